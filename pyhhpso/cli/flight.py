"""What the commands that fly the simulated quadrotor share (``hhpso simulate``, ``fly``,
``mission``; ``sim serve`` the vehicle's options): the options of a flight (checked by the
core, :func:`check_flight_options`), and the form of the flight report."""

from __future__ import annotations

import json
import re
from contextlib import contextmanager
from typing import Callable, Iterable, Sequence

import click

from pyhhpso._core import CONTROLLERS, LIMITS
from pyhhpso.trajectory import PROFILES

from .outputs import DPI_OPTION, image_file, output_file
from .view import VIEW_OPTION

#: The simulation step's range (s): finer only costs time (the rotors' time constants are
#: 10 ms and more), coarser is unstable.
STEP_RANGE = (LIMITS["min_sim_step"], LIMITS["max_sim_step"])


def apply_options(options: Sequence[Callable], f: Callable) -> Callable:
    """``f`` with the click ``options``, in the order given (the first one shown first)."""
    for option in reversed(options):
        f = option(f)
    return f


#: The option of each field of the core's SimOptions, to name it in a message.
_SIM_OPTION_OF = {"step": "--step", "history_rate": "--rate", "wind": "--wind",
                  "gust_intensity": "--gusts", "gust_time_constant": "--gust-time",
                  "gust_seed": "--seed", "controller": "--controller"}


@contextmanager
def options_named(option_of: dict):
    """Turn a ValueError whose message starts with a field of ``option_of`` (field name ->
    option) into a one-line usage error naming that option: how a command reports what the
    library checked (each option is checked once, where it is defined); others pass."""
    try:
        yield
    except ValueError as exc:
        message = str(exc)
        hint = next((option for field, option in option_of.items()
                     if re.match(re.escape(field) + r"\b", message)), None)
        if hint is None:
            raise
        raise click.BadParameter(str(exc), param_hint=f"'{hint}'") from None


def check_flight_options(**options) -> None:
    """Before anything is planned or flown: the core's check of the flight's options
    (``pyhhpso._core.check_sim_options``, SimOptions::validate, the one place they are
    checked), a failure a one-line usage error naming the option."""
    from pyhhpso import _core

    if not getattr(_core, "HAVE_SIM", False):
        return  # the flight itself says so
    with options_named(_SIM_OPTION_OF):
        _core.check_sim_options(**options)


def _wind(ctx, param, value: str | None):
    if value is None:
        return None
    from pyhhpso.flight.sim import parse_wind

    try:
        return parse_wind(value)
    except ValueError as exc:
        raise click.BadParameter(str(exc)) from None


#: The vehicle and the world it flies in; ``--wind`` reaches the command as (x, y, z) or None.
VEHICLE_OPTIONS = [
    click.option("--vehicle", default="generic", show_default=True, metavar="NAME|FILE",
                 help="Vehicle profile with a body and controller: generic, crazyflie or a "
                      "profile JSON file."),
    click.option("--wind", default=None, metavar="X,Y,Z", callback=_wind,
                 help="Constant wind (m/s, world frame: x east, y north, z up)."),
    click.option("--step", type=float, default=0.001, show_default=True, metavar="S",
                 help=f"Fixed simulation step (s), in [{STEP_RANGE[0]:g}, {STEP_RANGE[1]:g}]: "
                      "finer only costs time, coarser is unstable."),
]

#: What a flight command writes: the state history, the figure and the report as JSON.
OUTPUT_OPTIONS = [
    click.option("-o", "--output", "output", type=click.Path(dir_okay=False), default=None,
                 metavar="flight.csv", callback=output_file, help="Write the state history as CSV."),
    click.option("--plot", "plot", type=click.Path(dir_okay=False), default=None,
                 metavar="flight.png", callback=image_file,
                 help="Draw the planned and the flown path (top view, altitude) and the "
                      "tracking error over time (png, pdf, svg)."),
    DPI_OPTION,
    VIEW_OPTION,
    click.option("--json", "as_json", is_flag=True, help="Print the report as JSON."),
]


def vehicle_options(f: Callable) -> Callable:
    """The decorator of :data:`VEHICLE_OPTIONS`."""
    return apply_options(VEHICLE_OPTIONS, f)


def flight_options(f: Callable) -> Callable:
    """The decorator of a command that flies: :data:`VEHICLE_OPTIONS` and
    :data:`OUTPUT_OPTIONS`."""
    return apply_options(VEHICLE_OPTIONS + OUTPUT_OPTIONS, f)


def length_unit(scale: float) -> str:
    """The unit of the vehicle's lengths in a report: metres, at a scale below 1 the
    vehicle's metres."""
    return "m" if scale >= 1 else f"m (vehicle, scale {scale:g})"


def echo_report(report: dict, as_json: bool, headline: Iterable[str],
                details: Iterable[str] = ()) -> None:
    """Print a flight report (a flight's or a mission's, with the keys they share): as JSON,
    or the ``headline`` lines, the tracking, final distance, clearance and no-fly-zone
    lines every flight report has, and the ``details``; the files written (``output``,
    ``plot``, ``view``) named on stderr."""
    if as_json:
        click.echo(json.dumps(report, indent=2))
        return
    r = report
    unit = length_unit(r["scale"])
    for line in headline:
        click.echo(line)
    click.echo(f"  tracking error: RMS {r['rms_tracking_error_m']:.4f}, max "
               f"{r['max_tracking_error_m']:.4f} {unit}; final distance "
               f"{r['final_distance_m']:.4f} {unit}")
    click.echo(f"  min clearance above terrain {r['min_clearance_scenario_m']:.2f} scenario m; "
               f"no-fly-zone intrusions {r['zone_intrusions']}")
    for line in details:
        click.echo(line)
    for key in ("output", "plot", "view"):
        if key in report:
            click.echo(f"wrote {report[key]}", err=True)


#: The simulator's own options beside the flight options, shared with ``hhpso fly``; checked
#: by the core before any plan or flight (.flight.check_flight_options).
SIM_OPTIONS = [
    click.option("--gusts", "gusts", type=float, default=0.0, show_default=True,
                 metavar="INTENSITY",
                 help="Gusts on top of the wind: seeded first-order Gauss-Markov wind, "
                      "INTENSITY the std of x and y (m/s; z half of it), at most "
                      f"{LIMITS['max_gust_intensity']:g}."),
    click.option("--gust-time", "gust_time", type=float, default=2.0, show_default=True,
                 metavar="S",
                 help=f"Correlation time of the gusts (s), in [{LIMITS['min_gust_time_constant']:g}, "
                      f"{LIMITS['max_gust_time_constant']:g}]."),
    click.option("--controller", "controller", default=None, type=click.Choice(CONTROLLERS),
                 help="Tracking controller [default: the vehicle profile's]."),
    click.option("--rate", "history_rate", type=float, default=100.0, show_default=True,
                 metavar="HZ",
                 help="States kept per second (history, CSV, zone checks)."),
    click.option("--profile", "profile", type=click.Choice(PROFILES), default="time-optimal",
                 show_default=True,
                 help="How the plan is timed: time-optimal (bang-bang, as fast as the limits "
                      "allow) or smooth (hover to hover within the vehicle's j_max, what "
                      "`hhpso export` fits by default); see docs/flying-the-plan.md."),
] + [
    # Live: the state on LCM during the flight, real-time pacing, a progress bar.
    click.option("--lcm-url", "lcm_url", default=None, metavar="URL",
                 help="Publish the vehicle state (lcmt_vehicle_state) during the flight on "
                      "this LCM URL, e.g. udpm://239.255.76.67:7667?ttl=0 or "
                      "file:///tmp/flight.lcmlog?mode=w."),
    click.option("--state-rate", "state_rate", type=float, default=50.0, show_default=True,
                 metavar="HZ", help="States published per second of simulated time."),
    click.option("--state-channel", "state_channel", default="HHPSO_STATE",
                 show_default=True, metavar="NAME", help="LCM channel of the state."),
    click.option("--realtime", is_flag=True,
                 help="Pace the flight by the wall clock (with --lcm-url): states are "
                      "published as the flight would unfold."),
    click.option("--progress/--no-progress", "progress", default=None,
                 help="A progress bar on stderr for flights longer than 2 s of wall time "
                      "[default: when stderr is a terminal]."),
]

#: The names of the live options, passed to fly_and_report as one dict.
LIVE_OPTIONS = ("lcm_url", "state_rate", "state_channel", "realtime", "progress")


def sim_options(f):
    """The flight options (:func:`.flight.flight_options`), then :data:`SIM_OPTIONS`."""
    return flight_options(apply_options(SIM_OPTIONS, f))


def live_callback(plan, vehicle: str, lcm_url: str | None = None, state_rate: float = 50.0,
                  state_channel: str = "HHPSO_STATE", realtime: bool = False,
                  progress: bool | None = None, settle_time: float = 1.0,
                  profile: str = "time-optimal"):
    """The flight's (callback, callback_rate, finish) for the live options: states
    published on LCM, a progress bar; (None, rate, finish) when neither is wanted.
    ``finish(report)`` ends the bar and returns what to add to the report."""
    import sys

    from pyhhpso.flight.lcm_state import StatePublisher, check_rate
    from pyhhpso.trajectory import load_vehicle, make_trajectory
    from pyhhpso.viz.progress import flight_progress

    try:
        rate = check_rate(state_rate)
    except ValueError as exc:
        raise click.BadParameter(str(exc), param_hint="--state-rate") from None
    if realtime and lcm_url is None:
        raise click.BadParameter("needs --lcm-url (it paces the published states)",
                                 param_hint="--realtime")
    vehicle_profile = load_vehicle(vehicle)
    publisher = None
    if lcm_url is not None:
        try:
            publisher = StatePublisher(lcm_url, vehicle_profile.name, vehicle_profile.scale, state_channel,
                                       realtime)
        except ValueError as exc:
            raise click.BadParameter(str(exc), param_hint="--lcm-url") from None
    bar = None
    if progress or (progress is None and sys.stderr.isatty()):
        total = make_trajectory(plan, vehicle_profile, profile=profile).duration + settle_time
        bar = flight_progress(total, force=bool(progress))

    def finish(report: dict) -> dict:
        if bar is not None:
            bar.close(report["flight_time_s"])
        if publisher is None:
            return {}
        publisher.end_leg(report["flight_time_s"])
        publisher.close()
        return {"lcm_url": lcm_url, "state_channel": state_channel,
                "states_published": publisher.sequence}

    if publisher is None and bar is None:
        return None, rate, finish

    def on_progress(t: float, state: dict) -> bool:
        if bar is not None:
            bar.update(t)
        return False

    callback = publisher.callback(on_progress) if publisher is not None else on_progress
    return callback, (rate if publisher is not None else 10.0), finish


def fly_and_report(plan, scenario, vehicle: str, wind: tuple | None, step: float,
                   history_rate: float, output: str | None, plot: str | None, as_json: bool,
                   extra: dict | None = None, live: dict | None = None, *,
                   gusts: float = 0.0, gust_time: float = 2.0, seed: int = 0,
                   controller: str | None = None, view: str | None = None,
                   files: dict | None = None, profile: str = "time-optimal",
                   polynomials: str | None = None,
                   preamble: tuple[str, ...] = ()) -> int:
    """Simulate, write what was asked and print the report; exit status 0 if the flight
    completed, 1 if it did not. ``live``: the LIVE_OPTIONS; ``files``: more outputs (path:
    text) written with the flight's, all of them at the end or none; ``polynomials``: a
    Crazyflie CSV flown instead of the plan's trajectory (timed with ``profile``);
    ``preamble``: lines printed before the report."""
    from pyhhpso.flight import sim
    from pyhhpso.io.files import Outputs

    callback, callback_rate, finish = live_callback(plan, vehicle, **(live or {}), profile=profile)
    flight = sim.simulate(plan, scenario, vehicle, wind=wind, step=step,
                          history_rate=history_rate, gusts=gusts, gust_time=gust_time,
                          seed=seed, controller=controller, profile=profile,
                          polynomials=polynomials, callback=callback,
                          callback_rate=callback_rate)
    report = dict(extra or {}, **flight.report, **finish(flight.report))
    with Outputs() as out:
        for path, text in (files or {}).items():
            out.write_text(path, text)
        if output is not None:
            sim.write_flight_csv(out.path(output), flight)
            report["output"] = output
        if plot is not None:
            r = flight.report
            sim.save_flight_plot(flight, plot, outputs=out, title=(
                f"{flight.scenario.name}: {r['vehicle']} (scale {r['scale']:g}), "
                f"{r['outcome']}"))
            report["plot"] = plot
        if view is not None:
            from pyhhpso.viz.view3d import write_view  # plotly only for a view

            write_view(view, flight.scenario, plan=plan, flight=flight, outputs=out)
            report["view"] = view
    if not as_json:
        for line in preamble:
            click.echo(line)
    r = report
    unit = length_unit(r["scale"])
    gust_text = (f", gusts {r['gust_intensity_m_s']:g} m/s seed {r['seed']}"
                 if r["gust_intensity_m_s"] > 0 else "")
    flown_what = (f"{r['profile']} trajectory" if r["reference"] == "trajectory" else
                  f"{r['polynomial_pieces']} polynomial pieces of {polynomials}")
    headline = [f"{r['vehicle']} ({r['controller']}{gust_text}): {r['outcome']} after "
                f"{r['flight_time_s']:.3f} s ({flown_what} {r['trajectory_duration_s']:.3f} s, "
                f"{r['steps']} steps of {r['step_s'] * 1e3:g} ms), goal "
                f"{'reached' if r['reached_goal'] else 'NOT reached'}"]
    if r["outcome"] != "completed":
        p = r["event_position_m"]
        headline.append(f"  {r['outcome']} at t = {r['event_time_s']:.3f} s at "
                        f"({p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}) {unit}: {r['event']}")
    flown = ("n/a" if r["flown_f3_radar"] is None else
             f"{r['flown_f3_radar']:.4f}, missile f4 {r['flown_f4_missile']:.4f}")
    echo_report(report, as_json, headline, [
        f"  deviation from the planned path: RMS {r['plan_deviation_rms_m']:.4f}, max "
        f"{r['plan_deviation_max_m']:.4f} {unit}",
        f"  motor saturation {r['saturation_time_s']:.3f} s",
        f"  exposure at the plan's {r['exposure_points']} waypoints: radar f3 {flown} flown; "
        f"plan radar f3 {r['plan_f3_radar']:.4f}, missile f4 {r['plan_f4_missile']:.4f}"])
    return 0 if flight.completed else 1


__all__ = ["LIVE_OPTIONS", "OUTPUT_OPTIONS", "SIM_OPTIONS", "VEHICLE_OPTIONS", "apply_options",
           "check_flight_options", "echo_report", "flight_options", "fly_and_report",
           "length_unit", "live_callback", "options_named", "sim_options", "vehicle_options"]
