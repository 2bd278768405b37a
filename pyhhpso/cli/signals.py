"""SIGINT and SIGTERM in the ``hhpso`` command: the live temporary files removed, one line,
exit 130 or 143. The command's business, not the library's: a program that imports
pyhhpso keeps its own signal handlers."""

from __future__ import annotations

import contextlib
import signal
import threading
from typing import Any, Callable, Iterator

from pyhhpso.io.files import remove_live_temps


class Interrupted(BaseException):
    """Raised by :func:`handle_signals` on SIGINT or SIGTERM; ``exit_code`` is 130 or 143.

    A BaseException (like KeyboardInterrupt) so that ``except Exception`` does not swallow
    it, but not a KeyboardInterrupt, so that click does not turn it into its own Abort.
    """

    def __init__(self, signum: int) -> None:
        self.signum = signum
        self.exit_code = 128 + signum
        name = "SIGINT" if signum == signal.SIGINT else "SIGTERM" if signum == signal.SIGTERM \
            else f"signal {signum}"
        super().__init__(f"interrupted by {name}")


@contextlib.contextmanager
def handle_signals() -> Iterator[None]:
    """Within the body, SIGINT and SIGTERM remove the live temporary files and raise
    :class:`Interrupted` (exit code 130 or 143); the previous handlers come back after.

    Only in the main thread (elsewhere it does nothing): signals are delivered there.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def on_signal(signum: int, frame: Any) -> None:
        remove_live_temps()
        raise Interrupted(signum)

    previous: dict[int, Callable | int | None] = {}
    for sig in (signal.SIGINT, signal.SIGTERM):
        previous[sig] = signal.signal(sig, on_signal)
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler if handler is not None else signal.SIG_DFL)


__all__ = ["Interrupted", "handle_signals"]
