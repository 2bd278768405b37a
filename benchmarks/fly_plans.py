#!/usr/bin/env python3
"""Plan and fly: over seeds on each built-in scenario, plan with HHPSO for each vehicle
profile (as `hhpso fly` does: for a vehicle of its body's collision radius over its scale,
or the scenario's own radius where that is larger, kept exactly from every no-fly zone and
the terrain), fly the plan on the ODE-simulated quadrotor with the profile's controller,
and print crashes, no-fly-zone intrusions of the flown path, tracking error (RMS and max,
vehicle metres), the radar and missile exposure of the flown path against the plan's, the
duration of the smooth (jerk-limited) profile over the time-optimal one flown
(`smooth/opt`, the mean ratio), and the simulation speed (simulated time / wall time of the
whole `simulate` call, and / CPU time of this process, one core, 1 ms step).

    .venv/bin/python benchmarks/fly_plans.py                 # seeds 0-99
    .venv/bin/python benchmarks/fly_plans.py --seeds 10 --json
    .venv/bin/python benchmarks/fly_plans.py --collision-radius 0 --controller se3
    .venv/bin/python benchmarks/fly_plans.py --seeds 10 --poly   # and the exported CSVs

With --poly each plan is also exported as `hhpso export --format crazyflie` would (the
smooth profile fitted within the vehicle's limits) and the polynomials are flown beside the
trajectory: crashes, intrusions, tracking error, the deviation from the planned path and the
peak speed / acceleration / jerk of the file against the limits.

Targets (issue 8): no crash, no intrusion; generic RMS <= 0.3 m and max <= 1 m; crazyflie
(1:10) RMS <= 3 cm and max <= 10 cm; at least 100x faster than real time.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

import pyhhpso
from pyhhpso.flight import sim
from pyhhpso.io import crazyflie

TARGETS = {"generic": (0.3, 1.0), "crazyflie": (0.03, 0.1)}


def fly_exported(result, scenario, vehicle: str, args) -> dict:
    """The plan exported as the Crazyflie file `hhpso export` writes (smooth, within the
    limits) and flown: what the flight of the file gives, prefixed poly_."""
    profile = pyhhpso.load_vehicle(vehicle)
    limited = crazyflie.fit_within_limits(pyhhpso.make_trajectory(result, profile,
                                                                  profile="smooth"))
    flight = sim.simulate(result, scenario, profile, step=args.step, history_rate=100.0,
                          controller=args.controller, polynomials=limited.polynomials)
    r, peaks = flight.report, limited.peaks
    return {"poly_pieces": limited.polynomials.pieces, "poly_outcome": r["outcome"],
            "poly_intrusions": r["zone_intrusions"], "poly_rms": r["rms_tracking_error_m"],
            "poly_max": r["max_tracking_error_m"], "poly_deviation": r["plan_deviation_max_m"],
            "poly_duration": limited.polynomials.duration,
            "poly_speed_ratio": peaks.speed / profile.v_max,
            "poly_accel_ratio": max(peaks.tangential_acceleration,
                                    peaks.normal_acceleration) / profile.a_max,
            "poly_jerk_ratio": peaks.jerk / profile.j_max if profile.j_max else None}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=100, help="seeds 0..N-1 [100]")
    ap.add_argument("--scenarios", default="1,2,3,4", help="built-in scenarios [1,2,3,4]")
    ap.add_argument("--vehicles", default="generic,crazyflie")
    ap.add_argument("--step", type=float, default=0.001)
    ap.add_argument("--collision-radius", default="vehicle",
                    help="the radius the plans keep from zones and terrain, as `hhpso fly "
                         "--collision-radius`: 'vehicle' (the body's collision radius / scale) "
                         "or scenario metres (0: the scenario's own, to see what a plan for a "
                         "point costs) [vehicle]")
    ap.add_argument("--controller", default=None, choices=sim.CONTROLLERS,
                    help="controller [the profile's]")
    ap.add_argument("--poly", action="store_true",
                    help="also fly each plan's exported Crazyflie polynomials")
    ap.add_argument("--json", action="store_true", help="print one JSON document")
    args = ap.parse_args()
    if args.seeds < 1:
        ap.error("--seeds must be >= 1")
    vehicles = args.vehicles.split(",")
    try:
        margins = {v: (sim.nfz_margin(v) if args.collision_radius == "vehicle"
                       else float(args.collision_radius)) for v in vehicles}
    except ValueError:
        ap.error(f"--collision-radius must be 'vehicle' or metres >= 0, got {args.collision_radius!r}")
    if not all(0 <= m < float("inf") for m in margins.values()):
        ap.error(f"--collision-radius must be 'vehicle' or metres >= 0, got {args.collision_radius!r}")
    rows = []
    for name in args.scenarios.split(","):
        scenario = pyhhpso.load_scenario(name)
        for seed in range(args.seeds):
            for vehicle in vehicles:
                world = pyhhpso.load_scenario(name)  # the plan's radius, as `hhpso fly` sets it
                radius = max(margins[vehicle], world.limits.collision_radius)
                world.limits.collision_radius = radius
                result = pyhhpso.plan(world, "hhpso", seed)
                start, start_cpu = time.perf_counter(), time.process_time()
                flight = sim.simulate(result, scenario, vehicle, step=args.step,
                                      history_rate=100.0, controller=args.controller)
                wall = time.perf_counter() - start
                cpu = time.process_time() - start_cpu
                r = flight.report
                smooth = pyhhpso.make_trajectory(result, vehicle, profile="smooth")
                rows.append({"scenario": scenario.name, "seed": seed, "vehicle": vehicle,
                             "plan_success": bool(result.success),
                             "plan_strict_success": bool(result.strict_success),
                             "outcome": r["outcome"], "event": r.get("event"),
                             "intrusions": r["zone_intrusions"],
                             "rms": r["rms_tracking_error_m"], "max": r["max_tracking_error_m"],
                             "reached": r["reached_goal"], "flight_time": r["flight_time_s"],
                             "min_clearance": r["min_clearance_scenario_m"],
                             "saturation": r["saturation_time_s"], "wall": wall, "cpu": cpu,
                             "controller": r["controller"], "collision_radius": radius,
                             "smooth_ratio": smooth.duration / flight.trajectory.duration,
                             "plan_f3": r["plan_f3_radar"], "plan_f4": r["plan_f4_missile"],
                             "flown_f3": r["flown_f3_radar"], "flown_f4": r["flown_f4_missile"]})
                if args.poly:
                    rows[-1].update(fly_exported(result, scenario, vehicle, args))
    summary = []
    for scenario_name in sorted({r["scenario"] for r in rows}):
        for vehicle in vehicles:
            sel = [r for r in rows if r["scenario"] == scenario_name and r["vehicle"] == vehicle]
            rms = np.array([r["rms"] for r in sel])
            worst = np.array([r["max"] for r in sel])
            rms_t, max_t = TARGETS.get(vehicle, (np.inf, np.inf))
            done = [r for r in sel if r["flown_f3"] is not None]
            summary.append({
                "scenario": scenario_name, "vehicle": vehicle, "flights": len(sel),
                "controller": sel[0]["controller"], "collision_radius": margins[vehicle],
                "plans_strict": sum(r["plan_strict_success"] for r in sel),
                "plan_f3_mean": float(np.mean([r["plan_f3"] for r in sel])),
                "flown_f3_mean": float(np.mean([r["flown_f3"] for r in done])) if done else None,
                "plan_f4_mean": float(np.mean([r["plan_f4"] for r in sel])),
                "flown_f4_mean": float(np.mean([r["flown_f4"] for r in done])) if done else None,
                "crashes": sum(r["outcome"] == "crashed" for r in sel),
                "divergences": sum(r["outcome"] == "diverged" for r in sel),
                "flights_with_intrusions": sum(r["intrusions"] > 0 for r in sel),
                "intrusions_of_strict_plans": sum(r["intrusions"] > 0 for r in sel
                                                  if r["plan_strict_success"]),
                "reached": sum(r["reached"] for r in sel),
                "rms_mean": float(rms.mean()), "rms_max": float(rms.max()),
                "max_mean": float(worst.mean()), "max_max": float(worst.max()),
                "over_rms_target": int((rms > rms_t).sum()),
                "over_max_target": int((worst > max_t).sum()),
                "min_clearance": float(min(r["min_clearance"] for r in sel)),
                "smooth_ratio_mean": float(np.mean([r["smooth_ratio"] for r in sel])),
                "smooth_ratio_max": float(max(r["smooth_ratio"] for r in sel)),
                **(poly_summary(sel) if args.poly else {}),
                "speedup": float(sum(r["flight_time"] for r in sel) / sum(r["wall"] for r in sel)),
                # CPU time: the speed on one free core, whatever else the machine runs.
                "speedup_cpu": float(sum(r["flight_time"] for r in sel)
                                     / max(sum(r["cpu"] for r in sel), 1e-9)),
            })
    if args.json:
        print(json.dumps({"summary": summary, "flights": rows}, indent=2))
        return
    print(f"seeds 0..{args.seeds - 1}, step {args.step * 1e3:g} ms, collision radii "
          + ", ".join(f"{v} {m:g} m" for v, m in margins.items()))
    print(f"{'scenario':10} {'vehicle':10} {'ctrl':9} {'n':>4} {'strict':>6} {'crash':>5} "
          f"{'div':>4} {'intr':>5} {'reach':>5} {'RMS mean':>9} {'RMS max':>9} {'max mean':>9} "
          f"{'max max':>9} {'>RMS':>5} {'>max':>5} {'clear':>6} {'f3 plan':>8} {'flown':>8} "
          f"{'f4 plan':>8} {'flown':>8} {'smooth/opt':>10} {'speed':>7} {'cpu':>7}")
    fmt = lambda v: f"{v:8.4f}" if v is not None else f"{'n/a':>8}"  # noqa: E731
    for s in summary:
        print(f"{s['scenario']:10} {s['vehicle']:10} {s['controller']:9} {s['flights']:4d} "
              f"{s['plans_strict']:6d} {s['crashes']:5d} "
              f"{s['divergences']:4d} {s['flights_with_intrusions']:5d} {s['reached']:5d} "
              f"{s['rms_mean']:9.4f} {s['rms_max']:9.4f} {s['max_mean']:9.4f} "
              f"{s['max_max']:9.4f} {s['over_rms_target']:5d} {s['over_max_target']:5d} "
              f"{s['min_clearance']:6.2f} {fmt(s['plan_f3_mean'])} {fmt(s['flown_f3_mean'])} "
              f"{fmt(s['plan_f4_mean'])} {fmt(s['flown_f4_mean'])} "
              f"{s['smooth_ratio_mean']:10.4f} {s['speedup']:6.0f}x {s['speedup_cpu']:6.0f}x")
    if args.poly:
        print("exported Crazyflie files flown (peaks: the file's over the vehicle's limit)")
        print(f"{'scenario':10} {'vehicle':10} {'crash':>5} {'intr':>5} {'RMS mean':>9} "
              f"{'max max':>9} {'dev max':>9} {'v peak':>7} {'a peak':>7} {'j peak':>7}")
        for s in summary:
            print(f"{s['scenario']:10} {s['vehicle']:10} {s['poly_crashes']:5d} "
                  f"{s['poly_flights_with_intrusions']:5d} {s['poly_rms_mean']:9.4f} "
                  f"{s['poly_max_max']:9.4f} {s['poly_deviation_max']:9.4f} "
                  f"{s['poly_speed_ratio_max']:7.4f} {s['poly_accel_ratio_max']:7.4f} "
                  f"{fmt(s['poly_jerk_ratio_max'])}")
    for r in rows:
        if r["outcome"] != "completed" or r["intrusions"]:
            print(f"  {r['scenario']} seed {r['seed']} {r['vehicle']}: {r['outcome']} "
                  f"{r['event'] or ''} intrusions {r['intrusions']} (plan strict success "
                  f"{r['plan_strict_success']})")


def poly_summary(sel: list) -> dict:
    """The exported files' flights of a scenario and vehicle."""
    jerk = [r["poly_jerk_ratio"] for r in sel if r["poly_jerk_ratio"] is not None]
    return {"poly_crashes": sum(r["poly_outcome"] == "crashed" for r in sel),
            "poly_flights_with_intrusions": sum(r["poly_intrusions"] > 0 for r in sel),
            "poly_rms_mean": float(np.mean([r["poly_rms"] for r in sel])),
            "poly_max_max": float(max(r["poly_max"] for r in sel)),
            "poly_deviation_max": float(max(r["poly_deviation"] for r in sel)),
            "poly_speed_ratio_max": float(max(r["poly_speed_ratio"] for r in sel)),
            "poly_accel_ratio_max": float(max(r["poly_accel_ratio"] for r in sel)),
            "poly_jerk_ratio_max": float(max(jerk)) if jerk else None}


if __name__ == "__main__":
    main()
