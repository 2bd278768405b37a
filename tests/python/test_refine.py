"""The refinement and the budget's portfolio from Python: a larger budget is never less strict
nor of higher F on a small world of each hard-world family (evaluation budgets, so that the
test does not depend on the machine's speed), the options reach the C++ core, and --paper
stays without them."""

from __future__ import annotations

import json

import pytest
from clitools import run

import pyhhpso
from pyhhpso.bench.hard_worlds import FAMILIES, generate_world

#: A grid of evaluation budgets: each step must keep or improve the plan of the one before.
BUDGETS = (1500, 3000, 6000, 10000, 15000)


@pytest.mark.parametrize("family", FAMILIES)
def test_a_larger_budget_is_never_less_strict_nor_worse(family):
    world = generate_world(family, 0.2, 0)
    for seed in (0, 1):
        previous = None
        for budget in BUDGETS:
            r = pyhhpso.plan(world.scenario, seed=seed, evaluation_budget=budget)
            if previous is not None:
                assert r.strict_success >= previous.strict_success, (family, seed, budget)
                if r.strict_success == previous.strict_success:
                    assert r.fitness <= previous.fitness, (family, seed, budget)
            previous = r
            previous = r
        assert previous.strict_success, (family, seed)


def test_an_evaluation_budget_gives_the_same_plan_whatever_the_threads():
    a = pyhhpso.plan("4", seed=3, evaluation_budget=5000)
    b = pyhhpso.plan("4", seed=3, evaluation_budget=5000, threads=3)
    assert a.fitness == b.fitness and a.evaluations == b.evaluations
    assert (a.waypoints == b.waypoints).all()


def test_refine_options_are_set_and_checked():
    o = pyhhpso.planner_options(refine={"evaluations": 500, "initial_step": 0.01,
                                        "budget_population": 24, "enabled": True})
    assert o.refine.evaluations == 500 and o.refine.initial_step == 0.01
    assert o.refine.budget_population == 24 and o.refine.enabled
    with pytest.raises(ValueError, match="refine: unknown key 'steps'"):
        pyhhpso.planner_options(refine={"steps": 3})
    with pytest.raises(ValueError, match="refine.initial_step must be > 0"):
        pyhhpso.planner_options(refine={"initial_step": 0.0})
    with pytest.raises(ValueError, match="evaluation_budget must be >= 0"):
        pyhhpso.planner_options(evaluation_budget=-1)
    assert not pyhhpso.planner_options(paper=True).refine.enabled


def test_refinement_off_gives_the_plain_run():
    plain = pyhhpso.plan("2", seed=1, refine={"enabled": False})
    refined = pyhhpso.plan("2", seed=1)
    assert plain.evaluations == pyhhpso.PlannerOptions().matched_evaluations()
    assert refined.strict_success and refined.fitness <= plain.fitness


def test_cli_evaluation_budget_is_the_api_budget():
    done = run("plan", "--scenario", 3, "--seed", 2, "--evaluation-budget", 6000, "--json")
    assert done.code == 0, done.err
    doc = json.loads(done.out)
    r = pyhhpso.plan("3", seed=2, evaluation_budget=6000)
    assert doc["fitness"] == r.fitness and doc["evaluations"] == r.evaluations
    assert r.evaluations <= 6000 + 600
    bad = run("plan", "--scenario", 3, "--evaluation-budget", 0)
    assert bad.code == 2 and "--evaluation-budget" in bad.err and "must be > 0, got 0" in bad.err
    assert len(bad.err.strip().splitlines()) == 1


def test_the_defaults_start_more_swarm_runs_only_while_none_is_strict():
    # A steep climb whose first swarm run ends outside the strict set: another run makes it.
    s = generate_world("climb", 0.9, 3).scenario
    one = pyhhpso.plan(s, seed=1, refine={"strict_swarm_runs": 1})
    more = pyhhpso.plan(s, seed=1)
    assert not one.strict_success and more.strict_success
    assert more.evaluations > one.evaluations
    # Where the first run is strict, nothing changes.
    a = pyhhpso.plan("4", seed=0, refine={"strict_swarm_runs": 1})
    b = pyhhpso.plan("4", seed=0)
    assert a.fitness == b.fitness and a.evaluations == b.evaluations
    with pytest.raises(ValueError, match="refine.strict_swarm_runs"):
        pyhhpso.planner_options(refine={"strict_swarm_runs": 0})


def test_the_route_seeds_are_refined_as_starts_of_their_own():
    # A descent whose swarm ends in a worse basin than a refined route seed's
    # (refine.route_starts): never worse, here lower; a world without route seeds is unchanged.
    s = generate_world("descent", 0.6, 2).scenario
    without = pyhhpso.plan(s, seed=0, refine={"route_starts": 0})
    starts = pyhhpso.plan(s, seed=0)
    assert without.strict_success and starts.strict_success
    assert starts.fitness < 0.9 * without.fitness
    assert starts.evaluations > without.evaluations
    a = pyhhpso.plan("4", seed=0, refine={"route_starts": 0})
    b = pyhhpso.plan("4", seed=0)
    assert a.fitness == b.fitness and a.evaluations == b.evaluations
    with pytest.raises(ValueError, match="refine.route_starts"):
        pyhhpso.planner_options(refine={"route_starts": -1})


def test_loop_route_starts_rank_infeasible_candidates_by_violation():
    # A circling descent: its loops fly at the turn limit, where ranking by penalized fitness
    # drifted outside the thin feasible set (refine.route_violation_first).
    s = generate_world("circling-descent", 0.6, 2).scenario
    penalized = pyhhpso.plan(s, seed=0, refine={"route_violation_first": False})
    by_violation = pyhhpso.plan(s, seed=0)
    assert penalized.strict_success and by_violation.strict_success
    assert by_violation.fitness < 0.9 * penalized.fitness
