"""Trajectories (pyhhpso.trajectory, C++ Trajectory): the vehicle's limits hold on dense
samples of every built-in scenario's plan, positions stay on the planned curve, and the
duration is within 5 % of toppra's time-optimal one for the same path and limits."""

from __future__ import annotations

import importlib.util
import json
import math

import numpy as np
import pytest
from conftest import REPO

import pyhhpso
from pyhhpso.trajectory import speed_and_accelerations

VEHICLES = ("generic", "crazyflie")


@pytest.fixture(scope="module")
def plans():
    return {k: pyhhpso.plan(f"scenario{k}", seed=0) for k in range(1, 5)}


def tight_vehicle():
    """Fast but weak and slow to turn: the curvature and yaw-rate limits shape the profile."""
    return pyhhpso.VehicleProfile(v_max=20.0, a_max=1.5, yaw_rate_max=0.3, name="tight")


def toppra_reference():
    spec = importlib.util.spec_from_file_location(
        "trajectory_vs_toppra", REPO / "benchmarks" / "trajectory_vs_toppra.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.toppra_duration


def test_builtin_profiles():
    assert sorted(pyhhpso.VehicleProfile.builtin_names()) == ["crazyflie", "generic"]
    cf = pyhhpso.load_vehicle("crazyflie")
    assert (cf.v_max, cf.scale) == (1.0, 0.1)
    assert cf.a_max == pytest.approx(9.81 * math.tan(math.radians(20)), abs=0.01)
    for name in VEHICLES:
        doc = json.loads((REPO / "data" / "vehicles" / f"{name}.json").read_text())
        p = pyhhpso.load_vehicle(name)
        assert p.v_max == doc["limits"]["v_max"] and p.a_max == doc["limits"]["a_max"]
        assert set(doc["sources"]) >= {"v_max", "a_max", "yaw_rate_max_deg"}
        # The installed package ships the same file (data/vehicles is installed into it), and
        # it loads as a file.
        installed = pyhhpso.trajectory.VEHICLES_DIR / f"{name}.json"
        assert installed.read_bytes() == (REPO / "data" / "vehicles" / f"{name}.json").read_bytes()
        assert pyhhpso.load_vehicle(installed).v_max == p.v_max


def test_bad_vehicles_and_plans(tmp_path):
    with pytest.raises(ValueError, match="jumbo"):
        pyhhpso.load_vehicle("jumbo")
    bad = tmp_path / "v.json"
    bad.write_text('{"limits": {"v_max": 1, "a_max": -2, "yaw_rate_max": 1}}')
    with pytest.raises(ValueError, match=r"a_max must be in \(0, 10000\], got -2"):
        pyhhpso.load_vehicle(bad)
    with pytest.raises(ValueError, match="control_points"):
        pyhhpso.make_trajectory(np.zeros((3, 3)))
    with pytest.raises(ValueError, match="finite"):
        pyhhpso.make_trajectory(np.full((5, 3), np.nan))
    with pytest.raises(ValueError, match="scale"):
        pyhhpso.make_trajectory(np.eye(4, 3) * 10 + np.arange(4)[:, None], scale=-1)


@pytest.mark.parametrize("vehicle", VEHICLES + ("tight",))
def test_limits_hold_on_every_builtin_plan(plans, vehicle):
    profile = tight_vehicle() if vehicle == "tight" else pyhhpso.load_vehicle(vehicle)
    for k, result in plans.items():
        tr = pyhhpso.make_trajectory(result, profile)
        s = tr.sample(np.linspace(0.0, tr.duration, 20001))
        parts = speed_and_accelerations(s)
        assert parts["speed"].max() <= profile.v_max * (1 + 1e-9), k
        assert np.abs(parts["tangential"]).max() <= profile.a_max * (1 + 1e-9), k
        assert parts["normal"].max() <= profile.a_max * (1 + 1e-3), k
        assert np.abs(s["yaw_rate"]).max() <= profile.yaw_rate_max * (1 + 1e-3), k
        # From rest to rest, at the plan's (scaled) start and goal.
        assert parts["speed"][0] == 0.0 and parts["speed"][-1] < 1e-9
        np.testing.assert_allclose(s["position"][0], result.control_points[0] * tr.scale, atol=1e-12)
        np.testing.assert_allclose(s["position"][-1], result.control_points[-1] * tr.scale, atol=1e-9)
        # Some limit is active most of the way: a time-optimal profile never dawdles.
        active = ((parts["speed"] > 0.999 * profile.v_max) |
                  (parts["normal"] > 0.999 * profile.a_max) |
                  (np.abs(parts["tangential"]) > 0.999 * profile.a_max) |
                  (np.abs(s["yaw_rate"]) > 0.999 * profile.yaw_rate_max))
        assert active.mean() > 0.9, (k, active.mean())


def test_positions_stay_on_the_planned_curve(plans):
    for k, result in plans.items():
        tr = pyhhpso.make_trajectory(result, "crazyflie")
        control = np.asarray(result.control_points) * tr.scale
        spline = pyhhpso.BSpline(len(control), len(result.waypoints))
        times = np.linspace(0.0, tr.duration, 501)
        u = np.array([tr.parameter(t) for t in times])
        assert np.all(np.diff(u) >= 0) and u[0] == 0.0 and u[-1] == pytest.approx(1.0)
        on_curve = spline.derivatives(control, u, 0)
        np.testing.assert_allclose(tr.sample(times)["position"], on_curve, atol=1e-12)
        # Every planned waypoint is passed: the curve is the planner's B-spline.
        np.testing.assert_allclose(spline.evaluate(control), np.asarray(result.waypoints) * tr.scale,
                                   atol=1e-9)
        dense = tr.sample(np.linspace(0.0, tr.duration, 40001))["position"]
        for w in np.asarray(result.waypoints) * tr.scale:
            assert np.linalg.norm(dense - w, axis=1).min() < 1e-3, k


def test_velocity_is_the_derivative_of_position(plans):
    tr = pyhhpso.make_trajectory(plans[4], "generic")
    t = np.linspace(1.0, tr.duration - 1.0, 200)
    h = 1e-6
    a, b, s = tr.sample(t - h), tr.sample(t + h), tr.sample(t)
    np.testing.assert_allclose((b["position"] - a["position"]) / (2 * h), s["velocity"], atol=1e-4)


def test_sampling_at_a_rate(plans):
    tr = pyhhpso.make_trajectory(plans[1], "generic")
    s = tr.sample_at_rate(20.0)
    assert s["t"][0] == 0.0 and s["t"][-1] == tr.duration
    assert np.allclose(np.diff(s["t"][:-1]), 0.05)
    assert s["position"].shape == (len(s["t"]), 3) and s["yaw"].shape == (len(s["t"]),)
    with pytest.raises(ValueError, match="rate"):
        tr.sample_at_rate(0.0)


@pytest.mark.parametrize("vehicle", VEHICLES + ("tight",))
def test_duration_within_5_percent_of_toppra(plans, vehicle):
    toppra_duration = toppra_reference()
    profile = tight_vehicle() if vehicle == "tight" else pyhhpso.load_vehicle(vehicle)
    for k, result in plans.items():
        tr = pyhhpso.make_trajectory(result, profile)
        reference = toppra_duration(result.control_points, profile)
        print(f"{vehicle} scenario {k}: hhpso {tr.duration:.4f} s, toppra {reference:.4f} s")
        assert abs(tr.duration / reference - 1.0) <= 0.05, (k, tr.duration, reference)
