"""A simulated vehicle driven over LCM (``hhpso sim serve``): it listens on the trajectory
channels that ``hhpso plan --lcm-url`` publishes, flies each trajectory it receives from
where it is, and publishes its state (:mod:`pyhhpso.flight.lcm_state`) while it flies.

What is flown: the B-spline of ``BASE_BSPLINE`` (the exact geometry, in the sender's
vehicle metres), brought back to scenario metres and timed for the server's own vehicle
(:class:`pyhhpso.Trajectory`), so a ``generic`` sender and a ``generic`` server fly the very
trajectory published, and a ``crazyflie`` server flies the same path at its own scale and
limits. The ``BASE_SUMMARY`` sent just before it names the scenario and the planner.

* The first trajectory is flown from its start (the vehicle placed there at rest).
* A later one is flown on from the current state: when the vehicle is more than half a
  scenario metre from the trajectory's start it first flies a connecting leg there, a
  straight line when that line keeps clear of the terrain and the no-fly zones, else a
  path planned with HHPSO from the current position to the start.
* A trajectory arriving during a flight replaces the current one: the flight stops at the
  next state callback and the new trajectory is flown on from there.
* After a crash or a divergence the next trajectory starts afresh from its own start.
* Between flights (and before the first) the server publishes a heartbeat on the state
  channel at ``heartbeat_rate`` Hz of wall time: the state the last flight left, flagged
  ``idle`` (``lcmt_vehicle_state.idle``), so a listener knows the vehicle is there and at
  rest; before the first flight it carries trajectory -1 and a zero state.
* Whatever arrives on the wire, the server serves on: a message that does not decode, a
  trajectory with an inconsistent or non-finite field, one for another scenario, or one
  that starts off the map, under the terrain or in a zone is skipped with a one-line reason
  (an event), and leaves the vehicle as it was.

Each trajectory ends with one event (a dict) given to ``on_event``: its number, outcome
(completed, replaced, skipped, or the flight's own: crashed, entered_zone, left_map, diverged), the connecting leg, the tracking errors,
the final distance and the plan's summary.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable

import numpy as np

from .. import _core
from ..io.lcm import DEFAULT_CHANNEL, channels
from ..scenarios import load_scenario
from ..trajectory import VehicleLike, load_vehicle, make_trajectory, path_speed_at_start
from .lcm_state import DEFAULT_STATE_CHANNEL, DEFAULT_STATE_RATE_HZ, StatePublisher, check_rate, open_lcm

#: Closer than this to a trajectory's start (scenario metres), no connecting leg is flown.
START_TOLERANCE = 0.5
#: The degree of every hhpso B-spline (cubic, clamped).
DEGREE = 3
#: Spacing of the points at which a straight connecting leg is checked against the zones.
ZONE_CHECK_SPACING = 0.1
#: Heartbeats a second between flights (wall time).
DEFAULT_HEARTBEAT_RATE_HZ = 1.0


def trajectory_from_bspline(message, vehicle: VehicleLike = "generic",
                            scale: float | None = None) -> _core.Trajectory:
    """The trajectory of an ``lcmt_bspline`` message, timed for ``vehicle`` (at its scale,
    or ``scale``); ValueError naming the field of a malformed message."""
    if message.degree != DEGREE:
        raise ValueError(f"lcmt_bspline degree must be {DEGREE}, got {message.degree}")
    if not (message.scale > 0 and np.isfinite(message.scale)):
        raise ValueError(f"lcmt_bspline scale must be > 0, got {message.scale}")
    control = np.asarray(message.control_points, dtype=np.float64).reshape(-1, 3)
    if len(control) != message.num_control_points:
        raise ValueError(f"lcmt_bspline num_control_points is {message.num_control_points}, "
                         f"got {len(control)} points")
    if message.num_knots != len(control) + DEGREE + 1:
        raise ValueError(f"lcmt_bspline num_knots must be num_control_points + {DEGREE + 1} = "
                         f"{len(control) + DEGREE + 1}, got {message.num_knots}")
    trajectory = _core.Trajectory(control / message.scale, load_vehicle(vehicle), scale)
    # What is flown is the clamped uniform B-spline of the control points: other knots
    # would draw another curve than the one flown.
    knots = np.asarray(message.knots, dtype=np.float64)
    if not np.allclose(knots, trajectory.knots, rtol=0.0, atol=1e-9):
        raise ValueError(f"lcmt_bspline knots must be the clamped uniform knots of "
                         f"{len(control)} control points, got {np.round(knots, 6).tolist()}")
    return trajectory


def bspline_message(trajectory: _core.Trajectory, utime: int = 0):
    """The ``lcmt_bspline`` of a trajectory (what ``hhpso plan --lcm-url`` publishes)."""
    from ..lcmtypes import lcmt_bspline

    m = lcmt_bspline()
    m.utime, m.degree = int(utime), DEGREE
    knots = np.asarray(trajectory.knots, dtype=np.float64)
    control = np.asarray(trajectory.control_points, dtype=np.float64)
    m.num_knots, m.knots = len(knots), knots.tolist()
    m.num_control_points, m.control_points = len(control), control.tolist()
    m.duration_s, m.scale = float(trajectory.duration), float(trajectory.scale)
    return m


def straight_leg_is_clear(world: _core.Scenario, a, b) -> bool:
    """Whether the straight segment a -> b (scenario metres) stays above the terrain (by
    half the lower of h_safe and the endpoints' own clearance) and out of every zone."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    terrain = world.terrain
    ends = min(a[2] - terrain.height(a[0], a[1]), b[2] - terrain.height(b[0], b[1]))
    margin = 0.5 * max(0.0, min(world.limits.h_safe, ends))
    if terrain.min_clearance_along(a, b) <= margin:
        return False
    count = max(2, int(np.ceil(np.linalg.norm(b - a) / ZONE_CHECK_SPACING)) + 1)
    points = np.linspace(a, b, count)
    return not any(bool(np.any(zone.contains(points))) for zone in world.no_fly_zones)


def connecting_leg(world: _core.Scenario, a, b, vehicle: VehicleLike, scale: float,
                   seed: int = 0, velocity=None) -> tuple[_core.Trajectory, str]:
    """A trajectory from a to b (scenario metres) for the vehicle and its kind: "straight"
    when the segment is clear, else "planned" (HHPSO from a to b with ``seed``). Timed from
    the vehicle's ``velocity`` (vehicle m/s; None: at rest): its part along the leg's start
    (:func:`pyhhpso.trajectory.path_speed_at_start`), so a vehicle in flight flies on.
    ValueError when no clear leg is found."""
    from ..planner import plan

    profile = load_vehicle(vehicle)
    if straight_leg_is_clear(world, a, b):
        control = np.linspace(a, b, 4)
        speed = 0.0 if velocity is None else path_speed_at_start(velocity, control)
        return _core.Trajectory(control, profile, scale, initial_speed=speed), "straight"
    leg_world = world.copy()
    leg_world.start, leg_world.goal = np.asarray(a, float), np.asarray(b, float)
    result = plan(leg_world, seed=seed)
    if not result.strict_success:
        raise ValueError(f"no clear connecting leg from {np.round(a, 2).tolist()} to "
                         f"{np.round(b, 2).tolist()} (the straight line is blocked and the "
                         "planned one does not succeed)")
    speed = 0.0 if velocity is None else path_speed_at_start(velocity, result.control_points)
    return make_trajectory(result, profile, scale, initial_speed=speed), "planned"


class SimServer:
    """The serving loop of ``hhpso sim serve`` (see the module's documentation).

    ``lcm_or_url`` is an LCM URL or an ``lcm.LCM`` (a ``memq://`` one shared with the
    publisher in the same process). ``scenario`` defaults to the one the first plan's
    summary names. Run :meth:`serve` (in any thread); :meth:`stop` ends it from another.
    ``heartbeat_rate`` (Hz, > 0): idle states published between flights.
    """

    def __init__(self, lcm_or_url, scenario=None, vehicle: VehicleLike = "generic", *,
                 channel: str = DEFAULT_CHANNEL, state_channel: str = DEFAULT_STATE_CHANNEL,
                 state_rate: float = DEFAULT_STATE_RATE_HZ, realtime: bool = False,
                 step: float = 0.001, wind=None, seed: int = 0,
                 heartbeat_rate: float = DEFAULT_HEARTBEAT_RATE_HZ,
                 on_event: Callable[[dict], None] | None = None) -> None:
        if not isinstance(channel, str) or not channel:
            raise ValueError(f"trajectory channel must be a non-empty name, got {channel!r}")
        self.state_rate = check_rate(state_rate, "state_rate")
        self.heartbeat_rate = check_rate(heartbeat_rate, "heartbeat_rate")
        if getattr(_core, "HAVE_SIM", False):  # the core's check, before anything is opened
            _core.check_sim_options(step=step, wind=wind)
        self.profile = load_vehicle(vehicle)
        self.world = None if scenario is None else (
            scenario if isinstance(scenario, _core.Scenario) else load_scenario(scenario))
        self.lc = open_lcm(lcm_or_url) if isinstance(lcm_or_url, str) else lcm_or_url
        self.channels = channels(channel)
        self.publisher = StatePublisher(self.lc, self.profile.name, self.profile.scale,
                                        state_channel, realtime)
        self.step, self.wind, self.seed = float(step), wind, int(seed)
        self.on_event = on_event
        self.events: list[dict] = []
        self.simulator: _core.Simulator | None = None
        self._placed = False        # the vehicle flies (no crash or divergence since placed)
        self._pending = None        # (bspline message, summary) waiting to be flown
        self._summary = None        # the last summary received
        self._count = 0             # trajectories received
        self._failures = 0          # LCM waits failed in a row
        self._last_flown = -1       # the number of the last trajectory flown
        self._next_heartbeat = time.monotonic()  # due at once: the server is there
        self._stop = threading.Event()
        self.lc.subscribe(self.channels["bspline"], self._on_bspline)
        self.lc.subscribe(self.channels["summary"], self._on_summary)

    # --- LCM handlers -----------------------------------------------------------------
    def _on_summary(self, channel: str, data: bytes) -> None:
        from ..lcmtypes import lcmt_plan_summary

        self._summary, reason = _decode(lcmt_plan_summary, data)
        if reason:
            self._emit({"message": "lcmt_plan_summary", "outcome": "skipped", "reason": reason})

    def _on_bspline(self, channel: str, data: bytes) -> None:
        from ..lcmtypes import lcmt_bspline

        summary = self._summary
        self._summary = None
        message, reason = _decode(lcmt_bspline, data)
        if reason:
            self._emit({"trajectory": self._count, "outcome": "skipped", "reason": reason})
            self._count += 1
            return
        if summary is not None and summary.utime != message.utime:
            summary = None  # not the same plan's
        if self._pending is not None:  # never flown: replaced before it started
            self._emit(self._skipped(self._pending, "replaced by a newer trajectory before "
                                                    "it was flown"))
        self._pending = (self._count, message, summary)
        self._count += 1

    # --- the loop ---------------------------------------------------------------------
    def stop(self) -> None:
        """End :meth:`serve` (from another thread or a callback): the current flight stops
        at its next state callback."""
        self._stop.set()

    @property
    def stopped(self) -> bool:
        return self._stop.is_set()

    def serve(self, max_trajectories: int | None = None, poll_ms: int = 100) -> list[dict]:
        """Receive and fly trajectories until :meth:`stop` (or ``max_trajectories``
        trajectory events); returns the events (a summary that does not decode is an event
        without a ``trajectory`` number)."""
        while not self._stop.is_set():
            if max_trajectories is not None and \
                    sum("trajectory" in e for e in self.events) >= max_trajectories:
                break
            if self._pending is None:
                self._idle(poll_ms)
                continue
            job, self._pending = self._pending, None
            self._emit(self._fly(*job))
        return self.events

    def _idle(self, poll_ms: int) -> None:
        """Between flights: a heartbeat when one is due, then wait for what arrives until
        the next one (at most poll_ms)."""
        now = time.monotonic()
        if now >= self._next_heartbeat:
            state = self.simulator.state() if self.simulator is not None else None
            self.publisher.heartbeat(state, self._last_flown)
            period = 1.0 / self.heartbeat_rate
            # On the beat's grid; a beat missed (a long handler) is not made up.
            self._next_heartbeat = max(self._next_heartbeat + period, now)
        wait_ms = (self._next_heartbeat - time.monotonic()) * 1e3
        self._wait(max(0, min(poll_ms, int(wait_ms) + 1)))

    def _wait(self, poll_ms: int) -> None:
        """Handle what arrives within poll_ms. A signal interrupts the wait with an OSError
        (EINTR) and its Python handler runs right after; only lasting failures are raised."""
        try:
            self.lc.handle_timeout(poll_ms)
            self._failures = 0
        except OSError:
            self._failures += 1
            if self._failures >= 10:
                raise OSError("LCM stopped working: lcm_handle_timeout() failed 10 times "
                              "in a row") from None

    def _emit(self, event: dict) -> None:
        self.events.append(event)
        if self.on_event is not None:
            self.on_event(event)

    def _skipped(self, job, reason: str) -> dict:
        number, _, summary = job
        return dict(self._summary_fields(summary), trajectory=number, outcome="skipped",
                    reason=reason)

    @staticmethod
    def _summary_fields(summary) -> dict:
        if summary is None:
            return {}
        return {"scenario": summary.scenario, "algorithm": summary.algorithm,
                "seed": int(summary.seed), "plan_strict_success": bool(summary.strict_success)}

    def _world_for(self, summary):
        if self.world is not None:
            if summary is not None and summary.scenario and summary.scenario != self.world.name:
                raise ValueError(f"planned for {summary.scenario!r}, this server flies "
                                 f"{self.world.name!r}")
            return self.world
        if summary is None or not summary.scenario:
            raise ValueError("no scenario: the plan's summary did not arrive with it; give "
                             "the server one (--scenario)")
        self.world = load_scenario(summary.scenario)
        return self.world

    def _callback(self, t: float, state: dict) -> bool:
        self.publisher.publish(t, state)
        while self.lc.handle_timeout(0) > 0:  # take what has arrived meanwhile
            pass
        return self._pending is not None or self._stop.is_set()

    def _leg(self, fly, trajectory, number: int, connecting: bool) -> dict:
        """Fly one leg; ValueError (nothing flown, the vehicle as it was) when the simulator
        refuses its start."""
        self.publisher.begin_leg(number, connecting)
        flown = fly(trajectory, self._callback, self.state_rate)
        self.publisher.end_leg(flown.flight_time)
        self._last_flown = number
        self._next_heartbeat = time.monotonic()  # idle from now: one at once
        if flown.outcome != _core.Outcome.Completed:
            self._placed = False
        return flown.to_dict()

    def _fly(self, number: int, message, summary) -> dict:
        event = dict(self._summary_fields(summary), trajectory=number)
        try:
            world = self._world_for(summary)
            trajectory = trajectory_from_bspline(message, self.profile)
        except ValueError as exc:
            return dict(event, outcome="skipped", reason=str(exc))
        scale = self.profile.scale
        event["duration_s"] = trajectory.duration
        if self.simulator is None:
            self.simulator = _core.Simulator(world, self.profile, scale, step=self.step,
                                             wind=self.wind)
        sim = self.simulator
        event["connecting"] = None
        try:  # before any connecting leg: never fly towards a start no flight may have
            sim.check_start(trajectory.control_points[0])
        except ValueError as exc:
            return dict(event, outcome="skipped", reason=str(exc))
        if self._placed:
            state = sim.state()
            here = np.asarray(state["position"]) / scale
            start = np.asarray(trajectory.control_points[0]) / scale
            if np.linalg.norm(here - start) > START_TOLERANCE:
                try:  # from the vehicle's speed: a replaced flight flies on into the leg
                    leg, kind = connecting_leg(world, here, start, self.profile, scale,
                                               self.seed, velocity=state["velocity"])
                except ValueError as exc:
                    return dict(event, outcome="skipped", reason=str(exc))
                try:
                    r = self._leg(sim.fly_on, leg, number, True)
                except ValueError as exc:
                    return dict(event, outcome="skipped", reason=str(exc))
                event["connecting"] = {"kind": kind, "duration_s": leg.duration,
                                       "initial_speed_m_s": leg.initial_speed,
                                       "flight_time_s": r["flight_time_s"],
                                       "max_tracking_error_m": r["max_tracking_error_m"]}
                if r["outcome"] != "completed" or r.get("stopped"):
                    return dict(event, **self._outcome(r, connecting=True))
            fly = sim.fly_on
        else:
            fly = sim.fly
        try:
            report = self._leg(fly, trajectory, number, False)
        except ValueError as exc:
            return dict(event, outcome="skipped", reason=str(exc))
        self._placed = report["outcome"] == "completed"
        return dict(event, **self._outcome(report))

    def _outcome(self, report: dict, connecting: bool = False) -> dict:
        outcome = report["outcome"]
        if outcome == "completed" and report.get("stopped"):
            outcome = "stopped" if self._stop.is_set() else "replaced"
        out = {"outcome": outcome, "flight_time_s": report["flight_time_s"],
               "reached_goal": bool(report["reached_goal"]),
               "final_distance_m": report["final_distance_m"],
               "rms_tracking_error_m": report["rms_tracking_error_m"],
               "max_tracking_error_m": report["max_tracking_error_m"],
               "states_published": self.publisher.sequence}
        if report["outcome"] != "completed":
            out.update(event=report["event"], event_time_s=report["event_time_s"],
                       event_position_m=report["event_position_m"])
        if connecting:
            out["on_connecting_leg"] = True
        return out


def _decode(message_type, data: bytes):
    """(message, None), or (None, a one-line reason) for bytes that do not decode. The bytes
    come from anyone on the network: whatever the generated decoder raises on them
    (struct.error on a truncated body, ValueError on a wrong fingerprint, MemoryError on an
    absurd array length, ...) makes a bad message, never a dead server."""
    try:
        return message_type.decode(data), None
    except Exception as exc:  # noqa: BLE001 - see above
        return None, f"undecodable {message_type.__name__}: {type(exc).__name__}: {exc}"


__all__ = ["DEFAULT_HEARTBEAT_RATE_HZ", "START_TOLERANCE", "SimServer", "bspline_message", "connecting_leg",
           "straight_leg_is_clear", "trajectory_from_bspline"]
