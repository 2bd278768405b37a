"""FCL's certification of plans against the analytic strict checks (docs/model.md,
"Certification"), on the hard-world families, and the vehicle's collision radius."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from clitools import run

import pyhhpso
from pyhhpso.bench.hard_worlds import FAMILIES, generate_world

TOL = pyhhpso.CERTIFICATION_TOLERANCE

# "paper" worlds are found by a long search: the families built around a known path.
BUILT = [f for f in FAMILIES if f != "paper"]


def _agree(scenario, waypoints):
    """Segment by segment, FCL and the exact checks agree on the flown polyline."""
    fcl = pyhhpso.Certifier(scenario)
    w = np.asarray(waypoints)
    for a, b in zip(w[:-1], w[1:]):
        exact = min((pyhhpso.zone_distance(z, a, b) for z in scenario.no_fly_zones), default=math.inf)
        measured, _ = fcl.zone_distance(a, b)
        assert measured == pytest.approx(exact, abs=TOL) or (math.isinf(exact) and math.isinf(measured))
        vertical = scenario.terrain.min_clearance_along(a, b)
        euclid = fcl.terrain_distance(a, b)
        assert euclid <= vertical + TOL
        if vertical > TOL:
            assert euclid > 0.0
    return fcl.certify(w)


@pytest.mark.parametrize("family", BUILT)
def test_strict_witnesses_and_plans_of_every_family_are_certified(family):
    for difficulty, seed in ((0.2, 0), (0.8, 1)):
        world = generate_world(family, difficulty, seed)
        s = world.scenario
        # The witness is strictly successful by construction: FCL must agree.
        c = _agree(s, world.witness)
        assert c.certified, (family, difficulty, seed, c)
        plan = pyhhpso.plan(s, seed=seed, evaluation_budget=20_000)
        assert plan.certification.certified == _agree(s, plan.waypoints).certified
        if plan.strict_success:
            assert plan.certified, (family, difficulty, seed, plan.certification)


def test_a_collision_radius_makes_plans_keep_the_clearance():
    world = generate_world("wall", 0.3, 2)  # its point vehicle's plan passes 0.3 m from the wall
    s = world.scenario.copy()
    s.limits.collision_radius = 0.5
    plan = pyhhpso.plan(s, seed=1, evaluation_budget=40_000)
    assert plan.strict_success and plan.certified
    assert plan.certification.zone_clearance >= 0.5
    assert plan.certification.terrain_clearance >= 0.5
    assert plan.evaluation.min_polyline_clearance >= s.limits.h_safe + 0.5
    # The same world as a point vehicle: its plan comes closer to a zone than the radius.
    point = pyhhpso.plan(world.scenario, seed=1, evaluation_budget=40_000)
    assert point.certified and point.certification.zone_clearance < 0.5


def test_radius_zero_keeps_the_plans_and_files(tmp_path):
    s = pyhhpso.load_scenario(4)
    assert "collision_radius" not in s.to_json()
    a = pyhhpso.plan(s, seed=5)
    b = s.copy()
    b.limits.collision_radius = 0.0
    np.testing.assert_array_equal(a.waypoints, pyhhpso.plan(b, seed=5).waypoints)


def test_reports_carry_the_certification(tmp_path):
    out = run("plan", "--scenario", "4", "--iterations", "10", "--json")
    assert out.code == 0
    doc = json.loads(out.out)
    assert isinstance(doc["certified"], bool)
    c = doc["certification"]
    assert set(c) == {"zone_clearance", "nearest_zone", "terrain_clearance"}
    assert c["terrain_clearance"] > 0
    back = pyhhpso.Result.from_json(json.dumps(doc))
    assert back.certified == doc["certified"]
    assert back.certification.zone_clearance == pytest.approx(c["zone_clearance"])
    text = run("plan", "--scenario", "4", "--iterations", "10")
    assert "certified" in text.out and "by FCL" in text.out


def test_explain_and_violations_name_a_non_convex_zone_by_its_file_index(write_json):
    ell = [[30, 30], [70, 30], [70, 40], [40, 40], [40, 70], [30, 70]]
    doc = {"name": "ell", "start": [5, 5, 10], "goal": [95, 95, 10],
           "no_fly_zones": [{"shape": "cylinder", "center": [80, 20], "radius": 3},
                            {"shape": "polygon", "vertices": ell}]}
    s = pyhhpso.load_scenario(write_json(doc, "ell.json"))
    assert len(s.no_fly_zones) > 2  # the L is several convex pieces
    line = np.linspace([35, 20, 10], [35, 80, 10], 7)  # up the L's upright arm
    found = pyhhpso.violations(s, line)
    zones = {v.zone for v in found if v.zone >= 0}
    assert zones == {1}
    reasons = pyhhpso.explain(s, line)
    assert any("zone 1 (polygon)" in r.message for r in reasons)
    assert not any("zone 2" in r.message for r in reasons)
    c = pyhhpso.certify(s, line)
    assert not c.certified and c.nearest_zone == 1 and c.zone_clearance == 0.0


def test_a_bad_radius_through_the_api_is_refused():
    s = pyhhpso.load_scenario(1)
    s.limits.collision_radius = float("nan")
    with pytest.raises(ValueError, match="vehicle.collision_radius"):
        pyhhpso.plan(s, iterations=2)
