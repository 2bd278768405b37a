"""The fuzz target shared by the atheris harness, the crash-reproduction tests and the
bounded run in the test command.

``check_input(data)`` feeds one input through the scenario parser, the waypoint readers
and the evaluation, through the Python bindings, and checks what must hold for every input:

- the only error is ValueError (hhpso's InvalidInput, or the readers' ValueError) with a
  one-line message; anything else (TypeError, OverflowError, RecursionError, a crash) is a
  finding;
- every number an accepted scenario's evaluation or fitness returns is finite;
- strict success is never granted to a path that a dense sampling of its segments finds
  inside a no-fly zone or below the terrain by more than H_safe (the safety promise).

The flight side (tests/fuzz/flight_targets.py; the shared rules: fuzz_rules.py), with the
same rule on errors:

- vehicle profiles: an accepted profile with a body flies a short hover with a finite report;
- flight options (step, history rate, wind, settle time, gusts, seed, controller): a short
  flight is refused with ValueError or gives a finite report;
- LCM messages: a B-spline message is turned into a trajectory or refused with ValueError,
  and a SimServer fed the bytes on its channels never raises, gives one-line events and
  still flies a valid trajectory afterwards;
- exports: a trajectory of control points from the input is fitted with Crazyflie
  polynomials and sampled at a rate from the input, with finite output;
- bench options: the bench parsers and the ``hhpso bench`` option parsing (never a plan)
  refuse with a click usage error or a one-line ValueError.

The first byte picks the target (``data[0] % 16``), the rest is the input: 0-5 the scenario
parser (then the evaluation of a path derived from the input), 6 the waypoint JSON reader,
7 the CSV reader, 8 vehicle profiles, 9 flight options, 10 LCM messages, 11 exports,
12 bench options; 13-15 the scenario parser again (free for new targets: the shipped inputs
start with 0, 6 .. 12).
"""

from __future__ import annotations

import math
import os
import sys

import numpy as np

if __name__ == "__main__":
    import atheris

    # Coverage of the Python side of pyhhpso (the C++ core is not instrumented: GCC).
    with atheris.instrument_imports(include=["pyhhpso"]):
        import flight_targets  # inside the block: the pyhhpso modules it imports are instrumented

        import pyhhpso
        import pyhhpso.cli.main  # noqa: F401 - the CLI helpers, instrumented too
        from pyhhpso.io import files as hio
else:
    import flight_targets

    import pyhhpso
    from pyhhpso.io import files as hio
from flight_targets import _FLIGHT_SIDE
from fuzz_rules import Finding, _one_line, _scratch


def _finite_dict(d: dict, what: str) -> None:
    for key, value in d.items():
        if isinstance(value, float) and not math.isfinite(value):
            raise Finding(f"{what}: {key} = {value}")


def _path_from(data: bytes, s) -> np.ndarray:
    """A path of 2..12 waypoints from the input bytes, inside the map (mostly)."""
    rng = np.random.default_rng(int.from_bytes(data[-8:].ljust(8, b"\0"), "little"))
    n = 2 + len(data) % 11
    b = s.bounds
    lo = np.array([b.x_min, b.y_min, s.terrain.min_height])
    hi = np.array([b.x_max, b.y_max, b.z_max])
    inner = rng.uniform(lo, hi, size=(n - 2, 3)) if n > 2 else np.zeros((0, 3))
    return np.vstack([s.start, inner, s.goal])


def _dense_violation(s, w: np.ndarray) -> str | None:
    """A sampled point of the polyline inside a zone or below terrain + H_safe, if any."""
    t = np.linspace(0.0, 1.0, 257)
    for i in range(len(w) - 1):
        p = w[i] + np.outer(t, w[i + 1] - w[i])
        for k, zone in enumerate(s.no_fly_zones):
            inside = zone.contains(p)
            if inside.any():
                return f"segment {i} enters no_fly_zones[{k}] at {p[np.argmax(inside)].tolist()}"
        clearance = p[:, 2] - np.asarray(s.terrain.heights(p))
        if clearance.min() < s.limits.h_safe - 1e-9:
            return f"segment {i} is {clearance.min():.6g} m above the terrain"
    return None


def _check_scenario(text: str, data: bytes) -> None:
    try:
        s = pyhhpso.Scenario.from_json(text)
    except ValueError as exc:
        _one_line(exc)
        return
    if len(s.no_fly_zones) > 50 or len(s.radars) + len(s.missiles) > 200:
        return  # valid, but too slow for the dense oracle below
    w = _path_from(data, s)
    try:
        ev = pyhhpso.evaluate(s, w)
    except ValueError as exc:  # e.g. a waypoint outside the world box
        _one_line(exc)
        return
    _finite_dict(ev.to_dict(), "evaluate")
    if ev.strict_success:
        bad = _dense_violation(s, w)
        if bad:
            raise Finding(f"strict_success for a path whose {bad}")
    problem = pyhhpso.Problem(s)
    rng = np.random.default_rng(len(data))
    X = rng.uniform(problem.lower, problem.upper, size=(4, problem.dimension))
    f = problem.fitness_batch(X, 10.0)
    if not np.all(np.isfinite(f)):
        raise Finding(f"fitness_batch returned {f}")
    # The scenario survives its own round trip.
    again = pyhhpso.Scenario.from_json(s.to_json())
    if again.to_json() != s.to_json():
        raise Finding("to_json -> from_json -> to_json differs")


def check_input(data: bytes) -> None:
    """Run one fuzz input; raises Finding (or any unexpected exception) on a broken promise."""
    if not data:
        return
    target, body = data[0] % 16, data[1:]
    if target in _FLIGHT_SIDE:
        _FLIGHT_SIDE[target](body)
        return
    if target <= 5 or target >= 13:
        try:
            text = body.decode("utf-8")
        except UnicodeDecodeError:
            # Bytes that are not UTF-8 go through the file loader (which must name the file).
            path = os.path.join(_scratch(), "fuzz.json")
            with open(path, "wb") as f:
                f.write(body)
            try:
                pyhhpso.load_scenario(path)
            except ValueError as exc:
                _one_line(exc)
                if path not in str(exc):
                    raise Finding(f"file error does not name the file: {exc}") from None
            return
        _check_scenario(text, body)
        return
    try:
        text = hio.decode_text(body, "input")
        w = hio.parse_waypoints_json(text) if target == 6 else hio.parse_waypoints_csv(text)
    except ValueError as exc:
        _one_line(exc)
        return
    if w.dtype != np.float64 or w.ndim != 2 or w.shape[1] != 3 or not np.isfinite(w).all():
        raise Finding(f"reader returned {w!r}")


def main(argv: list[str]) -> None:
    """The atheris entry point: ``python tests/fuzz/harness.py [libFuzzer flags] CORPUS``."""
    ft = flight_targets
    for f in (check_input, _check_scenario, _path_from, _dense_violation, _finite_dict, _one_line,
              ft._check_vehicle, ft._check_flight_options, ft._check_lcm, ft._check_export, ft._check_bench,
              ft._finite_report, ft._bench_items):
        atheris.instrument_func(f)
    atheris.Setup(argv, check_input)
    atheris.Fuzz()


if __name__ == "__main__":
    main(sys.argv)
