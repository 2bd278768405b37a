"""Waypoint files (JSON, CSV with or without header) and atomic writes."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest

from pyhhpso.io import files as io


@pytest.fixture
def path3(rng):
    return np.column_stack([rng.uniform(0, 100, 7), rng.uniform(0, 100, 7),
                            rng.uniform(0, 50, 7)])


def test_json_round_trip_exact(tmp_path, path3):
    f = tmp_path / "w.json"
    io.write_waypoints(f, path3, scenario="scenario4")
    doc = json.loads(f.read_text())
    assert doc["scenario"] == "scenario4"
    back = io.read_waypoints(f)
    assert back.shape == (7, 3) and back.dtype == np.float64
    assert np.array_equal(back, path3)


def test_csv_round_trip_exact_with_header(tmp_path, path3):
    f = tmp_path / "w.csv"
    io.write_waypoints(f, path3)
    assert f.read_text().splitlines()[0] == "x,y,z"
    assert np.array_equal(io.read_waypoints(f), path3)


def test_csv_without_header_blank_lines_and_comments(tmp_path):
    f = tmp_path / "w.csv"
    f.write_text("# a path\n1,2,3\n\n4.5, 5 ,6e0\n7,8,9\n")
    assert np.array_equal(io.read_waypoints(f), [[1, 2, 3], [4.5, 5, 6], [7, 8, 9]])
    g = tmp_path / "h.csv"
    g.write_text("X, Y, Z\n1,2,3\n4,5,6\n")
    assert np.array_equal(io.read_waypoints(g), [[1, 2, 3], [4, 5, 6]])


def test_format_sniffed_for_other_extensions(tmp_path):
    (tmp_path / "a.txt").write_text('{"waypoints": [[0,0,1],[1,1,2]]}')
    (tmp_path / "b.txt").write_text("0,0,1\n1,1,2\n")
    assert np.array_equal(io.read_waypoints(tmp_path / "a.txt"),
                          io.read_waypoints(tmp_path / "b.txt"))


def test_atomic_write_keeps_old_file_on_failure(tmp_path):
    f = tmp_path / "out.json"
    f.write_text("old")
    with pytest.raises(RuntimeError):
        with io.atomic_path(f) as tmp:
            with open(tmp, "w") as h:
                h.write("half")
            raise RuntimeError("crash mid-write")
    assert f.read_text() == "old"
    assert os.listdir(tmp_path) == ["out.json"]
    # NaN is refused before anything is written.
    with pytest.raises(ValueError):
        io.write_json_atomic(f, {"x": float("nan")})
    assert f.read_text() == "old" and os.listdir(tmp_path) == ["out.json"]


def test_atomic_write_mode_and_missing_folder(tmp_path):
    f = tmp_path / "new.txt"
    io.write_text_atomic(f, "hello")
    assert f.read_text() == "hello"
    umask = os.umask(0)
    os.umask(umask)
    assert f.stat().st_mode & 0o777 == 0o666 & ~umask  # as open() would, not mkstemp's 0600
    os.chmod(f, 0o640)
    io.write_text_atomic(f, "again")
    assert f.stat().st_mode & 0o777 == 0o640  # an existing file keeps its mode
    with pytest.raises(FileNotFoundError, match="no such directory"):
        io.write_text_atomic(tmp_path / "nope" / "x.txt", "x")
