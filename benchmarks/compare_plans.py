"""Compare two runs of ``bench_planner --plans`` (say the build before a change and the one
after): every plan line (F, CV, evaluations, strict, the waypoints' sum, in full precision)
and every table row's deterministic columns (SR, strict SR, fitness, CV, evaluations; the two
time columns left out). Prints how many differ and the first few; exits 1 if any does.

    build-old/benchmarks/bench_planner --plans --budget-ms 0 > old.txt
    build/benchmarks/bench_planner --plans --budget-ms 0 > new.txt
    python3 benchmarks/compare_plans.py old.txt new.txt
"""

from __future__ import annotations

import sys


def read(path: str) -> tuple[list[str], list[str]]:
    """The plan lines and the table rows (times dropped) of a bench_planner output."""
    plans, rows = [], []
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("plan "):
                plans.append(line.strip())
            elif line[:1].isdigit():
                # scenario algorithm SR strict F ± sd CV ± sd median p90 evals
                fields = line.split()
                rows.append(" ".join(fields[:10] + fields[12:]))
    return plans, rows


def main(argv: list[str]) -> int:
    if len(argv) != 2:
        print("usage: compare_plans.py OLD NEW", file=sys.stderr)
        return 2
    old, new = read(argv[0]), read(argv[1])
    for what, a, b in (("plans", old[0], new[0]), ("table rows", old[1], new[1])):
        differ = [(x, y) for x, y in zip(a, b) if x != y]
        print(f"{what}: {len(a)} against {len(b)}, {len(differ)} differ")
        for x, y in differ[:5]:
            print(f"  - {x}\n  + {y}")
    return 0 if old == new else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
