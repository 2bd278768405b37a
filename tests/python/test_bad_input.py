"""Bad input: a ValueError from Python and, from the CLI, exit 2 with one line naming the
field, never a traceback or a silent wrong answer."""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest
from clitools import assert_one_line_error, run
from conftest import minimal_doc

import pyhhpso
from pyhhpso.io.files import read_waypoints


def _drop(key):
    def f(d):
        del d[key]
    return f


def _set(path, value):
    def f(d):
        target = d
        for k in path[:-1]:
            target = target[k]
        target[path[-1]] = value
    return f


def _add_zone(zone):
    return lambda d: d["no_fly_zones"].append(zone)


GRID_RAGGED = {"type": "grid", "x0": 0, "y0": 0, "spacing": 50,
               "heights": [[0, 0, 0], [0, 0], [0, 0, 0]]}
GRID_SMALL = {"type": "grid", "x0": 0, "y0": 0, "spacing": 100, "heights": [[0, 0]]}
GRID_ONE_COL = {"type": "grid", "x0": 0, "y0": 0, "spacing": 100, "heights": [[0], [0]]}
HILL = {"type": "grid", "x0": 0, "y0": 0, "spacing": 50,
        "heights": [[20, 20, 20], [20, 20, 20], [20, 20, 20]]}

# (id, change to the minimal document, fragments the message must hold)
DOC_CASES = [
    ("missing-start", _drop("start"), ["start"]),
    ("missing-goal", _drop("goal"), ["goal"]),
    ("unknown-key", _set(["colour"], "red"), ["colour"]),
    ("mistyped-start", _set(["start"], "here"), ["start"]),
    ("start-2-numbers", _set(["start"], [1, 2]), ["start"]),
    ("mistyped-range", _set(["radars", 0, "range"], "10"), ["radars[0].range"]),
    ("bool-range", _set(["missiles", 0, "range"], True), ["missiles[0].range"]),
    ("mistyped-name", _set(["name"], 3), ["name"]),
    ("radars-not-list", _set(["radars"], {}), ["radars"]),
    ("negative-radar-range", _set(["radars", 0, "range"], -2), ["radars[0].range", "-2"]),
    ("zero-missile-range", _set(["missiles", 0, "range"], 0), ["missiles[0].range"]),
    ("negative-box-size", _set(["no_fly_zones", 0, "size"], [-1, 2]),
     ["no_fly_zones[0].size"]),
    ("negative-radius", _add_zone({"shape": "cylinder", "center": [50, 20], "radius": -1}),
     ["no_fly_zones[1].radius"]),
    ("negative-spacing", _set(["terrain"], {"type": "flat", "spacing": -1}),
     ["terrain.spacing"]),
    ("negative-h-safe", _set(["vehicle"], {"h_safe": -1}), ["vehicle.h_safe"]),
    ("negative-collision-radius", _set(["vehicle"], {"collision_radius": -1}),
     ["vehicle.collision_radius", "-1"]),
    ("mistyped-collision-radius", _set(["vehicle"], {"collision_radius": "wide"}),
     ["vehicle.collision_radius"]),
    ("huge-collision-radius", _set(["vehicle"], {"collision_radius": 1e9}),
     ["vehicle.collision_radius", "1000000000"]),
    ("negative-weight", _set(["weights"], [0.2, -0.1, 0.3, 0.3, 0.1]), ["weights[1]"]),
    ("negative-sigma", _set(["radar_model"], {"sigma": -1}), ["radar_model.sigma"]),
    ("start-outside-map", _set(["start"], [-5, 5, 10]), ["start", "outside"]),
    ("goal-outside-map", _set(["goal"], [95, 105, 10]), ["goal", "outside"]),
    ("start-below-terrain", _set(["start"], [5, 5, -1]), ["start", "below"]),
    ("goal-below-hill", lambda d: (d.update(terrain=HILL), d["start"].__setitem__(2, 30)),
     ["goal", "below"]),
    ("start-in-zone", _add_zone({"shape": "box", "center": [5, 5], "size": [4, 4]}),
     ["start", "no_fly_zones[1]"]),
    ("goal-in-zone", _add_zone({"shape": "cylinder", "center": [95, 95], "radius": 2}),
     ["goal", "no_fly_zones[1]"]),
    ("start-equals-goal", _set(["goal"], [5.0, 5.0, 10.0]), ["start", "goal"]),
    ("grid-ragged", _set(["terrain"], GRID_RAGGED), ["terrain.heights[1]"]),
    ("grid-one-row", _set(["terrain"], GRID_SMALL), ["terrain.heights", "2x2"]),
    ("grid-one-column", _set(["terrain"], GRID_ONE_COL), ["terrain.heights", "2x2"]),
    ("unknown-terrain", _set(["terrain"], {"type": "mountains"}), ["terrain.type"]),
    ("unknown-shape", _set(["no_fly_zones", 0, "shape"], "sphere"),
     ["no_fly_zones[0].shape"]),
    ("polygon-2-vertices", _add_zone({"shape": "polygon", "vertices": [[50, 20], [60, 20]]}),
     ["no_fly_zones[1].vertices"]),
    ("inverted-map", _set(["map"], {"x_min": 100, "x_max": 0}), ["map.x_max"]),
]


def _doc(change):
    d = copy.deepcopy(minimal_doc())
    change(d)
    return d


@pytest.mark.parametrize("change,fragments", [c[1:] for c in DOC_CASES],
                         ids=[c[0] for c in DOC_CASES])
def test_bad_scenario_document(write_json, change, fragments):
    text = json.dumps(_doc(change))
    with pytest.raises(ValueError) as info:
        pyhhpso.Scenario.from_json(text)
    for f in fragments:
        assert f in str(info.value)
    path = write_json(text, "bad.json")
    with pytest.raises(ValueError):
        pyhhpso.load_scenario(path)
    r = run("scenario", "show", path)
    assert_one_line_error(r, "bad.json", *fragments)


def test_the_minimal_document_itself_is_valid():
    s = pyhhpso.Scenario.from_json(json.dumps(minimal_doc()))
    assert s.name == "mini" and len(s.no_fly_zones) == 1


# Non-finite numbers. Python's json writes NaN / Infinity tokens, which are not JSON:
# the parser must refuse them as malformed; 1e999 is valid JSON syntax but overflows.
NONFINITE = [
    ("nan-token", lambda t: t.replace('"range": 10.0', '"range": NaN', 1), ["malformed"]),
    ("infinity-token", lambda t: t.replace("[5.0, 5.0, 10.0]", "[5.0, Infinity, 10.0]", 1),
     ["malformed"]),
    ("minus-infinity", lambda t: t.replace("[95.0, 95.0, 10.0]", "[95.0, -Infinity, 10.0]"),
     ["malformed"]),
    ("huge-number", lambda t: t.replace('"range": 10.0', '"range": 1e999', 1), ["1e999"]),
    ("json-dumps-nan", None, ["malformed"]),
    ("nan-collision-radius",
     lambda t: t.replace('"name": "mini"', '"vehicle": {"collision_radius": NaN}, "name": "mini"'),
     ["malformed", "vehicle.collision_radius"]),
]


@pytest.mark.parametrize("edit,fragments", [c[1:] for c in NONFINITE],
                         ids=[c[0] for c in NONFINITE])
def test_non_finite_numbers(write_json, edit, fragments):
    if edit is None:
        doc = minimal_doc()
        doc["missiles"][0]["range"] = float("nan")
        text = json.dumps(doc)  # allow_nan=True by default: writes NaN
        assert "NaN" in text
    else:
        text = edit(json.dumps(minimal_doc()))
        assert text != json.dumps(minimal_doc())
    with pytest.raises(ValueError) as info:
        pyhhpso.Scenario.from_json(text)
    for f in fragments:
        assert f in str(info.value)
    assert_one_line_error(run("scenario", "show", write_json(text, "nf.json")), *fragments)


@pytest.mark.parametrize("text", ['{"start": [1, 2', "", "[1, 2, 3]", "{'start': 1}",
                                  '{"start": [5,5,10], "goal": [9,9,9],}'],
                         ids=["truncated", "empty", "not-an-object", "single-quotes",
                              "trailing-comma"])
def test_malformed_json(write_json, text):
    with pytest.raises(ValueError):
        pyhhpso.Scenario.from_json(text)
    r = run("scenario", "show", write_json(text, "m.json"))
    assert_one_line_error(r, "m.json")


@pytest.mark.parametrize("name", ["5", "scenario0", "scenario", "bogus", "missing.json"])
def test_unknown_scenario_names(name, tmp_path):
    with pytest.raises(ValueError, match="scenario1"):
        pyhhpso.load_scenario(name)
    for args in (("scenario", "show", name), ("scenario", "export", name, "-o",
                                              tmp_path / "x.json"),
                 ("scenario", "plot", name, "-o", tmp_path / "x.png")):
        assert_one_line_error(run(*args), repr(name), "scenario1", "scenario4")
    assert list(tmp_path.iterdir()) == []  # nothing written


@pytest.mark.parametrize("bad,fragment", [
    (np.zeros((5, 2)), "shape (5, 2)"),
    (np.zeros((1, 3)), "shape (1, 3)"),
    (np.zeros((0, 3)), "shape (0, 3)"),
    (np.zeros(3), "shape (3,)"),
    (np.zeros((2, 3, 1)), "shape (2, 3, 1)"),
    ([[0, 0, 1], [1, 1]], "(n, 3)"),
    ("abc", "(n, 3)"),
    ([[0, 0, np.nan], [1, 1, 1]], "waypoints[0][2] must be finite, got nan"),
    ([[0, 0, 1], [1, -np.inf, 1]], "waypoints[1][1] must be finite, got -inf"),
], ids=["n-by-2", "one-point", "empty", "flat", "3-d", "ragged", "string", "nan", "inf"])
def test_bad_waypoint_arrays(scenarios, bad, fragment):
    with pytest.raises(ValueError) as info:
        pyhhpso.evaluate(scenarios[1], bad)
    assert "waypoints" in str(info.value) and fragment in str(info.value)
    # The bound C++ entry points check too (they do not rely on the Python wrapper).
    if isinstance(bad, np.ndarray):
        with pytest.raises(ValueError, match="waypoints"):
            pyhhpso.CostModel(scenarios[1]).evaluate(bad)


WAYPOINT_FILES = [
    ("w.json", '{"waypoints": [[0, 0, 1], [1, 1', "malformed JSON"),
    ("w.json", '{"points": [[0, 0, 1], [1, 1, 2]]}', '"waypoints"'),
    ("w.json", '{"waypoints": [[0, 0, 1], [1, 1]]}', "waypoints[1]"),
    ("w.json", '{"waypoints": [[0, 0, 1], [1, "a", 2]]}', "waypoints[1][1]"),
    ("w.json", '{"waypoints": [[0, 0, 1]]}', "at least 2"),
    ("w.json", '{"waypoints": [[0, 0, NaN], [1, 1, 2]]}', "NaN"),
    ("w.json", '{"waypoints": [[0, 0, 1e999], [1, 1, 2]]}', "waypoints[0][2] must be finite"),
    ("w.json", '{"waypoints": 3}', "waypoints must be a list"),
    ("w.csv", "1,2,3\n4,5\n", "row 2"),
    ("w.csv", "x,y,z\n1,2,3\n4,five,6\n", "row 3, column 2 (y)"),
    ("w.csv", "1,2,3\n4,5,nan\n", "row 2, column 3 (z)"),
    ("w.csv", "1,2,3\n4,5,1e999\n", "row 2, column 3 (z): 1e999 is too large"),
    ("w.csv", "1,2,3,4\n5,6,7,8\n", "row 1"),
    ("w.csv", "x,y,z\n1,2,3\n", "at least 2"),
    ("w.csv", "", "at least 2"),
]


@pytest.mark.parametrize("name,text,fragment", WAYPOINT_FILES,
                         ids=[f"{n}:{t[:18]!r}" for n, t, _ in WAYPOINT_FILES])
def test_bad_waypoint_files(tmp_path, name, text, fragment):
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(ValueError) as info:
        read_waypoints(path)
    assert fragment in str(info.value) and name in str(info.value)
    assert_one_line_error(run("evaluate", "1", path), name, fragment)
    assert_one_line_error(run("scenario", "plot", "1", "--path", path,
                              "-o", tmp_path / "p.png"), fragment)
    assert not (tmp_path / "p.png").exists()


def test_missing_and_unreadable_files(tmp_path):
    assert_one_line_error(run("evaluate", "1", tmp_path / "none.csv"), "none.csv")
    assert_one_line_error(run("evaluate", "1", tmp_path), str(tmp_path))
    binary = tmp_path / "b.csv"
    binary.write_bytes(b"\xff\xfe\x00\x01")
    assert_one_line_error(run("evaluate", "1", binary), "b.csv")
    out = tmp_path / "no" / "dir" / "s.json"
    assert_one_line_error(run("scenario", "export", "1", "-o", out), "no such directory")


@pytest.mark.parametrize("args,fragment", [
    (["scenario", "generate", "--radars", "-1", "-o", "x.json"], "--radars"),
    (["scenario", "generate", "--terrain", "hilly", "-o", "x.json"], "--terrain"),
    (["scenario", "generate", "--seed", "-3", "-o", "x.json"], "--seed"),
    (["scenario", "generate", "--threat-range", "0", "-o", "x.json"], "--threat-range"),
    (["scenario", "generate", "--paper", "5", "-o", "x.json"], "--paper"),
    (["scenario", "generate"], "-o"),
    (["scenario", "show"], "SCENARIO"),
    (["evaluate", "1"], "PATH"),
    (["scenario", "frobnicate"], "frobnicate"),
])
def test_usage_errors_are_one_line(tmp_path, monkeypatch, args, fragment):
    monkeypatch.chdir(tmp_path)
    assert_one_line_error(run(*args), fragment)
    assert list(tmp_path.iterdir()) == []


def test_bad_python_arguments():
    with pytest.raises(ValueError, match="1..4"):
        pyhhpso.paper_scenario(5)
    with pytest.raises(ValueError, match="position"):
        pyhhpso.Radar([1, 2], 10)
    with pytest.raises(ValueError, match="start"):
        pyhhpso.Scenario().start = [1, 2, float("nan")]
    with pytest.raises(ValueError, match="heights"):
        pyhhpso.Terrain.from_grid(0, 0, 1, [[0, 0], [0, float("inf")]])
