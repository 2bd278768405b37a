"""What the commands that fly the simulated quadrotor share (``hhpso simulate``, ``fly``,
``mission``; ``sim serve`` the vehicle's options): the options of a flight, each checked
once where it is declared, and the form of the flight report."""

from __future__ import annotations

import json
from typing import Callable, Iterable, Sequence

import click

from pyhhpso._core import LIMITS

from .outputs import image_file, output_file
from .view import VIEW_OPTION

#: The simulation step's range (s): finer only costs time (the rotors' time constants are
#: 10 ms and more), coarser is unstable.
STEP_RANGE = (LIMITS["min_sim_step"], LIMITS["max_sim_step"])


def apply_options(options: Sequence[Callable], f: Callable) -> Callable:
    """``f`` with the click ``options``, in the order given (the first one shown first)."""
    for option in reversed(options):
        f = option(f)
    return f


def _step(ctx, param, value: float) -> float:
    low, high = STEP_RANGE
    if not low <= value <= high:
        raise click.BadParameter(f"must be in [{low:g}, {high:g}] s, got {value}")
    return value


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
                 callback=_step,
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


__all__ = ["OUTPUT_OPTIONS", "VEHICLE_OPTIONS", "apply_options", "echo_report",
           "flight_options", "length_unit", "vehicle_options"]
