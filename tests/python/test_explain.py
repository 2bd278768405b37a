"""Explanations: the blocking reasons of a plan that is not strictly successful."""

from __future__ import annotations

import json

import numpy as np
import pytest
from clitools import run
from conftest import minimal_doc

import pyhhpso


def scenario(**overrides):
    return pyhhpso.Scenario.from_json(json.dumps(minimal_doc(**overrides)))


def kinds(reasons):
    return [r.kind for r in reasons]


def test_strict_path_has_no_reasons():
    s = scenario(no_fly_zones=[])
    assert pyhhpso.explain(s, np.linspace(s.start, s.goal, 35)) == []


def test_start_below_h_safe():
    s = scenario(start=[5.0, 5.0, 3.2])
    reasons = pyhhpso.explain(s, np.linspace(s.start, s.goal, 35))
    assert "start_below_h_safe" in kinds(reasons)
    text = next(r.message for r in reasons if r.kind == "start_below_h_safe")
    assert "start is 3.2 m above terrain, below H_safe = 5 m" in text


def test_start_within_the_collision_radius_of_a_zone(write_json):
    # A cylinder 2 m from the start: a vehicle of radius 2.5 m can never leave strictly.
    zones = [minimal_doc()["no_fly_zones"][0], {"shape": "cylinder", "center": [10.0, 5.0], "radius": 3.0}]
    doc = minimal_doc(no_fly_zones=zones, vehicle={"collision_radius": 2.5})
    s = scenario(**{k: doc[k] for k in ("no_fly_zones", "vehicle")})
    world = pyhhpso._core.world_violations(pyhhpso.CostModel(s))
    assert [(v.kind, v.zone) for v in world] == [(pyhhpso.ViolationKind.StartZoneClearance, 1)]
    assert world[0].measured == pytest.approx(2.0) and world[0].limit == 2.5
    reasons = pyhhpso.explain(s, np.linspace(s.start, s.goal, 35))
    assert reasons[0].kind == "start_near_zone"
    assert reasons[0].message.startswith("start is 2 m from zone 1, within the vehicle's collision radius 2.5 m")
    # The planner's report says so rather than leaving a plan that is silently not strict.
    out = run("plan", "--scenario", write_json(doc), "--iterations", "3", "--json")
    assert out.code == 0
    report = json.loads(out.out)
    assert report["strict_success"] is False
    assert report["explanations"][0]["kind"] == "start_near_zone"


def test_infeasible_climb_names_the_needed_length():
    # Goal 60 m above a start 127 m away: the straight climb breaks alpha(z).
    d = 127.0 / np.sqrt(2.0)
    s = scenario(start=[10.0, 10.0, 10.0], goal=[10.0 + d, 10.0 + d, 70.0], no_fly_zones=[])
    # The paper's configuration (no route seeds: the default planner circles up and makes it
    # strict) gives a plan that is not strict, to explain.
    result = pyhhpso.plan(s, iterations=5, paper=True)
    assert not result.strict_success
    assert pyhhpso.plan(s).strict_success
    reasons = pyhhpso.explain(s, result)
    climb = [r for r in reasons if r.kind == "climb_too_steep"]
    assert len(climb) == 1
    alpha = min(s.limits.max_climb(10.0), s.limits.max_climb(70.0))
    assert f"goal is 60.0 m above start but only 127 m away: the climb limit {alpha:.2f}" \
        in climb[0].message
    assert f"at least {60.0 / alpha:.0f} m of horizontal path" in climb[0].message
    # The straight path's own steepest segment is named too, and it is the worst constraint.
    straight = pyhhpso.explain(s, np.linspace(s.start, s.goal, 35))
    assert "climb" in kinds(straight)
    worst = next(r for r in straight if r.kind == "worst")
    assert worst.message.startswith("worst constraint: g1_climb = ")
    assert "segment" in worst.message and worst.where is not None


def test_zone_cut_between_waypoints():
    # A thin zone straddles the segment between waypoints 1 and 2, which are both outside.
    s = scenario(no_fly_zones=[{"shape": "cylinder", "center": [50.0, 50.0], "radius": 2.0}])
    path = np.linspace(s.start, s.goal, 4)
    assert not any(z.contains(p) for z in s.no_fly_zones for p in path)
    reasons = pyhhpso.explain(s, path)
    cut = [r for r in reasons if r.kind == "zone_cut"]
    assert len(cut) == 1 and cut[0].where == 1
    assert "cuts zone 0" in cut[0].message and "try --waypoints" in cut[0].message
    worst = next(r for r in reasons if r.kind == "worst")
    assert "zone cut between waypoints" in worst.message and worst.where == 1
    suggested = int(cut[0].message.rsplit(" ", 1)[1])
    finer = np.linspace(s.start, s.goal, suggested)
    assert any(s.no_fly_zones[0].contains(p) for p in finer)  # the finer path sees the zone


def test_plan_cli_prints_reasons(write_json):
    path = write_json(minimal_doc(start=[5.0, 5.0, 3.2]))
    human = run("plan", "--scenario", path, "--iterations", "3")
    assert human.code == 0
    assert "not strict because:" in human.out and "below H_safe" in human.out
    machine = run("plan", "--scenario", path, "--iterations", "3", "--json")
    doc = json.loads(machine.out)
    assert doc["strict_success"] is False
    assert any(e["kind"] == "start_below_h_safe" for e in doc["explanations"])
    good = run("plan", "--scenario", "1", "--json")
    assert "explanations" not in json.loads(good.out)
