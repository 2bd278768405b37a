"""The replanning mission of the paper (section 4.3): checkpoints flown in closed loop.

The simulated quadrotor flies start -> A -> B -> ... (``loops`` times through the
checkpoints). When it comes within ``capture_radius`` of the checkpoint it is flying to, it
plans from where it is, at the speed it has, to the next checkpoint and flies on without
hovering. Two things make the new leg continue the flight:

* the lead-in: the last waypoints of the previous plan that the vehicle has passed (three,
  as in the paper) are put in front of the new plan, so that the turning-angle objective f5
  and constraint g3 see the turn at the new start after the heading the vehicle arrives
  with (``pyhhpso.plan(..., lead_in=...)``);
* the moving start: the leg's trajectory starts at the vehicle's position, at its speed
  along the new path (``make_trajectory(..., initial_speed=...)``, clamped to what the
  vehicle's limits allow there), not at rest.

How the mission feels the planning time (``latency``): by default (0) the simulated time
stands still while a leg is planned (the planning time is measured and reported, in
wall-clock milliseconds, beside the flight). With a latency of L seconds the vehicle keeps
flying the current trajectory while the next leg is planned: the leg is planned at the
capture from where the vehicle will be L seconds on (its position plus the move of the
current reference over L), the vehicle flies on for L, and the new leg starts from the
state it reached (timed from its speed along the new path). ``latency="measured"`` flies
for the planning time actually measured (predicting with the previous leg's), which makes
the mission depend on the machine; a given L keeps it a function of the seed alone.

>>> from pyhhpso import mission
>>> m = mission.fly_mission("scenario1", "30,70,10; 75,85,10", vehicle="generic")
>>> m.report["visited_in_order"], len(m.legs)
(True, 2)
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import _core
from ..io.files import parse_number
from ..planner import plan
from ..scenarios import ScenarioLike, load_scenario
from ..trajectory import VehicleLike, load_vehicle, make_trajectory, path_speed_at_start
from .checkpoints import as_checkpoints, check_checkpoints, checkpoint_label, parse_checkpoints
from .mission_outputs import plot_mission, save_mission_plot, write_mission_csv
from .sim import HAVE_SIM
from .sim import nfz_margin as vehicle_nfz_margin

#: Waypoints of the previous plan put in front of the next one (the paper's three).
LEAD_IN_POINTS = 3
#: Capture radius (scenario metres) when none is given.
DEFAULT_CAPTURE_RADIUS = 3.0
#: Radians taken off θ_max while a leg is planned (a search margin: the reported g3 is on
#: the scenario as given). The paper's model allows a 45° kink where the new plan joins the
#: flight; a vehicle at speed cannot follow one, and a 25° margin cuts the tracking error
#: after a replanning about four times (docs/the-replanning-mission.md).
DEFAULT_TURN_MARGIN = math.radians(25.0)
#: Capture checks a second of simulated time (the callback's rate).
CAPTURE_RATE_HZ = 100.0
#: Longest mission: checkpoints × loops.
MAX_LEGS = 1000
#: ``latency=`` for the planning time measured on this machine.
MEASURED = "measured"


def check_latency(latency) -> float | str:
    """``latency``: seconds >= 0 (a float) or ``"measured"``; ValueError naming it otherwise."""
    if latency == MEASURED:
        return MEASURED
    if isinstance(latency, str):
        try:
            latency = parse_number(latency)
        except ValueError:
            raise ValueError(f"latency must be seconds >= 0 or 'measured', got {latency!r}") from None
    if isinstance(latency, bool) or not isinstance(latency, (int, float)) or \
            not (math.isfinite(latency) and latency >= 0):
        raise ValueError(f"latency must be seconds >= 0 (finite) or 'measured', got {latency!r}")
    return float(latency)


def lead_in_from(waypoints: np.ndarray, position: np.ndarray,
                 points: int = LEAD_IN_POINTS) -> np.ndarray:
    """The last ``points`` waypoints of a plan that a vehicle at ``position`` has passed:
    those at least one mean waypoint spacing before the vehicle's closest point on the
    plan's polyline, so that the step from the last of them to the vehicle keeps the
    direction of travel whatever the tracking error. (0, 3) when none is."""
    w = np.asarray(waypoints, dtype=np.float64)
    seg = np.diff(w, axis=0)
    lengths = np.linalg.norm(seg, axis=1)
    arc = np.concatenate([[0.0], np.cumsum(lengths)])
    # The vehicle's arc position: its projection on the closest segment.
    rel = position[None, :] - w[:-1]
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.clip(np.einsum("ij,ij->i", rel, seg) / (lengths ** 2), 0.0, 1.0)
    t = np.where(lengths > 0, t, 0.0)
    foot = w[:-1] + t[:, None] * seg
    j = int(np.argmin(np.linalg.norm(foot - position[None, :], axis=1)))
    s_vehicle = arc[j] + t[j] * lengths[j]
    spacing = arc[-1] / max(1, len(w) - 1)
    passed = np.flatnonzero(arc <= s_vehicle - spacing)
    return w[passed[-points:]] if len(passed) else np.zeros((0, 3))


def junction_turn(lead_in: np.ndarray, waypoints: np.ndarray) -> float | None:
    """The turn (rad) at the first waypoint after the lead-in (eq. 12), None without one."""
    if len(lead_in) == 0:
        return None
    heading = None
    nxt = waypoints[0, :2]
    for p in lead_in[::-1, :2]:
        if np.any(nxt != p):
            heading = nxt - p
            break
        nxt = p
    first = waypoints[1, :2] - waypoints[0, :2]
    if heading is None or not np.any(first):
        return 0.0
    return float(math.atan2(abs(heading[0] * first[1] - heading[1] * first[0]),
                            heading @ first))


@dataclass
class Leg:
    """One planned and flown leg of a mission."""

    index: int
    target: int                 #: index of the checkpoint flown to
    start: np.ndarray           #: where the leg began (scenario m)
    goal: np.ndarray            #: the checkpoint (scenario m)
    lead_in: np.ndarray         #: the previous plan's points in front of this one
    result: _core.Result        #: the plan
    planning_ms: float          #: wall-clock planning time
    latency_s: float | None     #: flown on the previous leg while this one was planned (None: none)
    trajectory: _core.Trajectory
    report: dict                #: the flight report of the leg (pyhhpso.flight.sim)
    history: dict               #: the leg's states, t from the mission's start
    captured: bool              #: came within the capture radius of its checkpoint
    closest_m: float            #: closest approach to the checkpoint (scenario m)
    nfz_margin_m: float         #: the no-fly-zone margin the leg was planned with

    def summary(self, labels: list[str]) -> dict:
        r, e = self.report, self.result.evaluation
        w = np.asarray(self.result.waypoints)
        turn = junction_turn(self.lead_in, w)
        # The turn the vehicle is asked to make: its horizontal velocity at the leg's start
        # against the new plan's first segment (None when it starts at rest).
        v = np.asarray(self.history["velocity"])[0, :2]
        first = w[1, :2] - w[0, :2]
        arrival = None
        if np.linalg.norm(v) > 1e-6 and np.any(first):
            arrival = math.degrees(math.atan2(abs(v[0] * first[1] - v[1] * first[0]), v @ first))
        return {
            "leg": self.index,
            "from": labels[self.index],
            "to": checkpoint_label(self.target),
            "start": [float(v) for v in self.start],
            "goal": [float(v) for v in self.goal],
            "planning_ms": self.planning_ms,
            "latency_s": self.latency_s,
            "plan_success": bool(self.result.success),
            "plan_strict_success": bool(self.result.strict_success),
            "fitness": float(self.result.fitness),
            "g3_turn_deg": math.degrees(e.g3_turn),
            "lead_in_points": int(len(self.lead_in)),
            "junction_turn_deg": None if turn is None else math.degrees(turn),
            "arrival_turn_deg": arrival,
            "nfz_margin_m": self.nfz_margin_m,
            "initial_speed_m_s": float(self.trajectory.initial_speed),
            "outcome": r["outcome"],
            "captured": self.captured,
            "closest_approach_m": self.closest_m,
            "flight_time_s": r["flight_time_s"],
            "rms_tracking_error_m": r["rms_tracking_error_m"],
            "max_tracking_error_m": r["max_tracking_error_m"],
            "min_clearance_scenario_m": r["min_clearance_scenario_m"],
            "zone_intrusions": r["zone_intrusions"],
            "saturation_time_s": r["saturation_time_s"],
            **({k: r[k] for k in ("event", "event_time_s", "event_position_m") if k in r}
               if r["outcome"] != "completed" else {}),
        }


@dataclass
class Mission:
    """A flown mission: the report (a dict, see :func:`fly_mission`), the legs, the whole
    state history (dict of numpy arrays, t from the mission's start, ``leg`` per row), the
    scenario and the checkpoints."""

    report: dict
    legs: list[Leg]
    history: dict
    scenario: _core.Scenario
    checkpoints: np.ndarray
    vehicle: _core.VehicleProfile
    capture_radius: float
    labels: list[str] = field(default_factory=list)


def fly_mission(scenario: ScenarioLike, checkpoints, *, loops: int = 1,
                vehicle: VehicleLike = "generic", capture_radius: float = DEFAULT_CAPTURE_RADIUS,
                seed: int = 0, nfz_margin: float | None = None,
                turn_margin: float = DEFAULT_TURN_MARGIN, lead_in_points: int = LEAD_IN_POINTS,
                moving_start: bool = True, latency: float | str = 0.0,
                wind=None, step: float = 0.001, history_rate: float = 100.0,
                settle_time: float = 1.0, progress=None, **plan_options: Any) -> Mission:
    """Fly start -> checkpoints (``loops`` times) on the simulated quadrotor, replanning at
    each checkpoint from the vehicle's position and speed (module docstring).

    ``checkpoints``: (k, 3) scenario metres or the text ``"x,y,z;x,y,z;..."``. Leg i is
    planned with seed ``seed + i`` and the keyword ``plan_options`` of :func:`pyhhpso.plan`;
    by default with a no-fly-zone margin of the vehicle's collision radius (``nfz_margin``,
    scenario metres; a leg whose start lies within it of a zone is planned without) and
    ``turn_margin`` radians off θ_max (:data:`DEFAULT_TURN_MARGIN`; 0 plans with the paper's
    θ_max). ``lead_in_points`` (0..LIMITS["max_lead_in"], default 3) previous waypoints go in
    front of each new plan; 0 plans every leg without a lead-in. ``moving_start=False`` times
    every leg from rest (the vehicle still flies on: the controller takes the velocity
    error). ``latency`` (seconds >= 0, or "measured"; module docstring): how long the vehicle
    flies on while the next leg is planned; 0 stops the clock. The flight stops on a crash
    or a divergence. ``progress(leg_summary)`` (optional) is called after each leg.

    The report: ``visited_in_order`` (every checkpoint captured in order and the mission
    completed), ``checkpoints_visited`` of ``legs_planned``, ``outcome`` (the first leg's
    outcome that is not completed, as :func:`pyhhpso.flight.sim.simulate` names them), ``total_flight_time_s``, ``total_planning_ms`` and ``max_planning_ms``,
    ``plans_successful`` and ``plans_strictly_successful``, the RMS and maximum tracking error
    over the whole flight (vehicle metres), ``zone_intrusions``, ``min_clearance_scenario_m``,
    ``final_distance_m`` (to the last checkpoint at the end, vehicle metres) and ``legs``, one
    summary per leg (planning time, the latency flown while it was planned, success, the
    turn at the junction, initial speed, capture, tracking).
    """
    if not HAVE_SIM:
        raise ValueError("pyhhpso was built without the simulator (hhpso::sim needs ODE)")
    world = load_scenario(scenario)
    profile = load_vehicle(vehicle)
    points = as_checkpoints(checkpoints)
    if isinstance(loops, bool) or not isinstance(loops, int) or loops < 1:
        raise ValueError(f"loops must be an integer >= 1, got {loops!r}")
    if not (isinstance(capture_radius, (int, float)) and math.isfinite(capture_radius)
            and capture_radius > 0):
        raise ValueError(f"capture_radius must be > 0 (scenario m), got {capture_radius!r}")
    if isinstance(lead_in_points, bool) or not isinstance(lead_in_points, int) or \
            not 0 <= lead_in_points <= _core.LIMITS["max_lead_in"]:
        raise ValueError(f"lead_in_points must be an integer in [0, "
                         f"{_core.LIMITS['max_lead_in']}], got {lead_in_points!r}")
    if len(points) * loops > MAX_LEGS:
        raise ValueError(f"checkpoints x loops must be at most {MAX_LEGS}, got "
                         f"{len(points) * loops}")
    clearance = vehicle_nfz_margin(profile)
    margin = clearance if nfz_margin is None else float(nfz_margin)
    if not (math.isfinite(margin) and margin >= 0):
        raise ValueError(f"nfz_margin must be >= 0 (scenario m), got {nfz_margin!r}")
    check_checkpoints(world, points, float(capture_radius), max(margin, clearance), loops)
    if "margins" in plan_options:
        raise ValueError("give nfz_margin and turn_margin, not margins (the mission sets the "
                         "margins)")
    if not (isinstance(turn_margin, (int, float)) and not isinstance(turn_margin, bool)
            and 0 <= turn_margin < world.limits.theta_max):
        raise ValueError(f"turn_margin must be in [0, theta_max = "
                         f"{world.limits.theta_max:.6g}) radians, got {turn_margin!r}")
    if not isinstance(moving_start, bool):
        raise ValueError(f"moving_start must be True or False, got {moving_start!r}")
    latency = check_latency(latency)

    scale = profile.scale
    sim = _core.Simulator(world, profile, scale, step=step, history_rate=history_rate,
                          wind=wind, settle_time=settle_time)
    targets = [k for _ in range(loops) for k in range(len(points))]
    labels = ["start"] + [checkpoint_label(k) for k in targets]
    position = np.asarray(world.start, dtype=np.float64)
    velocity = np.zeros(3)
    legs: list[Leg] = []
    mission_time = 0.0

    def plan_to(i: int, start: np.ndarray, previous: np.ndarray | None):
        """Leg i planned from ``start`` (scenario m) after the plan whose waypoints are
        ``previous``: (start, lead-in, result, margin, ms)."""
        leg_world = world.copy()
        leg_world.start = start
        leg_world.goal = points[targets[i]]
        lead = (lead_in_from(previous, start, lead_in_points)
                if previous is not None and lead_in_points > 0 else np.zeros((0, 3)))
        return (start.copy(), lead, *_plan_leg(leg_world, lead, seed + i, margin, turn_margin,
                                               plan_options))

    planned = plan_to(0, position, None)  # on the ground: no latency
    flown_latency: float | None = None
    for i, target in enumerate(targets):
        goal = points[target]
        final = i == len(targets) - 1
        start, lead, result, used_margin, planning_ms = planned
        speed = path_speed_at_start(velocity, result.control_points) if moving_start else 0.0
        trajectory = make_trajectory(result, profile, initial_speed=speed)
        closest = [math.inf]
        # The replanning: at the capture (t_c), plan the next leg from where the vehicle will
        # be after the latency, and fly on until t_c + latency.
        replanning = {"captured_at": None, "until": None, "next": None}
        estimate = planning_ms / 1e3  # "measured": predict with the last planning time

        def capture(t, state, goal=goal, final=final, closest=closest, i=i, result=result,
                    trajectory=trajectory, replanning=replanning, estimate=estimate):
            here = np.asarray(state["position"]) / scale
            closest[0] = min(closest[0], float(np.linalg.norm(here - goal)))
            if replanning["until"] is not None:
                return t >= replanning["until"] - 1e-9
            if final or closest[0] > capture_radius:
                return False
            if latency == 0:
                return True  # the clock stands still: plan after the stop, from here
            ahead = estimate if latency == MEASURED else latency
            reference = trajectory.sample([t, t + ahead])["position"] / scale
            replanning["next"] = plan_to(i + 1, here + reference[1] - reference[0],
                                         np.asarray(result.waypoints))
            replanning["captured_at"] = t
            replanning["until"] = t + (replanning["next"][4] / 1e3 if latency == MEASURED
                                       else latency)
            return t >= replanning["until"] - 1e-9

        fly = sim.fly if i == 0 else sim.fly_on
        flown = fly(trajectory, capture, CAPTURE_RATE_HZ)
        report, history = flown.to_dict(), flown.history.to_dict()
        history["t"] = np.asarray(history["t"]) + mission_time
        history["leg"] = np.full(len(history["t"]), i, dtype=np.int64)
        end = np.asarray(sim.state()["position"]) / scale
        closest[0] = min(closest[0], float(np.linalg.norm(end - goal)))
        captured = closest[0] <= capture_radius
        leg = Leg(i, target, start, goal.copy(), lead, result, planning_ms, flown_latency,
                  trajectory, report, history, captured, closest[0], used_margin)
        legs.append(leg)
        if progress is not None:
            progress(leg.summary(labels))
        mission_time += report["flight_time_s"]
        if report["outcome"] != "completed" or final:
            break
        state = sim.state()
        position = np.asarray(state["position"], dtype=np.float64) / scale
        velocity = np.asarray(state["velocity"], dtype=np.float64)
        if replanning["next"] is not None:  # planned in flight; flown on until the flight ended
            planned = replanning["next"]
            flown_latency = report["flight_time_s"] - replanning["captured_at"]
        else:
            planned = plan_to(i + 1, position, np.asarray(result.waypoints))
            flown_latency = None if latency == 0 else 0.0
    mission = Mission(_mission_report(legs, targets, labels, world, profile, capture_radius,
                                      loops, points, seed, turn_margin, lead_in_points,
                                      moving_start, latency), legs, _joined_history(legs),
                      world, points, profile, float(capture_radius), labels)
    return mission


def _plan_leg(leg_world, lead, seed, margin, turn_margin, plan_options):
    """Plan one leg; with the no-fly-zone margin unless the leg's start lies within it of a
    zone (then without: the vehicle is already there)."""
    used = margin
    start = np.asarray(leg_world.start)
    if margin > 0 and leg_world.no_fly_zones:
        grown = _core.tightened_scenario(leg_world, _core.ConstraintMargins(nfz=margin))
        if any(z.contains(start) for z in grown.no_fly_zones):
            used = 0.0
    margins = {"altitude": 0.1, "nfz": used, "turn": turn_margin}  # 0.1: the planner's default
    t0 = time.perf_counter()
    result = plan(leg_world, seed=seed, lead_in=lead, margins=margins, **plan_options)
    return result, used, (time.perf_counter() - t0) * 1e3


def _joined_history(legs: list[Leg]) -> dict:
    """The legs' histories end to end. A leg's first row is the state the previous one ended
    in, at the same mission time: it is kept once."""
    if not legs:
        return {}
    keys = legs[0].history.keys()
    parts = []
    for k, leg in enumerate(legs):
        first = 0
        if k > 0 and len(leg.history["t"]) and \
                abs(leg.history["t"][0] - legs[k - 1].history["t"][-1]) < 1e-9:
            first = 1
        parts.append({key: np.asarray(leg.history[key])[first:] for key in keys})
    return {key: np.concatenate([p[key] for p in parts]) for key in keys}


def _mission_report(legs, targets, labels, world, profile, capture_radius, loops, points,
                    seed, turn_margin, lead_in_points, moving_start, latency) -> dict:
    steps = np.array([leg.report["steps"] for leg in legs], dtype=np.float64)
    rms = np.array([leg.report["rms_tracking_error_m"] for leg in legs])
    outcome = next((leg.report["outcome"] for leg in legs
                    if leg.report["outcome"] != "completed"), "completed")
    visited = 0
    for leg in legs:  # in order: the count stops at the first checkpoint missed
        if not leg.captured:
            break
        visited += 1
    planning = [leg.planning_ms for leg in legs]
    last = legs[-1]
    crashes = sum(leg.report["outcome"] == "crashed" for leg in legs)
    return {
        "scenario": world.name,
        "vehicle": profile.name,
        "scale": profile.scale,
        "seed": seed,
        "checkpoints": [[float(v) for v in p] for p in points],
        "loops": loops,
        "capture_radius_m": float(capture_radius),
        "turn_margin_deg": math.degrees(turn_margin),
        "lead_in_points": lead_in_points,
        "moving_start": moving_start,
        "latency_s": latency,
        "outcome": outcome,
        "visited_in_order": visited == len(targets) and outcome == "completed",
        "checkpoints_visited": visited,
        "legs_planned": len(targets),
        "legs_flown": len(legs),
        "crashes": int(crashes),
        "total_flight_time_s": float(sum(leg.report["flight_time_s"] for leg in legs)),
        "total_planning_ms": float(sum(planning)),
        "max_planning_ms": float(max(planning)),
        "plans_successful": int(sum(bool(leg.result.success) for leg in legs)),
        "plans_strictly_successful": int(sum(bool(leg.result.strict_success) for leg in legs)),
        "rms_tracking_error_m": float(math.sqrt((rms ** 2 * steps).sum() / max(steps.sum(), 1))),
        "max_tracking_error_m": float(max(leg.report["max_tracking_error_m"] for leg in legs)),
        "zone_intrusions": int(sum(leg.report["zone_intrusions"] for leg in legs)),
        "min_clearance_scenario_m": float(min(leg.report["min_clearance_scenario_m"]
                                              for leg in legs)),
        "final_distance_m": float(last.report["final_distance_m"]),
        "legs": [leg.summary(labels) for leg in legs],
    }


__all__ = ["CAPTURE_RATE_HZ", "DEFAULT_CAPTURE_RADIUS", "DEFAULT_TURN_MARGIN", "LEAD_IN_POINTS", "Leg",
           "MEASURED", "Mission", "check_checkpoints", "check_latency", "checkpoint_label", "fly_mission", "junction_turn",
           "lead_in_from", "parse_checkpoints", "plot_mission", "save_mission_plot",
           "write_mission_csv"]
