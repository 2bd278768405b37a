"""`hhpso sim serve` (pyhhpso.flight.serve): the exchange in one process over memq:// (the
server loop in a thread, plans published, states received, a trajectory replacing the one
in flight, then stopped); the two processes over UDP multicast in a private network
namespace; SIGTERM / SIGINT end it with 143 / 130 and one line; bad options exit 2."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest
from clitools import assert_one_line_error, hhpso_executable, run_script

import pyhhpso
from pyhhpso.flight import sim
from pyhhpso.flight.serve import (
    SimServer,
    bspline_message,
    connecting_leg,
    straight_leg_is_clear,
    trajectory_from_bspline,
)

lcm = pytest.importorskip("lcm")
pytestmark = [
    pytest.mark.skipif(not pyhhpso._core.HAVE_LCM, reason="pyhhpso built without LCM"),
    pytest.mark.skipif(not sim.HAVE_SIM, reason="pyhhpso built without hhpso::sim (ODE)"),
]

from pyhhpso.lcmtypes import lcmt_plan_summary, lcmt_vehicle_state  # noqa: E402
from test_lcm_export import _namespace_or_skip  # noqa: E402


def _publish_plan(lc, result, utime):
    """What `hhpso plan --lcm-url` publishes that the server reads: summary, B-spline."""
    summary = lcmt_plan_summary()
    summary.utime, summary.scenario, summary.algorithm = utime, result.scenario, result.algorithm
    summary.seed, summary.success = result.seed, result.success
    summary.strict_success = result.strict_success
    lc.publish("HHPSO_TRAJECTORY_SUMMARY", summary.encode())
    tr = pyhhpso.make_trajectory(result, "generic")
    lc.publish("HHPSO_TRAJECTORY_BSPLINE", bspline_message(tr, utime).encode())
    return tr


def test_bspline_message_gives_back_the_trajectory():
    result = pyhhpso.plan("scenario2", seed=1)
    sent = pyhhpso.make_trajectory(result, "generic")
    back = trajectory_from_bspline(bspline_message(sent), "generic")
    assert back.duration == sent.duration
    np.testing.assert_array_equal(back.control_points, sent.control_points)
    # The same geometry timed for another vehicle, at its scale.
    cf = trajectory_from_bspline(bspline_message(sent), "crazyflie")
    np.testing.assert_allclose(cf.control_points, sent.control_points * 0.1, rtol=1e-12)
    bad = bspline_message(sent)
    bad.scale = 0.0
    with pytest.raises(ValueError, match="scale"):
        trajectory_from_bspline(bad)


def test_connecting_legs_go_around_what_blocks_the_straight_line():
    world = pyhhpso.load_scenario("scenario4")
    start, goal = np.asarray(world.start), np.asarray(world.goal)
    assert not straight_leg_is_clear(world, goal, start)  # zones lie between
    leg, kind = connecting_leg(world, goal, start, "generic", 1.0, seed=0)
    assert kind == "planned"
    np.testing.assert_allclose(leg.control_points[0], goal)
    np.testing.assert_allclose(leg.control_points[-1], start)
    up = start + [0.0, 0.0, 5.0]
    leg, kind = connecting_leg(world, start, up, "generic", 1.0)
    assert kind == "straight" and leg.length == pytest.approx(5.0)
    assert leg.initial_speed == 0.0  # from rest when no velocity is given


def test_connecting_legs_start_from_the_vehicles_speed_along_them():
    world = pyhhpso.load_scenario("scenario4")
    start = np.asarray(world.start)
    up = start + [0.0, 0.0, 5.0]
    climbing, _ = connecting_leg(world, start, up, "generic", 1.0, velocity=(0.3, 0.0, 1.2))
    assert climbing.initial_speed == pytest.approx(1.2)  # the part along the leg
    assert climbing.sample([0.0])["velocity"][0] == pytest.approx([0.0, 0.0, 1.2])
    from_rest, _ = connecting_leg(world, start, up, "generic", 1.0)
    assert climbing.duration < from_rest.duration
    sinking, _ = connecting_leg(world, start, up, "generic", 1.0, velocity=(0.0, 0.0, -1.0))
    assert sinking.initial_speed == 0.0  # moving away: from rest along it


def test_serve_in_one_process_over_memq():
    lc = lcm.LCM("memq://")
    events, states = [], []
    server = SimServer(lc, None, "generic", state_rate=20.0, on_event=events.append)
    first, second = pyhhpso.plan("scenario1", seed=0), pyhhpso.plan("scenario1", seed=1)
    replaced = []

    def on_state(channel, data):
        m = lcmt_vehicle_state.decode(data)
        states.append(m)
        # Mid-flight, after 2 s of the first trajectory, the second one arrives.
        if m.trajectory == 0 and m.t >= 2.0 and not replaced:
            replaced.append(_publish_plan(lc, second, 2))

    lc.subscribe("HHPSO_STATE", on_state)
    thread = threading.Thread(target=server.serve, daemon=True)
    thread.start()
    _publish_plan(lc, first, 1)
    end = time.monotonic() + 120
    while len(events) < 2 and time.monotonic() < end and thread.is_alive():
        time.sleep(0.05)
    server.stop()
    thread.join(10)
    assert not thread.is_alive()
    assert [e["trajectory"] for e in events] == [0, 1], events
    a, b = events
    assert a["outcome"] == "replaced" and a["scenario"] == "scenario1" and a["seed"] == 0
    assert a["flight_time_s"] == pytest.approx(2.0, abs=0.06)
    assert b["outcome"] == "completed" and b["reached_goal"] and b["seed"] == 1
    assert b["connecting"]["kind"] in ("straight", "planned")
    assert b["max_tracking_error_m"] < 1.0
    assert b["duration_s"] == replaced[0].duration
    # The states, heartbeats among them: numbered without a gap, utime rising; in flight
    # the legs in order, and no jump in position where a flight hands over to the next
    # (fly_on flies on from the state).
    assert [m.sequence for m in states] == list(range(len(states)))
    assert np.all(np.diff([m.utime for m in states]) > 0)
    assert states[0].idle and states[0].trajectory == -1  # the server was there first
    states = [m for m in states if not m.idle]
    legs = [(m.trajectory, m.connecting) for m in states]
    assert legs == sorted(legs, key=lambda leg: (leg[0], not leg[1]))
    assert {(0, False), (1, True), (1, False)} == set(legs)
    p = np.array([m.position for m in states])
    assert np.linalg.norm(np.diff(p, axis=0), axis=1).max() < 2 * 5.0 / 20.0
    np.testing.assert_allclose(p[-1], second.waypoints[-1], atol=0.5)
    assert states[-1].sequence + 1 == b["states_published"]


def test_serve_publishes_a_heartbeat_between_flights():
    """Before the first flight and after one, the state channel carries idle states at the
    heartbeat rate: the vehicle where the flight left it, at rest, utime rising."""
    lc = lcm.LCM("memq://")
    events, states = [], []
    server = SimServer(lc, None, "generic", state_rate=20.0, heartbeat_rate=20.0,
                       on_event=events.append)
    lc.subscribe("HHPSO_STATE", lambda channel, data: states.append(
        (time.monotonic(), lcmt_vehicle_state.decode(data))))
    thread = threading.Thread(target=server.serve, daemon=True)
    thread.start()

    def beats_after(since: float, count: int, timeout: float = 60.0) -> list:
        end = time.monotonic() + timeout
        while time.monotonic() < end and thread.is_alive():
            beats = [m for at, m in list(states) if m.idle and at >= since]
            if len(beats) >= count:
                return beats
            time.sleep(0.02)
        raise AssertionError(f"fewer than {count} heartbeats")

    start = time.monotonic()
    before = beats_after(start, 5)
    assert all(m.trajectory == -1 and not m.connecting for m in before)
    assert all(list(m.position) == [0.0, 0.0, 0.0] and list(m.quaternion) == [1.0, 0.0, 0.0, 0.0]
               for m in before)
    plan = pyhhpso.plan("scenario1", seed=0)
    sent = _publish_plan(lc, plan, 1)
    end = time.monotonic() + 120
    while not events and time.monotonic() < end and thread.is_alive():
        time.sleep(0.02)
    after_flight = time.monotonic()
    after = beats_after(after_flight, 6)
    server.stop()
    thread.join(10)
    assert not thread.is_alive()
    assert events[0]["outcome"] == "completed"
    # After the flight: trajectory 0, at rest where it ended (the end of the trajectory).
    end_state = np.array(after[-1].position)
    np.testing.assert_allclose(end_state, sent.sample([sent.duration])["position"][0], atol=0.1)
    assert all(m.trajectory == 0 for m in after)
    assert max(np.linalg.norm(m.velocity) for m in after) < 0.05
    assert np.all(np.diff([m.t for m in after]) > 0)  # idle seconds
    # One clock for all: flight states and heartbeats rise together.
    everything = [m for _, m in states]
    assert [m.sequence for m in everything] == list(range(len(everything)))
    assert np.all(np.diff([m.utime for m in everything]) > 0)
    flying = [m for m in everything if not m.idle]
    assert flying and everything.index(flying[0]) > 0 and everything[-1].idle


def test_serve_skips_a_plan_for_another_scenario():
    lc = lcm.LCM("memq://")
    events = []
    server = SimServer(lc, "scenario2", "generic", on_event=events.append)
    _publish_plan(lc, pyhhpso.plan("scenario1", seed=0), 5)
    assert server.serve(max_trajectories=1) == events
    assert events[0]["outcome"] == "skipped" and "scenario2" in events[0]["reason"]


def test_two_processes_over_udp_multicast(tmp_path):
    """`hhpso sim serve` and `hhpso plan --lcm-url` in two processes and a state listener in
    a third, inside a private network namespace with loopback multicast; SIGTERM then ends
    the server with 143 and one line."""
    _namespace_or_skip()
    url = "udpm://239.255.76.67:7667?ttl=0"
    hhpso = hhpso_executable()
    out, err, got, ready = (tmp_path / n for n in ("serve.out", "serve.err", "states.json",
                                                   "ready"))
    listener = textwrap.dedent(f"""\
        import json, sys, time, lcm
        from pyhhpso.lcmtypes import lcmt_vehicle_state
        lc, seen = lcm.LCM("{url}"), []
        def on_state(ch, d):  # the flight states, not the heartbeats before it
            m = lcmt_vehicle_state.decode(d)
            if not m.idle:
                seen.append(m.t)
        lc.subscribe("HHPSO_STATE", on_state)
        open("{ready}", "w").close()
        end = time.time() + 60
        while len(seen) < 20 and time.time() < end:
            lc.handle_timeout(200)
        json.dump(seen, open("{got}", "w"))
        """)
    script = textwrap.dedent(f"""\
        set -e
        ip link set lo up multicast on
        ip route add 224.0.0.0/4 dev lo
        "{hhpso}" sim serve --lcm-url "{url}" --json --realtime >"{out}" 2>"{err}" &
        server=$!
        for i in $(seq 1 300); do grep -q listening "{err}" && break; sleep 0.1; done
        "{sys.executable}" -c '{listener}' &
        states=$!
        for i in $(seq 1 300); do [ -f "{ready}" ] && break; sleep 0.1; done
        "{hhpso}" plan --scenario 2 --seed 3 --lcm-url "{url}" >/dev/null
        wait $states
        kill -TERM $server
        set +e
        wait $server
        echo "server exit $?"
        """)
    # Not from the repository root, where the source folder pyhhpso/ would be imported.
    p = subprocess.run(["unshare", "-n", "sh", "-c", script], capture_output=True, text=True,
                       timeout=180, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert "server exit 143" in p.stdout, (p.stdout, err.read_text())
    seen = json.loads(got.read_text())
    assert len(seen) >= 20 and np.all(np.diff(seen) > 0)
    lines = err.read_text().strip().splitlines()
    assert lines[-1] == "Error: interrupted by SIGTERM" and "Traceback" not in err.read_text()
    # Ended in mid-flight (in real time the flight lasts half a minute): no line for it.
    assert out.read_text() == ""


@pytest.mark.parametrize("sig, code, name", [(signal.SIGTERM, 143, "SIGTERM"),
                                             (signal.SIGINT, 130, "SIGINT")])
def test_signals_end_serve_with_one_line(sig, code, name):
    p = subprocess.Popen([hhpso_executable(), "sim", "serve", "--lcm-url", "memq://",
                          "--scenario", "1"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    try:
        ready = p.stderr.readline()
        assert "listening" in ready, ready
        p.send_signal(sig)
        out, err = p.communicate(timeout=30)
    finally:
        if p.poll() is None:
            p.kill()
    assert p.returncode == code, err
    assert err.strip().splitlines() == [f"Error: interrupted by {name}"] and out == ""


@pytest.mark.parametrize("args, fragment", [
    (["--lcm-url", "bogus"], "bogus"),
    (["--lcm-url", "tcpq://127.0.0.1:1"], "tcpq"),
    (["--lcm-url", "memq://", "--state-rate", "0"], "--state-rate"),
    (["--lcm-url", "memq://", "--state-rate", "-1"], "--state-rate"),
    (["--lcm-url", "memq://", "--step", "0"], "--step"),
    (["--lcm-url", "memq://", "--vehicle", "nosuch"], "nosuch"),
    (["--lcm-url", "memq://", "--scenario", "9"], "9"),
    ([], "--lcm-url"),
])
def test_bad_serve_options_are_one_line(args, fragment):
    r = run_script("sim", "serve", *args)
    assert_one_line_error(r, fragment)
    assert os.environ.get("HHPSO_DEBUG") is None


def test_serve_survives_anything_on_the_wire():
    """Random and mutated messages of every type on the server's channels (truncated,
    corrupted, inconsistent, non-finite, off the map, under the terrain, in a zone): each is
    one skipped event, and the server still flies a valid trajectory after all of them, and
    after an off-map one (which never poisons the next)."""
    from pyhhpso.lcmtypes import lcmt_bspline, lcmt_trajectory, lcmt_trajectory_setpoint

    lc = lcm.LCM("memq://")
    events = []
    server = SimServer(lc, "scenario1", "generic", on_event=events.append)
    result = pyhhpso.plan("scenario1", seed=0)
    good = bspline_message(pyhhpso.make_trajectory(result, "generic"), 1)
    rng = np.random.default_rng(7)
    flown = [0]

    def deliver(channel: str, data: bytes, trajectory: bool = True) -> dict | None:
        lc.publish(channel, data)
        if not trajectory:  # a summary: handled with the next trajectory
            lc.handle_timeout(0)
            return None
        flown[0] += 1
        server.serve(max_trajectories=flown[0], poll_ms=10)
        return [e for e in events if "trajectory" in e][-1]

    def variant(**fields):
        m = lcmt_bspline.decode(good.encode())
        for k, v in fields.items():
            setattr(m, k, v)
        return m

    control = np.asarray(good.control_points)
    bad_messages = [
        variant(num_knots=-1, knots=[]), variant(num_knots=10**6), variant(degree=2),
        variant(scale=0.0), variant(scale=float("nan")), variant(scale=1e308),
        variant(num_control_points=3), variant(knots=list(np.linspace(0, 1, good.num_knots))),
        variant(control_points=(control + [5000.0, 0, 0]).tolist()),   # 5 km off the map
        variant(control_points=(control - [0, 0, 30.0]).tolist()),     # 30 m underground
        variant(control_points=(control * [1, 1, float("nan")]).tolist()),
        variant(control_points=(control * 1e300).tolist()),
    ]
    bad_bytes = []
    for m in bad_messages:
        try:
            bad_bytes.append(m.encode())
        except Exception:  # noqa: BLE001 - an inconsistent message the encoder refuses
            continue
    wire = good.encode()
    for _ in range(60):  # truncations, flipped bytes, random bodies behind the fingerprint
        cut = int(rng.integers(0, len(wire)))
        bad_bytes.append(wire[:cut])
        flipped = bytearray(wire)
        for i in rng.integers(0, len(wire), size=int(rng.integers(1, 8))):
            flipped[i] = int(rng.integers(0, 256))
        bad_bytes.append(bytes(flipped))
        bad_bytes.append(wire[:8] + rng.bytes(int(rng.integers(0, 400))))
    other = [lcmt_trajectory().encode(), lcmt_trajectory_setpoint().encode(),
             lcmt_vehicle_state().encode(), lcmt_plan_summary().encode(), b"", b"\x00" * 3]
    bad_bytes += other

    first = deliver("HHPSO_TRAJECTORY_BSPLINE", good.encode())
    assert first["outcome"] == "completed", first
    outcomes = set()
    for data in bad_bytes:
        e = deliver("HHPSO_TRAJECTORY_BSPLINE", data)
        outcomes.add(e["outcome"])
        assert e["outcome"] != "skipped" or "\n" not in e["reason"], e
        deliver("HHPSO_TRAJECTORY_SUMMARY", rng.bytes(int(rng.integers(0, 64))), trajectory=False)
    assert "skipped" in outcomes
    for _ in range(2):  # a valid one after all that, and after an off-map one
        e = deliver("HHPSO_TRAJECTORY_BSPLINE", good.encode())
        assert e["outcome"] == "completed" and e["reached_goal"], e
        e = deliver("HHPSO_TRAJECTORY_BSPLINE", bad_messages[8].encode())
        assert e["outcome"] == "skipped" and "left_map" in e["reason"], e
    assert any(e.get("message") == "lcmt_plan_summary" for e in events)
