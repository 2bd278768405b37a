"""The planner's sweeps, as Markdown tables: the paper's open choices, what each improvement
over the paper buys, the time budgets, and what an evaluation costs.

Each table row is one ``bench_planner --markdown`` run (HHPSO, seeds 0-99, one setting
changed, the others at the defaults or at the paper-exact configuration); this script runs
them, reads the rows they print and pivots them into the tables of one section. The
evaluation costs are ``bench_fitness --json``. It prints Markdown on standard output, for
``benchmarks/results_page.py``, which writes the section's page under ``docs/results/``:

    cmake -S . -B build/dev -G Ninja -DHHPSO_BUILD_BENCHMARKS=ON && \\
        cmake --build build/dev --target bench_planner bench_fitness
    .venv/bin/python benchmarks/results_page.py docs/results/planner-open-choices.md \\
        --title "..." -- python benchmarks/sweep_planner.py open-choices

``--set KEY=VALUE`` is added to every run of the defaults, ``--paper-set KEY=VALUE`` to every
run of the paper-exact configuration (``--set refine=0 --paper-set velocity_clamp=0.03`` is
the configuration the code had before the refinement joined the defaults and ``--paper`` lost
its velocity clamp). Fitness, SR, strict SR and evaluations are deterministic per seed; the
times, and what a time budget reaches, move with the machine's load.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

#: The open choices: option key, the table's title, its first column, the values, the default.
#: The paper-exact configuration has the same values, except where PAPER_VALUES says.
OPEN_CHOICES = [
    ("control_points", "Number of decision control points (`control_points`)", "control points",
     ["2", "3", "4", "5", "6", "8", "10"], "4"),
    ("velocity_clamp", "Velocity clamp (`velocity_clamp`, |v_d| ≤ k·(upper_d − lower_d))", "k",
     ["0", "0.02", "0.03", "0.05", "0.1", "0.2", "0.5"], "0.03"),
    ("bounds", "Bounds handling (`bounds`: clamp zeroes the velocity component, reflect reverses "
     "it, random redraws the position)", "rule", ["clamp", "reflect", "random"], "clamp"),
    ("first_injection", "First injection count λ₁ (`first_injection`; λ_{α+1} = 0.9 λ_α, rounded "
     "each iteration; unset = N/2 = 15)", "λ₁", ["0", "3", "6", "10", "15", "30"], "15"),
]

PAPER_VALUES = {"velocity_clamp": "0"}  # the paper has no velocity clamp

#: What each improvement buys: the defaults without one, the paper-exact configuration with one.
WITHOUT = [
    ("**defaults**", []),
    ("without feasibility_first", ["feasibility_first=0"]),
    ("without segment_checks", ["segment_checks=0"]),
    ("altitude margin 0", ["margin_altitude=0"]),
    ("altitude margin 0.2", ["margin_altitude=0.2"]),
    ("without repair", ["repair=0"]),
    ("without feasible_archive", ["feasible_archive=0"]),
    ("without repair and archive", ["repair=0", "feasible_archive=0"]),
    ("margin 0 and without repair", ["margin_altitude=0", "repair=0"]),
    ("without init_clearance_floor", ["init_clearance_floor=0"]),
    ("without the refinement", ["refine=0"]),
]
WITH = [
    ("**paper-exact**", []),
    ("+ feasibility_first", ["feasibility_first=1"]),
    ("+ segment_checks", ["segment_checks=1"]),
    ("+ altitude margin 0.1", ["margin_altitude=0.1"]),
    ("+ repair", ["repair=1"]),
    ("+ feasible_archive", ["feasible_archive=1"]),
    ("+ strict_archive (FCL check of the global best each iteration; off by default)",
     ["strict_archive=1"]),
    ("+ init_clearance_floor", ["init_clearance_floor=1"]),
    ("+ the refinement", ["refine=1"]),
]

#: The time budgets, HHPSO on scenario 4: label, paper-exact?, settings, seeds.
BUDGETS = [
    ("none (25 iterations)", False, [], 100),
    ("10 ms", False, ["time_budget_ms=10"], 100),
    ("20 ms", False, ["time_budget_ms=20"], 100),
    ("50 ms", False, ["time_budget_ms=50"], 100),
    ("50 ms, seeds 0–499", False, ["time_budget_ms=50"], 500),
    ("100 ms", False, ["time_budget_ms=100"], 100),
    ("50 ms, paper-exact", True, ["time_budget_ms=50"], 100),
    ("250 iterations (no budget), repair and feasible archive off", False,
     ["iterations=250", "repair=0", "feasible_archive=0"], 100),
]


@dataclass(frozen=True)
class Row:
    """One row `bench_planner --markdown` prints: one scenario and algorithm over the seeds."""
    scenario: int
    sr: float
    strict: float
    fitness: str  # "mean ± sd", as printed
    median_ms: float
    evals: int

    @property
    def mean(self) -> str:
        return self.fitness.split(" ± ")[0]


def parse_rows(text: str) -> dict[int, Row]:
    """The rows of a `bench_planner --markdown --quiet` run, by scenario."""
    rows = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.split("|")]
        if len(cells) < 10 or not cells[1].isdigit():
            continue
        rows[int(cells[1])] = Row(int(cells[1]), float(cells[3]), float(cells[4]), cells[5],
                                  float(cells[7]), int(cells[9]))
    return rows


class Sweep:
    def __init__(self, build: Path, defaults_set: list[str], paper_set: list[str]):
        self.bench = build / "benchmarks" / "bench_planner"
        self.fitness_bench = build / "benchmarks" / "bench_fitness"
        self.defaults_set = defaults_set
        self.paper_set = paper_set

    def run(self, paper: bool, sets: list[str], scenarios: str = "1,2,3,4",
            seeds: int = 100) -> dict[int, Row]:
        """One bench_planner run of HHPSO: the base configuration's settings, then ``sets``."""
        base = self.paper_set if paper else self.defaults_set
        command = [str(self.bench), "--quiet", "--markdown", "--algorithms", "hhpso",
                   "--budget-ms", "0", "--scenarios", scenarios, "--seeds", str(seeds)]
        command += ["--paper"] if paper else []
        for s in [*base, *sets]:
            command += ["--set", s]
        print("sweep_planner.py:", " ".join(command[1:]), file=sys.stderr, flush=True)
        out = subprocess.run(command, check=True, capture_output=True, text=True).stdout
        rows = parse_rows(out)
        if sorted(rows) != sorted(int(s) for s in scenarios.split(",")):
            raise SystemExit(f"sweep_planner.py: {' '.join(command)} printed no row for every scenario")
        return rows


def cell(row: Row) -> str:
    """A mean fitness, with the strict % and SR in brackets where they are below 100."""
    notes = [f"{row.strict:g}"] if row.strict < 100 else []
    notes += [f"SR {row.sr:g}"] if row.sr < 100 else []
    return row.mean + (f" ({', '.join(notes)})" if notes else "")


def strict_cell(row: Row) -> str:
    """Strict %, fitness (and SR where below 100)."""
    sr = f", SR {row.sr:g}" if row.sr < 100 else ""
    return f"{row.strict:g}, {row.mean}{sr}"


def table(header: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def configured(sets: list[str], key: str, default: str) -> str:
    """The value of ``key`` in a configuration: its last ``KEY=VALUE`` in ``sets``, or ``default``."""
    values = [s.split("=", 1)[1] for s in sets if s.split("=", 1)[0] == key]
    return values[-1] if values else default


def bold_if(condition: bool, text: str) -> str:
    return f"**{text}**" if condition else text


def open_choices(sweep: Sweep) -> str:
    parts = []
    for key, title, column, values, default in OPEN_CHOICES:
        # Bold: each configuration's own value (--set / --paper-set may have changed it).
        ours = configured(sweep.defaults_set, key, default)
        papers = configured(sweep.paper_set, key, PAPER_VALUES.get(key, default))
        rows = []
        for value in values:
            d = sweep.run(False, [f"{key}={value}"])
            p = sweep.run(True, [f"{key}={value}"])
            rows.append([bold_if(value in (ours, papers), value),
                         *(bold_if(value == ours, cell(d[s])) for s in range(1, 5)),
                         *(bold_if(value == papers, cell(p[s])) for s in range(1, 5)),
                         str(d[4].evals), f"{d[4].median_ms:.1f}"])
        header = [column, "defaults s1", "s2", "s3", "s4", "paper-exact s1", "s2", "s3", "s4",
                  "defaults s4 evals", "defaults s4 median ms"]
        parts.append(f"**{title}**\n\n{table(header, rows)}")
    return "\n\n".join(parts)


def improvements(sweep: Sweep) -> str:
    without = [[label, *(strict_cell(r[s]) for s in range(1, 5))]
               for label, sets in WITHOUT for r in [sweep.run(False, sets)]]
    with_ = [[label, *(strict_cell(r[s]) for s in range(1, 5))]
             for label, sets in WITH for r in [sweep.run(True, sets)]]
    header = ["configuration", "s1", "s2", "s3", "s4"]
    return ("**The defaults without one of them** (strict %, mean fitness; SR where below 100)"
            f"\n\n{table(header, without)}\n\n"
            "**The paper-exact configuration with one of them** (strict %, mean fitness; SR where "
            f"below 100)\n\n{table(header, with_)}")


def budgets(sweep: Sweep) -> str:
    rows = []
    for label, paper, sets, seeds in BUDGETS:
        r = sweep.run(paper, sets, scenarios="4", seeds=seeds)[4]
        rows.append([label, f"{r.sr:g}", f"{r.strict:g}", r.fitness, f"{r.median_ms:.1f}",
                     f"{r.evals:,}"])
    header = ["budget", "SR %", "strict %", "fitness", "median ms", "evals"]
    return "**HHPSO on scenario 4, seeds 0–99 unless said**\n\n" + table(header, rows)


def costs(sweep: Sweep) -> str:
    """What an evaluation costs on scenario 4 (35 waypoints, 4 control points), CPU time."""
    runs = {}
    for distribution in ("uniform", "near-line"):
        command = [str(sweep.fitness_bench), "--json", "--cpu-time", "--batch", "30", "--strict",
                   "--breakdown", "--distribution", distribution]
        print("sweep_planner.py:", " ".join(command[1:]), file=sys.stderr, flush=True)
        out = subprocess.run(command, check=True, capture_output=True, text=True).stdout
        runs[distribution] = json.loads(out)
    what = [("hot-path evaluation (`Problem::fitness`, one ξ at a time)", "evals_per_second"),
            ("`Problem::fitness_batch`, populations of 30 (what the optimizers call)",
             "batch_evals_per_second"),
            ("the B-spline alone (control polygon to waypoints)", "spline_per_second"),
            ("the cost model alone (waypoints to evaluation)", "cost_per_second"),
            ("full evaluation with the strict segment checks (`Problem::evaluate`)",
             "strict_evals_per_second")]
    rows = [[label, *(f"{1e6 / runs[d][key]['median']:.2f}" for d in runs)] for label, key in what]
    return table(["what", "µs, uniform ξ", "µs, ξ about the start–goal line"], rows)


SECTIONS = {"open-choices": open_choices, "improvements": improvements, "budgets": budgets,
            "costs": costs}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("section", choices=sorted(SECTIONS))
    parser.add_argument("--build", type=Path, default=ROOT / "build" / "dev",
                        help="the build folder holding benchmarks/bench_planner (default build/dev)")
    parser.add_argument("--set", dest="defaults_set", action="append", default=[],
                        metavar="KEY=VALUE", help="added to every run of the defaults")
    parser.add_argument("--paper-set", action="append", default=[], metavar="KEY=VALUE",
                        help="added to every run of the paper-exact configuration")
    args = parser.parse_args(argv)
    build = args.build if args.build.is_absolute() else ROOT / args.build
    for program in ("bench_planner", "bench_fitness"):
        if not (build / "benchmarks" / program).is_file():
            print(f"sweep_planner.py: {build / 'benchmarks' / program} does not exist: build it "
                  "with -DHHPSO_BUILD_BENCHMARKS=ON", file=sys.stderr)
            return 2
    sweep = Sweep(build, args.defaults_set, args.paper_set)
    print(SECTIONS[args.section](sweep))
    return 0


if __name__ == "__main__":
    sys.exit(main())
