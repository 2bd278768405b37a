"""``hhpso sim``: the simulator as a process; ``hhpso sim serve`` flies what LCM sends it."""

from __future__ import annotations

import click

from pyhhpso.cli.inputs import SCENARIO
from pyhhpso.io.files import dumps_json

from .flight import options_named, vehicle_options


@click.group("sim")
def command() -> None:
    """The simulated quadrotor as a process driven over LCM.

    \b
    Examples:
      hhpso sim serve --lcm-url udpm://239.255.76.67:7667?ttl=0
    """


def _describe(event: dict) -> str:
    if "trajectory" not in event:  # a message that is not a trajectory (a bad summary)
        return f"{event['message']}: {event['outcome']}: {event['reason']}"
    n = event["trajectory"]
    plan = ""
    if "algorithm" in event:
        plan = f" ({event['scenario']}, {event['algorithm']} seed {event['seed']})"
    if event["outcome"] == "skipped":
        return f"trajectory {n}{plan}: skipped: {event['reason']}"
    leg = ""
    if event.get("connecting"):
        c = event["connecting"]
        leg = f" after a {c['kind']} connecting leg of {c['flight_time_s']:.2f} s"
    line = (f"trajectory {n}{plan}: {event['outcome']}{leg}, flown {event['flight_time_s']:.2f} s"
            f" of {event['duration_s']:.2f} s, tracking RMS {event['rms_tracking_error_m']:.4f}"
            f" max {event['max_tracking_error_m']:.4f} m, final distance "
            f"{event['final_distance_m']:.3f} m")
    if "event" in event:
        p = event["event_position_m"]
        line += (f"; {event['event']} at t = {event['event_time_s']:.2f} s at "
                 f"({p[0]:.2f}, {p[1]:.2f}, {p[2]:.2f})")
    return line


@command.command("serve")
@click.option("--lcm-url", "lcm_url", required=True, metavar="URL",
              help="The LCM to listen and publish on, e.g. udpm://239.255.76.67:7667?ttl=0.")
@click.option("--scenario", "scenario", type=SCENARIO, default=None, metavar="1|2|3|4|FILE",
              help="The world flown in [default: the one the first plan's summary names].")
@vehicle_options
@click.option("--channel", "channel", default="HHPSO_TRAJECTORY", show_default=True,
              metavar="NAME", help="Base trajectory channel (as hhpso plan --lcm-channel): "
                                   "NAME_BSPLINE is flown, NAME_SUMMARY names the plan.")
@click.option("--state-channel", "state_channel", default="HHPSO_STATE", show_default=True,
              metavar="NAME", help="LCM channel of the published state (lcmt_vehicle_state).")
@click.option("--state-rate", "state_rate", type=float, default=50.0, show_default=True,
              metavar="HZ", help="States published per second of simulated time.")
@click.option("--heartbeat-rate", "heartbeat_rate", type=float, default=1.0, show_default=True,
              metavar="HZ", help="Idle states (lcmt_vehicle_state.idle) published per second "
                                 "of wall time between flights: the vehicle is there, at rest.")
@click.option("--realtime", is_flag=True,
              help="Fly at the wall clock's pace (else as fast as the simulation runs).")
@click.option("--seed", type=int, default=0, show_default=True, metavar="N",
              help="Seed of the connecting legs planned when a straight one is blocked.")
@click.option("--json", "as_json", is_flag=True,
              help="Print one JSON object a line per trajectory instead of text.")
def serve(lcm_url: str, scenario: str | None, vehicle: str, channel: str, state_channel: str,
          state_rate: float, heartbeat_rate: float, realtime: bool, step: float,
          wind: tuple | None, seed: int, as_json: bool) -> int:
    """Run a simulated quadrotor that flies every trajectory published on the LCM (by
    `hhpso plan --lcm-url URL`), timed for --vehicle, and publishes its state while it
    flies (between flights a heartbeat, an idle state, at --heartbeat-rate), until SIGINT
    or SIGTERM (exit 130 / 143).

    The first trajectory is flown from its start; each later one from where the vehicle
    is, after a connecting leg to its start (straight when clear, else planned). A
    trajectory arriving mid-flight replaces the current one. One line per trajectory on
    stdout: its outcome and tracking errors.

    \b
    Examples:
      hhpso sim serve --lcm-url udpm://239.255.76.67:7667?ttl=0 --realtime
      # in another terminal:
      hhpso plan --scenario 4 --seed 1 --lcm-url udpm://239.255.76.67:7667?ttl=0
    """
    from pyhhpso.flight.serve import SimServer

    def on_event(event: dict) -> None:
        click.echo(dumps_json(event, indent=None).strip() if as_json else _describe(event))

    try:
        # SimServer checks its options (the core the flight's): named here as the options.
        with options_named({"state_rate": "--state-rate", "heartbeat_rate": "--heartbeat-rate",
                            "step": "--step", "wind": "--wind"}):
            server = SimServer(lcm_url, scenario, vehicle, channel=channel,
                               state_channel=state_channel, state_rate=state_rate,
                               realtime=realtime, step=step, wind=wind, seed=seed,
                               heartbeat_rate=heartbeat_rate, on_event=on_event)
    except ValueError as exc:
        if "LCM URL" in str(exc):
            raise click.BadParameter(str(exc), param_hint="--lcm-url") from None
        raise
    click.echo(f"hhpso sim serve: {server.profile.name} listening on {lcm_url} channel "
               f"{server.channels['bspline']}; state on {state_channel} at {state_rate:g} Hz",
               err=True)
    server.serve()
    return 0

