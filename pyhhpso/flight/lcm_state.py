"""The simulated vehicle's state on LCM: ``lcmt_vehicle_state`` messages published during a
flight (``hhpso simulate/fly --lcm-url``, ``hhpso sim serve``) and read back from log files.

>>> from pyhhpso.flight.lcm_state import StatePublisher          # doctest: +SKIP
>>> publisher = StatePublisher("udpm://239.255.76.67:7667?ttl=0", "generic", scale=1.0)
>>> flight = sim.simulate(plan, "scenario1", callback=publisher.callback(), callback_rate=50)

A message holds utime, a sequence number, the vehicle's name and scale, which trajectory
is flown (and whether on its connecting leg), the leg's time t, position, velocity,
quaternion (w x y z), body rates and motor speeds, in the vehicle's metres. The utime is
the publisher's start plus the simulated time flown so far, so it rises monotonically and,
with ``realtime=True`` (the publisher then waits for the wall clock), matches the wall clock.
Uses the Python LCM runtime (PyPI ``lcm``).
"""

from __future__ import annotations

import os
import tempfile
import time
from typing import Any, Callable

DEFAULT_STATE_CHANNEL = "HHPSO_STATE"
DEFAULT_STATE_RATE_HZ = 50.0


def check_rate(rate_hz: float, name: str = "state rate") -> float:
    """``rate_hz`` as a float, or ValueError when it is not a finite number > 0."""
    try:
        rate = float(rate_hz)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number > 0 (Hz), got {rate_hz!r}") from None
    if not (rate > 0 and rate < float("inf")):
        raise ValueError(f"{name} must be > 0 and finite (Hz), got {rate_hz!r}")
    return rate


def open_lcm(url: str):
    """An ``lcm.LCM`` for ``url``; ValueError with one line (holding what LCM printed) when
    the URL is malformed or cannot be opened. LCM prints its reasons on file descriptor 2;
    they are taken into the message instead."""
    try:
        import lcm
    except ImportError:
        raise ValueError("the Python LCM runtime is not installed (pip install lcm)") from None
    if not isinstance(url, str) or not url:
        raise ValueError(f"LCM URL must be a non-empty string, got {url!r}")
    with tempfile.TemporaryFile() as captured:
        saved = os.dup(2)
        os.dup2(captured.fileno(), 2)
        try:
            lc = lcm.LCM(url)
            failure = None
        except (RuntimeError, OSError) as exc:  # "Couldn't create LCM"
            lc, failure = None, exc
        finally:
            os.dup2(saved, 2)
            os.close(saved)
        captured.seek(0)
        said = " ".join(captured.read().decode("utf-8", "replace").split())
    if lc is None:
        reason = said or str(failure)
        raise ValueError(f"LCM URL {url!r} cannot be opened: {reason}")
    return lc


def state_message(state: dict, *, t: float, utime: int, sequence: int, vehicle: str,
                  scale: float, trajectory: int = 0, connecting: bool = False,
                  idle: bool = False):
    """An ``lcmt_vehicle_state`` from a simulator state dict (position, velocity,
    quaternion, body_rates, motor_speeds); ``idle`` for a heartbeat between flights."""
    from ..lcmtypes import lcmt_vehicle_state

    m = lcmt_vehicle_state()
    m.utime, m.sequence, m.vehicle, m.scale = int(utime), int(sequence), str(vehicle), float(scale)
    m.trajectory, m.connecting, m.t = int(trajectory), bool(connecting), float(t)
    m.position = [float(v) for v in state["position"]]
    m.velocity = [float(v) for v in state["velocity"]]
    m.quaternion = [float(v) for v in state["quaternion"]]
    m.body_rates = [float(v) for v in state["body_rates"]]
    m.motor_speeds = [float(v) for v in state["motor_speeds"]]
    m.idle = bool(idle)
    return m


#: The state a heartbeat carries before any flight: nowhere, at rest.
NO_STATE = {"position": (0.0, 0.0, 0.0), "velocity": (0.0, 0.0, 0.0),
            "quaternion": (1.0, 0.0, 0.0, 0.0), "body_rates": (0.0, 0.0, 0.0),
            "motor_speeds": (0.0, 0.0, 0.0, 0.0)}


class StatePublisher:
    """Publishes simulator states as ``lcmt_vehicle_state`` on ``channel`` of an LCM (a URL,
    opened here, or an ``lcm.LCM``), numbering them and stamping them with a clock that
    runs with the simulated time.

    Call :meth:`begin_leg` before each flight (or leg) and :meth:`end_leg` with its flown
    time after it; :meth:`callback` gives the ``callback(t, state)`` of
    ``Simulator.fly``/``fly_on``. With ``realtime`` the callback waits until the wall clock
    has caught up with the simulated time, so the flight unfolds at its own pace.
    :meth:`heartbeat` publishes an idle state between flights, stamped with the wall time
    spent idle since the last leg on top of the clock (which the next leg then starts from),
    so that utime keeps rising.
    """

    def __init__(self, lcm_or_url, vehicle: str, scale: float,
                 channel: str = DEFAULT_STATE_CHANNEL, realtime: bool = False) -> None:
        self.lc = open_lcm(lcm_or_url) if isinstance(lcm_or_url, str) else lcm_or_url
        if not isinstance(channel, str) or not channel:
            raise ValueError(f"state channel must be a non-empty name, got {channel!r}")
        self.channel = channel
        self.vehicle, self.scale, self.realtime = str(vehicle), float(scale), bool(realtime)
        self.sequence = 0
        self.trajectory, self.connecting = 0, False
        self._start_utime = int(time.time() * 1e6)
        self._start_wall = time.monotonic()
        self._flown = 0.0  # simulated seconds flown before the current leg
        self._idle_since = time.monotonic()  # wall time the last leg ended (or the start)
        self._idle_stamped = 0.0  # idle seconds the last heartbeat was stamped with

    def begin_leg(self, trajectory: int, connecting: bool = False) -> None:
        """The next states belong to this trajectory (and leg). In real time, the clock
        first catches up with the wall clock (time spent idle between flights)."""
        self.trajectory, self.connecting = int(trajectory), bool(connecting)
        self._flown += self._idle_stamped  # after the heartbeats published meanwhile
        self._idle_stamped = 0.0
        if self.realtime:
            self._flown = max(self._flown, time.monotonic() - self._start_wall)

    def end_leg(self, flown_s: float) -> None:
        """The leg just flown lasted ``flown_s`` simulated seconds."""
        self._flown += max(0.0, float(flown_s))
        self._idle_since = time.monotonic()

    def heartbeat(self, state: dict | None, trajectory: int) -> None:
        """Publish ``state`` (where the last flight left the vehicle; None before any:
        :data:`NO_STATE`) as idle, ``t`` the seconds idle since the last leg ended, for
        ``trajectory`` (the last one flown, -1 before the first)."""
        idle = time.monotonic() - self._idle_since
        self._idle_stamped = max(self._idle_stamped, idle)
        clock = self._flown + self._idle_stamped
        if self.realtime:
            clock = max(clock, time.monotonic() - self._start_wall)
        m = state_message(NO_STATE if state is None else state, t=idle,
                          utime=self._start_utime + round(clock * 1e6), sequence=self.sequence,
                          vehicle=self.vehicle, scale=self.scale, trajectory=trajectory,
                          idle=True)
        self.lc.publish(self.channel, m.encode())
        self.sequence += 1

    def clock(self, t: float = 0.0) -> float:
        """Simulated seconds since the publisher started, at leg time ``t``."""
        return self._flown + t

    def publish(self, t: float, state: dict) -> None:
        if self.realtime:
            lag = self.clock(t) - (time.monotonic() - self._start_wall)
            if lag > 0:
                time.sleep(lag)
        m = state_message(state, t=t, utime=self._start_utime + round(self.clock(t) * 1e6),
                          sequence=self.sequence, vehicle=self.vehicle, scale=self.scale,
                          trajectory=self.trajectory, connecting=self.connecting)
        self.lc.publish(self.channel, m.encode())
        self.sequence += 1

    def close(self) -> None:
        """Let go of the LCM (the Python runtime closes it, and a log file, when the last
        reference goes)."""
        self.lc = None

    def callback(self, then: Callable[[float, dict], Any] | None = None):
        """A ``callback(t, state)`` that publishes the state, then returns ``then(t, state)``
        (True ends the flight) when given."""
        def on_state(t: float, state: dict):
            self.publish(t, state)
            return then(t, state) if then is not None else False
        return on_state


def read_state_log(path, channel: str = DEFAULT_STATE_CHANNEL) -> tuple[list, list]:
    """The ``lcmt_vehicle_state`` messages of ``channel`` in an LCM log file and their event
    timestamps (µs)."""
    import lcm

    from ..lcmtypes import lcmt_vehicle_state

    name = os.fspath(path)
    if not os.path.isfile(name):
        raise FileNotFoundError(2, "No such file or directory", name)
    states, stamps = [], []
    log = lcm.EventLog(name, "r")
    try:
        for event in log:
            if event.channel == channel:
                states.append(lcmt_vehicle_state.decode(event.data))
                stamps.append(event.timestamp)
    finally:
        log.close()
    return states, stamps


__all__ = ["DEFAULT_STATE_CHANNEL", "DEFAULT_STATE_RATE_HZ", "NO_STATE", "StatePublisher", "check_rate",
           "open_lcm", "read_state_log", "state_message"]
