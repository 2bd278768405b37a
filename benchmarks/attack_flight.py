"""Hostile input, signals and threads against the flight side, counted per surface.

Each case runs the installed ``hhpso`` (or the API in a subprocess) and holds it to what
the house promises: exit 0 only for a flight that completed, 1 for one that did not (never
0 after a crash, a zone entry, a flight under the terrain or off the map), 2 with exactly
one stderr line and no traceback for bad input, 130 / 143 for SIGINT / SIGTERM; no case
may crash, hang (60 s) or leave an output behind when it fails. Prints, per surface, the
cases tried and the ones that broke a promise (with why, under --verbose).

    python benchmarks/attack_flight.py [--hhpso PATH] [--json] [--verbose]
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

TIMEOUT_S = 30.0
#: Address space of each case (bytes): a reader that never stops (/dev/zero) fails there
#: instead of taking the machine's memory.
MEMORY_LIMIT = 8 << 30


def _limit_memory() -> None:
    import resource

    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))


def _python(python: str, program: str, *args: str, timeout: float = TIMEOUT_S):
    """(exit status, output) of a Python program in a subprocess; status None when hung."""
    try:
        p = subprocess.run([python, "-c", program, *args], capture_output=True, text=True,
                           timeout=timeout, preexec_fn=_limit_memory)
    except subprocess.TimeoutExpired:
        return None, "hung"
    return p.returncode, (p.stdout + p.stderr).strip()[-200:]


@dataclass
class Case:
    surface: str
    args: list[str]
    expect: tuple[int, ...]          # allowed exit statuses
    outputs: tuple[str, ...] = ()    # files that must not exist when the status is not 0/1
    signal_after: float | None = None
    sig: int = signal.SIGINT
    group: bool = False
    stdin: str | None = None
    why: str = ""


@dataclass
class Tally:
    tried: int = 0
    failed: list[str] = field(default_factory=list)


def world(folder: Path, name: str, **fields) -> str:
    doc = {"map": {"x_min": 0, "x_max": 100, "y_min": 0, "y_max": 100, "z_max": 100},
           "start": [5, 5, 10], "goal": [95, 95, 10]}
    doc.update(fields)
    path = folder / f"{name}.json"
    path.write_text(json.dumps(doc))
    return str(path)


def vehicle(folder: Path, name: str, field_path: str, value) -> str:
    from pyhhpso.trajectory import VEHICLES_DIR

    doc = json.loads((VEHICLES_DIR / "generic.json").read_text())
    section, key = field_path.split(".")
    doc[section][key] = value
    path = folder / f"vehicle-{name}.json"
    path.write_text(json.dumps(doc).replace('"NaN"', "NaN"))
    return str(path)


def cases(folder: Path, plan: str) -> list[Case]:
    out = str(folder / "out")
    fifo = folder / "fifo"
    os.mkfifo(fifo)
    grid = lambda h: {"type": "grid", "x0": 0, "y0": 0, "spacing": 50,  # noqa: E731
                      "heights": [[h] * 3] * 3}
    through = {"box": {"shape": "box", "center": [50, 50], "size": [30, 30], "yaw_deg": 20},
               "cylinder": {"shape": "cylinder", "center": [50, 50], "radius": 15},
               "polygon": {"shape": "polygon",
                           "vertices": [[35, 35], [65, 36], [64, 65], [36, 64]]}}
    c: list[Case] = []
    # --- what a flight reports ---------------------------------------------------------
    for shape, zone in through.items():
        c.append(Case("simulate: outcome", ["simulate", plan, "--scenario",
                      world(folder, f"through-{shape}", no_fly_zones=[zone])], (1,),
                      why=f"a plan through a {shape} zone"))
    bad_starts = {
        "inside-polygon": {"no_fly_zones": [{"shape": "polygon", "vertices":
                           [[-1, -1], [60, -1], [60, 101], [-1, 101]]}],
                           "start": [95, 5, 10], "goal": [95, 95, 10]},
        "underground": {"terrain": grid(40), "start": [5, 5, 50], "goal": [95, 95, 50]},
        "half-underground": {"terrain": grid(9.9), "start": [5, 5, 20], "goal": [95, 95, 20]},
        "off-map": {"map": {"x_min": 5000, "x_max": 5100, "y_min": 0, "y_max": 100,
                            "z_max": 100}, "start": [5005, 5, 10], "goal": [5095, 95, 10]},
    }
    for name, fields in bad_starts.items():  # the plan of scenario 1 in another world
        c.append(Case("simulate: outcome", ["simulate", plan, "--scenario",
                      world(folder, name, **fields), "-o", out], (1, 2), (out,),
                      why=f"a flight {name}"))
    # --- flight options ----------------------------------------------------------------
    bad_options = [["--step", v] for v in ("0", "-1", "1e-9", "1e-6", "0.06", "nan", "inf")]
    bad_options += [["--gusts", v] for v in ("-1", "1e300", "nan", "inf")]
    bad_options += [["--gust-time", v] for v in ("0", "-2", "1e300", "nan")]
    bad_options += [["--wind", v] for v in ("1,2", "1_0,0,0", "nan,0,0", "1e300,0,0", "")]
    bad_options += [["--controller", "pid"], ["--rate", "0"], ["--rate", "-1"], ["--rate", "1e9"]]
    # A special file as an output: a FIFO of our own, never /dev/null, which a version that
    # renamed its output over it would replace by a regular file for the whole machine.
    special = str(folder / "special")
    os.mkfifo(special)
    bad_options += [["-o", ""], ["-o", "/nonexistent/x.csv"], ["-o", special],
                    ["--plot", "x.txt"], ["--plot", "/nonexistent/x.png"], ["--seed", "-1"],
                    ["--seed", str(2**64)]]
    for option in bad_options:
        c.append(Case("simulate: options", ["simulate", plan, "-o", out, *option], (2,), (out,)))
        if option[0] != "--seed":
            c.append(Case("fly: options", ["fly", "--scenario", "1", "--save-plan", out,
                                           *option], (2,), (out,)))
    c.append(Case("simulate: options", ["simulate", plan, "--seed", str(2**63)], (0,)))
    # --- plan files and vehicle profiles -------------------------------------------------
    (folder / "empty.json").write_text("")
    (folder / "garbage.json").write_text("{not json")
    for bad in (str(fifo), str(folder), "/dev/zero", str(folder / "missing.json"),
                str(folder / "empty.json"), str(folder / "garbage.json")):
        c.append(Case("simulate: files", ["simulate", bad, "-o", out], (2,), (out,)))
        c.append(Case("export: files", ["export", bad, "--format", "csv", "-o", out], (2,),
                      (out,)))
        c.append(Case("simulate: files", ["simulate", plan, "--vehicle", bad], (2,)))
    for key in ("mass", "arm_length", "k_f", "k_m", "drag_coefficient", "collision_radius",
                "max_rotor_speed", "motor_time_constant"):
        for value in (1e308, -1, "NaN") + ((0,) if key != "drag_coefficient" else ()):
            path = vehicle(folder, f"{key}-{value}", f"body.{key}", value)
            c.append(Case("vehicle profiles", ["simulate", plan, "--vehicle", path], (2,)))
            c.append(Case("vehicle profiles", ["mission", "--scenario", "1", "--checkpoints",
                                               "30,70,10", "--vehicle", path], (2,)))
    # --- mission -----------------------------------------------------------------------
    for text in ("3_0,70,10", "nan,0,0", "1e300,0,0", "", "30,70", "500,500,10"):
        c.append(Case("mission", ["mission", "--scenario", "1", "--checkpoints", text,
                                  "-o", out], (2,), (out,)))
    c.append(Case("mission", ["mission", "--scenario", "1", "--checkpoints", "30,70,10",
                              "-o", "/nonexistent/x.csv"], (2,)))
    c.append(Case("mission", ["mission", "--scenario", "1", "--checkpoints", "30,70,10",
                              "--seed", str(2**63)], (0,)))
    # --- export ------------------------------------------------------------------------
    for option in (["--plot", "x.txt"], ["--channel", "bad\nchan"], ["--channel", ""],
                   ["--rate", "0"], ["--rate", "1e9"], ["--scale", "0"], ["--scale", "1e5"],
                   ["-o", ""], ["-o", special]):
        for fmt in ("csv", "lcm-log", "crazyflie"):
            unused = (option[0] == "--channel" and fmt != "lcm-log") or \
                (option == ["--rate", "1e9"] and fmt == "crazyflie")  # the format ignores it
            c.append(Case("export", ["export", plan, "--format", fmt, "-o", out, *option],
                          (0, 2) if unused else (2,), (out,)))
    # --- bench -------------------------------------------------------------------------
    for option in (["--runs", str(2**63)], ["--runs", str(10**9)], ["--runs", "0"],
                   ["--jobs", str(2**63)], ["--jobs", "0"], ["-o", ""], ["-o", plan],
                   ["--seed-base", str(2**64 - 1), "--runs", "2"], ["--ray", "127.0.0.1:1"],
                   ["--ray", "localhost:notaport"]):
        c.append(Case("bench", ["bench", "--runs", "1", "--scenarios", "1", *option], (2,)))
    for group in (False, True):
        for sig in (signal.SIGINT, signal.SIGTERM):
            c.append(Case("bench: signals", ["bench", "--runs", "3000", "--scenarios", "4",
                                             "--jobs", "2", "-o", out],
                          (130 if sig == signal.SIGINT else 143,), (out,), signal_after=4.0,
                          sig=sig, group=group))
    # --- signals during a flight -------------------------------------------------------
    for command in (["simulate", plan], ["fly", "--scenario", "1"]):
        for sig in (signal.SIGINT, signal.SIGTERM):
            c.append(Case("simulate/fly: signals", command + ["--step", "1e-5", "-o", out],
                          (130 if sig == signal.SIGINT else 143,), (out,), signal_after=3.0,
                          sig=sig))
    return c


API_CASES = {
    "weights of 4 numbers": "pyhhpso.Scenario().weights = [1, 2, 3, 4]",
    "PlannerOptions.seed = -1": "pyhhpso.PlannerOptions().seed = -1",
    "Simulator(gust_seed=-1)": "pyhhpso._core.Simulator(pyhhpso.Scenario(), "
                               "pyhhpso.load_vehicle('generic'), 1.0, gust_seed=-1)",
    "make_trajectory(scale='1')": "pyhhpso.make_trajectory(LINE, 'generic', scale='1')",
    "complex control points": "pyhhpso.make_trajectory(LINE + 1j)",
    "Trajectory(grid_intervals=10**9)": "pyhhpso._core.Trajectory(LINE, "
                                        "pyhhpso.load_vehicle('generic'), 1.0, "
                                        "grid_intervals=10**9)",
    "Simulator(settle_time=1e5)": "pyhhpso._core.Simulator(pyhhpso.Scenario(), "
                                  "pyhhpso.load_vehicle('generic'), 1.0, settle_time=1e5)",
    "plan(seed=2**64)": "pyhhpso.plan('scenario1', seed=2**64)",
}

API_PROGRAM = """
import sys, warnings, numpy as np, pyhhpso
warnings.simplefilter("error")
LINE = np.linspace([10.0, 50.0, 20.0], [90.0, 50.0, 20.0], 6)
try:
    exec(sys.argv[1])
except ValueError:
    sys.exit(0)
except BaseException as exc:
    print(type(exc).__name__, exc)
    sys.exit(3)
print("accepted")
sys.exit(3)
"""

THREAD_PROGRAM = """
import threading, numpy as np, pyhhpso
try:
    from pyhhpso.flight import sim
except ImportError:  # hhpso before its package was laid out by role
    from pyhhpso import sim
world = pyhhpso.load_scenario("scenario4")
plans = [pyhhpso.plan(world, seed=k) for k in range(8)]
out = {}
def fly(k):
    out[k] = sim.simulate(plans[k], world, "generic", gusts=0.5, seed=k).history["position"].tobytes()
threads = [threading.Thread(target=fly, args=(k,)) for k in range(8)]
[t.start() for t in threads]; [t.join() for t in threads]
alone = {k: sim.simulate(plans[k], world, "generic", gusts=0.5, seed=k).history["position"].tobytes()
         for k in range(8)}
assert out == alone, "threads changed a flight"
s = pyhhpso._core.Simulator(world, pyhhpso.load_vehicle("generic"), 1.0)
tr = pyhhpso.make_trajectory(plans[0], "generic")
errors = []
def again():
    try:
        s.fly(tr)
    except RuntimeError as exc:
        errors.append(exc)
t = [threading.Thread(target=again) for _ in range(2)]
[x.start() for x in t]; [x.join() for x in t]
print("threads ok", len(errors))
"""


def run_case(hhpso: str, case: Case, folder: Path) -> str | None:
    """None when the case kept every promise, else why not."""
    for name in case.outputs:  # what an earlier case may have left (a file or a folder)
        if Path(name).is_dir():
            shutil.rmtree(name)
        else:
            Path(name).unlink(missing_ok=True)
    p = subprocess.Popen([hhpso, *case.args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         stdin=subprocess.DEVNULL, text=True, cwd=folder,
                         start_new_session=True, preexec_fn=_limit_memory)
    try:
        if case.signal_after is not None:
            time.sleep(case.signal_after)
            if case.group:
                os.killpg(p.pid, case.sig)
            else:
                p.send_signal(case.sig)
            sent = time.monotonic()
        out, err = p.communicate(timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        p.communicate()
        return "hung"
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
    code = p.returncode
    if code not in case.expect:
        return f"exit {code}, expected {case.expect}: {err.strip()[-200:]}"
    if "Traceback" in err:
        return "a traceback"
    if code == 2 and len(err.strip().splitlines()) != 1:
        return f"{len(err.strip().splitlines())} stderr lines"
    if code not in (0, 1) and any(Path(o).exists() for o in case.outputs):
        return "an output left behind"
    if case.signal_after is not None and time.monotonic() - sent > 2.0:
        return f"exited {time.monotonic() - sent:.1f} s after the signal"
    return None


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hhpso", default=shutil.which("hhpso") or "hhpso")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--verbose", action="store_true")
    args = ap.parse_args()
    python = str(Path(args.hhpso).with_name("python"))
    tallies: dict[str, Tally] = {}
    with tempfile.TemporaryDirectory(prefix="hhpso-attack-") as tmp:
        folder = Path(tmp)
        plan = str(folder / "plan.json")
        subprocess.run([args.hhpso, "plan", "--scenario", "1", "-o", plan], check=True,
                       capture_output=True)
        for case in cases(folder, plan):
            why = run_case(args.hhpso, case, folder)
            t = tallies.setdefault(case.surface, Tally())
            t.tried += 1
            if why:
                t.failed.append(f"{' '.join(case.args)} ({case.why or 'bad input'}): {why}")
        t = tallies.setdefault("API", Tally())
        for name, code in API_CASES.items():
            status, output = _python(python, API_PROGRAM, code)
            t.tried += 1
            if status != 0:
                t.failed.append(f"{name}: {output}")
        t = tallies.setdefault("threads", Tally())
        t.tried += 1
        status, output = _python(python, THREAD_PROGRAM, timeout=300)
        if status != 0 or "threads ok 1" not in output:
            t.failed.append(f"exit {status}: {output}")
    rows = [{"surface": s, "cases": t.tried, "failures": len(t.failed), "why": t.failed}
            for s, t in tallies.items()]
    if args.json:
        print(json.dumps(rows, indent=1))
    else:
        print("| surface | cases | failures |\n|---|---|---|")
        for r in rows:
            print(f"| {r['surface']} | {r['cases']} | {r['failures']} |")
        total = sum(r["cases"] for r in rows), sum(r["failures"] for r in rows)
        print(f"| all | {total[0]} | {total[1]} |")
        if args.verbose:
            for r in rows:
                for why in r["why"]:
                    print(f"- {r['surface']}: {why}")
    return 1 if any(r["failures"] for r in rows) else 0


if __name__ == "__main__":
    sys.exit(main())
