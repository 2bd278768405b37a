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
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from .. import _core
from ..interruptible import run_interruptibly
from ..io.crazyflie import Polynomials, read_csv
from ..io.files import PathLike, parse_number, write_text_atomic
from ..scenarios import load_scenario
from ..trajectory import PlanLike, VehicleLike, load_vehicle, make_trajectory, read_plan

HAVE_SIM: bool = bool(getattr(_core, "HAVE_SIM", False))

#: The controllers the simulator has (``controller=``, ``--controller``).
CONTROLLERS: tuple[str, ...] = tuple(_core.CONTROLLERS)


@dataclass
class Flight:
    """A simulated flight: the core's typed report (``flown``, a
    :class:`pyhhpso._core.FlightReport` with its ``history``) and the exposure of the flown
    path beside the plan's (``exposure``, a :class:`pyhhpso._core.FlightExposure`), the
    trajectory flown, the scenario, and the options the report states that the core does
    not (``inputs``: wind, gust time constant, seed).

    ``polynomials`` are the Crazyflie polynomials flown instead of the trajectory (None for
    a flight of the trajectory), ``deviation`` the flown path's from the planned one (a
    :class:`pyhhpso._core.PathDeviation`).

    ``report`` is the JSON form (a dict, see :func:`simulate`), ``history`` the state history
    as a dict of numpy arrays at the history rate: both formatted from the typed objects."""

    flown: _core.FlightReport
    exposure: _core.FlightExposure
    trajectory: _core.Trajectory
    scenario: _core.Scenario
    inputs: dict = field(default_factory=dict)
    deviation: _core.PathDeviation | None = None
    polynomials: Polynomials | None = None

    @cached_property
    def report(self) -> dict:
        deviation = self.deviation.to_dict() if self.deviation is not None else {}
        return {**self.flown.to_dict(), **self.inputs, **self.exposure.to_dict(), **deviation}

    @cached_property
    def history(self) -> dict:
        return self.flown.history.to_dict()

    @property
    def completed(self) -> bool:
        return self.flown.outcome == _core.Outcome.Completed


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
    B-spline parameters u_i = i / (n − 1) the waypoints are sampled at (the core's
    ``hhpso::waypoint_times``)."""
    return np.asarray(_core.waypoint_times(trajectory, int(waypoints)))


def polynomials_of(polynomials, trajectory: _core.Trajectory, tolerance: float) -> Polynomials:
    """The Crazyflie polynomials to fly (a CSV path or :class:`Polynomials`), checked to be
    the planned trajectory's: starting and ending within ``tolerance`` (vehicle metres) of
    its start and end, else ValueError naming the file (another plan's, or exported at
    another scale)."""
    source = polynomials if isinstance(polynomials, Polynomials) else None
    if source is None:
        source = read_csv(polynomials)
    name = "the polynomials" if isinstance(polynomials, Polynomials) else str(polynomials)
    ends = source.evaluate([0.0, source.duration])[:, :3]
    planned = np.asarray(trajectory.sample([0.0, trajectory.duration])["position"])
    for which, got, want in (("start", ends[0], planned[0]), ("end", ends[1], planned[1])):
        if np.linalg.norm(got - want) > tolerance:
            raise ValueError(f"{name}: its {which} {np.round(got, 4).tolist()} is "
                             f"{np.linalg.norm(got - want):.4g} m from the plan's "
                             f"{np.round(want, 4).tolist()} (vehicle metres, scale "
                             f"{trajectory.scale:g}): not this plan's file at this scale")
    return source


def simulate(plan: PlanLike, scenario=None, vehicle: VehicleLike = "generic", *,
             scale: float | None = None, wind=None, step: float = 0.001,
             history_rate: float = 100.0, settle_time: float = 1.0, gusts: float = 0.0,
             gust_time: float = 2.0, seed: int = 0, controller: str | None = None,
             profile: str = "time-optimal", polynomials=None,
             callback=None, callback_rate: float = 50.0) -> Flight:
    """Time the plan for the vehicle (:func:`pyhhpso.make_trajectory`, ``profile``
    time-optimal or smooth) and fly it; or, with ``polynomials`` (a Crazyflie polynomial CSV
    as ``hhpso export --format crazyflie`` writes it, or :class:`Polynomials`, in the
    vehicle's metres at ``scale``), fly those in the plan's world instead.

    ``gusts`` (m/s, 0: none) adds seeded first-order Gauss–Markov gusts with correlation
    time ``gust_time`` (s) to the constant ``wind``; the same ``seed`` gives the same flight,
    bit for bit. ``controller`` is "se3" or "mellinger" (default: the profile's).

    The report: ``outcome`` (completed; crashed: the terrain touched or below its surface;
    entered_zone; left_map; diverged: see ``pyhhpso._core.Simulator``), ``reached_goal`` and
    ``final_distance_m``, ``flight_time_s``, ``rms_tracking_error_m`` and
    ``max_tracking_error_m`` (against the reference flown: the trajectory or the
    polynomials), ``plan_deviation_max_m`` and ``plan_deviation_rms_m`` (the flown path's
    distance to the planned path, whatever the clock), ``min_clearance_scenario_m`` (lowest
    height above the terrain, scenario metres), ``zone_intrusions`` (flown segments at the
    history rate touching a no-fly zone), ``saturation_time_s``, the exposure (plan and
    flown f3/f4 at the plan's waypoints, :class:`pyhhpso._core.FlightExposure`),
    ``controller``, ``gust_intensity_m_s``, ``seed``, ``profile``, ``reference``
    ("trajectory" or "polynomials", with ``polynomial_pieces`` and
    ``polynomial_duration_s``), and for a crash or divergence ``event`` (what was hit, or
    why), ``event_time_s`` and ``event_position_m``. They are the JSON form of the typed
    ``Flight.flown``, ``Flight.exposure`` and ``Flight.deviation`` (their keys listed once,
    in C++).

    ``callback(t, state)``, when given, is called at ``callback_rate`` Hz of simulated time
    with the state dict (position, velocity, quaternion, body_rates, motor_speeds); True
    ends the flight there (e.g. :class:`pyhhpso.flight.lcm_state.StatePublisher` publishes it).
    """
    if not HAVE_SIM:
        raise ValueError("pyhhpso was built without the simulator (hhpso::sim needs ODE)")
    if isinstance(wind, str):
        wind = parse_wind(wind)
    if not isinstance(plan, (_core.Result, np.ndarray)):
        plan = read_plan(plan)  # once: the scenario, trajectory and waypoints all come from it
    world = scenario_of(plan, scenario)
    profile_ = load_vehicle(vehicle)
    trajectory = make_trajectory(plan, profile_, scale, profile=profile)
    pieces = reference = None
    if polynomials is not None:  # checked against the plan at the goal tolerance's distance
        pieces = polynomials_of(polynomials, trajectory, 0.5 * trajectory.scale)
        reference = pieces.core()
    # Every option is checked once, by the core (SimOptions::validate, ValueError naming it).
    physics = dict(step=step, history_rate=history_rate, wind=wind, settle_time=settle_time,
                   gust_intensity=gusts, gust_time_constant=gust_time,
                   gust_seed=int(seed) if isinstance(seed, np.integer) else seed,
                   controller=controller or "")

    def fly(token):  # Ctrl-C ends the flight within a step
        if callback is None and reference is None:
            return _core.simulate_flight(world, trajectory, cancel=token, **physics)
        if callback is None:
            return _core.simulate_polynomials(world, reference, trajectory.vehicle, trajectory.scale,
                                              cancel=token, **physics)
        simulator = _core.Simulator(world, trajectory.vehicle, trajectory.scale, cancel=token,
                                    **physics)
        return simulator.fly(reference if reference is not None else trajectory, callback,
                             callback_rate)

    flown = run_interruptibly(fly)
    model = _core.CostModel(world)
    waypoints = plan_waypoints_of(plan)
    if reference is None:
        exposure = _core.flight_exposure(model, trajectory, flown.history, waypoints)
    else:
        exposure = _core.flight_exposure(model, trajectory, reference, flown.history, waypoints)
    inputs = {"wind_m_s": [float(v) for v in wind] if wind is not None else [0.0, 0.0, 0.0],
              "gust_time_constant_s": float(gust_time), "seed": int(seed),
              "profile": trajectory.profile,
              "reference": "trajectory" if reference is None else "polynomials"}
    if reference is not None:
        inputs.update(polynomial_pieces=reference.pieces, polynomial_duration_s=reference.duration)
    return Flight(flown, exposure, trajectory, world, inputs,
                  _core.path_deviation(flown.history, trajectory), pieces)


def write_flight_csv(path: PathLike, flight: Flight) -> None:
    """The state history as CSV (whole or not at all): t, position, velocity, quaternion
    (w x y z), body rates, motor speeds, the reference position, the tracking error and the
    wind (gusts included)."""
    h = flight.history  # the series in the core's order (FlightHistory::visit_series)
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
    ended = None if flight.completed else flight.report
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


__all__ = ["CONTROLLERS", "HAVE_SIM", "Flight", "parse_wind", "plan_waypoints_of", "polynomials_of",
           "plot_flight", "save_flight_plot", "scenario_of", "simulate", "waypoint_times",
           "write_flight_csv", "flight_margins", "nfz_margin"]
