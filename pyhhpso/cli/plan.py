"""``hhpso plan``: plan a path with HHPSO (or an ablation) and report, save or plot it."""

from __future__ import annotations

import functools
import json

import click

import pyhhpso
from pyhhpso.cli.inputs import SCENARIO
from pyhhpso.io.files import STANDARD_STREAM, Outputs
from pyhhpso.viz.report import certification_report, evaluation_report

from .outputs import DPI_OPTION, image_file, output_file
from .view import VIEW_OPTION


@click.command("plan")
@click.option("--scenario", "scenario", type=SCENARIO, default="4", show_default=True, metavar="1|2|3|4|FILE",
              help="A built-in scenario (1..4, scenario1..scenario4) or a scenario JSON file.")
@click.option("--algorithm", type=click.Choice(list(pyhhpso.ALGORITHMS)), default="hhpso",
              show_default=True, help="HHPSO or one of its ablations.")
@click.option("--seed", type=int, default=0, show_default=True, metavar="N",
              help="Random seed (>= 0); the same seed gives the same plan.")
@click.option("--particles", type=int, default=30, show_default=True, metavar="N")
@click.option("--iterations", type=int, default=25, show_default=True, metavar="N")
@click.option("--waypoints", type=int, default=None, metavar="N",
              help="Waypoints sampled along the path [default: fitted to the world, at "
                   "least 35: no segment longer than the narrow zones and terrain "
                   "features allow].")
@click.option("--control-points", "control_points", type=int, default=None, metavar="N",
              help="Decision control points between start and goal [default: 4].")
@click.option("--time-budget-ms", "time_budget_ms", type=float, default=None, metavar="T",
              help="Spend T ms of wall time: runs of the iteration count with new seeds, each "
                   "refined, while the budget lasts (with --paper: one run whose penalty "
                   "schedule is stretched over the budget).")
@click.option("--evaluation-budget", "evaluation_budget", type=int, default=None, metavar="N",
              help="Spend N fitness evaluations as --time-budget-ms spends time: the same "
                   "plan on any machine (with both, whichever ends first).")
@click.option("--until-strict", "until_strict", is_flag=True,
              help="With --time-budget-ms: the same portfolio of refined runs even with "
                   "--paper (without --paper every budget already spends it so).")
@click.option("--restarts", type=int, default=1, show_default=True, metavar="K",
              help="Independent runs; the best plan wins.")
@click.option("--threads", type=int, default=1, show_default=True, metavar="T",
              help="Threads for the restarts (never changes the result).")
@click.option("--paper", is_flag=True,
              help="The paper-exact configuration: no margins, pure penalty, no segment "
                   "checks, no archives, no repair.")
@click.option("-o", "--output", "output", type=click.Path(dir_okay=False), default=None,
              metavar="plan.json", callback=output_file,
              help="Write the result JSON to this file ('-': standard output, the report then "
                   "going to standard error).")
@click.option("--plot", "plot", type=click.Path(dir_okay=False), default=None,
              metavar="plan.png", callback=image_file, help="Draw the path over the top view and its altitude "
                                       "profile against the terrain (png, pdf, svg).")
@DPI_OPTION
@VIEW_OPTION
@click.option("--json", "as_json", is_flag=True, help="Print the result JSON.")
@click.option("--require-strict", "require_strict", is_flag=True,
              help="Exit with status 3 when the plan is not strictly successful (the report "
                   "and the files are still written), for scripts.")
@click.option("--lcm-url", "lcm_url", default=None, metavar="URL",
              help="Publish the plan summary, B-spline and sampled trajectory (generic "
                   "vehicle) on this LCM URL, e.g. udpm://239.255.76.67:7667?ttl=0.")
@click.option("--lcm-channel", "lcm_channel", default="HHPSO_TRAJECTORY", show_default=True,
              metavar="NAME", help="Base LCM channel (NAME, NAME_SUMMARY, NAME_BSPLINE).")
def command(scenario: str, algorithm: str, seed: int, particles: int, iterations: int,
            waypoints: int | None, control_points: int | None, time_budget_ms: float | None,
            evaluation_budget: int | None, until_strict: bool, restarts: int, threads: int,
            paper: bool, output: str | None, plot: str | None,
            view: str | None, as_json: bool, require_strict: bool = False,
            lcm_url: str | None = None, lcm_channel: str = "HHPSO_TRAJECTORY") -> int:
    """Plan a path from start to goal in a scenario.

    Prints whether the plan succeeds (the paper's criterion and hhpso's strict one) and,
    if not, which constraint fails and by how much, then F and each objective, the time
    and the number of fitness evaluations. With --json it prints the result JSON (keys
    algorithm seed scenario success strict_success certified fitness constraint_value
    objectives constraints certification (FCL's zone_clearance, nearest_zone and
    terrain_clearance of the flown path) waypoints control_points evaluations time_s
    history, and explanations when
    the plan is not strictly successful: a list of {kind, message, where, value}).

    \b
    Examples:
      hhpso plan --scenario 4 --plot plan.png
      hhpso plan --scenario 3 --algorithm heuristic-pso --seed 7 --json
      hhpso plan --scenario world.json --time-budget-ms 50 -o plan.json
      hhpso plan --scenario climb.json --time-budget-ms 200
      hhpso plan --scenario climb.json --evaluation-budget 100000
      hhpso plan --scenario world.json --require-strict -o plan.json || echo "no strict plan"
    """
    s = pyhhpso.load_scenario(scenario)
    if until_strict and time_budget_ms is None and evaluation_budget is None:
        raise click.UsageError("--until-strict needs --time-budget-ms or --evaluation-budget")
    if evaluation_budget is not None and evaluation_budget <= 0:
        raise click.BadParameter(f"must be > 0, got {evaluation_budget}",
                                 param_hint="--evaluation-budget")
    extra = {name: value for name, value in (("waypoints", waypoints),
                                             ("control_points", control_points),
                                             ("evaluation_budget", evaluation_budget))
             if value is not None}
    if until_strict:
        extra["until_strict"] = True
    result = pyhhpso.plan(s, algorithm, seed, paper=paper, time_budget_ms=time_budget_ms,
                          particles=particles, iterations=iterations, restarts=restarts,
                          threads=threads, **extra)
    text = result.to_json()
    if lcm_url is not None:
        from pyhhpso.io.lcm import publish_plan_of

        publish_plan_of(result, lcm_url, lcm_channel)
    # The command's files land together at the end, or none of them (a failed plot leaves
    # no -o file behind).
    with Outputs() as out:
        if output is not None:
            out.write_text(output, text + "\n")
        if plot is not None:
            title = (f"{s.name}: {algorithm} seed {seed}, fitness {result.fitness:.3f}, "
                     f"{'strict success' if result.strict_success else 'success' if result.success else 'failed'}")
            from pyhhpso.viz.plots import save_plan_plot  # matplotlib only when plotting

            save_plan_plot(s, result.waypoints, plot, title=title, outputs=out)
        if view is not None:
            from pyhhpso.viz.view3d import write_view

            write_view(view, s, plan=result, outputs=out)
    reasons = [] if result.strict_success else pyhhpso.explain(s, result)
    if output == STANDARD_STREAM:  # the result JSON is standard output; the report goes aside
        echo = functools.partial(click.echo, err=True)
        as_json = False
    else:
        echo = click.echo
    if as_json:
        if reasons:  # a key of its own, next to the result's
            doc = json.loads(text)
            doc["explanations"] = [r.to_dict() for r in reasons]
            text = json.dumps(doc, indent=2)
        click.echo(text)
        return _strict_status(result, require_strict)
    echo(f"scenario      {s.name}")
    echo(f"algorithm     {algorithm}, seed {seed}" +
         (f", best of {restarts} restarts (restart {result.restart})" if restarts > 1 else ""))
    echo(f"search        {result.iterations} iterations, {result.evaluations} fitness "
         f"evaluations, {result.time_s * 1e3:.1f} ms")
    echo(f"size          {len(result.waypoints)} waypoints, "
         f"{len(result.control_points) - 2} control points")
    echo(evaluation_report(result.evaluation, s, result.waypoints))
    echo(certification_report(result.certification, s))
    if reasons:
        echo("not strict because:")
        for r in reasons:
            echo(f"  - {r.message}")
    for path, what in ((output, "result"), (plot, "plot"), (view, "view")):
        if path is not None and path != STANDARD_STREAM:
            click.echo(f"wrote {what} {path}", err=True)
    return _strict_status(result, require_strict)


#: The exit status of `plan --require-strict` for a plan that is not strictly successful.
NOT_STRICT_STATUS = 3


def _strict_status(result, require_strict: bool) -> int:
    """0, or with --require-strict NOT_STRICT_STATUS and one line on stderr when the plan
    is not strictly successful."""
    if require_strict and not result.strict_success:
        click.echo("hhpso plan: the plan is not strictly successful (--require-strict: exit "
                   f"{NOT_STRICT_STATUS})", err=True)
        return NOT_STRICT_STATUS
    return 0
