"""pyhhpso.sim and ``hhpso simulate`` / ``hhpso fly``: real ODE flights of real plans."""

from __future__ import annotations

import json

import numpy as np
import pytest

import pyhhpso
from pyhhpso import sim

from clitools import assert_one_line_error, run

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
        np.testing.assert_allclose(h["position"][-1], np.array([90, 50, 20]) * scale,
                                   atol=0.05 * scale)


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

    report, history = simulator.fly(out, stop_after_two_seconds, callback_rate=10.0)
    assert report["stopped"] and report["outcome"] == "completed"
    assert report["flight_time_s"] == pytest.approx(2.0, abs=2e-3)
    times = np.array([t for t, _ in seen])
    np.testing.assert_allclose(np.diff(times), 0.1, atol=1.5e-3)  # the callback's rate
    here = simulator.state()
    assert here["velocity"][0] > 0.5 and here["quaternion"].shape == (4,)
    back = pyhhpso.make_trajectory(np.linspace(here["position"], [here["position"][0], 80, 20], 6),
                                   vehicle)
    report, history = simulator.fly_on(back)
    assert report["outcome"] == "completed" and report["reached_goal"] and not report["stopped"]
    np.testing.assert_allclose(history["position"][0], here["position"], atol=1e-12)

    def fail(t, state):
        raise RuntimeError("from the callback")

    here = simulator.state()["position"]
    home = pyhhpso.make_trajectory(np.linspace(here, [10, 50, 20], 6), vehicle)
    with pytest.raises(RuntimeError, match="from the callback"):
        simulator.fly_on(home, fail)


def test_flying_through_a_zone_is_a_crash():
    world = pyhhpso.Scenario.from_json(json.dumps({
        "start": [10, 50, 20], "goal": [90, 50, 20],
        "no_fly_zones": [{"shape": "cylinder", "center": [50, 50], "radius": 6}]}))
    control = np.linspace([10.0, 50.0, 20.0], [90.0, 50.0, 20.0], 6)
    r = sim.simulate(control, world, "generic").report
    assert r["outcome"] == "crashed" and r["event"] == "no-fly zone 0"
    assert 40 < r["event_position_m"][0] < 44.5 and not r["reached_goal"]


def test_simulate_cli_writes_csv_plot_and_json(tmp_path, plan_file):
    csv, png = tmp_path / "flight.csv", tmp_path / "flight.png"
    r = run("simulate", plan_file, "--rate", "20", "-o", csv, "--plot", png, "--json")
    assert r.code == 0, r.err
    report = json.loads(r.out)
    assert report["outcome"] == "completed" and report["reached_goal"]
    assert report["zone_intrusions"] == 0 and report["rms_tracking_error_m"] < 0.3
    data = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert data.shape[1] == 22 and png.stat().st_size > 10000
    assert csv.read_text().splitlines()[0].startswith("t,x,y,z,vx,vy,vz,qw")


def test_fly_cli_plans_then_flies():
    r = run("fly", "--scenario", "1", "--seed", "0", "--vehicle", "crazyflie", "--json")
    assert r.code == 0, r.err
    report = json.loads(r.out)
    assert report["scenario"] == "scenario1" and report["seed"] == 0
    assert report["vehicle"] == "crazyflie" and report["scale"] == 0.1
    assert report["outcome"] == "completed"
    human = run("fly", "--scenario", "1", "--iterations", "5")
    assert human.code == 0 and "tracking error" in human.out


@pytest.mark.parametrize("args, needle", [
    (("--vehicle", "zeppelin"), "zeppelin"),
    (("--step", "0"), "--step"),
    (("--step", "-0.001"), "--step"),
    (("--wind", "1,2"), "wind"),
    (("--wind", "a,b,c"), "wind"),
    (("--rate", "0"), "--rate"),
])
def test_bad_options_are_one_line_errors(plan_file, args, needle):
    r = run("simulate", plan_file, *args)
    assert_one_line_error(r, needle)


def test_wind_parsing():
    assert sim.parse_wind("1, -2.5,0") == (1.0, -2.5, 0.0)
    with pytest.raises(ValueError, match="wind"):
        sim.parse_wind("1,2,nan")
