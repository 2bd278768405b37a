"""``hhpso simulate``: fly a saved plan on the ODE-simulated quadrotor and report the flight."""

from __future__ import annotations

import click

from pyhhpso._core import LIMITS

from .flight import apply_options, echo_report, flight_options, length_unit
from .outputs import output_file

#: The controllers the simulator has (pyhhpso.flight.sim.CONTROLLERS, without importing it).
CONTROLLERS = ("se3", "mellinger")


def _within(low: float, high: float, unit: str, low_open: bool = False):
    """A click callback: a number in [low, high] ((low, high] with ``low_open``)."""
    def check(ctx, param, value: float) -> float:
        if not ((value > low if low_open else value >= low) and value <= high):
            raise click.BadParameter(f"must be in {'(' if low_open else '['}{low:g}, {high:g}] "
                                     f"{unit}, got {value}")
        return value

    return check


#: The simulator's own options beside the flight options, shared with ``hhpso fly``; each
#: checked here, before any plan or flight, against the limits of the C++ core.
SIM_OPTIONS = [
    click.option("--gusts", "gusts", type=float, default=0.0, show_default=True,
                 metavar="INTENSITY", callback=_within(0, LIMITS["max_gust_intensity"], "m/s"),
                 help="Gusts on top of the wind: seeded first-order Gauss-Markov wind, "
                      "INTENSITY the std of x and y (m/s; z half of it)."),
    click.option("--gust-time", "gust_time", type=float, default=2.0, show_default=True,
                 metavar="S", callback=_within(LIMITS["min_gust_time_constant"],
                                               LIMITS["max_gust_time_constant"], "s"),
                 help="Correlation time of the gusts (s)."),
    click.option("--controller", "controller", default=None, type=click.Choice(CONTROLLERS),
                 help="Tracking controller [default: the vehicle profile's]."),
    click.option("--rate", "history_rate", type=float, default=100.0, show_default=True,
                 metavar="HZ", callback=_within(0, 1.0 / LIMITS["min_sim_step"], "Hz", True),
                 help="States kept per second (history, CSV, zone checks)."),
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
                  progress: bool | None = None, settle_time: float = 1.0):
    """The flight's (callback, callback_rate, finish) for the live options: states
    published on LCM, a progress bar; (None, rate, finish) when neither is wanted.
    ``finish(report)`` ends the bar and returns what to add to the report."""
    import sys

    from pyhhpso.flight.lcm_state import StatePublisher, check_rate
    from pyhhpso.viz.progress import flight_progress
    from pyhhpso.trajectory import load_vehicle, make_trajectory

    try:
        rate = check_rate(state_rate)
    except ValueError as exc:
        raise click.BadParameter(str(exc), param_hint="--state-rate") from None
    if realtime and lcm_url is None:
        raise click.BadParameter("needs --lcm-url (it paces the published states)",
                                 param_hint="--realtime")
    profile = load_vehicle(vehicle)
    publisher = None
    if lcm_url is not None:
        try:
            publisher = StatePublisher(lcm_url, profile.name, profile.scale, state_channel,
                                       realtime)
        except ValueError as exc:
            raise click.BadParameter(str(exc), param_hint="--lcm-url") from None
    bar = None
    if progress or (progress is None and sys.stderr.isatty()):
        total = make_trajectory(plan, profile).duration + settle_time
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
                   files: dict | None = None,
                   preamble: tuple[str, ...] = ()) -> int:
    """Simulate, write what was asked and print the report; exit status 0 if the flight
    completed, 1 if it did not. ``live``: the LIVE_OPTIONS; ``files``: more outputs (path:
    text) written with the flight's, all of them at the end or none; ``preamble``: lines
    printed before the report."""
    from pyhhpso.flight import sim
    from pyhhpso.io.files import Outputs

    callback, callback_rate, finish = live_callback(plan, vehicle, **(live or {}))
    flight = sim.simulate(plan, scenario, vehicle, wind=wind, step=step,
                          history_rate=history_rate, gusts=gusts, gust_time=gust_time,
                          seed=seed, controller=controller, callback=callback,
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
    headline = [f"{r['vehicle']} ({r['controller']}{gust_text}): {r['outcome']} after "
                f"{r['flight_time_s']:.3f} s (trajectory {r['trajectory_duration_s']:.3f} s, "
                f"{r['steps']} steps of {r['step_s'] * 1e3:g} ms), goal "
                f"{'reached' if r['reached_goal'] else 'NOT reached'}"]
    if r["outcome"] != "completed":
        p = r["event_position_m"]
        headline.append(f"  {r['outcome']} at t = {r['event_time_s']:.3f} s at "
                        f"({p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}) {unit}: {r['event']}")
    flown = ("n/a" if r["flown_f3_radar"] is None else
             f"{r['flown_f3_radar']:.4f}, missile f4 {r['flown_f4_missile']:.4f}")
    echo_report(report, as_json, headline, [
        f"  motor saturation {r['saturation_time_s']:.3f} s",
        f"  exposure at the plan's {r['exposure_points']} waypoints: radar f3 {flown} flown; "
        f"plan radar f3 {r['plan_f3_radar']:.4f}, missile f4 {r['plan_f4_missile']:.4f}"])
    return 0 if flight.report["outcome"] == "completed" else 1


@click.command("simulate")
@click.argument("plan_file", metavar="PLAN.json", type=click.Path(dir_okay=False))
@click.option("--scenario", "scenario", default=None, metavar="1|2|3|4|FILE",
              help="The scenario the plan was made for [default: the plan's own, when it "
                   "is a built-in one].")
@click.option("--seed", type=click.IntRange(0, 2**64 - 1), default=0, show_default=True,
              metavar="N",
              help="Seed of the gusts (>= 0); the same seed gives the same flight.")
@sim_options
def command(plan_file: str, scenario: str | None, vehicle: str, wind: tuple | None, gusts: float,
            gust_time: float, controller: str | None, step: float, history_rate: float,
            output: str | None, plot: str | None, view: str | None, as_json: bool, seed: int,
            **live) -> int:
    """Fly a plan (written by `hhpso plan -o PLAN.json`) on a physically simulated
    quadrotor (ODE): the plan timed for the vehicle as by `hhpso export`, tracked by the
    profile's controller (geometric SE(3), or the Crazyflie firmware's Mellinger one),
    over the scenario's terrain among its no-fly zones scaled to the vehicle, in a constant
    wind and seeded gusts if asked. Reports whether the goal was reached, the tracking
    error, the lowest clearance above the terrain, no-fly-zone intrusions of the flown path,
    the radar and missile exposure (f3, f4) of the flown path beside the plan's, motor
    saturation, and any crash or divergence with where and when. Exit status 1 when the
    flight did not complete (crashed, entered a zone, left the map, diverged).

    \b
    Examples:
      hhpso plan --scenario 4 -o plan.json
      hhpso simulate plan.json --plot flight.png
      hhpso simulate plan.json --vehicle crazyflie --wind 0.3,0,0 -o flight.csv --json
      hhpso simulate plan.json --lcm-url udpm://239.255.76.67:7667?ttl=0 --realtime
      hhpso simulate plan.json --gusts 1.5 --seed 7 --controller mellinger
    """
    from pyhhpso.trajectory import read_plan

    result = read_plan(plan_file)
    return fly_and_report(result, scenario, vehicle, wind, step, history_rate, output, plot,
                          as_json, live=live, gusts=gusts, gust_time=gust_time, seed=seed,
                          controller=controller, view=view)
