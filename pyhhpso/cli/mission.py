"""``hhpso mission``: the paper's replanning mission (section 4.3) on the simulated quadrotor."""

from __future__ import annotations

import math

import click

import pyhhpso
from pyhhpso.cli.inputs import SCENARIO
from pyhhpso.io.files import Outputs

from .flight import check_flight_options, echo_report, flight_options, options_named

#: The option of each argument of fly_mission its messages name.
_MISSION_OPTION_OF = {"capture_radius": "--capture-radius", "loops": "--loops",
                      "turn_margin": "--turn-margin-deg", "seed": "--seed",
                      "latency": "--latency"}


@click.command("mission")
@click.option("--scenario", "scenario", type=SCENARIO, default="1", show_default=True, metavar="1|2|3|4|FILE",
              help="A built-in scenario (1..4) or a scenario JSON file.")
@click.option("--checkpoints", "checkpoints", required=True, metavar="X,Y,Z;X,Y,Z;...",
              help="The checkpoints A, B, ... in scenario metres, flown in order after the "
                   "scenario's start.")
@click.option("--loops", type=int, default=1, show_default=True, metavar="N",
              help="Times through the checkpoints (A after the last one when N > 1).")
@click.option("--capture-radius", "capture_radius", type=float, default=3.0,
              show_default=True, metavar="R",
              help="Scenario metres from a checkpoint at which it counts as visited and the "
                   "next leg is planned.")
@click.option("--turn-margin-deg", "turn_margin_deg", type=float, default=25.0,
              show_default=True, metavar="DEG",
              help="Degrees taken off theta_max while planning a leg, so that the new plan "
                   "joins the flight smoothly (0: the paper's limit).")
@click.option("--no-lead-in", "no_lead_in", is_flag=True,
              help="Plan each leg without the previous plan's last points in front of it.")
@click.option("--from-rest", "from_rest", is_flag=True,
              help="Time each leg from rest instead of the vehicle's speed.")
@click.option("--latency", "latency", default="0", show_default=True, metavar="S|measured",
              help="Seconds the vehicle flies on along the current leg while the next one is "
                   "planned (planned from where it will be then); 'measured': the planning "
                   "time measured on this machine (the mission then depends on it); 0: the "
                   "clock stands still while a leg is planned.")
@click.option("--algorithm", type=click.Choice(list(pyhhpso.ALGORITHMS)), default="hhpso",
              show_default=True)
@click.option("--seed", type=int, default=0, show_default=True, metavar="N",
              help="Leg i is planned with seed N + i: the same seed, the same mission.")
@click.option("--time-budget-ms", "time_budget_ms", type=float, default=None, metavar="T",
              help="Planning budget per leg (wall-clock ms) instead of the iteration count.")
@flight_options
def command(scenario: str, checkpoints: str, loops: int, vehicle: str, capture_radius: float,
            turn_margin_deg: float, no_lead_in: bool, from_rest: bool, latency: str, algorithm: str,
            seed: int, time_budget_ms: float | None, wind: tuple | None, step: float,
            output: str | None, plot: str | None, view: str | None, as_json: bool) -> int:
    """Fly start -> A -> B -> ... (--loops times) on the simulated quadrotor with
    replanning in the loop, as in the paper's Crazyflie experiment: when the vehicle comes
    within the capture radius of the checkpoint it flies to, a new leg is planned from its
    position to the next checkpoint, with the last three points of the previous plan in
    front so that the turning angle sees the heading it arrives with, and timed from its
    current speed, so it flies on without hovering; with --latency it flies on along the
    current leg while the next one is planned. Reports each leg (planning time,
    success, the turn where it joins the flight, tracking, capture) and the mission
    (checkpoints visited in order, total time, crashes). Exit status 1 when a checkpoint
    was missed or a leg did not complete (crashed, entered a zone, left the map, diverged).

    \b
    Examples:
      hhpso mission --scenario 1 --checkpoints "30,70,10;75,85,10;85,30,10;45,20,10" --plot mission.png
      hhpso mission --scenario 1 --checkpoints "30,70,10;75,85,10;85,30,10" --loops 2 --vehicle crazyflie --json
      hhpso mission --scenario 1 --checkpoints "30,70,10;75,85,10;85,30,10" --latency 0.3
    """
    from pyhhpso.flight import mission

    check_flight_options(step=step, wind=wind)
    world = pyhhpso.load_scenario(scenario)
    points = mission.parse_checkpoints(checkpoints)
    progress = None
    if not as_json:
        def progress(leg: dict) -> None:
            turn = leg["junction_turn_deg"]
            flown_on = "" if leg["latency_s"] is None else f" while flying on {leg['latency_s']:.2f} s"
            click.echo(
                f"leg {leg['leg']} {leg['from']} -> {leg['to']}: planned in "
                f"{leg['planning_ms']:.1f} ms{flown_on}, "
                f"{'strict success' if leg['plan_strict_success'] else 'success' if leg['plan_success'] else 'FAILED'}"
                f"{'' if turn is None else f', turn at the junction {turn:.1f} deg'}, "
                f"start speed {leg['initial_speed_m_s']:.2f} m/s; flew {leg['flight_time_s']:.2f} s, "
                f"tracking RMS {leg['rms_tracking_error_m']:.3f} max "
                f"{leg['max_tracking_error_m']:.3f} m, "
                f"{'captured' if leg['captured'] else 'MISSED'} (closest "
                f"{leg['closest_approach_m']:.2f} m)"
                + ("" if leg["outcome"] == "completed" else
                   f", {leg['outcome'].upper()}: {leg.get('event', '')}"))
    # fly_mission checks its options first (the one place), named here as the options.
    with options_named(_MISSION_OPTION_OF):
        m = mission.fly_mission(world, points, loops=loops, vehicle=vehicle,
                                capture_radius=capture_radius,
                                turn_margin=math.radians(turn_margin_deg),
                                lead_in_points=0 if no_lead_in else mission.LEAD_IN_POINTS,
                                moving_start=not from_rest, latency=latency, seed=seed,
                                wind=wind, step=step,
                                algorithm=algorithm, time_budget_ms=time_budget_ms,
                                progress=progress)
    report = dict(m.report)
    # The command's files land together at the end, or none of them.
    with Outputs() as out:
        if output is not None:
            mission.write_mission_csv(out.path(output), m)
            report["output"] = output
        if plot is not None:
            mission.save_mission_plot(m, plot, outputs=out)
            report["plot"] = plot
        if view is not None:
            from pyhhpso.viz.view3d import write_view

            write_view(view, world, mission=m, outputs=out)
            report["view"] = view
    r = report
    echo_report(report, as_json, [
        f"mission: {r['checkpoints_visited']} of {r['legs_planned']} checkpoints visited "
        f"in order{' (all)' if r['visited_in_order'] else ''}, {r['outcome']}, "
        f"{r['crashes']} crashes; flight {r['total_flight_time_s']:.2f} s, planning "
        f"{r['total_planning_ms']:.1f} ms in all (max {r['max_planning_ms']:.1f} ms a leg)",
        f"  plans: {r['plans_strictly_successful']} of {r['legs_flown']} strictly "
        f"successful, {r['plans_successful']} successful"])
    return 0 if m.report["visited_in_order"] else 1
