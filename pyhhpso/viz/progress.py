"""A one-line progress bar on stderr for simulated flights that take a while.

It appears only once a flight has run for ``after_s`` seconds of wall time (short flights
print nothing) and only on a terminal unless forced; it redraws at most ten times a second.
"""

from __future__ import annotations

import sys
import time
from typing import TextIO

BAR_WIDTH = 30


class FlightProgress:
    """``update(t)`` with the simulated time flown of ``total_s``; ``close()`` at the end."""

    def __init__(self, total_s: float, *, label: str = "flight", stream: TextIO | None = None,
                 force: bool = False, after_s: float = 2.0) -> None:
        self.stream = stream if stream is not None else sys.stderr
        isatty = getattr(self.stream, "isatty", None)
        self.enabled = bool(force or (isatty is not None and isatty()))
        self.total = max(float(total_s), 1e-9)
        self.label = label
        self.after = float(after_s)
        self.shown = False
        self._start = time.monotonic()
        self._last_draw = 0.0

    def update(self, t: float) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        if now - self._start < self.after or now - self._last_draw < 0.1:
            return
        self._last_draw = now
        self.shown = True
        self._draw(t, now)

    def _draw(self, t: float, now: float) -> None:
        done = min(max(t / self.total, 0.0), 1.0)
        filled = int(round(done * BAR_WIDTH))
        speed = t / max(now - self._start, 1e-9)
        self.stream.write(f"\r{self.label} [{'#' * filled}{'.' * (BAR_WIDTH - filled)}] "
                          f"{done * 100:5.1f}%  {t:.1f}/{self.total:.1f} s simulated, "
                          f"{speed:.0f}x real time")
        self.stream.flush()

    def close(self, t: float | None = None) -> None:
        """Draw the final state and end the line (only if the bar was shown)."""
        if self.shown:
            self._draw(self.total if t is None else t, time.monotonic())
            self.stream.write("\n")
            self.stream.flush()
            self.shown = False


__all__ = ["FlightProgress"]
