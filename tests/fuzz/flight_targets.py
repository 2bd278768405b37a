"""The flight side of the fuzz target (tests/fuzz/harness.py dispatches to it by the first
byte: 8 vehicle profiles, 9 flight options, 10 LCM messages, 11 exports, 12 bench options),
with the same rule on errors: ValueError (or a click usage error) with a one-line message."""

from __future__ import annotations

import math
import os
import struct

import numpy as np
from fuzz_rules import Finding, _one_line, _scratch

import pyhhpso
from pyhhpso.bench import runner as bench_runner
from pyhhpso.flight import serve, sim
from pyhhpso.io import crazyflie

#: Outcomes a flight may end with (pyhhpso._core.Simulator).
OUTCOMES = {"completed", "crashed", "entered_zone", "left_map", "diverged"}
#: Simulated steps an input may take: a flight is a few thousand steps, so that an input
#: stays well under a second; longer ones within the limits are valid and only slow.
MAX_FUZZ_STEPS = 20000
#: Values the option decoders draw besides sensible ones: the edges every check must hold.
EXTREMES = (0.0, -1.0, 1e-300, 1e308, -1e308, math.nan, math.inf, -math.inf)


class _Bytes:
    """Reads numbers off the input, zeros once it is spent (so every input decodes)."""

    def __init__(self, data: bytes):
        self.data, self.at = data, 0

    def take(self, n: int) -> bytes:
        out = self.data[self.at:self.at + n]
        self.at += n
        return out.ljust(n, b"\0")

    def byte(self) -> int:
        return self.take(1)[0]

    def unit(self) -> float:
        """A number in [0, 1]."""
        return int.from_bytes(self.take(2), "little") / 65535.0

    def double(self) -> float:
        return struct.unpack("<d", self.take(8))[0]

    def value(self, low: float, high: float) -> float:
        """Mostly a number in [low, high]; one time in eight an extreme or raw bits."""
        pick = self.byte()
        if pick < 224:
            return low + (high - low) * self.unit()
        if pick < 248:
            return EXTREMES[pick % len(EXTREMES)]
        return self.double()

    def rest(self) -> bytes:
        return self.data[self.at:]


def _finite_report(report: dict, what: str) -> None:
    if report.get("outcome") not in OUTCOMES:
        raise Finding(f"{what}: outcome {report.get('outcome')!r}")
    for key in ("rms_tracking_error_m", "max_tracking_error_m", "flight_time_s"):
        value = report.get(key)
        if not (isinstance(value, float) and math.isfinite(value)):
            raise Finding(f"{what}: {key} = {value!r}")


def _short_hop(world, scale: float, length_vehicle_m: float = 2.0,
               body_radius_m: float = 0.0) -> np.ndarray:
    """Four control points (scenario metres) of a level hop about length_vehicle_m vehicle
    metres long, in the middle of the map, 10 scenario metres above the terrain or higher
    for a large body (``body_radius_m`` vehicle metres), below the ceiling."""
    b = world.bounds
    x, y = 0.5 * (b.x_min + b.x_max), 0.5 * (b.y_min + b.y_max)
    ground = world.terrain.height(x, y)
    z = min(ground + max(10.0, 3.0 * body_radius_m / scale), 0.5 * (ground + b.z_max))
    length = min(length_vehicle_m / scale, 0.2 * (b.x_max - b.x_min))
    return np.array([[x, y, z], [x + length / 3, y, z], [x + 2 * length / 3, y, z],
                     [x + length, y, z]])


def _check_vehicle(body: bytes) -> None:
    """A profile from a file of the bytes and from their text: a one-line ValueError, or a
    profile; one with a body flies a short hop with a finite report."""
    path = os.path.join(_scratch(), "vehicle.json")
    with open(path, "wb") as f:
        f.write(body)
    profiles = []
    try:
        profiles.append(pyhhpso.load_vehicle(path))
    except ValueError as exc:
        _one_line(exc)
    try:
        profiles.append(pyhhpso.VehicleProfile.from_json(body.decode("utf-8")))
    except UnicodeDecodeError:
        pass
    except ValueError as exc:
        _one_line(exc)
    for profile in profiles:
        again = pyhhpso.VehicleProfile.from_json(profile.to_json())
        if again.to_json() != profile.to_json():
            raise Finding("vehicle to_json -> from_json -> to_json differs")
    if not profiles or not profiles[0].has_body:
        return
    profile = profiles[0]
    world = pyhhpso.Scenario()
    try:
        trajectory = pyhhpso.make_trajectory(
            _short_hop(world, profile.scale, body_radius_m=profile.collision_radius), profile)
    except ValueError as exc:
        _one_line(exc)
        return
    if not math.isfinite(trajectory.duration) or (trajectory.duration + 0.5) / 1e-3 > MAX_FUZZ_STEPS:
        return  # a slow vehicle: valid, but too long a flight for an input
    try:
        simulator = pyhhpso._core.Simulator(world, profile, profile.scale, settle_time=0.5)
        report = simulator.fly(trajectory).to_dict()
    except ValueError as exc:
        _one_line(exc)
        return
    _finite_report(report, "vehicle hop")


def _check_flight_options(body: bytes) -> None:
    """A short flight with options decoded from the bytes: ValueError or a finite report."""
    r = _Bytes(body)
    vehicle = ("generic", "crazyflie")[r.byte() % 2]
    limits = pyhhpso.LIMITS
    step = r.value(limits["min_sim_step"] * 100, limits["max_sim_step"] / 5)
    history_rate = r.value(1.0, 500.0)
    wind = [r.value(-5.0, 5.0) for _ in range(3)]
    settle_time = r.value(0.0, 1.0)
    gusty, gusts = r.byte() % 2, r.value(0.0, 3.0)
    gusts = gusts if gusty else 0.0  # without gusts half the time: the plain flight
    gust_time = r.value(0.05, 5.0)
    seed = (int.from_bytes(r.take(8), "little", signed=True), 0, 2**64 - 1, 2**64, -1)[r.byte() % 5]
    pick = r.byte() % 4
    controller = (("",) + sim.CONTROLLERS)[pick] if pick < 3 else r.take(4).decode("latin-1")
    profile = pyhhpso.load_vehicle(vehicle)
    world = pyhhpso.Scenario()
    trajectory = pyhhpso.make_trajectory(_short_hop(world, profile.scale, 1.0), profile)
    steps = (trajectory.duration + settle_time) / step if step > 0 else math.inf
    in_limits = (limits["min_sim_step"] <= step <= limits["max_sim_step"]
                 and 0 <= settle_time <= limits["max_settle_time"])
    if in_limits and math.isfinite(steps) and steps > MAX_FUZZ_STEPS:
        return  # valid, only too slow for an input
    try:
        flown = pyhhpso._core.simulate_flight(
            world, trajectory, step=step, history_rate=history_rate, wind=wind,
            settle_time=settle_time, gust_intensity=gusts, gust_time_constant=gust_time,
            gust_seed=seed, controller=controller)
        report, history = flown.to_dict(), flown.history.to_dict()
    except ValueError as exc:
        _one_line(exc)
        return
    _finite_report(report, "flight")
    if len(history["t"]) > steps + 2:
        raise Finding(f"{len(history['t'])} history samples from {steps:.0f} steps")


def _bspline_events_check(events: list[dict]) -> None:
    for e in events:
        for key, value in e.items():
            if isinstance(value, str) and ("\n" in value or (key == "reason" and not value.strip())):
                raise Finding(f"SimServer event {key} is not one line: {value!r}")


def _check_lcm(body: bytes) -> None:
    """A B-spline message from the bytes: a trajectory or a one-line ValueError; when the
    first byte says so, a SimServer is fed the bytes on its channels and must serve on."""
    from pyhhpso.lcmtypes import lcmt_bspline

    mode, wire = (body[0], body[1:]) if body else (0, b"")
    if mode & 1:  # behind the right fingerprint, so that the fields themselves are fuzzed
        wire = lcmt_bspline._get_packed_fingerprint() + wire
    try:
        message = lcmt_bspline.decode(wire)
    except Exception:  # noqa: BLE001 - the generated decoder's own errors; the server's _decode
        message = None  # turns them into skipped events (checked below)
    trajectory = None
    if message is not None:
        try:
            trajectory = serve.trajectory_from_bspline(message, "generic")
        except ValueError as exc:
            _one_line(exc)
        else:
            if not (math.isfinite(trajectory.duration) and trajectory.duration >= 0):
                raise Finding(f"trajectory_from_bspline: duration {trajectory.duration}")
    if (mode & 6) != 6 or not os.environ.get("HHPSO_FUZZ_SERVER"):
        # The server part, a flight or two, on one input in four, and only when asked for:
        # under atheris it fails on inputs that pass alone (issue 22, not yet understood).
        return
    if trajectory is not None and trajectory.duration > 5.0:
        return  # a valid long trajectory: flown, but too slow for an input
    import lcm

    lc = lcm.LCM("memq://")
    world = pyhhpso.Scenario()
    server = serve.SimServer(lc, world, "generic")

    def deliver(channel: str, data: bytes) -> None:
        before = sum("trajectory" in e for e in server.events)
        lc.publish(channel, data)
        if channel == server.channels["bspline"]:
            server.serve(max_trajectories=before + 1, poll_ms=10)
        else:
            lc.handle_timeout(0)

    deliver(server.channels["summary"], wire[: len(wire) // 2])
    deliver(server.channels["bspline"], wire)
    _bspline_events_check(server.events)
    # A valid hop from where a completed flight left the vehicle (so no connecting leg, which
    # may be a plan), towards the map's middle; else from the map's middle.
    profile = server.profile
    hop = _short_hop(world, profile.scale, 1.0)
    if server.events[-1].get("outcome") == "completed":
        here = np.asarray(server.simulator.state()["position"]) / profile.scale
        toward = 1.0 if here[0] <= hop[0, 0] else -1.0
        hop = here + toward * (hop - hop[0])
    good = pyhhpso.make_trajectory(hop, profile)
    deliver(server.channels["bspline"], serve.bspline_message(good, 1).encode())
    _bspline_events_check(server.events)
    last = [e for e in server.events if "trajectory" in e][-1]
    if last["outcome"] != "completed":
        raise Finding(f"a valid trajectory after {wire[:40]!r}...: {last}")


def _check_export(body: bytes) -> None:
    """Control points from the bytes, a trajectory, its Crazyflie polynomials and samples at
    a rate from the bytes: a one-line ValueError, or finite output."""
    r = _Bytes(body)
    vehicle = ("generic", "crazyflie")[r.byte() % 2]
    n = 2 + r.byte() % 7
    points = np.array([[r.value(0.0, 30.0), r.value(0.0, 30.0), r.value(0.0, 20.0)]
                       for _ in range(n)])
    rate = r.value(1.0, 500.0)
    # Up to 8 of the firmware's 31 pieces: a fit's refinements cost seconds for a long
    # trajectory with sharp turns, valid but too slow for an input.
    max_pieces = 8 - r.byte() % 8
    try:
        trajectory = pyhhpso.make_trajectory(points, vehicle)
    except ValueError as exc:
        _one_line(exc)
        return
    duration = trajectory.duration
    if not (math.isfinite(duration) and duration >= 0):
        raise Finding(f"make_trajectory: duration {duration}")
    if duration <= 10.0:  # a longer fit is valid, only slow (the cap is checked before work)
        try:
            poly = crazyflie.fit_polynomials(trajectory, max_pieces=max_pieces)
        except ValueError as exc:
            _one_line(exc)
        else:
            if not (np.isfinite(poly.coefficients).all() and np.isfinite(poly.durations).all()):
                raise Finding("fit_polynomials: non-finite coefficients")
    if math.isfinite(rate) and rate > 0 and duration * rate > 1e5:
        return  # samples within the limit are valid, only slow
    try:
        samples = trajectory.sample_at_rate(rate)
    except ValueError as exc:
        _one_line(exc)
        return
    for key, value in samples.items():
        if not np.isfinite(np.asarray(value)).all():
            raise Finding(f"sample_at_rate({rate}): non-finite {key}")


#: The bench command's options the fuzzer sets (never --help: it prints).
BENCH_OPTIONS = ("--runs", "--jobs", "--seed-base", "-o", "--scenarios", "--algorithms",
                 "--mode", "--json", "--ray")


def _bench_items(text: str) -> str:
    """The scenario list with every file name moved into the scratch folder: the fuzzer
    never reads a device or a FIFO of this machine."""
    items = []
    for item in text.split(","):
        if "/" in item or item.strip().startswith("."):
            item = os.path.join(_scratch(), "bench", item.replace("/", "_").lstrip("."))
        items.append(item)
    return ",".join(items)


def _check_bench(body: bytes) -> None:
    """The bench parsers on text from the bytes, and the bench command's option parsing
    (click's make_context: callbacks run, the command does not)."""
    import click

    from pyhhpso.cli.bench import command

    text = body.decode("utf-8", errors="replace")
    first, _, rest = text.partition("\n")
    os.makedirs(os.path.join(_scratch(), "bench"), exist_ok=True)
    with open(os.path.join(_scratch(), "bench", "s.json"), "w", encoding="utf-8") as f:
        f.write(rest)  # a scenario file the list may name (s.json after the move)
    for parse, arg in ((bench_runner.parse_algorithms, first), (bench_runner.parse_modes, first),
                       (bench_runner.load_scenarios, _bench_items(first))):
        try:
            parse(arg)
        except ValueError as exc:
            _one_line(exc)
    args = []
    for line in rest.split("\n"):
        if not line:
            continue
        option = BENCH_OPTIONS[ord(line[0]) % len(BENCH_OPTIONS)]
        value = line[1:]
        if option == "--scenarios":
            value = _bench_items(value)
        elif option == "-o" and ("/" in value or value.startswith(".")):
            value = os.path.join(_scratch(), "out", value.replace("/", "_"))
        args += [option] if option == "--json" else [option, value]
    try:
        with command.make_context("bench", args):
            pass
    except click.UsageError as exc:
        _one_line(exc)
    except ValueError as exc:
        _one_line(exc)


_FLIGHT_SIDE = {8: _check_vehicle, 9: _check_flight_options, 10: _check_lcm, 11: _check_export,
                12: _check_bench}
