"""The one-line progress bar on stderr of the commands that take a while (a simulated
flight, a bench).

It appears only once the work has run for ``after_s`` seconds of wall time (short work
prints nothing) and only on a terminal unless forced; it redraws at most ten times a second.
"""

from __future__ import annotations

import sys
import time
from typing import Callable, TextIO

BAR_WIDTH = 30


class ProgressBar:
    """``update(done)`` with the work done of ``total`` (``advance(n)``: n more); ``close()``
    at the end. ``describe(done, elapsed_s)`` says what follows the percentage."""

    def __init__(self, total: float, *, label: str, describe: Callable[[float, float], str],
                 stream: TextIO | None = None, force: bool = False,
                 after_s: float = 2.0) -> None:
        self.stream = stream if stream is not None else sys.stderr
        isatty = getattr(self.stream, "isatty", None)
        self.enabled = bool(force or (isatty is not None and isatty()))
        self.total = max(float(total), 1e-9)
        self.label = label
        self.describe = describe
        self.after = float(after_s)
        self.done = 0.0
        self.shown = False
        self._start = time.monotonic()
        self._last_draw = 0.0

    def update(self, done: float) -> None:
        self.done = float(done)
        if not self.enabled:
            return
        now = time.monotonic()
        if now - self._start < self.after or now - self._last_draw < 0.1:
            return
        self._last_draw = now
        self.shown = True
        self._draw(now)

    def advance(self, n: float = 1) -> None:
        self.update(self.done + n)

    def _draw(self, now: float) -> None:
        fraction = min(max(self.done / self.total, 0.0), 1.0)
        filled = int(round(fraction * BAR_WIDTH))
        self.stream.write(f"\r{self.label} [{'#' * filled}{'.' * (BAR_WIDTH - filled)}] "
                          f"{fraction * 100:5.1f}%  "
                          f"{self.describe(self.done, max(now - self._start, 1e-9))}")
        self.stream.flush()

    def close(self, done: float | None = None) -> None:
        """Draw the last state (``done`` when given) and end the line, if the bar was shown."""
        if done is not None:
            self.done = float(done)
        if self.shown:
            self._draw(time.monotonic())
            self.stream.write("\n")
            self.stream.flush()
            self.shown = False


def flight_progress(total_s: float, **kwargs) -> ProgressBar:
    """The bar of a simulated flight of ``total_s`` seconds: ``update(t)`` with the
    simulated time flown; it tells the simulated time and how much faster than real time."""
    total = max(float(total_s), 1e-9)

    def describe(t: float, elapsed: float) -> str:
        return f"{t:.1f}/{total:.1f} s simulated, {t / elapsed:.0f}x real time"

    return ProgressBar(total, label="flight", describe=describe, **kwargs)


def runs_progress(total: int, label: str, **kwargs) -> ProgressBar:
    """The bar of ``total`` runs: ``advance(n)`` as n more finish; it tells the runs done and
    the time left at the pace so far."""

    def describe(done: float, elapsed: float) -> str:
        if done <= 0:
            return f"0/{total} runs"
        left = elapsed * (total - done) / done
        return f"{int(done)}/{total} runs, {int(left // 60):02d}:{int(left % 60):02d} left"

    return ProgressBar(total, label=label, describe=describe, **kwargs)


__all__ = ["ProgressBar", "flight_progress", "runs_progress"]
