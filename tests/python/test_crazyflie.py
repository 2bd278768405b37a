"""Crazyflie export (pyhhpso.io.crazyflie): piecewise 7th-degree polynomials in the Crazyflie
tools' CSV layout reproduce the trajectory within 1 mm at the exported scale, in at most 31
pieces, continuous in position, velocity and acceleration at the joints."""

from __future__ import annotations

import numpy as np
import pytest

import pyhhpso
from pyhhpso.io import crazyflie

from clitools import run


@pytest.fixture(scope="module")
def fits():
    out = {}
    for k in range(1, 5):
        result = pyhhpso.plan(f"scenario{k}", seed=0)
        tr = pyhhpso.make_trajectory(result, "crazyflie")
        out[k] = (result, tr, crazyflie.fit_polynomials(tr))
    return out


def test_polynomials_reproduce_the_trajectory_within_1_mm(fits):
    rng = np.random.default_rng(1)
    for k, (_, tr, poly) in fits.items():
        assert 1 <= poly.pieces <= crazyflie.MAX_PIECES
        assert poly.duration == pytest.approx(tr.duration, abs=1e-9)
        t = np.sort(rng.uniform(0.0, tr.duration, 20000))
        error = np.linalg.norm(poly.evaluate(t)[:, :3] - tr.sample(t)["position"], axis=1)
        assert error.max() < 1e-3, (k, error.max())
        # Yaw follows the heading too (unwrapped), within a small angle.
        yaw_error = np.abs(np.angle(np.exp(1j * (poly.evaluate(t)[:, 3] - tr.sample(t)["yaw"]))))
        assert yaw_error.max() < 0.01, (k, yaw_error.max())


def test_joints_are_continuous_and_the_ends_at_rest(fits):
    for k, (_, tr, poly) in fits.items():
        starts = np.concatenate([[0.0], np.cumsum(poly.durations)])
        for i in range(poly.pieces - 1):
            left = Poly1(poly, i)
            right = Poly1(poly, i + 1)
            for d in range(3):  # position, velocity, acceleration
                a, b = left(poly.durations[i], d), right(0.0, d)
                assert np.allclose(a, b, rtol=1e-7, atol=1e-7), (k, i, d, a, b)
        begin, end = poly.evaluate([0.0]), poly.evaluate([starts[-1]])
        np.testing.assert_allclose(begin[0, :3], tr.sample([0.0])["position"][0], atol=1e-9)
        np.testing.assert_allclose(end[0, :3], tr.sample([tr.duration])["position"][0], atol=1e-9)
        np.testing.assert_allclose(poly.evaluate([0.0], 1)[0], 0.0, atol=1e-9)
        np.testing.assert_allclose(poly.evaluate([starts[-1]], 1)[0], 0.0, atol=1e-9)


class Poly1:
    """Piece i of the polynomials, evaluated in its own time (independent of evaluate())."""

    def __init__(self, poly, i):
        self.c = poly.coefficients[i]

    def __call__(self, tau, d):
        return np.array([np.polyval(np.polyder(axis[::-1], d), tau) if d else
                         np.polyval(axis[::-1], tau) for axis in self.c])


def test_csv_layout(tmp_path, fits):
    _, _, poly = fits[4]
    path = tmp_path / "cf.csv"
    crazyflie.write_csv(path, poly)
    lines = path.read_text().splitlines()
    assert lines[0] == ("Duration," + ",".join(f"{a}^{j}" for a in ("x", "y", "z", "yaw")
                                               for j in range(8)))
    assert len(lines) == 1 + poly.pieces
    assert all(len(line.split(",")) == 33 for line in lines[1:])
    back = crazyflie.read_csv(path)
    np.testing.assert_array_equal(back.durations, poly.durations)
    np.testing.assert_array_equal(back.coefficients, poly.coefficients)


def test_cli_export_crazyflie_with_scale(tmp_path, fits):
    result, tr, _ = fits[2]
    plan = tmp_path / "plan.json"
    plan.write_text(result.to_json())
    out = tmp_path / "cf.csv"
    r = run("export", plan, "--format", "crazyflie", "-o", out, "--scale", "0.05")
    assert r.code == 0, r.err
    assert "pieces" in r.out
    poly = crazyflie.read_csv(out)
    half = pyhhpso.make_trajectory(result, "crazyflie", scale=0.05)
    assert poly.pieces <= 31 and poly.duration == pytest.approx(half.duration)
    t = np.linspace(0.0, half.duration, 5001)
    assert np.linalg.norm(poly.evaluate(t)[:, :3] - half.sample(t)["position"], axis=1).max() < 1e-3
    np.testing.assert_allclose(poly.evaluate([0.0])[0, :3], np.asarray(result.control_points[0]) * 0.05)


def test_read_csv_rejects_other_files(tmp_path):
    bad = tmp_path / "x.csv"
    bad.write_text("t,x,y\n0,1,2\n")
    with pytest.raises(ValueError, match="not a Crazyflie polynomial CSV"):
        crazyflie.read_csv(bad)
