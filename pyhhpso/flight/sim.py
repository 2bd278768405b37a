"""Fly a plan on an ODE-simulated quadrotor (the C++ hhpso::sim component).

>>> import pyhhpso
>>> from pyhhpso import sim
>>> r = pyhhpso.plan("scenario1", seed=0)
>>> flight = sim.simulate(r, "scenario1", "generic")
>>> flight.report["outcome"], flight.history["position"].shape[1]
('completed', 3)

The vehicle profile's ``body`` and ``controller`` sections give the rigid body, the rotors
and the gains of the tracking controller (the geometric SE(3) one or the Crazyflie
firmware's Mellinger one, as ``controller.type`` says or ``controller=`` chooses); the world
is the scenario scaled by the vehicle's scale (the trajectory's metres), so positions and
tracking errors are in the vehicle's metres, clearances and exposures in scenario metres.
"""

from __future__ import annotations

import io as _io
from dataclasses import dataclass

import numpy as np

from .. import _core
from ..evaluate import evaluate
from ..interruptible import run_interruptibly
from ..io.files import PathLike, parse_number, write_text_atomic
from ..scenarios import load_scenario
from ..trajectory import PlanLike, VehicleLike, load_vehicle, make_trajectory, read_plan

HAVE_SIM: bool = bool(getattr(_core, "HAVE_SIM", False))

#: The controllers the simulator has (``controller=``, ``--controller``).
CONTROLLERS = ("se3", "mellinger")

#: Waypoints of a plan when only its control points are known (the planner's default).
DEFAULT_WAYPOINTS = 35


@dataclass
class Flight:
    """A simulated flight: the report (a dict, see :func:`simulate`), the state history (a
    dict of numpy arrays at the history rate), the trajectory flown and the scenario."""

    report: dict
    history: dict
    trajectory: _core.Trajectory
    scenario: _core.Scenario


def parse_wind(text: str) -> tuple[float, float, float]:
    """``"X,Y,Z"`` (m/s) as three finite floats; ValueError naming the text otherwise."""
    try:
        values = tuple(parse_number(p) for p in str(text).split(","))
    except ValueError:
        values = ()
    if len(values) != 3:
        raise ValueError(f"wind must be X,Y,Z (three finite numbers, m/s), got {text!r}")
    return values  # type: ignore[return-value]


def scenario_of(plan: PlanLike, scenario=None) -> _core.Scenario:
    """The scenario given, else the plan's own when it names a built-in scenario."""
    if scenario is not None:
        return scenario if isinstance(scenario, _core.Scenario) else load_scenario(scenario)
    result = read_plan(plan) if not isinstance(plan, (_core.Result, np.ndarray)) else plan
    name = getattr(result, "scenario", None)
    if not name:
        raise ValueError("the plan names no scenario: give one (--scenario)")
    try:
        return load_scenario(name)
    except (ValueError, OSError):
        raise ValueError(f"the plan's scenario {name!r} is not a built-in one: give it "
                         "(--scenario FILE)") from None


def nfz_margin(vehicle: VehicleLike = "generic") -> float:
    """The no-fly-zone margin to plan a flight of this vehicle with (scenario metres): its
    collision radius divided by its scale, so that a path that keeps the margin keeps the
    whole vehicle out of every zone (``pyhhpso.plan(..., margins={"nfz": m})``)."""
    profile = load_vehicle(vehicle)
    if not profile.has_body:
        raise ValueError(f"vehicle {profile.name!r} has no body (collision radius) to plan a margin for")
    return float(profile.collision_radius / profile.scale)


def flight_margins(zone_margin: float, algorithm: str = "hhpso", paper: bool = False) -> dict:
    """The planner's constraint margins (``pyhhpso.plan(..., margins=...)``) for ``algorithm``
    (and ``paper``) as they are by default, with the no-fly zones inflated by
    ``zone_margin`` scenario metres (:func:`nfz_margin` for a vehicle)."""
    from ..planner import planner_options

    m = planner_options(algorithm, paper=paper).margins
    return {"altitude": m.altitude, "slope": m.slope, "turn": m.turn, "nfz": float(zone_margin)}


def plan_waypoints_of(plan: PlanLike) -> np.ndarray | None:
    """The waypoints of a Result or a plan file (scenario metres), None for bare control
    points."""
    if isinstance(plan, _core.Result):
        return np.asarray(plan.waypoints)
    if isinstance(plan, np.ndarray):
        return None
    return np.asarray(read_plan(plan).waypoints)


def waypoint_times(trajectory: _core.Trajectory, waypoints: int) -> np.ndarray:
    """When the trajectory passes the plan's waypoints: the times at which it reaches the
    B-spline parameters u_i = i / (n − 1) the waypoints are sampled at (by the timing grid,
    on which u and t both increase)."""
    u = np.linspace(0.0, 1.0, int(waypoints))
    return np.interp(u, np.asarray(trajectory.node_parameters), np.asarray(trajectory.node_times))


def exposure(flight: Flight, plan_waypoints: np.ndarray | None = None) -> dict:
    """Radar and missile exposure (f3, f4 of the cost model, eq. 10–11: the sums of P_R and
    P_M over the interior waypoints) of the flown path beside the plan's.

    The flown path is taken at the plan's waypoints: its positions (the history,
    interpolated linearly between samples, in scenario metres) at the times the reference
    passes each of the plan's n waypoints, so the flown f3/f4 sum over the same n − 2
    interior points as the plan's and differ from them only by where the vehicle actually
    was. A flight that ended early (a crash) counts the waypoints it reached. Returns
    ``plan_f3_radar``, ``plan_f4_missile`` (the plan's waypoints; without them, the planned
    trajectory at those times), ``flown_f3_radar``, ``flown_f4_missile`` and
    ``exposure_points`` (the waypoints counted)."""
    traj = flight.trajectory
    scale = traj.scale
    n = len(plan_waypoints) if plan_waypoints is not None else DEFAULT_WAYPOINTS
    times = waypoint_times(traj, n)
    h = flight.history
    t = np.asarray(h["t"])
    reached = times[times <= t[-1] + 1e-9]
    if plan_waypoints is None:
        plan_points = np.asarray(traj.sample(times)["position"]) / scale
    else:
        plan_points = np.asarray(plan_waypoints, dtype=np.float64)
    position = np.asarray(h["position"])
    flown = np.column_stack([np.interp(reached, t, position[:, k]) for k in range(3)]) / scale
    plan_ev = evaluate(flight.scenario, plan_points)
    out = {"plan_f3_radar": float(plan_ev.f3_radar), "plan_f4_missile": float(plan_ev.f4_missile),
           "flown_f3_radar": None, "flown_f4_missile": None, "exposure_points": int(len(flown))}
    if len(flown) >= 2 and np.isfinite(flown).all():
        try:
            flown_ev = evaluate(flight.scenario, flown)
        except ValueError:  # a diverged flight far outside the world box
            return out
        out["flown_f3_radar"] = float(flown_ev.f3_radar)
        out["flown_f4_missile"] = float(flown_ev.f4_missile)
    return out


def simulate(plan: PlanLike, scenario=None, vehicle: VehicleLike = "generic", *,
             scale: float | None = None, wind=None, step: float = 0.001,
             history_rate: float = 100.0, settle_time: float = 1.0, gusts: float = 0.0,
             gust_time: float = 2.0, seed: int = 0, controller: str | None = None,
             callback=None, callback_rate: float = 50.0) -> Flight:
    """Time the plan for the vehicle (:func:`pyhhpso.make_trajectory`) and fly it.

    ``gusts`` (m/s, 0: none) adds seeded first-order Gauss–Markov gusts with correlation
    time ``gust_time`` (s) to the constant ``wind``; the same ``seed`` gives the same flight,
    bit for bit. ``controller`` is "se3" or "mellinger" (default: the profile's).

    The report: ``outcome`` (completed; crashed: the terrain touched or below its surface;
    entered_zone; left_map; diverged: see ``pyhhpso._core.Simulator``), ``reached_goal`` and
    ``final_distance_m``, ``flight_time_s``, ``rms_tracking_error_m`` and
    ``max_tracking_error_m``, ``min_clearance_scenario_m`` (lowest height above the terrain,
    scenario metres), ``zone_intrusions`` (flown segments at the history rate touching a
    no-fly zone), ``saturation_time_s``, the exposure of :func:`exposure` (plan and flown
    f3/f4), ``controller``, ``gust_intensity_m_s``, ``seed``, and for a crash or divergence
    ``event`` (what was hit, or why), ``event_time_s`` and ``event_position_m``.

    ``callback(t, state)``, when given, is called at ``callback_rate`` Hz of simulated time
    with the state dict (position, velocity, quaternion, body_rates, motor_speeds); True
    ends the flight there (e.g. :class:`pyhhpso.flight.lcm_state.StatePublisher` publishes it).
    """
    if not HAVE_SIM:
        raise ValueError("pyhhpso was built without the simulator (hhpso::sim needs ODE)")
    if isinstance(wind, str):
        wind = parse_wind(wind)
    if controller is not None and controller not in CONTROLLERS:
        raise ValueError(f"controller must be se3 or mellinger, got {controller!r}")
    if not (isinstance(seed, (int, np.integer)) and not isinstance(seed, bool) and seed >= 0):
        raise ValueError(f"seed must be an integer >= 0, got {seed!r}")
    world = scenario_of(plan, scenario)
    profile = load_vehicle(vehicle)
    trajectory = make_trajectory(plan, profile, scale)
    physics = dict(step=step, history_rate=history_rate, wind=wind, settle_time=settle_time,
                   gust_intensity=gusts, gust_time_constant=gust_time, gust_seed=int(seed),
                   controller=controller or "")

    def fly(token):  # Ctrl-C ends the flight within a step
        if callback is None:
            return _core.simulate_flight(world, trajectory, cancel=token, **physics)
        simulator = _core.Simulator(world, trajectory.vehicle, trajectory.scale, cancel=token,
                                    **physics)
        return simulator.fly(trajectory, callback, callback_rate)

    report, history = run_interruptibly(fly)
    report["wind_m_s"] = list(wind) if wind is not None else [0.0, 0.0, 0.0]
    report["gust_time_constant_s"] = float(gust_time)
    report["seed"] = int(seed)
    flight = Flight(report, history, trajectory, world)
    report.update(exposure(flight, plan_waypoints_of(plan)))
    return flight


def write_flight_csv(path: PathLike, flight: Flight) -> None:
    """The state history as CSV (whole or not at all): t, position, velocity, quaternion
    (w x y z), body rates, motor speeds, the reference position, the tracking error and the
    wind (gusts included)."""
    h = flight.history
    buf = _io.StringIO()
    buf.write("t,x,y,z,vx,vy,vz,qw,qx,qy,qz,p,q,r,w1,w2,w3,w4,x_ref,y_ref,z_ref,error,"
              "wind_x,wind_y,wind_z\n")
    table = np.column_stack([h["t"], h["position"], h["velocity"], h["quaternion"],
                             h["body_rates"], h["motor_speeds"], h["reference"],
                             h["tracking_error"], h["wind"]])
    for row in table:
        buf.write(",".join(repr(float(v)) for v in row) + "\n")
    write_text_atomic(path, buf.getvalue())


def plot_flight(flight: Flight, *, title: str | None = None):
    """Planned against flown path (top view, altitude against time) and the tracking error
    over time, in scenario metres (positions) and the vehicle's metres (error)."""
    from ..viz.plots import flight_figure

    scale = flight.trajectory.scale
    planned = np.asarray(flight.trajectory.sample_at_rate(50.0)["position"]) / scale
    ended = flight.report if flight.report["outcome"] != "completed" else None
    fig, top, _, _ = flight_figure(flight.scenario, flight.history, scale, [planned],
                                   flight.report, plans_label="planned", ended=ended)
    top.legend(loc="upper left", fontsize=7)
    top.set_title("top view (scenario m)")
    if title:
        fig.suptitle(title)
    return fig


def save_flight_plot(flight: Flight, out: PathLike, *, outputs=None, **kwargs) -> None:
    """:func:`plot_flight`, saved atomically (png, pdf, svg), or staged in ``outputs``
    (:class:`pyhhpso.io.files.Outputs`)."""
    from ..viz.plots import save_figure

    save_figure(plot_flight(flight, **kwargs), out, outputs=outputs)


__all__ = ["CONTROLLERS", "HAVE_SIM", "Flight", "exposure", "parse_wind", "plan_waypoints_of",
           "plot_flight", "save_flight_plot", "scenario_of", "simulate", "waypoint_times",
           "write_flight_csv", "flight_margins", "nfz_margin"]
