"""``hhpso simulate``: fly a saved plan on the ODE-simulated quadrotor and report the flight."""

from __future__ import annotations

import click

from pyhhpso.cli.inputs import SCENARIO

from .flight import check_flight_options, fly_and_report, sim_options


@click.command("simulate")
@click.argument("plan_file", metavar="PLAN.json", type=click.Path(dir_okay=False))
@click.option("--scenario", "scenario", type=SCENARIO, default=None, metavar="1|2|3|4|FILE",
              help="The scenario the plan was made for [default: the plan's own, when it "
                   "is a built-in one].")
@click.option("--seed", type=click.IntRange(0, 2**64 - 1), default=0, show_default=True,
              metavar="N",
              help="Seed of the gusts (>= 0); the same seed gives the same flight.")
@click.option("--poly", "poly_file", type=click.Path(dir_okay=False), default=None,
              metavar="FILE.csv",
              help="Fly this Crazyflie polynomial CSV (as `hhpso export --format crazyflie` "
                   "writes it for this plan and vehicle) instead of the timed plan: what a "
                   "Crazyflie would fly, in the plan's world; the report adds its deviation "
                   "from the planned path.")
@sim_options
def command(plan_file: str, scenario: str | None, vehicle: str, wind: tuple | None, gusts: float,
            gust_time: float, controller: str | None, step: float, history_rate: float,
            output: str | None, plot: str | None, view: str | None, as_json: bool, seed: int,
            profile: str, poly_file: str | None, **live) -> int:
    """Fly a plan (written by `hhpso plan -o PLAN.json`) on a physically simulated
    quadrotor (ODE): the plan timed for the vehicle as by `hhpso export`, tracked by the
    profile's controller (geometric SE(3), or the Crazyflie firmware's Mellinger one),
    over the scenario's terrain among its no-fly zones scaled to the vehicle, in a constant
    wind and seeded gusts if asked. Reports whether the goal was reached, the tracking
    error, the lowest clearance above the terrain, no-fly-zone intrusions of the flown path,
    the radar and missile exposure (f3, f4) of the flown path beside the plan's, motor
    saturation, the flown path's deviation from the planned one, and any crash or
    divergence with where and when. With --poly it flies the exported Crazyflie file
    itself (a bad file: one line naming its line and column, exit status 2). Exit status 1
    when the flight did not complete (crashed, entered a zone, left the map, diverged).

    \b
    Examples:
      hhpso plan --scenario 4 -o plan.json
      hhpso simulate plan.json --plot flight.png
      hhpso simulate plan.json --vehicle crazyflie --wind 0.3,0,0 -o flight.csv --json
      hhpso simulate plan.json --lcm-url udpm://239.255.76.67:7667?ttl=0 --realtime
      hhpso simulate plan.json --gusts 1.5 --seed 7 --controller mellinger
      hhpso export plan.json --format crazyflie -o plan.csv
      hhpso simulate plan.json --vehicle crazyflie --poly plan.csv
    """
    from pyhhpso.trajectory import read_plan

    check_flight_options(step=step, history_rate=history_rate, wind=wind, gust_intensity=gusts,
                         gust_time_constant=gust_time, gust_seed=seed, controller=controller or "")
    result = read_plan(plan_file)
    return fly_and_report(result, scenario, vehicle, wind, step, history_rate, output, plot,
                          as_json, live=live, gusts=gusts, gust_time=gust_time, seed=seed,
                          controller=controller, view=view, profile=profile,
                          polynomials=poly_file)
