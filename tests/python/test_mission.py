"""pyhhpso.flight.mission and ``hhpso mission``: the replanning mission (section 4.3) flown on the
ODE quadrotor, the lead-in of pyhhpso.plan and the moving start of a trajectory."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from clitools import assert_one_line_error, run

import pyhhpso
from pyhhpso.flight import mission, sim

needs_sim = pytest.mark.skipif(not sim.HAVE_SIM, reason="pyhhpso built without hhpso::sim (ODE)")

#: Four checkpoints on scenario 1 around its radar, missile and zone: turns of 50-90°.
CHECKPOINTS = "30,70,10; 75,85,10; 85,30,10"


@needs_sim
def test_mission_visits_every_checkpoint_in_order_without_hovering():
    m = mission.fly_mission("1", CHECKPOINTS, vehicle="generic", seed=0)
    r = m.report
    assert r["visited_in_order"] and r["outcome"] == "completed" and r["crashes"] == 0
    assert r["checkpoints_visited"] == r["legs_planned"] == r["legs_flown"] == 3
    assert r["zone_intrusions"] == 0 and r["min_clearance_scenario_m"] > 4.5
    h = m.history
    assert np.all(np.diff(h["t"]) > 0) and list(np.unique(h["leg"])) == [0, 1, 2]
    points = mission.parse_checkpoints(CHECKPOINTS)
    scale = m.vehicle.scale
    for k, leg in enumerate(m.legs):
        assert leg.captured and leg.target == k
        # The checkpoint is first within the capture radius during its own leg, not before.
        d = np.linalg.norm(h["position"] / scale - points[k], axis=1)
        assert h["leg"][np.flatnonzero(d <= r["capture_radius_m"] + 1e-6)[0]] == k
        np.testing.assert_allclose(leg.start, leg.history["position"][0] / scale, atol=0.1)
    for leg in m.legs[1:]:
        s = leg.summary(m.labels)
        # Replanned in flight: a lead-in of three points, started at speed, a smooth junction.
        assert s["lead_in_points"] == 3 and s["initial_speed_m_s"] > 1.0
        assert s["plan_strict_success"] and s["junction_turn_deg"] <= 45.0
    # Never hovering between the first capture and the last: the speed stays up.
    between = h["leg"] == 1
    assert np.linalg.norm(h["velocity"][between], axis=1).min() > 1.0
    assert r["rms_tracking_error_m"] < 0.3 and r["max_tracking_error_m"] < 1.0


@needs_sim
def test_same_seed_same_mission_and_loops():
    a = mission.fly_mission("1", "40,60,10; 70,40,10", vehicle="crazyflie", loops=2, seed=3)
    b = mission.fly_mission("1", "40,60,10; 70,40,10", vehicle="crazyflie", loops=2, seed=3)
    assert a.report["visited_in_order"] and a.report["legs_planned"] == 4
    assert [leg.target for leg in a.legs] == [0, 1, 0, 1]
    np.testing.assert_array_equal(a.history["position"], b.history["position"])
    assert a.report["total_flight_time_s"] == b.report["total_flight_time_s"]


def test_plan_lead_in_changes_the_turning_terms():
    s = pyhhpso.load_scenario("1")
    # Arriving heading south-east while the goal lies north-east: a 90° turn at the start.
    lead = np.array([[s.start[0] - 6, s.start[1] + 6, 10.0], [s.start[0] - 3, s.start[1] + 3, 10.0]])
    straight = np.linspace(s.start, s.goal, 35)
    plain = pyhhpso.evaluate(s, straight)
    sharp = pyhhpso.evaluate(s, straight, lead_in=lead)
    assert plain.g3_turn == pytest.approx(-math.radians(45), abs=1e-12)
    assert sharp.g3_turn == pytest.approx(math.radians(45), abs=1e-9)
    assert sharp.f1_length == plain.f1_length and not sharp.success
    assert pyhhpso.evaluate(s, straight, lead_in=[]).g3_turn == plain.g3_turn
    r = pyhhpso.plan(s, seed=1, lead_in=lead)
    assert r.strict_success and r.evaluation.g3_turn <= 0
    again = pyhhpso.evaluate(s, r.waypoints, lead_in=lead)
    assert again.g3_turn == r.evaluation.g3_turn
    assert pyhhpso.evaluate(s, pyhhpso.plan(s, seed=1).waypoints, lead_in=lead).g3_turn > 0
    o = pyhhpso.ProblemOptions(lead_in=lead)
    np.testing.assert_array_equal(o.lead_in, lead)
    with pytest.raises(ValueError, match="lead_in"):
        pyhhpso.plan(s, lead_in=np.full((pyhhpso.LIMITS["max_lead_in"] + 1, 3), 5.0))
    with pytest.raises(ValueError, match="lead_in"):
        pyhhpso.plan(s, lead_in=[[1.0, 2.0, float("nan")]])
    with pytest.raises(ValueError, match=r"lead_in\[0\].*world box"):
        pyhhpso.plan(s, lead_in=[[1e6, 2.0, 3.0]])


def test_trajectory_from_an_initial_speed():
    control = np.linspace([10.0, 50.0, 20.0], [90.0, 50.0, 20.0], 6)
    rest = pyhhpso.make_trajectory(control, "generic")
    moving = pyhhpso.make_trajectory(control, "generic", initial_speed=3.0)
    assert rest.initial_speed == 0.0 and moving.initial_speed == pytest.approx(3.0)
    v0 = moving.sample([0.0])["velocity"][0]
    np.testing.assert_allclose(v0, [3.0, 0.0, 0.0], atol=1e-9)
    assert moving.duration < rest.duration
    assert pyhhpso.make_trajectory(control, "generic", initial_speed=50.0).initial_speed == \
        pytest.approx(pyhhpso.load_vehicle("generic").v_max)
    with pytest.raises(ValueError, match="initial_speed"):
        pyhhpso.make_trajectory(control, "generic", initial_speed=-1.0)


def test_lead_in_from_takes_the_points_passed():
    w = np.linspace([0.0, 0.0, 10.0], [34.0, 0.0, 10.0], 35)  # 1 m apart
    lead = mission.lead_in_from(w, np.array([20.4, 0.3, 10.0]))
    np.testing.assert_array_equal(lead[:, 0], [17.0, 18.0, 19.0])
    assert len(mission.lead_in_from(w, np.array([0.5, 0.0, 10.0]))) == 0


@needs_sim
def test_cli_mission_json_csv_and_plot(tmp_path):
    csv, png = tmp_path / "flight.csv", tmp_path / "mission.png"
    r = run("mission", "--scenario", "1", "--checkpoints", "40,60,10;70,40,10",
            "--vehicle", "crazyflie", "--json", "-o", csv, "--plot", png)
    assert r.code == 0, r.err
    report = json.loads(r.out)
    assert report["visited_in_order"] and len(report["legs"]) == 2
    assert report["legs"][1]["from"] == "A" and report["legs"][1]["to"] == "B"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    rows = csv.read_text().splitlines()
    assert rows[0].startswith("t,leg,x,y,z") and {line.split(",")[1] for line in rows[1:]} == {"0", "1"}
    text = run("mission", "--scenario", "1", "--checkpoints", "40,60,10;70,40,10",
               "--vehicle", "crazyflie")
    assert text.code == 0 and "2 of 2 checkpoints visited in order" in text.out
    assert "leg 1 A -> B" in text.out


@pytest.mark.parametrize("checkpoints, fragments", [
    ("40,60,10;120,40,10", ("checkpoint B", "outside the map")),
    ("40,60,10;68.76,73.59,10", ("checkpoint B", "inside no_fly_zones[0]")),
    ("40,60,3", ("checkpoint A", "below the terrain plus H_safe")),
    ("40,60,10;40,62,10", ("checkpoint B", "2 x capture radius")),
    ("40,60,10;70,40", ("checkpoint B", "x,y,z")),
    ("40,60,10;70,40,nan", ("checkpoint B", "x,y,z")),
    ("40,60,10;70,40,500", ("checkpoint B", "ceiling")),
])
def test_cli_bad_checkpoints_exit_2(checkpoints, fragments):
    r = run("mission", "--scenario", "1", "--checkpoints", checkpoints)
    assert_one_line_error(r, *fragments)


@needs_sim
def test_a_mission_with_latency_flies_on_while_planning_and_reaches_every_checkpoint():
    latency = 0.4
    m = mission.fly_mission("1", CHECKPOINTS, vehicle="generic", seed=0, latency=latency)
    r = m.report
    assert r["visited_in_order"] and r["outcome"] == "completed" and r["crashes"] == 0
    assert r["checkpoints_visited"] == r["legs_planned"] == 3 and r["latency_s"] == latency
    assert r["zone_intrusions"] == 0
    still = mission.fly_mission("1", CHECKPOINTS, vehicle="generic", seed=0)
    scale = m.vehicle.scale
    assert m.legs[0].latency_s is None and m.legs[0].summary(m.labels)["latency_s"] is None
    points = mission.parse_checkpoints(CHECKPOINTS)
    for k, leg in enumerate(m.legs[1:], start=1):
        previous = m.legs[k - 1]
        # The previous leg flew on for the latency after its capture (to the callback's
        # 10 ms), then stopped: its flight is that much longer than without latency.
        assert leg.latency_s == pytest.approx(latency, abs=1.5 / mission.CAPTURE_RATE_HZ)
        captured_at = previous.report["flight_time_s"] - leg.latency_s
        h = previous.history
        at = np.argmin(np.abs(h["t"] - h["t"][0] - captured_at))
        assert np.linalg.norm(h["position"][at] / scale - points[k - 1]) <= 3.0 + 0.2
        # Planned from where the vehicle would be, and it was there when the leg began.
        np.testing.assert_allclose(leg.start, leg.history["position"][0] / scale, atol=0.5)
        assert np.linalg.norm(leg.start - still.legs[k].start) > 0.5  # not the capture point
        assert leg.summary(m.labels)["initial_speed_m_s"] > 1.0  # flies on, from its speed
    assert r["total_flight_time_s"] > still.report["total_flight_time_s"] - 1.0
    # Reproducible: with a given latency the mission depends on the seed alone.
    again = mission.fly_mission("1", CHECKPOINTS, vehicle="generic", seed=0, latency=latency)
    np.testing.assert_array_equal(again.history["position"], m.history["position"])


@needs_sim
def test_a_measured_latency_is_the_planning_time():
    m = mission.fly_mission("1", "30,70,10; 75,85,10", vehicle="generic", seed=0,
                            latency="measured")
    assert m.report["visited_in_order"] and m.report["latency_s"] == "measured"
    leg = m.legs[1]
    assert leg.latency_s == pytest.approx(leg.planning_ms / 1e3,
                                          abs=1.5 / mission.CAPTURE_RATE_HZ)


@pytest.mark.parametrize("latency", ["-0.1", "nan", "soon", "inf"])
def test_cli_bad_latency_exit_2(latency):
    r = run("mission", "--scenario", "1", "--checkpoints", "40,60,10;70,40,10",
            "--latency", latency)
    assert_one_line_error(r, "--latency", "latency must be seconds >= 0")


@pytest.mark.parametrize("args, fragment", [
    (("--capture-radius", "0"), "--capture-radius"),
    (("--loops", "0"), "--loops"),
    (("--vehicle", "nosuch"), "nosuch"),
    (("--plot", "mission.nope"), "image"),
    (("--turn-margin-deg", "50"), "turn_margin"),
])
def test_cli_bad_options_exit_2(args, fragment):
    r = run("mission", "--scenario", "1", "--checkpoints", "40,60,10;70,40,10", *args)
    assert_one_line_error(r, fragment)
