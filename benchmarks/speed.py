#!/usr/bin/env python3
"""Raw speed, old against new: the hot path, the strict evaluation and a plan, as ratios.

Builds the library twice with today's benchmark programs (benchmarks/bench_fitness.cpp and
bench_planner.cpp, which build against older versions too): at the base commit (default: the
code before the batch evaluation and the analytic strict check) and at the working tree.
Then runs both, each measurement old and new back to back (in alternating order), --runs
times, and prints the medians of the times and, for each row, the median of the pairs'
ratios old / new with their range:

- Problem::fitness on scenario 4 (one ξ at a time), and the new Problem::fitness_batch on
  populations of 30 (what the optimizers call), for uniform ξ and ξ about the start–goal line;
- the full evaluation with the strict segment checks (Problem::evaluate of a vector);
- a plan of scenario 4 at the paper's settings (bench_planner --paper, seeds 0..S-1), and with
  the defaults.

    python3 benchmarks/speed.py                 # base c0a3cbd, 5 runs
    python3 benchmarks/speed.py --base main --runs 3

Every run keeps its results, whole or not at all, in
benchmarks/results/speed_<base>_<new>.json (the two commits; ``+dirty`` when the working tree
had changes): each measurement's samples, old and new, the medians, the pairs' ratios, the
machine and its load. It prints them as a Markdown table, and ``--from FILE`` prints that
table again from a kept file without running anything, which is how
``benchmarks/results_page.py`` writes docs/results/speed.md:

    .venv/bin/python benchmarks/results_page.py docs/results/speed.md --title "..." \\
        -- python benchmarks/speed.py --from benchmarks/results/speed_c0a3cbd_<new>.json

``--instructions`` counts the work instead, which does not move with the load: valgrind's
callgrind (``--branch-sim=yes``) runs ``bench_fitness --samples 2000 --passes 1 --repeats 1
--batch 30 --strict`` of both builds for each distribution of ξ and reads, from the call records
of its output, the instructions and mispredicted branches (conditional and indirect) of every
call of ``Problem::fitness``, ``Problem::fitness_batch`` and the strict ``Problem::evaluate``
(inclusive); per evaluation is that over the evaluations (a warm-up pass and a timed one:
4,000 fitness evaluations, 2,000 strict ones). It keeps them, whole or not at all, in
benchmarks/results/instructions_<base>_<new>.json and prints the table; ``--from`` prints that
table too, and takes several files (one page, both tables):

    python3 benchmarks/speed.py --instructions
    python benchmarks/speed.py --from benchmarks/results/speed_c0a3cbd_<new>.json \\
        --from benchmarks/results/instructions_c0a3cbd_<new>.json

Times are CPU time of the benchmark process (--cpu-time of both programs): on a shared
machine the wall clock also counts the time other jobs hold the core. Alternating the two
builds and taking medians keeps the ratios fair when the load changes (a busy sibling
hyperthread still slows both). Builds go to build/speed-{base,new} (ccache helps).
"""
from __future__ import annotations

import argparse
import datetime
import json
import os
import shutil
import statistics
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from results_page import machine  # noqa: E402  (the page's own machine line, one home)
from results_page import write_page as write_whole  # noqa: E402  (whole or not at all)

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_BASE = "c0a3cbd"  # main before the batch evaluation and the analytic strict check
BENCHES = ["bench_fitness", "bench_planner"]


def run(cmd: list[str], **kw) -> str:
    return subprocess.run(cmd, check=True, text=True, capture_output=True, **kw).stdout


def configure_and_build(src: Path, build: Path, jobs: int) -> Path:
    env = dict(os.environ)
    if shutil.which("ccache"):
        env.setdefault("CMAKE_CXX_COMPILER_LAUNCHER", "ccache")
        env.setdefault("CCACHE_BASEDIR", str(ROOT.parent))
    gen = ["-G", "Ninja"] if shutil.which("ninja") else []
    run(["cmake", "-S", str(src), "-B", str(build), *gen, "-DCMAKE_BUILD_TYPE=Release",
         "-DHHPSO_BUILD_BENCHMARKS=ON", "-DHHPSO_WITH_LCM=OFF", "-DHHPSO_WITH_SIM=OFF"], env=env)
    run(["cmake", "--build", str(build), "-j", str(jobs), "--target", *BENCHES], env=env)
    return build / "benchmarks"


def base_sources(ref: str, dest: Path) -> Path:
    """The tree at `ref`, with today's benchmark programs in its benchmarks/."""
    commit = run(["git", "-C", str(ROOT), "rev-parse", "--verify", ref + "^{commit}"]).strip()
    src = dest / "src"
    stamp = dest / "commit"
    if not (stamp.exists() and stamp.read_text() == commit and src.exists()):
        shutil.rmtree(src, ignore_errors=True)
        # A new ref's files carry its commit time, older than the last build's objects:
        # start its build afresh (ccache keeps that cheap) or ninja would keep stale ones.
        shutil.rmtree(dest / "build", ignore_errors=True)
        src.mkdir(parents=True)
        with tempfile.TemporaryFile() as tar:
            subprocess.run(["git", "-C", str(ROOT), "archive", commit], stdout=tar, check=True)
            tar.seek(0)
            with tarfile.open(fileobj=tar) as t:
                t.extractall(src)
        stamp.write_text(commit)
    for name in BENCHES:
        shutil.copy2(ROOT / "benchmarks" / f"{name}.cpp", src / "benchmarks" / f"{name}.cpp")
    return src


def fitness_figures(bin_dir: Path, distribution: str) -> dict[str, float]:
    out = json.loads(run([str(bin_dir / "bench_fitness"), "--json", "--cpu-time", "--batch", "30", "--strict",
                          "--distribution", distribution, "--samples", "10000", "--passes", "5",
                          "--repeats", "5"]))
    fig = {"fitness_us": 1e6 / out["evals_per_second"]["median"],
           "strict_us": 1e6 / out["strict_evals_per_second"]["median"]}
    batch = out["batch_evals_per_second"]["median"]
    fig["batch_us"] = 1e6 / batch if batch > 0 else float("nan")
    return fig


def plan_figures(bin_dir: Path, paper: bool, seeds: int) -> dict[str, float]:
    cmd = [str(bin_dir / "bench_planner"), "--scenarios", "4", "--algorithms", "hhpso", "--seeds",
           str(seeds), "--budget-ms", "0", "--quiet", "--cpu-time"]
    if paper:
        cmd.append("--paper")
    line = run(cmd).strip().splitlines()[-1]
    # scn algorithm SR% strict% F ± sd CV ± sd median_ms p90_ms evals
    tok = line.split()
    return {"plan_ms": float(tok[-3]), "sr": float(tok[2]), "strict": float(tok[3]), "fitness": float(tok[4])}


def commit_of(ref: str) -> str:
    """The short commit of ``ref``; for the working tree (``None``), HEAD with ``+dirty`` when
    tracked files have changes."""
    if ref is not None:
        return run(["git", "-C", str(ROOT), "rev-parse", "--short", ref + "^{commit}"]).strip()
    head = run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"]).strip()
    dirty = run(["git", "-C", str(ROOT), "status", "--porcelain", "--untracked-files=no"]).strip()
    return head + ("+dirty" if dirty else "")


#: The table's rows: label, the new side's key, the old side's key (the batch is compared
#: with the old single evaluation, which had no batch), unit.
ROWS = [(f"{label}, {'uniform ξ' if dist == 'uniform' else 'ξ about the start–goal line'}", f"{key}:{dist}",
         f"{old}:{dist}", "µs")
        for dist in ("uniform", "near-line")
        for label, key, old in [("`Problem::fitness`, scenario 4", "fitness_us", "fitness_us"),
                                ("`Problem::fitness_batch`, populations of 30 (old: `Problem::fitness`)",
                                 "batch_us", "fitness_us"),
                                ("full strict evaluation (`Problem::evaluate`)", "strict_us", "strict_us")]]
ROWS += [("plan, scenario 4, hhpso `--paper` (median)", "plan_ms:paper", "plan_ms:paper", "ms"),
         ("plan, scenario 4, hhpso defaults (median)", "plan_ms:defaults", "plan_ms:defaults", "ms")]


#: What --instructions runs under callgrind (the first 1,000 samples for the strict evaluation).
CALLGRIND_SAMPLES, CALLGRIND_STRICT_SAMPLES = 2000, 1000
CALLGRIND_ARGS = ["--samples", str(CALLGRIND_SAMPLES), "--passes", "1", "--repeats", "1", "--batch", "30", "--strict"]
#: The functions counted, by the start of their demangled names (the overload the bench calls).
COUNTED = {"fitness": "hhpso::Problem::fitness(double const*",
           "batch": "hhpso::Problem::fitness_batch(",
           "strict": "hhpso::Problem::evaluate(Eigen::Matrix<double, -1, 1"}


def callgrind_counts(out_file: Path) -> dict[str, dict[str, int]]:
    """For each function of COUNTED, its calls and the sum of their inclusive events (``Ir``
    instructions, ``Bcm``/``Bim`` mispredicted conditional/indirect branches, ...), from the call
    records of a callgrind output file: a ``calls=`` line after ``cfn=`` (the callee, its name
    given once with its number and later by the number alone), then the call's inclusive cost."""
    names: dict[str, str] = {}
    events: list[str] = []
    counts: dict[str, dict[str, int]] = {key: {"calls": 0} for key in COUNTED}
    callee = pending = None
    for line in out_file.read_text(encoding="utf-8", errors="replace").splitlines():
        if pending is not None:  # the cost line of a call: its position, then the events
            for event, value in zip(events, line.split()[1:]):
                counts[pending][event] = counts[pending].get(event, 0) + int(value)
            pending = None
        elif line.startswith("events:"):
            events = line.split()[1:]
        elif line.startswith(("fn=", "cfn=")):
            ref = line.split("=", 1)[1]
            name = ref
            if ref.startswith("("):
                number, _, name = ref.partition(")")
                name = name.strip() or names.get(number, "")
                names[number] = name
            if line.startswith("cfn="):
                callee = next((key for key, prefix in COUNTED.items() if name.startswith(prefix)), None)
        elif line.startswith("calls=") and callee is not None:
            counts[callee]["calls"] += int(line[len("calls="):].split()[0])
            pending = callee
    return counts


def instruction_counts(bin_dir: Path, distribution: str, tmp: Path) -> dict[str, dict[str, int]]:
    """callgrind's counts of bench_fitness in ``bin_dir`` (see COUNTED), each with the number of
    evaluations it made: a warm-up pass and one timed pass."""
    out_file = tmp / f"callgrind.{bin_dir.parent.name}.{distribution}"
    subprocess.run(["valgrind", "--tool=callgrind", "--branch-sim=yes", f"--callgrind-out-file={out_file}",
                    str(bin_dir / "bench_fitness"), *CALLGRIND_ARGS, "--distribution", distribution],
                   check=True, capture_output=True, text=True)
    counts = callgrind_counts(out_file)
    counts["fitness"]["evaluations"] = counts["batch"]["evaluations"] = 2 * CALLGRIND_SAMPLES
    counts["strict"]["evaluations"] = 2 * CALLGRIND_STRICT_SAMPLES
    for key in ("fitness", "strict"):  # one call an evaluation, or the division would be wrong
        if counts[key]["calls"] != counts[key]["evaluations"]:
            raise RuntimeError(f"{out_file}: {COUNTED[key]}...) called {counts[key]['calls']} times, "
                               f"not {counts[key]['evaluations']}")
    return counts


def per_evaluation(counts: dict[str, int], what: str) -> float:
    """Instructions (``"Ir"``) or mispredicted branches (``"mispredicted"``: conditional and
    indirect) per evaluation; NaN where the library lacks the function."""
    if not counts.get("calls"):
        return float("nan")
    total = counts.get("Bcm", 0) + counts.get("Bim", 0) if what == "mispredicted" else counts.get(what, 0)
    return total / counts["evaluations"]


#: The instruction table's columns: heading, side, function (a key of COUNTED).
COLUMNS = [("old `Problem::fitness`", "old", "fitness"), ("new `Problem::fitness`", "new", "fitness"),
           ("new `fitness_batch`", "new", "batch"), ("old strict", "old", "strict"), ("new strict", "new", "strict")]


def instructions_markdown(results: dict) -> str:
    """The kept callgrind counts as Markdown: per evaluation, for each distribution, the
    instructions (with how many times fewer the new batch and strict evaluation take than the
    old single and strict ones) and the mispredicted branches."""
    counts = results["counts"]
    lines = ["## The work: instructions and mispredicted branches", "",
             f"old = {results['base']} ({results['base_commit']}), new = {results['new_commit']}; "
             f"{results['valgrind']} callgrind `--branch-sim=yes` of `bench_fitness {' '.join(results['args'])}` "
             "against each library, counted inclusive in the function named over all its calls and divided "
             "by the evaluations (a warm-up pass and a timed one: 4,000 fitness evaluations, 2,000 strict "
             "ones, `Problem::evaluate` of a vector); mispredicted branches are the conditional and the "
             "indirect ones, as callgrind models them. Counts do not move with the load.", "",
             "| per evaluation | " + " | ".join(c[0] for c in COLUMNS) + " |", "|---" * (len(COLUMNS) + 1) + "|"]
    for dist, label in (("uniform", "uniform ξ"), ("near-line", "about the line")):
        ir = [per_evaluation(counts[side][dist][key], "Ir") for _, side, key in COLUMNS]
        cells = [f"{v:,.0f}" if v == v else "–" for v in (round(x, -2) for x in ir)]
        if ir[2] == ir[2]:  # a library without the batch has no ratio
            cells[2] = f"**{cells[2]}** ({ir[0] / ir[2]:.1f}× fewer)"
        cells[4] = f"**{cells[4]}** ({ir[3] / ir[4]:.1f}×)"
        lines.append(f"| {label}: instructions | " + " | ".join(cells) + " |")
        bm = [per_evaluation(counts[side][dist][key], "mispredicted") for _, side, key in COLUMNS]
        lines.append(f"| {label}: mispredicted branches | " + " | ".join(f"{v:,.0f}" if v == v else "–" for v in bm)
                     + " |")
    return "\n".join(lines)


def markdown(results: dict) -> str:
    """The kept results as Markdown: the medians, the median of the pairs' ratios and their
    range, then the plans' SR, strict SR and fitness on both sides."""
    samples = results["samples"]
    lines = ["## CPU time, old against new", "",
             f"old = {results['base']} ({results['base_commit']}), new = {results['new_commit']}; "
             f"{results['runs']} pairs, old and new back to back, CPU time (fitness: 10,000 ξ × 5 passes, "
             f"median of 5 repeats; plans: seeds 0..{results['seeds'] - 1}); {results['machine']}.", "",
             "| | old | new | old / new (median of the pairs) | the pairs' range |", "|---|---|---|---|---|"]
    for label, key, old_key, unit in ROWS:
        ratios = [o / n for o, n in zip(samples["old"][old_key], samples["new"][key])]
        lines.append(f"| {label} | {statistics.median(samples['old'][old_key]):.2f} {unit} | "
                     f"{statistics.median(samples['new'][key]):.2f} {unit} | **{statistics.median(ratios):.2f}×** | "
                     f"{min(ratios):.2f}–{max(ratios):.2f} |")
    lines += ["", "The plans (deterministic; they must not get worse):", "",
              "| configuration | side | SR % | strict % | fitness |", "|---|---|---|---|---|"]
    for cfg in ("paper", "defaults"):
        for side in ("old", "new"):
            m = {k: statistics.median(v) for k, v in samples[side].items()}
            lines.append(f"| {'`--paper`' if cfg == 'paper' else 'defaults'} | {side} | {m[f'sr:{cfg}']:.1f} | "
                         f"{m[f'strict:{cfg}']:.1f} | {m[f'fitness:{cfg}']:.3f} |")
    return "\n".join(lines)


def count_instructions(results: dict, old_bin: Path, new_bin: Path) -> int:
    """--instructions: callgrind's counts of both builds for each distribution, kept and printed."""
    del results["runs"], results["seeds"]  # counts, not times: neither applies
    results["valgrind"] = run(["valgrind", "--version"]).strip()
    results["args"] = CALLGRIND_ARGS
    counts: dict[str, dict[str, dict]] = {"old": {}, "new": {}}
    with tempfile.TemporaryDirectory(prefix="speed-callgrind-") as tmp:
        for side, bin_dir in (("old", old_bin), ("new", new_bin)):
            for dist in ("uniform", "near-line"):
                try:
                    counts[side][dist] = instruction_counts(bin_dir, dist, Path(tmp))
                except subprocess.CalledProcessError as e:
                    sys.stderr.write(f"speed.py: callgrind failed: {' '.join(e.cmd)}\n{e.stderr}\n")
                    return 2
                except RuntimeError as e:
                    print(f"speed.py: {e}", file=sys.stderr)
                    return 2
                print(f"callgrind {side} {dist} done", file=sys.stderr)
    results["counts"] = counts
    return keep(results, "instructions", instructions_markdown)


def keep(results: dict, kind: str, table) -> int:
    """Keep a run's results as benchmarks/results/<kind>_<base>_<new>.json (whole or not at
    all) and print its table."""
    kept = ROOT / "benchmarks" / "results" / f"{kind}_{results['base_commit']}_{results['new_commit']}.json"
    write_whole(kept, json.dumps(results, indent=1) + "\n")
    print(f"speed.py: kept {kept.relative_to(ROOT)}", file=sys.stderr)
    print(table(results))
    return 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--base", default=DEFAULT_BASE, help="git ref of the old code (default %(default)s)")
    ap.add_argument("--runs", type=int, default=5, help="pairs of old and new runs of each measurement (default %(default)s)")
    ap.add_argument("--seeds", type=int, default=30, help="plans a run, seeds 0..N-1 (default %(default)s)")
    ap.add_argument("--jobs", type=int, default=2, help="build jobs (default %(default)s)")
    ap.add_argument("--instructions", action="store_true",
                    help="count instructions and mispredicted branches under callgrind instead of timing")
    ap.add_argument("--from", dest="from_files", type=Path, metavar="FILE", action="append",
                    help="print the table of a kept results file and run nothing (again for each file)")
    args = ap.parse_args()
    if args.from_files:
        tables = []
        for path in args.from_files:
            try:
                results = json.loads(path.read_text(encoding="utf-8"))
                tables.append(instructions_markdown(results) if "counts" in results else markdown(results))
            except (OSError, ValueError, KeyError) as e:
                print(f"speed.py: {path}: {type(e).__name__}: {e}", file=sys.stderr)
                return 2
        print("\n\n".join(tables))
        return 0
    if args.runs < 1 or args.seeds < 1:
        ap.error("--runs and --seeds must be >= 1")
    if args.instructions and not shutil.which("valgrind"):
        print("speed.py: --instructions needs valgrind (callgrind) on PATH", file=sys.stderr)
        return 2

    results = {"base": args.base, "base_commit": commit_of(args.base), "new_commit": commit_of(None),
               "date": datetime.date.today().isoformat(), "machine": machine(), "runs": args.runs,
               "seeds": args.seeds}
    work = ROOT / "build"
    try:
        old_bin = configure_and_build(base_sources(args.base, work / "speed-base"), work / "speed-base" / "build",
                                      args.jobs)
        new_bin = configure_and_build(ROOT, work / "speed-new", args.jobs)
    except subprocess.CalledProcessError as e:
        sys.stderr.write(f"speed.py: build failed: {' '.join(e.cmd)}\n{e.stdout}\n{e.stderr}\n")
        return 2

    if args.instructions:
        return count_instructions(results, old_bin, new_bin)

    # Old and new back to back for each measurement, in alternating order: this virtual
    # machine's speed drifts by tens of percent over minutes, which a pair shares. Each row's
    # ratio is the median of the pairs' ratios (and its range, the spread of the pairs).
    samples: dict[str, dict[str, list[float]]] = {"old": {}, "new": {}}
    measurements = [("fitness", dist) for dist in ("uniform", "near-line")] + [("plan", cfg) for cfg in ("paper", "defaults")]
    for r in range(args.runs):
        for kind, what in measurements:
            order = (("old", old_bin), ("new", new_bin)) if r % 2 == 0 else (("new", new_bin), ("old", old_bin))
            for side, bin_dir in order:
                if kind == "fitness":
                    figs = {f"{k}:{what}": v for k, v in fitness_figures(bin_dir, what).items()}
                else:
                    figs = {f"{k}:{what}": v for k, v in plan_figures(bin_dir, what == "paper", args.seeds).items()}
                for k, v in figs.items():
                    samples[side].setdefault(k, []).append(v)
        print(f"run {r + 1}/{args.runs} done", file=sys.stderr)

    results["samples"] = samples
    return keep(results, "speed", markdown)


if __name__ == "__main__":
    sys.exit(main())
