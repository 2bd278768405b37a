"""Fly a plan on an ODE-simulated quadrotor (the C++ hhpso::sim component).

>>> import pyhhpso
>>> from pyhhpso import sim
>>> r = pyhhpso.plan("scenario1", seed=0)
>>> flight = sim.simulate(r, "scenario1", "generic")
>>> flight.report["outcome"], flight.history["position"].shape[1]
('completed', 3)

The vehicle profile's ``body`` and ``controller`` sections give the rigid body, the rotors
and the gains of the geometric SE(3) tracking controller; the world is the scenario scaled
by the vehicle's scale (the trajectory's metres), so positions and tracking errors are in
the vehicle's metres, clearances in scenario metres.
"""

from __future__ import annotations

import io as _io
from dataclasses import dataclass

import numpy as np

from . import _core
from .io import PathLike, write_text_atomic
from .scenarios import load_scenario
from .trajectory import PlanLike, VehicleLike, load_vehicle, make_trajectory, read_plan

HAVE_SIM: bool = bool(getattr(_core, "HAVE_SIM", False))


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
    parts = [p.strip() for p in str(text).split(",")]
    try:
        values = tuple(float(p) for p in parts)
    except ValueError:
        values = ()
    if len(values) != 3 or not all(np.isfinite(values)):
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


def simulate(plan: PlanLike, scenario=None, vehicle: VehicleLike = "generic", *,
             scale: float | None = None, wind=None, step: float = 0.001,
             history_rate: float = 100.0, settle_time: float = 1.0, callback=None,
             callback_rate: float = 50.0) -> Flight:
    """Time the plan for the vehicle (:func:`pyhhpso.make_trajectory`) and fly it.

    The report: ``outcome`` (completed, crashed, diverged), ``reached_goal`` and
    ``final_distance_m``, ``flight_time_s``, ``rms_tracking_error_m`` and
    ``max_tracking_error_m``, ``min_clearance_scenario_m`` (lowest height above the terrain,
    scenario metres), ``zone_intrusions`` (flown segments at the history rate touching a
    no-fly zone), ``saturation_time_s``, and for a crash or divergence ``event`` (what was
    hit, or why), ``event_time_s`` and ``event_position_m``.

    ``callback(t, state)``, when given, is called at ``callback_rate`` Hz of simulated time
    with the state dict (position, velocity, quaternion, body_rates, motor_speeds); True
    ends the flight there (e.g. :class:`pyhhpso.lcm_state.StatePublisher` publishes it).
    """
    if not HAVE_SIM:
        raise ValueError("pyhhpso was built without the simulator (hhpso::sim needs ODE)")
    if isinstance(wind, str):
        wind = parse_wind(wind)
    world = scenario_of(plan, scenario)
    profile = load_vehicle(vehicle)
    trajectory = make_trajectory(plan, profile, scale)
    if callback is None:
        report, history = _core.simulate_flight(world, trajectory, step=step,
                                                history_rate=history_rate, wind=wind,
                                                settle_time=settle_time)
    else:
        simulator = _core.Simulator(world, trajectory.vehicle, trajectory.scale, step=step,
                                    history_rate=history_rate, wind=wind,
                                    settle_time=settle_time)
        report, history = simulator.fly(trajectory, callback, callback_rate)
    report["wind_m_s"] = list(wind) if wind is not None else [0.0, 0.0, 0.0]
    return Flight(report, history, trajectory, world)


def write_flight_csv(path: PathLike, flight: Flight) -> None:
    """The state history as CSV (whole or not at all): t, position, velocity, quaternion
    (w x y z), body rates, motor speeds, the reference position and the tracking error."""
    h = flight.history
    buf = _io.StringIO()
    buf.write("t,x,y,z,vx,vy,vz,qw,qx,qy,qz,p,q,r,w1,w2,w3,w4,x_ref,y_ref,z_ref,error\n")
    table = np.column_stack([h["t"], h["position"], h["velocity"], h["quaternion"],
                             h["body_rates"], h["motor_speeds"], h["reference"],
                             h["tracking_error"]])
    for row in table:
        buf.write(",".join(repr(float(v)) for v in row) + "\n")
    write_text_atomic(path, buf.getvalue())


def plot_flight(flight: Flight, *, title: str | None = None):
    """Planned against flown path (top view, altitude against time) and the tracking error
    over time, in scenario metres (positions) and the vehicle's metres (error)."""
    from .plots import draw_scenario, new_figure

    scale = flight.trajectory.scale
    h = flight.history
    planned = flight.trajectory.sample_at_rate(50.0)
    fig = new_figure((11.0, 7.5))
    grid = fig.add_gridspec(2, 2, width_ratios=(1.1, 1.0))
    top = fig.add_subplot(grid[:, 0])
    draw_scenario(top, flight.scenario, contours=False)
    plan_xyz = np.asarray(planned["position"]) / scale
    flown = np.asarray(h["position"]) / scale
    top.plot(plan_xyz[:, 0], plan_xyz[:, 1], "--", color="k", lw=1.2, label="planned")
    top.plot(flown[:, 0], flown[:, 1], color="tab:red", lw=1.4, label="flown")
    if flight.report["outcome"] != "completed":
        p = np.asarray(flight.report["event_position_m"]) / scale
        top.plot(p[0], p[1], "x", color="tab:red", ms=10, mew=2,
                 label=f"{flight.report['outcome']}: {flight.report['event']}")
    top.legend(loc="upper left", fontsize=7)
    top.set_title("top view (scenario m)")
    alt = fig.add_subplot(grid[0, 1])
    alt.plot(planned["t"], plan_xyz[:, 2], "--", color="k", lw=1.2, label="planned")
    alt.plot(h["t"], flown[:, 2], color="tab:red", lw=1.2, label="flown")
    ground = [flight.scenario.terrain.height(x, y) for x, y in flown[:, :2]]
    alt.fill_between(h["t"], 0, ground, color="tab:brown", alpha=0.3, label="terrain below")
    alt.set_ylabel("altitude (scenario m)")
    alt.legend(fontsize=7)
    err = fig.add_subplot(grid[1, 1], sharex=alt)
    err.plot(h["t"], np.asarray(h["tracking_error"]), color="tab:blue")
    err.set_xlabel("t (s)")
    err.set_ylabel("tracking error (vehicle m)")
    r = flight.report
    err.set_title(f"RMS {r['rms_tracking_error_m']:.4g} m, max {r['max_tracking_error_m']:.4g} m",
                  fontsize=9)
    if title:
        fig.suptitle(title)
    return fig


def save_flight_plot(flight: Flight, out: PathLike, **kwargs) -> None:
    """:func:`plot_flight`, saved atomically (png, pdf, svg)."""
    from .plots import save_figure

    save_figure(plot_flight(flight, **kwargs), out)


__all__ = ["HAVE_SIM", "Flight", "parse_wind", "plot_flight", "save_flight_plot", "scenario_of",
           "simulate", "write_flight_csv"]
