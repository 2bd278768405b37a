"""pyhhpso.viz.progress: the progress bar (of a flight, of a bench's runs) shows only after
its delay, only on a terminal unless forced, and ends its line."""

from __future__ import annotations

import io
import time

from pyhhpso.viz.progress import flight_progress, runs_progress


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_bar_appears_after_the_delay_and_ends_its_line():
    out = Terminal()
    bar = flight_progress(40.0, stream=out, after_s=0.05)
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
    bar = flight_progress(10.0, stream=plain, after_s=0.0)
    bar.update(5.0)
    bar.close()
    assert plain.getvalue() == ""
    forced = io.StringIO()
    bar = flight_progress(10.0, stream=forced, after_s=0.0, force=True)
    bar.update(5.0)
    bar.close()
    assert "50.0%" in forced.getvalue() and forced.getvalue().endswith("\n")


def test_short_flight_closes_without_output():
    out = Terminal()
    bar = flight_progress(5.0, stream=out, after_s=10.0)
    bar.update(5.0)
    bar.close()
    assert out.getvalue() == ""


def test_runs_bar_counts_up_and_closes_at_the_count_reached():
    out = Terminal()
    bar = runs_progress(8, "bench: 8 runs", stream=out, after_s=0.0)
    bar.advance(0)
    assert out.getvalue().startswith("\rbench: 8 runs [") and "0/8 runs" in out.getvalue()
    time.sleep(0.11)
    bar.advance(2)
    assert "25.0%" in out.getvalue() and "2/8 runs" in out.getvalue()
    bar.advance(6)  # within 0.1 s of the last draw: not drawn yet
    assert "8/8 runs" not in out.getvalue()
    bar.close()
    assert out.getvalue().endswith("8/8 runs, 00:00 left\n") and "100.0%" in out.getvalue()
