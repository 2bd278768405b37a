"""The flight side under hostile input, threads and signals: bad values in the API are
ValueError naming them, 64-bit seeds everywhere, limits from one table, and `hhpso bench`
stopped by Ctrl-C (to the process or its whole group) within seconds, leaving no worker and
no output behind."""

from __future__ import annotations

import os
import signal
import subprocess
import time

import numpy as np
import pytest

import pyhhpso
from clitools import assert_one_line_error, hhpso_executable, run

LINE = np.linspace([10.0, 50.0, 20.0], [90.0, 50.0, 20.0], 6)


@pytest.mark.parametrize("misuse, fragment", [
    (lambda: setattr(pyhhpso.Scenario(), "weights", [1, 2, 3, 4]), "weights must be 5 numbers"),
    (lambda: setattr(pyhhpso.PlannerOptions(), "seed", -1), "seed must be an integer in [0, 2**64)"),
    (lambda: setattr(pyhhpso.PlannerOptions(), "seed", 2**64), "seed must be an integer"),
    (lambda: pyhhpso._core.Simulator(pyhhpso.Scenario(), pyhhpso.load_vehicle("generic"), 1.0,
                                     gust_seed=-1), "gust_seed"),
    (lambda: pyhhpso.make_trajectory(LINE, "generic", scale="1"), "scale must be a number"),
    (lambda: pyhhpso.make_trajectory(LINE + 1j), "real numbers"),
    (lambda: pyhhpso._core.Trajectory(LINE, pyhhpso.load_vehicle("generic"), 1.0,
                                      grid_intervals=10**9), "grid_intervals"),
    (lambda: pyhhpso._core.Simulator(pyhhpso.Scenario(), pyhhpso.load_vehicle("generic"), 1.0,
                                     settle_time=1e5), "settle_time"),
    (lambda: pyhhpso._core.Simulator(pyhhpso.Scenario(), pyhhpso.load_vehicle("generic"), 1.0,
                                     step=1e-9), "step must be in"),
])
def test_api_misuse_is_a_value_error_naming_the_value(misuse, fragment):
    with pytest.raises(ValueError) as info:
        misuse()
    assert fragment in str(info.value)


def test_seeds_take_64_bits_everywhere(tmp_path):
    seed = 2**63 + 12345
    a = pyhhpso.plan("scenario1", seed=seed)
    assert a.seed == seed and a.waypoints.tobytes() == pyhhpso.plan("scenario1", seed=seed).waypoints.tobytes()
    r = run("plan", "--scenario", "1", "--seed", str(seed), "--json")
    assert r.code == 0, r.err
    assert_one_line_error(run("plan", "--scenario", "1", "--seed", str(2**64)), "seed")


def test_the_limits_live_in_one_table():
    limits = pyhhpso.LIMITS
    for key in ("min_sim_step", "max_sim_step", "max_flight_steps", "max_settle_time",
                "max_gust_intensity", "max_vehicle_length", "max_rotor_coefficient",
                "max_trajectory_grid_intervals", "max_trajectory_samples", "max_bench_runs"):
        assert limits[key] > 0, key
    # The CLI's bounds are the table's.
    r = run("simulate", "--help")
    assert f"[{limits['min_sim_step']:g}, {limits['max_sim_step']:g}]" in " ".join(r.out.split())


@pytest.mark.parametrize("args, fragment", [
    (("--runs", str(2**63)), "--runs"),
    (("--runs", str(10**9)), "--runs"),
    (("--jobs", str(2**63)), "--jobs"),
    (("--runs", "200000", "--scenarios", "1,2,3,4"), "more than"),
    (("--seed-base", str(2**64 - 1), "--runs", "2"), "2**64"),
])
def test_bench_counts_are_capped(args, fragment):
    assert_one_line_error(run("bench", *args), fragment)


def test_bench_to_an_unnamed_folder_is_refused(tmp_path):
    os.chdir(tmp_path)
    assert_one_line_error(run("bench", "--runs", "1", "--scenarios", "1", "-o", ""), "named")
    assert list(tmp_path.iterdir()) == []


def _children(pid: int) -> list[int]:
    out = subprocess.run(["pgrep", "-P", str(pid)], capture_output=True, text=True).stdout
    return [int(p) for p in out.split()]


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False


@pytest.mark.parametrize("to_group", [True, False], ids=["group", "process"])
def test_ctrl_c_stops_bench_and_its_workers_and_leaves_no_output(tmp_path, to_group):
    out = tmp_path / "bench"
    p = subprocess.Popen([hhpso_executable(), "bench", "--runs", "5000", "--scenarios", "4",
                          "--jobs", "2", "-o", str(out)], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, start_new_session=True, cwd=tmp_path)
    try:
        deadline = time.monotonic() + 120
        while len(_children(p.pid)) < 2 and time.monotonic() < deadline:  # workers planning
            time.sleep(0.1)
        workers = _children(p.pid)
        assert len(workers) >= 2, "the workers did not start"
        time.sleep(1.0)
        if to_group:  # as a terminal sends it
            os.killpg(p.pid, signal.SIGINT)
        else:
            p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=30)  # a hang fails here
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
    assert p.returncode == 130, err
    assert err.strip().splitlines() == ["Error: interrupted by SIGINT"]
    assert not [w for w in workers if _alive(w)]
    assert not out.exists()
