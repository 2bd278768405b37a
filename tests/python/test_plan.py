"""pyhhpso.plan, the Result type and ``hhpso plan``."""

from __future__ import annotations

import json
import re
import subprocess
import sys
import threading

import numpy as np
import pytest

import pyhhpso
from pyhhpso.bench.hard_worlds import generate_world

TOP_LEVEL_KEYS = {"algorithm", "seed", "scenario", "success", "strict_success", "certified",
                  "fitness", "constraint_value", "objectives", "constraints", "certification",
                  "waypoints",
                  "control_points", "evaluations", "time_s", "history"}


def hhpso_cli(*args, cwd):
    """Run the installed CLI; returns (exit code, stdout, stderr)."""
    p = subprocess.run([sys.executable, "-m", "pyhhpso", *map(str, args)], cwd=cwd,
                       capture_output=True, text=True, timeout=120)
    return p.returncode, p.stdout, p.stderr


@pytest.mark.parametrize("algorithm", pyhhpso.ALGORITHMS)
@pytest.mark.parametrize("k", [1, 2, 3, 4])
def test_every_algorithm_plans_every_builtin_scenario(scenarios, algorithm, k):
    s = scenarios[k]
    r = pyhhpso.plan(s, algorithm, seed=0)
    assert r.algorithm == algorithm and r.scenario == s.name and r.seed == 0
    assert r.waypoints.shape == (35, 3) and r.waypoints.dtype == np.float64
    # k + 2 points, or 2k + 1 where the refinement's finer resolution won.
    assert r.control_points.shape in ((4 + 2, 3), (2 * 4 + 1, 3))
    np.testing.assert_array_equal(r.waypoints[0], s.start)
    np.testing.assert_allclose(r.waypoints[-1], s.goal, atol=1e-9)
    np.testing.assert_array_equal(r.control_points[0], s.start)
    np.testing.assert_array_equal(r.control_points[-1], s.goal)
    assert r.iterations == 25 and len(r.history_fitness) == 25
    assert len(r.history_constraint_value) == 25
    assert np.isfinite(r.fitness)
    # The reported evaluation is the scenario's own breakdown of the waypoints.
    ev = pyhhpso.evaluate(s, r.waypoints)
    assert ev.constraint_value == r.constraint_value
    assert ev.strict_success == r.strict_success
    assert r.fitness == pytest.approx(ev.objective + 10 * ev.constraint_value, rel=1e-12)
    if algorithm == "hhpso":
        assert r.success and r.strict_success


def test_plan_accepts_names_and_files(scenarios):
    a = pyhhpso.plan("scenario3", seed=2)
    b = pyhhpso.plan(3, seed=2)
    c = pyhhpso.plan(str(pyhhpso.builtin_path(3)), seed=2)
    d = pyhhpso.plan(scenarios[3], seed=2)
    for other in (b, c, d):
        np.testing.assert_array_equal(a.waypoints, other.waypoints)


def test_waypoints_are_read_only_views(scenarios):
    r = pyhhpso.plan(scenarios[1], seed=1)
    with pytest.raises(ValueError):
        r.waypoints[0, 0] = 1.0


def test_same_seed_same_result_and_thread_counts_agree(scenarios):
    s = scenarios[4]
    a = pyhhpso.plan(s, seed=21)
    b = pyhhpso.plan(s, seed=21)
    np.testing.assert_array_equal(a.waypoints, b.waypoints)
    np.testing.assert_array_equal(a.history_fitness, b.history_fitness)
    assert not np.array_equal(a.waypoints, pyhhpso.plan(s, seed=22).waypoints)
    one = pyhhpso.plan(s, seed=5, restarts=4, threads=1)
    two = pyhhpso.plan(s, seed=5, restarts=4, threads=2)
    np.testing.assert_array_equal(one.waypoints, two.waypoints)
    assert one.fitness == two.fitness and one.restart == two.restart
    assert one.evaluations == two.evaluations


def test_plans_in_python_threads_match_sequential_ones(scenarios):
    # plan() releases the GIL; concurrent calls give the same plans as sequential ones.
    s = scenarios[2]
    expected = [pyhhpso.plan(s, seed=k).waypoints.copy() for k in range(4)]
    got = [None] * 4

    def work(k):
        got[k] = pyhhpso.plan(s, seed=k).waypoints.copy()

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for e, g in zip(expected, got):
        np.testing.assert_array_equal(e, g)


def test_result_json_round_trip(scenarios):
    r = pyhhpso.plan(scenarios[4], seed=8, iterations=10)
    d = r.to_dict()
    assert set(d) == TOP_LEVEL_KEYS
    assert set(d["objectives"]) >= {"f1_length", "f2_altitude", "f3_radar", "f4_missile",
                                    "f5_smoothness"}
    assert set(d["constraints"]) >= {"g1_climb", "g2_glide", "g3_turn", "g4_altitude",
                                     "h1_nfz"}
    assert d["history"]["fitness"] == list(r.history_fitness)
    back = pyhhpso.Result.from_json(r.to_json())
    np.testing.assert_array_equal(back.waypoints, r.waypoints)
    np.testing.assert_array_equal(back.control_points, r.control_points)
    assert back.fitness == r.fitness and back.evaluations == r.evaluations
    assert back.evaluation.to_dict() == r.evaluation.to_dict()
    with pytest.raises(ValueError, match="waypoints"):
        del d["waypoints"]
        pyhhpso.Result.from_json(json.dumps(d))


def test_options_reach_the_planner(scenarios):
    s = scenarios[1]
    r = pyhhpso.plan(s, particles=10, iterations=7, waypoints=20, control_points=6)
    assert r.waypoints.shape == (20, 3) and r.control_points.shape in ((8, 3), (13, 3))
    assert r.iterations == 7
    # heuristic-pso: no mutation, no injection: N evaluations an iteration.
    h = pyhhpso.plan(s, "heuristic-pso", particles=10, iterations=7, paper=True)
    assert h.evaluations == 10 + 7 * 10
    # The same run through a PlannerOptions object.
    o = pyhhpso.PlannerOptions.paper("heuristic-pso")
    o.particles, o.iterations = 10, 7
    np.testing.assert_array_equal(pyhhpso.plan(s, options=o).waypoints, h.waypoints)
    # Pieces switch independently of the algorithm name.
    o = pyhhpso.planner_options("hhpso", mutation=False, injection=False,
                                penalty_schedule=False, paper=True, particles=10,
                                iterations=7)
    assert o.pieces() == {"heuristic_init": True, "penalty_schedule": False,
                          "mutation": False, "injection": False}
    np.testing.assert_array_equal(pyhhpso.plan(s, options=o).waypoints, h.waypoints)
    m = pyhhpso.planner_options(margins={"altitude": 1.0, "nfz": 0.5}, bounds="reflect")
    assert (m.margins.altitude, m.margins.nfz, m.bounds) == (1.0, 0.5, "reflect")


def test_time_budget(scenarios):
    r = pyhhpso.plan(scenarios[4], seed=3, time_budget_ms=20)
    assert r.iterations >= 1 and len(r.history_fitness) == r.iterations
    assert np.isfinite(r.fitness)


@pytest.mark.parametrize("kwargs, message", [
    ({"particles": 0}, "particles must be >= 1, got 0"),
    ({"iterations": -1}, "iterations must be >= 1, got -1"),
    ({"algorithm": "sa"},
     "algorithm must be one of hhpso, heuristic-pso, hybrid-pso, ga, cipso, jade, cipde, mwps"),
    ({"waypoints": 3}, r"waypoints must be .*4.*, got 3"),
    ({"time_budget_ms": 0}, "time_budget_ms must be > 0"),
    ({"time_budget_ms": -5}, "time_budget_ms must be > 0"),
    ({"time_budget_ms": float("nan")}, "time_budget_ms must be finite"),
    ({"threads": 0}, "threads must be >= 1, got 0"),
    ({"restarts": 0}, "restarts must be >= 1, got 0"),
    ({"control_points": 1}, r"control_points must be .*2.*, got 1"),
    ({"seed": -1}, "seed must be an integer in"),
    ({"particles": 2.5}, "particles must be an integer"),
    ({"velocity_clamp": -0.1}, "velocity_clamp must be >= 0"),
    ({"bounds": "wrap"}, "bounds must be one of clamp, reflect, random"),
    ({"margins": {"height": 1}}, "margins: unknown key 'height'"),
    ({"mutation": "yes"}, "mutation must be True or False"),
    ({"particels": 30}, "unknown option 'particels'"),
])
def test_bad_options_are_value_errors(scenarios, kwargs, message):
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        pyhhpso.plan(scenarios[1], **kwargs)


def test_bad_scenario_is_a_value_error():
    with pytest.raises(ValueError, match="unknown scenario"):
        pyhhpso.plan("scenario9")


def test_cli_json_matches_pyhhpso_plan(tmp_path):
    code, out, err = hhpso_cli("plan", "--scenario", "3", "--seed", "7", "--json",
                               cwd=tmp_path)
    assert code == 0, err
    d = json.loads(out)
    assert set(d) == TOP_LEVEL_KEYS
    r = pyhhpso.plan("scenario3", seed=7)
    assert d["algorithm"] == "hhpso" and d["seed"] == 7 and d["scenario"] == "scenario3"
    np.testing.assert_array_equal(np.array(d["waypoints"]), r.waypoints)
    np.testing.assert_array_equal(np.array(d["control_points"]), r.control_points)
    assert d["fitness"] == r.fitness
    assert d["success"] == r.success and d["strict_success"] == r.strict_success
    assert d["evaluations"] == r.evaluations
    assert d["history"]["fitness"] == list(r.history_fitness)


def test_cli_options_output_file_and_plot(tmp_path):
    code, out, err = hhpso_cli("plan", "--scenario", "2", "--algorithm", "hybrid-pso",
                               "--seed", "4", "--particles", "12", "--iterations", "9",
                               "--waypoints", "25", "--control-points", "5",
                               "--restarts", "2", "--threads", "2", "-o", "plan.json",
                               "--plot", "plan.png", cwd=tmp_path)
    assert code == 0, err
    assert "success" in out and "f1_length" in out and "evaluations" in out
    d = json.loads((tmp_path / "plan.json").read_text())
    assert d["algorithm"] == "hybrid-pso" and len(d["waypoints"]) == 25
    assert len(d["control_points"]) in (7, 11) and len(d["history"]["fitness"]) == 9
    r = pyhhpso.plan("2", "hybrid-pso", 4, particles=12, iterations=9, waypoints=25,
                     control_points=5, restarts=2, threads=2)
    np.testing.assert_array_equal(np.array(d["waypoints"]), r.waypoints)
    assert (tmp_path / "plan.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("args, message", [
    (["--particles", "0"], "particles must be >= 1, got 0"),
    (["--iterations", "-1"], "iterations must be >= 1, got -1"),
    (["--waypoints", "3"], r"waypoints must be .*4.*, got 3"),
    (["--time-budget-ms", "0"], "time_budget_ms must be > 0"),
    (["--threads", "0"], "threads must be >= 1, got 0"),
    (["--algorithm", "sa"], "'sa' is not one of"),
    (["--scenario", "nowhere.json"], "unknown scenario 'nowhere.json'"),
])
def test_cli_bad_options_exit_2_with_one_line(tmp_path, args, message):
    code, out, err = hhpso_cli("plan", *args, cwd=tmp_path)
    assert code == 2
    assert out == ""
    assert len(err.strip().splitlines()) == 1 and re.search(message, err), err


def test_a_raised_cancel_token_stops_a_long_plan():
    import threading
    token = pyhhpso.CancelToken()
    o = pyhhpso.planner_options(time_budget_ms=60000, restarts=3)
    o.cancel = token
    timer = threading.Timer(0.2, token.cancel)
    timer.start()
    with pytest.raises(pyhhpso.Cancelled):
        pyhhpso.plan("scenario4", options=o)
    timer.join()
    assert token.cancelled


def test_sigint_stops_a_long_plan_in_the_cli(tmp_path):
    import signal
    import time
    # The CLI in a child that says when it is past its imports, so the signal lands in the
    # plan (a minute's budget) and not in the interpreter's start.
    code = ("import sys; from pyhhpso.cli.main import cli; print('ready', flush=True); "
            "sys.argv = ['hhpso', 'plan', '--scenario', '4', '--time-budget-ms', '60000']; cli()")
    proc = subprocess.Popen([sys.executable, "-c", code], cwd=tmp_path, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "ready"
    time.sleep(0.5)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=20)  # a minute's plan ends at once
    assert proc.returncode == 130, err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err


def test_a_failed_plot_leaves_no_plan_file(tmp_path):
    plan_file = tmp_path / "plan.json"
    code, out, err = hhpso_cli("plan", "--scenario", 1, "-o", plan_file,
                               "--plot", tmp_path / "missing" / "plan.png", cwd=tmp_path)
    assert code == 2 and len(err.strip().splitlines()) == 1, err
    assert not plan_file.exists()
    assert list(tmp_path.iterdir()) == []  # no temporary file either
    code, out, err = hhpso_cli("plan", "--scenario", 1, "-o", plan_file, "--plot",
                               tmp_path / "plan.txt", cwd=tmp_path)
    assert code == 2 and "plan.txt" in err and not plan_file.exists()


def test_integers_too_large_for_cpp_are_named():
    for name in ("particles", "iterations", "waypoints", "restarts"):
        with pytest.raises(ValueError, match=name):
            pyhhpso.planner_options(**{name: 2**31})
    with pytest.raises(ValueError, match=r"waypoints must be .*10000.*, got 1000000"):
        pyhhpso.planner_options(waypoints=1000000)


BASELINES = ("ga", "cipso", "jade", "cipde", "mwps")


@pytest.mark.parametrize("algorithm", BASELINES)
def test_baselines_plan_as_published_deterministically(scenarios, algorithm):
    assert algorithm in pyhhpso.ALGORITHMS
    s = scenarios[3]
    a = pyhhpso.plan(s, algorithm, seed=4, paper=True)
    assert a.algorithm == algorithm and a.waypoints.shape == (35, 3)
    np.testing.assert_array_equal(a.waypoints[0], s.start)
    assert np.isfinite(a.fitness) and len(a.history_fitness) == 25
    b = pyhhpso.plan(s, algorithm, seed=4, paper=True)
    np.testing.assert_array_equal(a.waypoints, b.waypoints)
    np.testing.assert_array_equal(a.history_fitness, b.history_fitness)
    assert not np.array_equal(a.waypoints, pyhhpso.plan(s, algorithm, seed=5,
                                                         paper=True).waypoints)


def test_baseline_options_are_nested_dicts(scenarios):
    o = pyhhpso.planner_options("jade", 1, jade={"c": 0.2, "archive_factor": 1})
    assert o.jade.c == 0.2 and o.jade.archive_factor == 1.0 and o.jade.mu_f == 0.5
    o = pyhhpso.planner_options("mwps", mwps={"scouts": 3}, cipde={"collective": 2})
    assert o.mwps.scouts == 3 and o.cipde.collective == 2
    a = pyhhpso.plan(scenarios[1], "jade", 1, jade={"c": 0.2})
    b = pyhhpso.plan(scenarios[1], "jade", 1)
    assert not np.array_equal(a.waypoints, b.waypoints)
    with pytest.raises(ValueError, match="jade: unknown key 'q'"):
        pyhhpso.plan(scenarios[1], "jade", jade={"q": 1})
    with pytest.raises(ValueError, match="jade.c must be"):
        pyhhpso.plan(scenarios[1], "jade", jade={"c": 2.0})
    with pytest.raises(ValueError, match="mwps.scouts must be an integer"):
        pyhhpso.planner_options("mwps", mwps={"scouts": 1.5})
    with pytest.raises(ValueError, match="ga must be a dict"):
        pyhhpso.planner_options("ga", ga=3)


def test_keyword_options_are_the_cpp_field_tables():
    # Every field of every table is bound, documented and taken as a keyword (the defaults,
    # with each switch of the PSO loop and the families flipped): Python lists none itself.
    defaults = pyhhpso.PlannerOptions()
    flat, families = {}, {}
    for family, fields in pyhhpso.OPTION_FIELDS.items():
        target = defaults if family == "planner" else getattr(defaults, family)
        values = {}
        for name, field in fields.items():
            assert field.name == name and field.doc, (family, name)
            assert field.kind in ("real", "integer", "flag", "optional real", "optional flag",
                                  "choice"), field.kind
            assert (field.kind == "choice") == bool(field.choices), name
            value = getattr(target, name)
            if family != "planner" and field.kind.endswith("flag"):
                value = not value
            values[name] = value
        if family in ("planner", "pso", "problem"):
            flat.update(values)
        else:
            families[family] = values
    flat.pop("time_budget_ms")  # its own argument, > 0 when given
    o = pyhhpso.planner_options(**flat, **families)
    for family, values in [*((f, {k: flat[k] for k in pyhhpso.OPTION_FIELDS[f]}) for f in ("pso", "problem")),
                           *families.items()]:
        for name, value in values.items():
            assert getattr(getattr(o, family), name) == value, (family, name)
    assert o.pso.heuristic_init is True and o.refine.enabled is False
    # The tables' ranges, checked in C++, name the field.
    with pytest.raises(ValueError, match=r"^ga.mutation must be <= 1, got 1.5$"):
        pyhhpso.planner_options("ga", ga={"mutation": 1.5})
    with pytest.raises(ValueError, match=r"^refine.initial_step must be > 0, got 0$"):
        pyhhpso.planner_options(refine={"initial_step": 0})
    with pytest.raises(ValueError, match=r"got 'truncat' \(did you mean \"truncate\"\?\)"):
        pyhhpso.planner_options(init_lateral_band="truncat")
    # Each options class takes its fields as keywords and shows them all.
    g = pyhhpso.GaOptions(mutation=0.25)
    assert g.mutation == 0.25 and repr(g).startswith("GaOptions(crossover=0.5, mutation=0.25")
    assert [f.name for f in pyhhpso.GaOptions.fields] == list(pyhhpso.OPTION_FIELDS["ga"])
    with pytest.raises(ValueError, match=r"GaOptions: unknown field 'mutatoin' \(did you mean"):
        pyhhpso.GaOptions(mutatoin=0.2)
    assert "mutation: beta: probability that a child is mutated (in [0, 1])" in pyhhpso.GaOptions.__doc__


def test_cli_plans_with_a_baseline(tmp_path):
    code, out, err = hhpso_cli("plan", "--scenario", 2, "--algorithm", "jade", "--seed", 3,
                               "--json", cwd=tmp_path)
    assert code == 0, err
    doc = json.loads(out)
    assert doc["algorithm"] == "jade" and doc["seed"] == 3
    assert len(doc["waypoints"]) == 35


def test_auto_size_follows_the_world_and_keeps_35_on_the_papers(scenarios):
    for k in range(1, 5):
        assert pyhhpso.PlannerOptions().sized_problem(scenarios[k]).waypoints == 35
    small = generate_world("large", 0.0, 1).scenario
    big = generate_world("large", 0.3, 1).scenario
    n_small = pyhhpso.AutoSize.sized(small).waypoints
    n_big = pyhhpso.AutoSize.sized(big).waypoints
    assert 35 <= n_small < n_big <= pyhhpso.AutoSize.MAX_WAYPOINTS
    assert pyhhpso.AutoSize.scale(big).path_length > pyhhpso.AutoSize.scale(small).path_length
    r = pyhhpso.plan(big, iterations=2, particles=6)
    assert len(r.waypoints) == n_big
    # Waypoints given (or auto_size=False) are used as given.
    assert len(pyhhpso.plan(big, iterations=2, particles=6, waypoints=40).waypoints) == 40
    assert len(pyhhpso.plan(big, iterations=2, particles=6, auto_size=False).waypoints) == 35
    o = pyhhpso.planner_options(waypoints=50)
    assert o.auto_size is False and o.problem.waypoints == 50


def test_until_strict_needs_a_budget_and_the_cli_says_so(tmp_path):
    with pytest.raises(ValueError, match="time_budget_ms must be > 0 with until_strict"):
        pyhhpso.plan("1", until_strict=True)
    code, out, err = hhpso_cli("plan", "--scenario", 1, "--until-strict", cwd=tmp_path)
    assert code == 2 and "--until-strict needs --time-budget-ms" in err
    assert len(err.strip().splitlines()) == 1


# One small world of each hard-world class, and the budget the test gives it (ms).
_UNTIL_STRICT_WORLDS = [("large", 0.0, 0), ("climb", 0.3, 2), ("descent", 0.3, 1),
                        ("ridge", 0.0, 0), ("wall", 0.0, 0), ("gap", 0.0, 3),
                        ("dense", 0.0, 0), ("edge", 0.5, 0), ("paper", 0.0, 0)]


@pytest.mark.parametrize("family,difficulty,seed", _UNTIL_STRICT_WORLDS)
def test_until_strict_returns_a_strict_plan_within_the_budget(family, difficulty, seed):
    world = generate_world(family, difficulty, seed)
    budget = 300.0
    r = pyhhpso.plan(world.scenario, seed=0, time_budget_ms=budget, until_strict=True)
    assert r.strict_success, (family, difficulty, seed)
    assert pyhhpso.evaluate(world.scenario, r.waypoints).strict_success
    # Within the budget plus about one run's last iteration and final choice (a loaded
    # machine can stretch that; the bound only catches a plan that ignores its budget).
    assert r.time_s < 3 * budget / 1000.0


def test_cli_until_strict_prints_the_size(tmp_path):
    code, out, err = hhpso_cli("plan", "--scenario", 2, "--time-budget-ms", 60,
                               "--until-strict", cwd=tmp_path)
    assert code == 0, err
    assert "strict" in out
    # 4, or 7 or 13 where a finer resolution won (how far a time budget gets depends on the machine)
    assert re.search(r"size          35 waypoints, (4|7|13) control points", out)
