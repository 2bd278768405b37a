"""pyhhpso.flight.sim and ``hhpso simulate`` / ``hhpso fly``: real ODE flights of real plans."""

from __future__ import annotations

import json

import numpy as np
import pytest
from clitools import assert_one_line_error, run

import pyhhpso
from pyhhpso.flight import sim

pytestmark = pytest.mark.skipif(not sim.HAVE_SIM, reason="pyhhpso built without hhpso::sim (ODE)")


@pytest.fixture(scope="module")
def plan_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("sim") / "plan.json"
    assert run("plan", "--scenario", "1", "--seed", "0", "-o", path).code == 0
    return path


def test_straight_line_history_and_targets():
    control = np.linspace([10.0, 50.0, 20.0], [90.0, 50.0, 20.0], 6)
    world = pyhhpso.Scenario()
    for name, rms, worst in (("generic", 0.3, 1.0), ("crazyflie", 0.03, 0.1)):
        flight = sim.simulate(control, world, name, history_rate=50.0)
        r, h = flight.report, flight.history
        assert r["outcome"] == "completed" and r["reached_goal"]
        assert 0 < r["rms_tracking_error_m"] <= rms and r["max_tracking_error_m"] <= worst
        n = len(h["t"])
        assert h["position"].shape == (n, 3) and h["quaternion"].shape == (n, 4)
        assert h["motor_speeds"].shape == (n, 4) and h["body_rates"].shape == (n, 3)
        np.testing.assert_allclose(np.diff(h["t"][:-1]), 0.02, atol=1.5e-3)
        np.testing.assert_allclose(np.linalg.norm(h["quaternion"], axis=1), 1.0, atol=1e-9)
        scale = flight.trajectory.scale
        # The Crazyflie's Mellinger controller is 1.4 cm off 1 s after the end: its firmware
        # integral, wound up by the lag behind the accelerating reference, unwinds slowly.
        np.testing.assert_allclose(h["position"][-1], np.array([90, 50, 20]) * scale,
                                   atol=(0.05 if name == "generic" else 0.2) * scale)


def test_simulator_keeps_the_vehicle_between_flights():
    world = pyhhpso.Scenario()
    vehicle = pyhhpso.load_vehicle("generic")
    out = pyhhpso.make_trajectory(np.linspace([10.0, 50.0, 20.0], [90.0, 50.0, 20.0], 6),
                                  vehicle)
    simulator = pyhhpso._core.Simulator(world, vehicle, 1.0)
    with pytest.raises(ValueError, match="fly_on"):
        simulator.fly_on(out)
    seen = []

    def stop_after_two_seconds(t, state):
        seen.append((t, state["position"].copy()))
        return t >= 2.0

    report = simulator.fly(out, stop_after_two_seconds, callback_rate=10.0)
    assert report.stopped and report.outcome == pyhhpso._core.Outcome.Completed
    assert report.flight_time == pytest.approx(2.0, abs=2e-3)
    assert report.to_dict()["flight_time_s"] == report.flight_time  # the JSON form
    times = np.array([t for t, _ in seen])
    np.testing.assert_allclose(np.diff(times), 0.1, atol=1.5e-3)  # the callback's rate
    here = simulator.state()
    assert here["velocity"][0] > 0.5 and here["quaternion"].shape == (4,)
    back = pyhhpso.make_trajectory(np.linspace(here["position"], [here["position"][0], 80, 20], 6),
                                   vehicle)
    report = simulator.fly_on(back)
    assert report.outcome == pyhhpso._core.Outcome.Completed and report.reached_goal
    assert not report.stopped
    np.testing.assert_allclose(report.history.position[0], here["position"], atol=1e-12)

    def fail(t, state):
        raise RuntimeError("from the callback")

    here = simulator.state()["position"]
    home = pyhhpso.make_trajectory(np.linspace(here, [10, 50, 20], 6), vehicle)
    with pytest.raises(RuntimeError, match="from the callback"):
        simulator.fly_on(home, fail)


def test_flying_through_a_zone_enters_it():
    world = pyhhpso.Scenario.from_json(json.dumps({
        "start": [10, 50, 20], "goal": [90, 50, 20],
        "no_fly_zones": [{"shape": "cylinder", "center": [50, 50], "radius": 6}]}))
    control = np.linspace([10.0, 50.0, 20.0], [90.0, 50.0, 20.0], 6)
    r = sim.simulate(control, world, "generic").report
    assert r["outcome"] == "entered_zone" and r["event"] == "no-fly zone 0"
    assert 40 < r["event_position_m"][0] < 44.5 and not r["reached_goal"]


def test_simulate_cli_writes_csv_plot_and_json(tmp_path, plan_file):
    csv, png = tmp_path / "flight.csv", tmp_path / "flight.png"
    r = run("simulate", plan_file, "--rate", "20", "-o", csv, "--plot", png, "--json")
    assert r.code == 0, r.err
    report = json.loads(r.out)
    assert report["outcome"] == "completed" and report["reached_goal"]
    assert report["zone_intrusions"] == 0 and report["rms_tracking_error_m"] < 0.3
    data = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert data.shape[1] == 25 and png.stat().st_size > 10000
    np.testing.assert_array_equal(data[:, 22:], 0.0)  # no wind, no gusts
    assert csv.read_text().splitlines()[0].startswith("t,x,y,z,vx,vy,vz,qw")


def test_fly_cli_plans_then_flies():
    r = run("fly", "--scenario", "1", "--seed", "0", "--vehicle", "crazyflie", "--json")
    assert r.code == 0, r.err
    report = json.loads(r.out)
    assert report["scenario"] == "scenario1" and report["seed"] == 0
    assert report["vehicle"] == "crazyflie" and report["scale"] == 0.1
    assert report["outcome"] == "completed"
    # Planned for the Crazyflie's collision radius (0.07 m at 1:10), certified by FCL, and
    # flown with its firmware's Mellinger controller.
    assert report["collision_radius_m"] == pytest.approx(0.7)
    assert report["plan_certified"] is True
    assert report["controller"] == "mellinger"
    human = run("fly", "--scenario", "1", "--iterations", "5")
    assert human.code == 0 and "tracking error" in human.out and "exposure" in human.out
    assert "collision radius 0.27 m" in human.out
    off = run("fly", "--scenario", "1", "--iterations", "5", "--collision-radius", "0", "--json")
    assert off.code == 0 and json.loads(off.out)["collision_radius_m"] == 0.0


@pytest.mark.parametrize("args, needle", [
    (("--vehicle", "zeppelin"), "zeppelin"),
    (("--step", "0"), "--step"),
    (("--step", "-0.001"), "--step"),
    (("--wind", "1,2"), "wind"),
    (("--wind", "a,b,c"), "wind"),
    (("--rate", "0"), "--rate"),
    (("--gusts", "-1"), "--gusts"),
    (("--gusts", "nan"), "--gusts"),
    (("--gust-time", "0"), "--gust-time"),
    (("--controller", "pid"), "--controller"),
    (("--seed", "-1"), "--seed"),
])
def test_bad_options_are_one_line_errors(plan_file, args, needle):
    r = run("simulate", plan_file, *args)
    assert_one_line_error(r, needle)


def test_wind_parsing():
    assert sim.parse_wind("1, -2.5,0") == (1.0, -2.5, 0.0)
    with pytest.raises(ValueError, match="wind"):
        sim.parse_wind("1,2,nan")


@pytest.mark.parametrize("args, needle", [
    (("--collision-radius", "wide"), "--collision-radius"),
    (("--collision-radius", "-1"), "--collision-radius"),
    (("--gusts", "-0.5"), "--gusts"),
    (("--controller", "lqr"), "--controller"),
])
def test_fly_bad_options_are_one_line_errors(args, needle):
    assert_one_line_error(run("fly", "--scenario", "1", "--iterations", "2", *args), needle)


def test_unknown_controller_type_in_a_profile_is_a_one_line_error(tmp_path, plan_file):
    profile = json.loads(pyhhpso.load_vehicle("generic").to_json())
    profile["controller"]["type"] = "pid"
    path = tmp_path / "pid.json"
    path.write_text(json.dumps(profile))
    assert_one_line_error(run("simulate", plan_file, "--vehicle", path), "controller.type")
    with pytest.raises(ValueError, match="controller.type must be se3 or mellinger"):
        pyhhpso.load_vehicle(path)


def test_gusts_are_reproducible_for_a_seed_and_differ_for_another():
    control = np.linspace([10.0, 50.0, 20.0], [60.0, 50.0, 20.0], 6)
    world = pyhhpso.Scenario()
    fly = lambda seed, gusts=1.5: sim.simulate(control, world, "generic", gusts=gusts,  # noqa: E731
                                               seed=seed, history_rate=50.0)
    a, b, c, calm = fly(3), fly(3), fly(4), fly(3, 0.0)
    assert a.report["outcome"] == c.report["outcome"] == "completed"
    for key in ("position", "velocity", "quaternion", "motor_speeds", "wind"):
        np.testing.assert_array_equal(a.history[key], b.history[key])  # bit for bit
    assert a.report == b.report
    assert np.abs(a.history["wind"] - c.history["wind"]).max() > 0.1
    assert np.abs(a.history["position"] - c.history["position"]).max() > 1e-3
    np.testing.assert_array_equal(calm.history["wind"], 0.0)
    assert a.report["gust_intensity_m_s"] == 1.5 and a.report["seed"] == 3
    with pytest.raises(ValueError, match="gust_intensity"):
        fly(0, -1.0)


def test_controller_choice_and_mellinger_tracking():
    control = np.linspace([10.0, 50.0, 20.0], [90.0, 50.0, 20.0], 6)
    world = pyhhpso.Scenario()
    default = sim.simulate(control, world, "crazyflie")
    se3 = sim.simulate(control, world, "crazyflie", controller="se3")
    assert default.report["controller"] == "mellinger" and se3.report["controller"] == "se3"
    for flight in (default, se3):
        r = flight.report
        assert r["outcome"] == "completed" and r["reached_goal"]
        assert r["rms_tracking_error_m"] <= 0.03 and r["max_tracking_error_m"] <= 0.1
    assert default.report["rms_tracking_error_m"] != se3.report["rms_tracking_error_m"]
    with pytest.raises(ValueError, match="controller"):
        sim.simulate(control, world, "crazyflie", controller="pid")


def test_exposure_of_the_flown_path_beside_the_plan():
    world = pyhhpso.load_scenario("4")
    # Planned as `hhpso fly` plans: for the vehicle's collision radius (a point's plan may
    # graze a zone, which the vehicle's body then touches).
    world.limits.collision_radius = sim.nfz_margin("generic")
    result = pyhhpso.plan(world, seed=2)
    flight = sim.simulate(result, world, "generic", history_rate=50.0)
    r = flight.report
    # The plan's own f3/f4, from its waypoints, exactly.
    ev = pyhhpso.evaluate(world, result.waypoints)
    assert r["plan_f3_radar"] == ev.f3_radar and r["plan_f4_missile"] == ev.f4_missile
    assert r["exposure_points"] == len(result.waypoints)
    # The flown path at the times the reference passes the waypoints is the plan's path up
    # to the tracking error, and is what the flown exposure is computed from.
    times = sim.waypoint_times(flight.trajectory, len(result.waypoints))
    assert times[0] == 0.0 and times[-1] == pytest.approx(flight.trajectory.duration)
    planned = np.asarray(flight.trajectory.sample(times)["position"])
    np.testing.assert_allclose(planned, result.waypoints, atol=0.02)
    h = flight.history
    flown = np.column_stack([np.interp(times, h["t"], h["position"][:, k]) for k in range(3)])
    assert np.abs(flown - planned).max() <= r["max_tracking_error_m"] + 0.01
    flown_ev = pyhhpso.evaluate(world, flown)
    assert r["flown_f3_radar"] == flown_ev.f3_radar
    assert r["flown_f4_missile"] == flown_ev.f4_missile
    # And it shows on the command line.
    out = run("fly", "--scenario", "4", "--seed", "2", "--json")
    assert out.code in (0, 1)
    report = json.loads(out.out)
    for key in ("plan_f3_radar", "plan_f4_missile", "flown_f3_radar", "flown_f4_missile"):
        assert key in report


def test_nfz_margin_is_the_collision_radius_in_scenario_metres():
    assert sim.nfz_margin("generic") == pytest.approx(0.27)
    assert sim.nfz_margin("crazyflie") == pytest.approx(0.7)
    m = sim.flight_margins(0.7)
    assert m["nfz"] == 0.7 and m["altitude"] == pyhhpso.planner_options().margins.altitude


# --- A flight's outcome tells the truth: every zone shape, under the terrain, off the map.

def _world(tmp_path, name: str, **fields) -> str:
    doc = {"map": {"x_min": 0, "x_max": 100, "y_min": 0, "y_max": 100, "z_max": 100},
           "start": [5, 5, 10], "goal": [95, 95, 10]}
    doc.update(fields)
    path = tmp_path / f"{name}.json"
    path.write_text(json.dumps(doc))
    return str(path)


@pytest.mark.parametrize("shape", ["box", "cylinder", "polygon"])
def test_a_plan_through_a_zone_of_any_shape_ends_in_it(tmp_path, plan_file, shape):
    waypoints = json.loads(plan_file.read_text())["waypoints"]
    x, y = waypoints[len(waypoints) // 2][:2]  # a zone about the plan's middle
    zone = {"box": {"shape": "box", "center": [x, y], "size": [8, 8], "yaw_deg": 30},
            "cylinder": {"shape": "cylinder", "center": [x, y], "radius": 4},
            "polygon": {"shape": "polygon", "vertices": [[x - 4, y - 4], [x + 4, y - 3],
                                                         [x + 3, y + 4], [x - 3, y + 3]]}}[shape]
    world = _world(tmp_path, "zone", no_fly_zones=[zone])
    r = run("simulate", plan_file, "--scenario", world, "--json")
    assert r.code == 1, (r.out, r.err)
    report = json.loads(r.out)
    assert report["outcome"] == "entered_zone" and report["event"] == "no-fly zone 0"
    assert not report["reached_goal"]


@pytest.mark.parametrize("fields, outcome", [
    # the plan's start inside a polygon prism, away from its walls
    ({"no_fly_zones": [{"shape": "polygon",
                        "vertices": [[-1, -1], [60, -1], [60, 101], [-1, 101]]}],
      "start": [95, 5, 10], "goal": [95, 95, 10]}, "entered_zone"),
    # the plan 30 m under a plateau, and its start half in the ground
    ({"terrain": {"type": "grid", "x0": 0, "y0": 0, "spacing": 50,
                  "heights": [[40, 40, 40], [40, 40, 40], [40, 40, 40]]},
      "start": [5, 5, 50], "goal": [95, 95, 50]}, "crashed"),
    ({"terrain": {"type": "grid", "x0": 0, "y0": 0, "spacing": 50,
                  "heights": [[9.8, 9.8, 9.8], [9.8, 9.8, 9.8], [9.8, 9.8, 9.8]]},
      "start": [5, 5, 20], "goal": [95, 95, 20]}, "crashed"),
    # the plan 5 km off the map
    ({"map": {"x_min": 5000, "x_max": 5100, "y_min": 0, "y_max": 100, "z_max": 100},
      "start": [5005, 5, 10], "goal": [5095, 95, 10]}, "left_map")])
def test_a_plan_that_starts_where_no_flight_may_is_refused(tmp_path, plan_file, fields,
                                                          outcome):
    world = _world(tmp_path, "bad", **fields)
    csv = tmp_path / "flight.csv"
    assert_one_line_error(run("simulate", plan_file, "--scenario", world, "-o", csv),
                          "the flight cannot start", outcome)
    assert not csv.exists()
    with pytest.raises(ValueError, match=outcome):
        sim.simulate(plan_file, world, "generic")


def test_the_flight_report_is_typed_and_its_json_form_is_the_cores(plan_file):
    flight = sim.simulate(plan_file, None, "generic", history_rate=50.0)
    flown = flight.flown
    assert isinstance(flown, pyhhpso._core.FlightReport)
    assert flown.outcome == pyhhpso._core.Outcome.Completed and flight.completed
    # The JSON form: the core's keys (one list, FlightReport::visit_fields) as to_json and
    # to_dict write them, then the options the report states, the exposure and the deviation
    # from the planned path.
    form = flown.to_dict()
    assert json.loads(flown.to_json()) == form
    assert form["outcome"] == flown.outcome.key == "completed"
    assert form["flight_time_s"] == flown.flight_time and form["event"] is None
    assert list(flight.report) == (list(form) + ["wind_m_s", "gust_time_constant_s", "seed",
                                                 "profile", "reference"]
                                   + list(flight.exposure.to_dict())
                                   + ["plan_deviation_max_m", "plan_deviation_rms_m"])
    assert flight.report["reference"] == "trajectory" and flight.polynomials is None
    # The history: typed numpy arrays, and the dict of them.
    h = flown.history
    assert isinstance(h.position, np.ndarray) and h.position.shape == (len(h.t), 3)
    assert list(flight.history) == ["t", "position", "velocity", "quaternion", "body_rates",
                                    "motor_speeds", "reference", "tracking_error", "wind"]
    np.testing.assert_array_equal(flight.history["quaternion"], h.quaternion)
    # The exposure is the core's, at the plan's waypoints.
    e = flight.exposure
    assert isinstance(e, pyhhpso._core.FlightExposure)
    waypoints = pyhhpso.read_plan(plan_file).waypoints
    assert e.exposure_points == len(waypoints)
    assert e.plan_f3_radar == pyhhpso.evaluate("1", waypoints).f3_radar


def test_a_plan_file_is_read_once(plan_file, monkeypatch):
    import pyhhpso.io.files as files

    reads = []
    real = files.read_text_file

    def counting(path, *args, **kwargs):
        reads.append(str(path))
        return real(path, *args, **kwargs)

    monkeypatch.setattr(files, "read_text_file", counting)
    sim.simulate(plan_file, None, "generic", history_rate=20.0)
    assert reads.count(str(plan_file)) == 1


@pytest.mark.parametrize("options, needle", [
    ({"step": 0.0}, "step must be > 0"),
    ({"step": 1.0}, "step must be in"),
    ({"history_rate": 0.0}, "history_rate must be > 0"),
    ({"wind": (1.0, float("nan"), 0.0)}, "wind[1] must be finite"),
    ({"gust_intensity": -1.0}, "gust_intensity must be >= 0"),
    ({"gust_time_constant": 0.0}, "gust_time_constant must be"),
    ({"controller": "pid"}, "controller must be se3 or mellinger"),
    ({"gust_seed": -1}, "gust_seed must be an integer"),
])
def test_flight_options_are_checked_by_the_core_alone(options, needle):
    with pytest.raises(ValueError) as caught:
        pyhhpso._core.check_sim_options(**options)
    assert needle in str(caught.value)
    pyhhpso._core.check_sim_options()  # the defaults pass
    # The Python API passes them on: the same message.
    control = np.linspace([10.0, 50.0, 20.0], [90.0, 50.0, 20.0], 6)
    python = {"step": "step", "history_rate": "history_rate", "wind": "wind",
              "gust_intensity": "gusts", "gust_time_constant": "gust_time",
              "controller": "controller", "gust_seed": "seed"}
    with pytest.raises(ValueError) as again:
        sim.simulate(control, pyhhpso.Scenario(), "generic",
                     **{python[k]: v for k, v in options.items()})
    assert str(again.value) == str(caught.value)
