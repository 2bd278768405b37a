"""The paper's comparison (section 4.1, Table 2, Figure 4): many seeded plans per scenario,
algorithm and mode, run over local worker processes or as Ray tasks (:mod:`.executors`), summarized as Table 2
and drawn as the Figure 4 analogue.

A *mode* is how a plan is configured: ``"paper"`` is the paper-exact configuration
(``plan(..., paper=True)``), ``"strict"`` hhpso's defaults. Every run is a
:func:`pyhhpso.plan` call with a seed, so a bench is reproducible to the last digit (except
the wall times), whether it runs in one process, over ``jobs`` processes or on a Ray
cluster.

>>> from pyhhpso.bench import runner as bench
>>> b = bench.run_bench(bench.load_scenarios("1"), ["hhpso"], ["strict"], runs=2, jobs=1)
>>> [row["sr_percent"] for row in bench.summarize(b)]
[100.0]
"""

from __future__ import annotations

import csv
import io as _io
import math
import os
import shutil
import statistics
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Sequence

from .._core import Scenario
from ..io import files as _hio
from ..planner import ALGORITHMS
from ..scenarios import load_scenario
from .executors import LocalExecutor, Progress, RayExecutor, Task, make_executor, run_chunk, run_one

#: The modes a bench runs: the paper-exact configuration and hhpso's strict defaults.
MODES = ("paper", "strict")

#: The scalar fields of a run record, in the order of runs.csv.
RUN_FIELDS = ("scenario", "algorithm", "mode", "seed", "success", "strict_success", "fitness",
              "objective", "constraint_value", "time_s", "evaluations", "iterations")

#: The columns of table.csv (one row per scenario, algorithm and mode).
TABLE_FIELDS = ("scenario", "algorithm", "mode", "runs", "sr_percent", "sr_stderr_percent",
                "strict_sr_percent", "af_mean", "af_std", "ac_mean", "ac_std", "at_mean_s",
                "at_std_s", "median_time_s", "evaluations_mean")



@dataclass
class Bench:
    """What a bench ran and what came out.

    ``runs`` holds one record per run (the :data:`RUN_FIELDS` plus ``history_fitness`` and
    ``history_constraint_value``, lists per iteration), in the order scenario, algorithm,
    mode, seed. ``best`` maps (scenario, algorithm, mode) to the best run's seed, fitness
    and waypoints: strict success first, then the paper's success, then the lowest fitness.
    """

    scenarios: dict[str, Scenario]
    algorithms: list[str]
    modes: list[str]
    seeds: list[int]
    runs: list[dict[str, Any]] = field(default_factory=list)
    best: dict[tuple[str, str, str], dict[str, Any]] = field(default_factory=dict)
    wall_s: float = 0.0
    executor: str = "local"
    workers: int = 1

    def config(self) -> dict[str, Any]:
        return {"scenarios": list(self.scenarios), "algorithms": list(self.algorithms),
                "modes": list(self.modes), "runs": len(self.seeds),
                "seed_base": self.seeds[0] if self.seeds else 0,
                "executor": self.executor, "workers": self.workers,
                "wall_s": round(self.wall_s, 3)}


# --- choosing what to run ------------------------------------------------------------------

def load_scenarios(spec: str | Sequence[str]) -> dict[str, Scenario]:
    """Scenarios by label from a comma-separated list (or a sequence) of built-in names
    ("1".."4", "scenario1".."scenario4") or scenario JSON files.

    The label is the scenario's name, made unique with "#2", "#3", ... Raises ValueError
    for an empty list or a bad scenario.
    """
    items = [s.strip() for s in spec.split(",")] if isinstance(spec, str) else list(spec)
    if not items or any(not s for s in items):
        raise ValueError(f"scenarios must be a comma-separated list of 1..4 or scenario "
                         f"files, got {spec!r}")
    out: dict[str, Scenario] = {}
    for item in items:
        s = load_scenario(item)
        label, k = s.name, 1
        while label in out:
            k += 1
            label = f"{s.name}#{k}"
        out[label] = s
    return out


def parse_algorithms(spec: str | Sequence[str]) -> list[str]:
    """``"all"`` (every name in :data:`pyhhpso.ALGORITHMS`) or a comma-separated list."""
    if isinstance(spec, str):
        if spec.strip() == "all":
            return list(ALGORITHMS)
        items = [a.strip() for a in spec.split(",")]
    else:
        items = list(spec)
    if not items:
        raise ValueError("algorithms must name at least one algorithm")
    for a in items:
        if a not in ALGORITHMS:
            raise ValueError(f"unknown algorithm {a!r}; choose from all, "
                             f"{', '.join(ALGORITHMS)}")
    if len(set(items)) != len(items):
        raise ValueError(f"algorithms: a name is repeated in {','.join(items)}")
    return items


def parse_modes(mode: str) -> list[str]:
    """``"paper"``, ``"strict"`` or ``"both"``."""
    if mode == "both":
        return list(MODES)
    if mode not in MODES:
        raise ValueError(f"mode must be paper, strict or both, got {mode!r}")
    return [mode]


def run_bench(scenarios: dict[str, Scenario], algorithms: Sequence[str],
              modes: Sequence[str], runs: int = 100, seed_base: int = 0, jobs: int = 1,
              executor: LocalExecutor | RayExecutor | None = None,
              progress: Progress | None = None) -> Bench:
    """Run every (scenario, algorithm, mode, seed) with seeds seed_base .. seed_base+runs-1.

    The runs go to ``executor`` (entered by the caller: see :func:`make_executor`), else to
    ``jobs`` local processes. ``progress(n)`` is called as each chunk of n runs finishes.
    Raises ValueError for bad arguments.
    """
    if isinstance(runs, bool) or not isinstance(runs, int) or runs < 1:
        raise ValueError(f"runs must be an integer >= 1, got {runs!r}")
    if isinstance(seed_base, bool) or not isinstance(seed_base, int) or seed_base < 0 \
            or seed_base + runs > 2**64:
        raise ValueError(f"seed_base must be an integer in [0, 2**64 - runs], got {seed_base!r}")
    if not scenarios:
        raise ValueError("scenarios must hold at least one scenario")
    algorithms = parse_algorithms(list(algorithms))
    if not modes:
        raise ValueError("modes must hold at least one of paper, strict")
    for m in modes:
        parse_modes(m)
    if executor is None:
        with LocalExecutor(jobs) as local:
            return run_bench(scenarios, algorithms, modes, runs, seed_base,
                             executor=local, progress=progress)
    seeds = list(range(seed_base, seed_base + runs))
    tasks: list[Task] = []
    for label in scenarios:
        for a in algorithms:
            for m in modes:
                for seed in seeds:
                    tasks.append((len(tasks), label, a, m, seed))
    texts = {label: s.to_json() for label, s in scenarios.items()}

    bench = Bench(dict(scenarios), list(algorithms), list(modes), seeds,
                  executor=executor.name, workers=executor.workers)
    t0 = time.perf_counter()
    results = executor.run(texts, tasks, progress)
    bench.wall_s = time.perf_counter() - t0

    results.sort(key=lambda item: item[0])
    if [i for i, _ in results] != list(range(len(tasks))):
        raise RuntimeError("bench: some runs are missing from the results")
    for _, record in results:
        waypoints = record.pop("waypoints")
        key = (record["scenario"], record["algorithm"], record["mode"])
        rank = _rank(record)
        if key not in bench.best or rank < bench.best[key]["rank"]:
            bench.best[key] = {"rank": rank, "seed": record["seed"],
                               "fitness": record["fitness"], "waypoints": waypoints}
        bench.runs.append(record)
    for b in bench.best.values():
        b.pop("rank")
    return bench


def _rank(record: dict[str, Any]) -> tuple:
    return (not record["strict_success"], not record["success"], record["fitness"],
            record["seed"])


# --- Table 2 -------------------------------------------------------------------------------

def _mean_std(values: Sequence[float]) -> tuple[float, float]:
    m = statistics.fmean(values)
    return m, (statistics.stdev(values) if len(values) > 1 else 0.0)


def groups(bench: Bench) -> Iterable[tuple[tuple[str, str, str], list[dict[str, Any]]]]:
    """The runs of each (scenario, algorithm, mode), in the bench's order."""
    by_key: dict[tuple[str, str, str], list[dict[str, Any]]] = {}
    for r in bench.runs:
        by_key.setdefault((r["scenario"], r["algorithm"], r["mode"]), []).append(r)
    return by_key.items()


def summarize(bench: Bench) -> list[dict[str, Any]]:
    """Table 2 as rows of :data:`TABLE_FIELDS`: SR, AF (fitness F + 10 CV), AC (constraint
    value) and AT (wall time) as in the paper, plus strict SR and the median time.

    SR's spread is the standard error of a rate, 100·sqrt(p(1-p)/n); AF, AC and AT carry
    the sample standard deviation across runs.
    """
    rows = []
    for (scenario, algorithm, mode), runs in groups(bench):
        n = len(runs)
        p = sum(r["success"] for r in runs) / n
        af = _mean_std([r["fitness"] for r in runs])
        ac = _mean_std([r["constraint_value"] for r in runs])
        times = [r["time_s"] for r in runs]
        at = _mean_std(times)
        rows.append({
            "scenario": scenario, "algorithm": algorithm, "mode": mode, "runs": n,
            "sr_percent": 100.0 * p, "sr_stderr_percent": 100.0 * math.sqrt(p * (1 - p) / n),
            "strict_sr_percent": 100.0 * sum(r["strict_success"] for r in runs) / n,
            "af_mean": af[0], "af_std": af[1], "ac_mean": ac[0], "ac_std": ac[1],
            "at_mean_s": at[0], "at_std_s": at[1], "median_time_s": statistics.median(times),
            "evaluations_mean": statistics.fmean(r["evaluations"] for r in runs),
        })
    return rows


MARKDOWN_HEADER = ("scenario", "algorithm", "mode", "runs", "SR %", "strict SR %", "AF", "AC",
                   "AT (ms)", "median ms")


def _pm(mean: float, std: float, digits: int) -> str:
    return f"{mean:.{digits}f} ± {std:.{digits}f}"


def table_markdown(rows: Sequence[dict[str, Any]]) -> str:
    """Table 2 as a Markdown table (SR ± its standard error; AF, AC, AT ± std)."""
    lines = ["| " + " | ".join(MARKDOWN_HEADER) + " |",
             "|" + "---|" * len(MARKDOWN_HEADER)]
    for r in rows:
        cells = (r["scenario"], r["algorithm"], r["mode"], str(r["runs"]),
                 _pm(r["sr_percent"], r["sr_stderr_percent"], 1),
                 f"{r['strict_sr_percent']:.1f}",
                 _pm(r["af_mean"], r["af_std"], 3), _pm(r["ac_mean"], r["ac_std"], 4),
                 _pm(r["at_mean_s"] * 1e3, r["at_std_s"] * 1e3, 2),
                 f"{r['median_time_s'] * 1e3:.2f}")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def parse_table_markdown(text: str) -> list[dict[str, str]]:
    """The rows of a :func:`table_markdown` table as dicts of cell text (for checks)."""
    lines = [ln.strip() for ln in text.strip().splitlines()]
    cells = [[c.strip() for c in ln.strip("|").split("|")] for ln in lines]
    header, rule, body = cells[0], cells[1], cells[2:]
    if tuple(header) != MARKDOWN_HEADER or any(set(c) - {"-"} for c in rule):
        raise ValueError("not a bench table: unexpected header")
    for row in body:
        if len(row) != len(header):
            raise ValueError(f"bench table: a row has {len(row)} cells, not {len(header)}")
    return [dict(zip(header, row)) for row in body]


def _csv_text(fields: Sequence[str], rows: Iterable[dict[str, Any]]) -> str:
    out = _io.StringIO()
    w = csv.DictWriter(out, fieldnames=list(fields), extrasaction="ignore",
                       lineterminator="\n")
    w.writeheader()
    for row in rows:
        w.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in row.items()})
    return out.getvalue()


# --- files ---------------------------------------------------------------------------------

def summary_document(bench: Bench, rows: Sequence[dict[str, Any]] | None = None) -> dict:
    """The machine-readable summary (what ``hhpso bench --json`` prints)."""
    return {"config": bench.config(), "table": list(rows if rows is not None
                                                     else summarize(bench))}


def runs_document(bench: Bench) -> dict:
    """Every run record and the best run's waypoints per scenario, algorithm and mode."""
    best = [{"scenario": s, "algorithm": a, "mode": m, **b}
            for (s, a, m), b in bench.best.items()]
    return {"config": bench.config(), "runs": bench.runs, "best": best}


def figure_name(label: str) -> str:
    safe = "".join(c if c.isalnum() or c in "-_" else "_" for c in label)
    return f"figure4_{safe}.png"


def check_output_folder(folder: str | os.PathLike[str]) -> Path:
    """The output folder ``folder`` as a Path, checked before any run: ValueError for an
    empty name or a path that is not a folder (it is created when the results are
    written, so a bench that fails or is interrupted leaves none behind)."""
    if not os.fspath(folder):
        raise ValueError("the output folder must be named, got ''")
    out = Path(folder)
    if out.exists() and not out.is_dir():
        raise ValueError(f"output folder {os.fspath(folder)} exists and is not a folder")
    return out


def write_outputs(bench: Bench, folder: str | os.PathLike[str],
                  rows: Sequence[dict[str, Any]] | None = None,
                  figures: bool = True) -> list[Path]:
    """Write runs.csv, runs.json, table.md, table.csv and one Figure 4 analogue per
    scenario into ``folder`` (created if missing), all of them or none: each is staged
    and all are renamed into place at the end; a folder this call created is removed
    again when anything fails."""
    out = check_output_folder(folder)
    created = not out.exists()
    out.mkdir(parents=True, exist_ok=True)
    rows = list(rows if rows is not None else summarize(bench))
    names = ["runs.csv", "runs.json", "table.md", "table.csv"]
    try:
        with _hio.Outputs() as staged:
            staged.write_text(out / "runs.csv", _csv_text(RUN_FIELDS, bench.runs))
            staged.write_text(out / "runs.json", _hio.dumps_json(runs_document(bench), indent=1))
            staged.write_text(out / "table.md", table_markdown(rows))
            staged.write_text(out / "table.csv", _csv_text(TABLE_FIELDS, rows))
            if figures:
                from ..viz.plots import save_figure  # noqa: PLC0415 - matplotlib only here

                for label in bench.scenarios:
                    name = figure_name(label)
                    save_figure(comparison_figure(bench, label), out / name, dpi=90,
                                outputs=staged)
                    names.append(name)
    except BaseException:
        if created:
            shutil.rmtree(out, ignore_errors=True)
        raise
    return [out / name for name in names]


# --- Figure 4 ------------------------------------------------------------------------------

def _band(histories: list[list[float]]):
    import numpy as np  # noqa: PLC0415

    length = max(len(h) for h in histories)
    # A run that stopped early keeps its last best (a best never gets worse).
    a = np.array([h + [h[-1]] * (length - len(h)) for h in histories if h])
    q = np.percentile(a, [25, 50, 75], axis=0)
    return np.arange(1, length + 1), q[0], q[1], q[2]


def comparison_figure(bench: Bench, label: str):
    """The Figure 4 analogue of one scenario: per mode a row with the top view and each
    algorithm's best path, the global best's fitness over the iterations and its
    constraint value (median and interquartile band across runs, per algorithm)."""
    from matplotlib import colormaps  # noqa: PLC0415
    from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: PLC0415
    from matplotlib.figure import Figure  # noqa: PLC0415

    from ..viz.plots import draw_scenario  # noqa: PLC0415

    scenario = bench.scenarios[label]
    colors = colormaps["tab10"]
    rows = len(bench.modes)
    # A fixed layout: constrained layout would double the drawing time of these figures.
    fig = Figure(figsize=(16.0, 5.2 * rows))
    FigureCanvasAgg(fig)
    axes = fig.subplots(rows, 3, squeeze=False, gridspec_kw={"width_ratios": [1.25, 1, 1]})
    fig.subplots_adjust(left=0.045, right=0.985, bottom=0.1 / rows, top=1 - 0.13 / rows,
                        wspace=0.28, hspace=0.32)
    runs = {key: rs for key, rs in groups(bench)}
    for row, mode in enumerate(bench.modes):
        top, conv_f, conv_cv = axes[row]
        draw_scenario(top, scenario, None, contours=False)
        for k, a in enumerate(bench.algorithms):
            best = bench.best.get((label, a, mode))
            rs = runs.get((label, a, mode))
            if best is None or not rs:
                continue
            w = best["waypoints"]
            top.plot([p[0] for p in w], [p[1] for p in w], "-", color=colors(k % 10), lw=2,
                     zorder=6, label=f"{a} (seed {best['seed']}, {best['fitness']:.3f})")
            for ax, key in ((conv_f, "history_fitness"), (conv_cv, "history_constraint_value")):
                x, q1, med, q3 = _band([r[key] for r in rs])
                ax.plot(x, med, color=colors(k % 10), lw=1.8, label=a)
                ax.fill_between(x, q1, q3, color=colors(k % 10), alpha=0.2, lw=0)
        top.legend(loc="upper left", fontsize=7, framealpha=0.85)
        top.set_title(f"{mode} mode: best path of each algorithm")
        conv_f.set_yscale("log")
        conv_f.set_ylabel("fitness F + 10·CV")
        conv_f.set_title(f"{mode} mode: fitness of the global best")
        conv_cv.set_yscale("symlog", linthresh=1e-3)
        conv_cv.set_ylim(bottom=0)
        conv_cv.set_ylabel("constraint value CV")
        conv_cv.set_title(f"{mode} mode: constraint value of the global best")
        for ax in (conv_f, conv_cv):
            ax.set_xlabel("iteration")
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=7)
    fig.suptitle(f"{label}: best path per algorithm; convergence as the median and "
                 f"interquartile band over {len(bench.seeds)} runs")
    return fig


__all__ = ["Bench", "LocalExecutor", "RayExecutor", "make_executor", "MARKDOWN_HEADER", "MODES", "RUN_FIELDS", "TABLE_FIELDS",
           "comparison_figure", "figure_name", "groups", "load_scenarios",
           "parse_algorithms", "parse_modes", "parse_table_markdown", "run_bench", "run_chunk",
           "run_one", "runs_document", "summarize", "summary_document", "table_markdown",
           "write_outputs"]
