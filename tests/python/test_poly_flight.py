"""``hhpso simulate --poly`` and ``simulate(..., polynomials=...)``: the exported Crazyflie
file flown through the same simulator in the plan's world, against the trajectory it was
fitted to; bad files are one-line errors naming the file, line and column."""

from __future__ import annotations

import json

import numpy as np
import pytest
from clitools import assert_one_line_error, run

import pyhhpso
from pyhhpso.flight import sim
from pyhhpso.io import crazyflie

pytestmark = pytest.mark.skipif(not sim.HAVE_SIM, reason="pyhhpso built without hhpso::sim (ODE)")


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    """A plan, its Crazyflie file (the export's defaults: the crazyflie profile, smooth) and
    the export's report."""
    folder = tmp_path_factory.mktemp("poly")
    plan, csv = folder / "plan.json", folder / "plan.csv"
    assert run("plan", "--scenario", "1", "--seed", "0", "-o", plan).code == 0
    r = run("export", plan, "--format", "crazyflie", "-o", csv, "--json")
    assert r.code == 0, r.err
    return plan, csv, json.loads(r.out)


def test_the_file_flies_as_the_trajectory_it_was_fitted_to(exported):
    plan, csv, export = exported
    vehicle = pyhhpso.load_vehicle("crazyflie")
    limited = crazyflie.fit_within_limits(pyhhpso.make_trajectory(
        pyhhpso.read_plan(plan), vehicle, profile="smooth"))
    # The file is these pieces (to the CSV's digits), fitted to `fitted` (re-timed to hold
    # the limits, not slowed): the same clock.
    assert export["time_stretch"] == 1.0 and limited.stretch == 1.0
    assert export["retime_rounds"] == limited.rounds
    from_file = crazyflie.read_csv(csv)
    np.testing.assert_allclose(from_file.durations, limited.polynomials.durations, rtol=1e-12)
    fitted = limited.fitted
    assert fitted.duration == pytest.approx(from_file.duration, abs=1e-9)
    poly = sim.simulate(plan, None, vehicle, polynomials=csv)
    simulator = pyhhpso._core.Simulator(poly.scenario, vehicle, vehicle.scale)
    timed = simulator.fly(fitted)
    assert poly.completed and timed.outcome == pyhhpso._core.Outcome.Completed
    r, t = poly.report, timed.to_dict()
    assert r["reference"] == "polynomials" and r["polynomial_pieces"] == export["pieces"]
    # The references differ by the fit's error in position, and the flights by what the fit
    # leaves in the derivatives the controller feeds forward (a fraction of a mm/s, some
    # hundredths of m/s^2): far below the tracking error of either.
    fit = export["max_error_m"]
    assert 0 < fit < 1e-4
    h, g = poly.flown.history, timed.history
    np.testing.assert_array_equal(h.t, g.t)
    reference_gap = np.linalg.norm(h.reference - g.reference, axis=1)
    assert reference_gap.max() <= fit * (1 + 1e-3)
    flight_gap = np.linalg.norm(h.position - g.position, axis=1)
    within = 0.01 * t["max_tracking_error_m"]
    assert 0 < flight_gap.max() <= within  # two flights, not one twice
    for key in ("rms_tracking_error_m", "max_tracking_error_m", "final_distance_m"):
        assert r[key] == pytest.approx(t[key], abs=within), key
    # Its deviation from the plan is the trajectory flight's, within as much.
    deviation = pyhhpso._core.path_deviation(timed.history, poly.trajectory)
    assert r["plan_deviation_max_m"] == pytest.approx(deviation.max, abs=within)
    assert r["plan_deviation_rms_m"] == pytest.approx(deviation.rms, abs=within)


def test_simulate_poly_cli_reports_the_deviation_from_the_plan(exported):
    plan, csv, _ = exported
    r = run("simulate", plan, "--vehicle", "crazyflie", "--poly", csv, "--json")
    assert r.code == 0, r.err
    report = json.loads(r.out)
    assert report["reference"] == "polynomials" and report["outcome"] == "completed"
    assert 0 < report["plan_deviation_rms_m"] <= report["plan_deviation_max_m"] < 1.0
    text = run("simulate", plan, "--vehicle", "crazyflie", "--poly", csv)
    assert text.code == 0, text.err
    assert "polynomial pieces of" in text.out and "deviation from the planned path" in text.out


def test_a_file_of_another_plan_or_scale_is_refused(exported, tmp_path):
    plan, csv, _ = exported
    other = tmp_path / "other.json"
    assert run("plan", "--scenario", "4", "--seed", "0", "-o", other).code == 0  # another start
    assert_one_line_error(run("simulate", other, "--vehicle", "crazyflie", "--poly", csv), str(csv),
                          "not this plan's file")
    # The crazyflie's file flown by the generic vehicle (scale 1): not at this scale.
    assert_one_line_error(run("simulate", plan, "--poly", csv), str(csv), "scale 1")
    small = crazyflie.read_csv(csv)
    small.coefficients[:, :3] *= 0.5
    with pytest.raises(ValueError, match="not this plan's file"):
        sim.simulate(plan, None, "crazyflie", polynomials=small)


def _rows(csv) -> list[str]:
    return csv.read_text().splitlines()


def _bad(tmp_path, csv, edit) -> str:
    lines = _rows(csv)
    edit(lines)
    path = tmp_path / "bad.csv"
    path.write_text("\n".join(lines) + "\n")
    return path


def _set(line: int, column: int, value: str):
    def edit(lines):
        fields = lines[line - 1].split(",")
        fields[column] = value
        lines[line - 1] = ",".join(fields)
    return edit


@pytest.mark.parametrize("edit, fragments", [
    (_set(2, 0, "0"), ["line 2 (piece 0)", "Duration must be > 0", "got 0"]),
    (_set(3, 0, "-0.5"), ["line 3 (piece 1)", "Duration must be > 0", "got -0.5"]),
    (_set(2, 0, "inf"), ["line 2 (piece 0)", "Duration", "'inf'"]),
    (_set(3, 12, "nan"), ["line 3 (piece 1)", "y^3", "'nan'"]),
    (_set(2, 5, "1e999"), ["line 2 (piece 0)", "x^4", "not a finite number"]),
    (_set(2, 7, "abc"), ["line 2 (piece 0)", "x^6", "'abc'"]),
    (_set(3, 32, "1_0"), ["line 3 (piece 1)", "yaw^7", "'1_0'"]),
    (lambda lines: lines.__setitem__(2, lines[2].rsplit(",", 1)[0]),
     ["line 3 (piece 1)", "33 values expected", "got 32"]),
    (lambda lines: lines.__setitem__(0, "t,x,y"), ["line 1", "header"]),
    (lambda lines: lines.extend(lines[1:2] * 32), ["(piece 31)", "more than 31 pieces", "4096"]),
    (lambda lines: lines.__delitem__(slice(1, None)), ["no pieces"]),
])
def test_bad_files_are_one_line_errors_naming_file_line_and_column(exported, tmp_path, edit,
                                                                    fragments):
    plan, csv, _ = exported
    bad = _bad(tmp_path, csv, edit)
    assert_one_line_error(run("simulate", plan, "--vehicle", "crazyflie", "--poly", bad), str(bad),
                          *fragments)
    with pytest.raises(ValueError, match="bad.csv"):
        crazyflie.read_csv(bad)


def test_the_python_evaluation_is_the_cores(exported):
    _, csv, _ = exported
    poly = crazyflie.read_csv(csv)
    core = poly.core()
    assert isinstance(core, pyhhpso._core.PolynomialTrajectory) and core.pieces == poly.pieces
    t = np.linspace(0.0, poly.duration, 777)
    for order in range(4):
        np.testing.assert_array_equal(poly.evaluate(t, order), core.evaluate(t, order))
    # Against the polynomials written out from the CSV's coefficients.
    starts = np.concatenate([[0.0], np.cumsum(poly.durations)[:-1]])
    piece = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, poly.pieces - 1)
    tau = t - starts[piece]
    by_hand = np.stack([np.polynomial.polynomial.polyval(tau[i], poly.coefficients[piece[i]].T)
                        for i in range(len(t))])
    np.testing.assert_allclose(poly.evaluate(t), by_hand, rtol=1e-12, atol=1e-9)
    s = core.sample(t)
    np.testing.assert_allclose(s["velocity"], poly.evaluate(t, 1)[:, :3], rtol=0, atol=0)
