"""RouteSeed: a gap world and a descent world of moderate difficulty, which the heuristic
initialization alone does not plan strictly, become strict at the planner's defaults once
the route seeds join the swarm; the paper's scenarios never trigger it."""

from __future__ import annotations

import numpy as np
import pytest

import pyhhpso
from pyhhpso.bench.hard_worlds import generate_world


@pytest.mark.parametrize("family, difficulty, seed, need", [
    ("gap", 0.5, 1, "blocked"),
    ("descent", 0.5, 0, "slope"),
])
def test_route_seed_makes_the_world_strict(family, difficulty, seed, need):
    w = generate_world(family, difficulty, seed)
    route = pyhhpso.RouteSeed(w.scenario)
    assert route.need == need
    assert pyhhpso.plan(w.scenario, seed=0).strict_success
    # Without the seeds the heuristic initialization misses it (what the seed is for) in
    # one swarm run (the defaults start more while none is strict: refine.strict_swarm_runs).
    one_run = {"strict_swarm_runs": 1}
    assert not pyhhpso.plan(w.scenario, seed=0, route_seed=False, refine=one_run).strict_success
    assert pyhhpso.plan(w.scenario, seed=0, refine=one_run).strict_success


def test_blocked_route_sizes_the_plan_and_fits_the_problem():
    w = generate_world("gap", 0.5, 1)
    route = pyhhpso.RouteSeed(w.scenario)
    assert route.bends >= 1 and route.detour > 0
    k = route.control_points(4)
    n = route.waypoints(35)
    assert k == max(4, pyhhpso.RouteSeed.CONTROL_PER_BEND * route.bends)
    assert 35 <= n <= pyhhpso.RouteSeed.MAX_ROUTE_WAYPOINTS
    r = pyhhpso.plan(w.scenario, seed=0)
    assert len(r.control_points) in (k + 2, 2 * k + 1) and len(r.waypoints) == n
    problem = pyhhpso.Problem(w.scenario, pyhhpso.ProblemOptions(waypoints=n, control_points=k))
    fit = np.asarray(route.fit(problem))
    assert fit.shape == (1, 3 * k)
    assert np.all(fit >= problem.lower - 1e-9) and np.all(fit <= problem.upper + 1e-9)
    np.testing.assert_array_equal(fit, route.fit(problem))  # deterministic


@pytest.mark.parametrize("k", [1, 2, 3, 4])
def test_silent_on_the_paper_scenarios(k):
    route = pyhhpso.RouteSeed(pyhhpso.paper_scenario(k))
    assert route.need == "none" and not route.active and route.routes == []


def test_route_seed_option_is_checked():
    with pytest.raises(ValueError, match="route_share"):
        pyhhpso.plan(pyhhpso.paper_scenario(1), route_share=1.5)
    assert not pyhhpso.planner_options(paper=True).pso.route_seed
