#!/usr/bin/env python3
"""What FCL's certification of a plan costs (docs/real-worlds.md, "Certification's cost").

For scenario 4 and a large hard world, plans --seeds plans (default settings) and, for each,
times what the planner adds for certification (``pyhhpso.certify``: a Certifier built for the
plan, the zones as FCL objects, the pyramid of the terrain's block heights, and FCL's distance
queries along the polyline) against the plan's own time. Each measurement is the median of
--repeats; the table gives the medians over the seeds, the ratio certification / plan (the
plan's time_s includes one certification: it is taken off), and the Certifier's setup alone
(``setup ms``, part of ``certify ms``).

    .venv/bin/python benchmarks/certification_cost.py
    .venv/bin/python benchmarks/certification_cost.py --seeds 5 --repeats 7
"""
from __future__ import annotations

import argparse
import os
import statistics
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import pyhhpso  # noqa: E402
from pyhhpso.bench.hard_worlds import generate_world  # noqa: E402


def timed(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def measure(name: str, scenario, seeds: int, repeats: int) -> dict:
    fresh = pyhhpso.Scenario.from_json(scenario.to_json(frozen=True))
    certifier = pyhhpso.Certifier(fresh)
    setup_s = timed(lambda: pyhhpso.Certifier(fresh), repeats)
    plan_s, cert_s, ratios = [], [], []
    for seed in range(seeds):
        result = pyhhpso.plan(fresh, seed=seed)
        c = timed(lambda w=result.waypoints: pyhhpso.certify(fresh, w), repeats)
        p = result.time_s - c
        plan_s.append(p)
        cert_s.append(c)
        ratios.append(c / p)
    return {"world": name, "triangles": certifier.terrain_triangles, "zones": len(fresh.no_fly_zones),
            "waypoints": len(result.waypoints), "setup_ms": setup_s * 1e3,
            "plan_ms": statistics.median(plan_s) * 1e3, "certify_ms": statistics.median(cert_s) * 1e3,
            "ratio": statistics.median(ratios)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    worlds = [("scenario 4", pyhhpso.load_scenario(4)),
              ("large d=1 (2 km)", generate_world("large", 1.0, 0).scenario)]
    print(f"{'world':<18}{'triangles':>10}{'zones':>7}{'setup ms':>9}{'plan ms':>10}"
          f"{'certify ms':>12}{'certify/plan':>14}")
    for name, s in worlds:
        r = measure(name, s, args.seeds, args.repeats)
        print(f"{r['world']:<18}{r['triangles']:>10}{r['zones']:>7}{r['setup_ms']:>9.2f}"
              f"{r['plan_ms']:>10.1f}{r['certify_ms']:>12.2f}{r['ratio'] * 100:>13.2f}%")
    print(f"load: {os.getloadavg()[0]:.2f} (1-minute average)")


if __name__ == "__main__":
    main()
