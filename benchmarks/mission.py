"""The replanning mission (``hhpso mission``, section 4.3) over seeds, with its pieces off.

For each vehicle and configuration it flies the same checkpoint mission for seeds
0..N-1 and prints: missions that visited every checkpoint in order, crashes, no-fly-zone
intrusions, the tracking error (mean of the missions' RMS, worst maximum; vehicle metres),
the turn a replanned leg asks of the vehicle (its velocity at the leg's start against the new
plan's first segment; mean and largest, degrees), the speed a leg
starts at (mean, vehicle m/s), the flight time and the planning time a leg (median and
largest, wall-clock ms; measured on whatever else the machine runs).

Configurations: ``full`` (lead-in of three points, moving start, 25° turn margin: the
defaults), ``paper-theta`` (no turn margin: the paper's θ_max), ``no-lead-in`` and
``from-rest`` (each one piece off from ``full``).

    .venv/bin/python benchmarks/mission.py --seeds 10
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from pyhhpso.flight import mission

CONFIGS = {
    "full": {},
    "paper-theta": {"turn_margin": 0.0},
    "no-lead-in": {"lead_in_points": 0},
    "from-rest": {"moving_start": False},
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenario", default="1")
    ap.add_argument("--checkpoints", default="30,70,10; 75,85,10; 85,30,10; 45,20,10")
    ap.add_argument("--loops", type=int, default=1)
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--vehicles", default="generic,crazyflie")
    ap.add_argument("--configs", default=",".join(CONFIGS))
    args = ap.parse_args()
    print(f"scenario {args.scenario}, checkpoints {args.checkpoints!r}, loops {args.loops}, "
          f"seeds 0..{args.seeds - 1}")
    print(f"{'vehicle':10} {'config':12} {'in order':>8} {'crash':>5} {'nfz':>4} "
          f"{'RMS m':>8} {'max m':>8} {'arrival deg':>13} {'v0 m/s':>7} {'flight s':>8} "
          f"{'plan ms med/max':>16}")
    t0 = time.perf_counter()
    for vehicle in args.vehicles.split(","):
        for name in args.configs.split(","):
            rows = [mission.fly_mission(args.scenario, args.checkpoints, loops=args.loops,
                                        vehicle=vehicle, seed=seed, **CONFIGS[name]).report
                    for seed in range(args.seeds)]
            legs = [leg for r in rows for leg in r["legs"]]
            turns = [leg["arrival_turn_deg"] for leg in legs if leg["arrival_turn_deg"] is not None]
            v0 = [leg["initial_speed_m_s"] for leg in legs if leg["leg"] > 0]
            planning = [leg["planning_ms"] for leg in legs]
            print(f"{vehicle:10} {name:12} "
                  f"{sum(r['visited_in_order'] for r in rows):>3}/{len(rows):<4} "
                  f"{sum(r['crashes'] for r in rows):>5} "
                  f"{sum(r['zone_intrusions'] for r in rows):>4} "
                  f"{np.mean([r['rms_tracking_error_m'] for r in rows]):>8.4f} "
                  f"{max(r['max_tracking_error_m'] for r in rows):>8.4f} "
                  f"{np.mean(turns):>6.1f}/{max(turns):>5.1f} "
                  f"{np.mean(v0):>7.2f} "
                  f"{np.mean([r['total_flight_time_s'] for r in rows]):>8.2f} "
                  f"{statistics.median(planning):>8.1f}/{max(planning):<7.1f}")
    print(f"({time.perf_counter() - t0:.0f} s)")


if __name__ == "__main__":
    main()
