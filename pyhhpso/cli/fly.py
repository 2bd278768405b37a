"""``hhpso fly``: plan (with the options of ``hhpso plan``), then fly the plan in the simulator."""

from __future__ import annotations

import click

import pyhhpso
from pyhhpso.flight import sim

from . import plan as _plan
from .flight import LIVE_OPTIONS, check_flight_options, fly_and_report, sim_options
from .outputs import output_file

#: The planning options taken over from ``hhpso plan`` (its outputs are this command's own).
PLAN_OPTIONS = ("scenario", "algorithm", "seed", "particles", "iterations", "waypoints",
                "control_points", "time_budget_ms", "restarts", "threads", "paper")


def collision_radius(text: str, vehicle: str) -> float:
    """--collision-radius: "vehicle" (the body's collision radius in scenario metres), or
    metres >= 0."""
    if text == "vehicle":
        return sim.nfz_margin(vehicle)
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not (value >= 0 and value != float("inf")):
        raise click.BadParameter(f"must be 'vehicle' or metres >= 0, got {text!r}",
                                 param_hint="--collision-radius")
    return value


@click.command("fly")
@sim_options
@click.option("--collision-radius", "radius_text", default="vehicle", show_default=True,
              metavar="vehicle|M", help="Plan for a vehicle of this collision radius (scenario "
              "metres; the scenario's vehicle.collision_radius where that is larger): the plan "
              "keeps it from every zone and H_safe plus it from the terrain. 'vehicle': the "
              "simulated body's collision radius / scale, so the whole vehicle stays out; 0: "
              "plan with the scenario's own radius, as `hhpso plan` does.")
@click.option("--save-plan", "save_plan", type=click.Path(dir_okay=False), default=None,
              callback=output_file,
              metavar="plan.json", help="Also write the plan's result JSON.")
def command(vehicle: str, wind: tuple | None, gusts: float, gust_time: float,
            controller: str | None, step: float, history_rate: float,
            output: str | None, plot: str | None, view: str | None, as_json: bool,
            radius_text: str, save_plan: str | None, profile: str, **plan_options) -> int:
    """Plan a path (as `hhpso plan`, same options) and fly it on the simulated quadrotor
    (as `hhpso simulate`). The plan keeps the vehicle's collision radius from every
    no-fly zone and H_safe plus it from the terrain (--collision-radius). --seed seeds the plan and the gusts. Exit status 1 when
    the flight did not complete (crashed, entered a zone, left the map, diverged).

    \b
    Examples:
      hhpso fly --scenario 4 --plot flight.png
      hhpso fly --scenario 2 --seed 3 --vehicle crazyflie --json
      hhpso fly --scenario 4 --lcm-url udpm://239.255.76.67:7667?ttl=0 --realtime
      hhpso fly --scenario 4 --gusts 1.0 --collision-radius 0
    """
    live = {name: plan_options.pop(name) for name in LIVE_OPTIONS}
    check_flight_options(step=step, history_rate=history_rate, wind=wind, gust_intensity=gusts,
                         gust_time_constant=gust_time, gust_seed=plan_options["seed"],
                         controller=controller or "")
    s = pyhhpso.load_scenario(plan_options.pop("scenario"))
    algorithm = plan_options.pop("algorithm")
    seed = plan_options.pop("seed")
    paper = plan_options.pop("paper")
    time_budget_ms = plan_options.pop("time_budget_ms")
    if plan_options.get("control_points") is None:
        plan_options.pop("control_points", None)
    radius = max(collision_radius(radius_text, vehicle), s.limits.collision_radius)
    s.limits.collision_radius = radius
    result = pyhhpso.plan(s, algorithm, seed, paper=paper, time_budget_ms=time_budget_ms,
                          **plan_options)
    extra = {"scenario": s.name, "algorithm": algorithm, "seed": seed,
             "plan_success": bool(result.success),
             "plan_strict_success": bool(result.strict_success),
             "plan_certified": bool(result.certified), "collision_radius_m": radius}
    verdict = ("strict success" if result.strict_success else
               "success" if result.success else "failed")
    return fly_and_report(result, s, vehicle, wind, step, history_rate, output, plot, as_json,
                          extra, live, gusts=gusts, gust_time=gust_time, seed=seed,
                          controller=controller, view=view, profile=profile,
                          files={save_plan: result.to_json() + "\n"} if save_plan else None,
                          preamble=(f"{s.name}: {algorithm} seed {seed}: plan {verdict}, "
                                    f"fitness {result.fitness:.4f}, collision radius {radius:g} m, "
                                    f"{'' if result.certified else 'NOT '}certified",))


# The planning options, the very ones of `hhpso plan`.
command.params.extend(p for p in _plan.command.params if p.name in PLAN_OPTIONS)
