"""``hhpso bench``: the paper's comparison (Table 2, Figure 4), locally or on Ray."""

from __future__ import annotations

import os

import click

import pyhhpso
from pyhhpso.bench import runner as _bench
from pyhhpso.io.files import dumps_json
from pyhhpso.viz.progress import runs_progress


def _count(limit: str):
    """A click callback: an integer in [1, LIMITS[limit]] (or None)."""
    high = int(pyhhpso.LIMITS[limit])

    def check(ctx, param, value):
        if value is not None and not 1 <= value <= high:
            raise click.BadParameter(f"must be in [1, {high}], got {value}")
        return value

    return check


@click.command("bench")
@click.option("--scenarios", default="1,2,3,4", show_default=True, metavar="1,2,3,4|FILES",
              help="Comma-separated built-in scenarios (1..4) or scenario JSON files.")
@click.option("--runs", type=int, default=100, show_default=True, metavar="N",
              callback=_count("max_bench_runs"),
              help="Seeded runs per scenario, algorithm and mode.")
@click.option("--algorithms", default="all", show_default=True, metavar="all|LIST",
              help="all, or a comma-separated list of: " + ", ".join(pyhhpso.ALGORITHMS) + ".")
@click.option("--mode", type=click.Choice(["paper", "strict", "both"]), default="both",
              show_default=True,
              help="paper: the paper-exact configuration (--paper of hhpso plan); strict: "
                   "hhpso's defaults; both: each run in both.")
@click.option("--seed-base", "seed_base", type=click.IntRange(min=0), default=0,
              show_default=True, metavar="N", help="Seeds N .. N+runs-1.")
@click.option("--jobs", type=int, default=None, callback=_count("max_threads"), metavar="N",
              help="Local worker processes (or the CPUs of a local Ray instance) "
                   "[default: the CPU count].")
@click.option("--ray", "ray_address", is_flag=False, flag_value="", default=None,
              metavar="[ADDRESS]",
              help="Run as Ray tasks: on the cluster at ADDRESS (HOST:PORT, ray://HOST:PORT "
                   "or auto), or without ADDRESS on a local Ray instance. Needs "
                   "pip install 'hhpso[ray]' (and hhpso on every node).")
@click.option("-o", "--output", "output", type=click.Path(file_okay=False), default=None,
              metavar="DIR", help="Write runs.csv, runs.json, table.md, table.csv and "
                                  "figure4_<scenario>.png here (created if missing).")
@click.option("--json", "as_json", is_flag=True,
              help="Print the summary as JSON (no progress bar).")
def command(scenarios: str, runs: int, algorithms: str, mode: str, seed_base: int,
            jobs: int | None, ray_address: str | None, output: str | None,
            as_json: bool) -> None:
    """Run the paper's comparison and print its Table 2.

    Every (scenario, algorithm, mode, seed) is one seeded plan; the runs go to --jobs local
    worker processes, or with --ray to Ray tasks, and give the same numbers either way
    (except the wall times). Prints per scenario, algorithm and mode: SR (%, the paper's
    success, ± its standard error), strict SR, AF (mean fitness F + 10 CV ± std), AC (mean
    constraint value ± std), AT (mean time ± std) and the median time, as a Markdown
    table. With -o DIR it also writes every run and, per scenario, the Figure 4 analogue:
    each algorithm's best path over the top view, and the convergence of fitness and of
    constraint value (median and interquartile band across runs).

    \b
    Examples:
      hhpso bench -o bench/                        # the full comparison, both modes
      hhpso bench --scenarios 3,4 --algorithms hhpso,hybrid-pso --runs 20 --mode strict
      hhpso bench --runs 100 --ray                 # on a local Ray instance
      hhpso bench --ray head-node:6379 --json      # on a Ray cluster
    """
    loaded = _bench.load_scenarios(scenarios)
    chosen = _bench.parse_algorithms(algorithms)
    modes = _bench.parse_modes(mode)
    jobs = jobs or os.cpu_count() or 1
    total = len(loaded) * len(chosen) * len(modes) * runs
    if total > pyhhpso.LIMITS["max_bench_runs"]:
        raise click.BadParameter(f"{total} runs in all (scenarios x algorithms x modes x runs) "
                                 f"is more than {pyhhpso.LIMITS['max_bench_runs']}",
                                 param_hint="'--runs'")
    if seed_base + runs > 2**64:
        raise click.BadParameter(f"seeds {seed_base} .. {seed_base + runs - 1} go beyond 2**64 - 1",
                                 param_hint="'--seed-base'")
    use_ray = ray_address is not None
    if output is not None:  # before the runs, not after them
        _bench.check_output_folder(output)

    # Connect (or start Ray) before the progress bar, so a failure is one line alone.
    with _bench.make_executor(jobs, use_ray, ray_address) as executor:
        def execute(progress):
            return _bench.run_bench(loaded, chosen, modes, runs=runs, seed_base=seed_base,
                                    executor=executor, progress=progress)

        if as_json:
            result = execute(None)
        else:
            bar = runs_progress(total, f"bench: {total} runs", after_s=0.0)
            bar.advance(0)
            try:
                result = execute(bar.advance)
            finally:
                bar.close()
    rows = _bench.summarize(result)
    written = _bench.write_outputs(result, output, rows) if output is not None else []
    if as_json:
        click.echo(dumps_json(_bench.summary_document(result, rows)), nl=False)
    else:
        click.echo(_bench.table_markdown(rows), nl=False)
        where = (f"{result.executor} ({result.workers} CPUs)" if use_ray else
                 f"{result.workers} local worker" + ("s" if result.workers > 1 else ""))
        click.echo(f"bench: {total} runs in {result.wall_s:.1f} s on {where}", err=True)
        if written:
            click.echo(f"wrote {len(written)} files to {output}", err=True)
