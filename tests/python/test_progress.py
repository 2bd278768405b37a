"""pyhhpso.progress: the flight progress bar shows only after its delay, only on a terminal
unless forced, and ends its line."""

from __future__ import annotations

import io
import time

from pyhhpso.viz.progress import FlightProgress


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_bar_appears_after_the_delay_and_ends_its_line():
    out = Terminal()
    bar = FlightProgress(40.0, stream=out, after_s=0.05)
    bar.update(1.0)
    assert out.getvalue() == ""  # too early: short flights print nothing
    time.sleep(0.06)
    bar.update(10.0)
    assert "25.0%" in out.getvalue() and "10.0/40.0 s simulated" in out.getvalue()
    bar.close(40.0)
    assert out.getvalue().endswith("\n") and "100.0%" in out.getvalue()
    assert out.getvalue().count("\n") == 1


def test_no_bar_off_a_terminal_unless_forced():
    plain = io.StringIO()
    bar = FlightProgress(10.0, stream=plain, after_s=0.0)
    bar.update(5.0)
    bar.close()
    assert plain.getvalue() == ""
    forced = io.StringIO()
    bar = FlightProgress(10.0, stream=forced, after_s=0.0, force=True)
    bar.update(5.0)
    bar.close()
    assert "50.0%" in forced.getvalue() and forced.getvalue().endswith("\n")


def test_short_flight_closes_without_output():
    out = Terminal()
    bar = FlightProgress(5.0, stream=out, after_s=10.0)
    bar.update(5.0)
    bar.close()
    assert out.getvalue() == ""
