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


def write_whole(path: Path, text: str) -> None:
    """Whole or not at all: a temporary file beside ``path``, renamed over it."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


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


def markdown(results: dict) -> str:
    """The kept results as Markdown: the medians, the median of the pairs' ratios and their
    range, then the plans' SR, strict SR and fitness on both sides."""
    samples = results["samples"]
    lines = [f"old = {results['base']} ({results['base_commit']}), new = {results['new_commit']}; "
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


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--base", default=DEFAULT_BASE, help="git ref of the old code (default %(default)s)")
    ap.add_argument("--runs", type=int, default=5, help="pairs of old and new runs of each measurement (default %(default)s)")
    ap.add_argument("--seeds", type=int, default=30, help="plans a run, seeds 0..N-1 (default %(default)s)")
    ap.add_argument("--jobs", type=int, default=2, help="build jobs (default %(default)s)")
    ap.add_argument("--from", dest="from_file", type=Path, metavar="FILE",
                    help="print the table of a kept results file and run nothing")
    args = ap.parse_args()
    if args.from_file:
        try:
            results = json.loads(args.from_file.read_text(encoding="utf-8"))
        except (OSError, ValueError) as e:
            print(f"speed.py: {args.from_file}: {e}", file=sys.stderr)
            return 2
        print(markdown(results))
        return 0
    if args.runs < 1 or args.seeds < 1:
        ap.error("--runs and --seeds must be >= 1")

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
    kept = ROOT / "benchmarks" / "results" / f"speed_{results['base_commit']}_{results['new_commit']}.json"
    write_whole(kept, json.dumps(results, indent=1) + "\n")
    print(f"speed.py: kept {kept.relative_to(ROOT)}", file=sys.stderr)
    print(markdown(results))
    return 0


if __name__ == "__main__":
    sys.exit(main())
