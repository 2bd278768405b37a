"""Files written whole or not at all, and the outputs of a command.

An output file goes to a temporary file in the same folder, then is renamed over the
target. :class:`Outputs` stages every output of a command and commits them together at its
end, so that a command that fails (or is interrupted, or terminated) writes none of them.
``-`` (:data:`STANDARD_STREAM`) writes to standard output instead.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import sys
import tempfile
from pathlib import Path
from typing import Any, Iterator, Union

import numpy as np

PathLike = Union[str, "os.PathLike[str]"]


@contextlib.contextmanager
def atomic_path(path: PathLike, suffix: str | None = None) -> Iterator[str]:
    """Yield a temporary path beside ``path``; on success it replaces ``path``.

    If the body raises, the temporary file is removed and ``path`` is left untouched.
    """
    target, folder = _folder_of(path)
    tmp = _new_temp(target, folder, suffix)
    try:
        yield tmp
        os.chmod(tmp, _mode_for(target))
        os.replace(tmp, target)
    except BaseException:
        _drop_temp(tmp)
        raise
    _LIVE_TEMPS.discard(tmp)


#: Temporary files not yet renamed or removed (:func:`remove_live_temps`).
_LIVE_TEMPS: set[str] = set()

#: The name of standard input as a file to read and of standard output as a file to write
#: (``hhpso plan -o -``, ``hhpso evaluate 4 -``): the Unix convention.
STANDARD_STREAM = "-"


def remove_live_temps() -> None:
    """Remove every temporary file not yet renamed or removed: what a process about to end
    on a signal (the CLI's SIGINT and SIGTERM handler) leaves tidy."""
    for tmp in list(_LIVE_TEMPS):
        _drop_temp(tmp)


def _new_temp(target: Path, folder: Path, suffix: str | None) -> str:
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=suffix or ".tmp", dir=folder)
    except OSError as exc:  # the message names the output, not the temporary file
        raise OSError(exc.errno, f"cannot write {target}: {exc.strerror}") from None
    os.close(fd)
    _LIVE_TEMPS.add(tmp)
    return tmp


def _drop_temp(tmp: str) -> None:
    with contextlib.suppress(OSError):
        os.unlink(tmp)
    _LIVE_TEMPS.discard(tmp)


def check_output(path: PathLike) -> None:
    """ValueError or OSError, naming ``path``, when an output cannot be written there: an
    empty name, a missing or unwritable folder, a folder or a special file (a device, a
    FIFO: never replaced by a regular file) in its place. Commands call it for each output
    before their work, so a bad path fails at once, not after the work."""
    if os.fspath(path) != STANDARD_STREAM:
        _folder_of(path)


def _folder_of(path: PathLike) -> tuple[Path, Path]:
    name = os.fspath(path)
    if not name:
        raise ValueError("an output file must be named, got ''")
    target = Path(name)
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        raise FileNotFoundError(f"cannot write {name}: no such directory {folder}")
    if target.is_dir():
        raise IsADirectoryError(f"cannot write {name}: it is a folder")
    if target.exists() and not target.is_file():
        raise ValueError(f"cannot write {name}: it is not a regular file (a device, FIFO or "
                         "socket is never replaced)")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise PermissionError(f"cannot write {name}: folder {folder} is not writable")
    return target, folder


class Outputs:
    """The output files of one command, committed together at its end.

    Each output is first written to a temporary file beside its target; :meth:`commit`
    renames them all over their targets (after everything has been written), and
    :meth:`discard` removes them. As a context manager it commits when the body succeeds
    and discards on any exception (including KeyboardInterrupt and SystemExit), so a
    command that fails half-way leaves no output and no temporary file behind::

        with Outputs() as out:
            out.write_text("plan.json", text)
            save_figure(fig, out.path("plan.png", suffix=".png"))   # any writer of a path
    """

    def __init__(self) -> None:
        self._staged: list[tuple[str, Path]] = []

    def path(self, target: PathLike, suffix: str | None = None) -> str:
        """A temporary path to write ``target``'s content to; renamed at commit (``-``:
        copied to standard output at commit, so a failed command prints nothing of it)."""
        if os.fspath(target) == STANDARD_STREAM:
            t, folder = Path(STANDARD_STREAM), Path(tempfile.gettempdir())
        else:
            t, folder = _folder_of(target)
        if any(t == staged for _, staged in self._staged):
            raise ValueError(f"output {os.fspath(target)!r} is given twice")
        tmp = _new_temp(Path("stdout") if t == Path(STANDARD_STREAM) else t, folder, suffix)
        self._staged.append((tmp, t))
        return tmp

    def write_text(self, target: PathLike, text: str) -> None:
        """Stage ``text`` (UTF-8) for ``target``."""
        with open(self.path(target), "w", encoding="utf-8") as f:
            f.write(text)

    def write_json(self, target: PathLike, obj: Any, indent: int | None = 2) -> None:
        """Stage ``obj`` as JSON for ``target`` (NaN/inf refused, naming the key)."""
        self.write_text(target, dumps_json(obj, indent))

    def commit(self) -> None:
        """Rename every staged file over its target, in the order staged."""
        try:
            files = [(tmp, target) for tmp, target in self._staged if target != Path(STANDARD_STREAM)]
            for tmp, target in files:
                os.chmod(tmp, _mode_for(target))
            for tmp, target in files:
                os.replace(tmp, target)
                _LIVE_TEMPS.discard(tmp)
            for tmp, target in self._staged:
                if target == Path(STANDARD_STREAM):
                    _copy_to_stdout(tmp)
        finally:
            self.discard()

    def discard(self) -> None:
        """Remove every staged file that was not committed."""
        for tmp, _ in self._staged:
            _drop_temp(tmp)
        self._staged.clear()

    def __enter__(self) -> "Outputs":
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.commit()
        else:
            self.discard()


def _copy_to_stdout(tmp: str) -> None:

    with open(tmp, "rb") as f:
        data = f.read()
    sys.stdout.flush()
    out = getattr(sys.stdout, "buffer", None)
    if out is not None:
        out.write(data)
        out.flush()
    else:  # a text stream (click's test runner): the outputs written to "-" are text
        sys.stdout.write(data.decode("utf-8"))
        sys.stdout.flush()


def _mode_for(target: Path) -> int:
    """The existing file's mode, else what a plain open() would give (0o666 less umask)."""
    try:
        return target.stat().st_mode & 0o7777
    except OSError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


def write_text_atomic(path: PathLike, text: str) -> None:
    """Write ``text`` to ``path`` atomically (UTF-8)."""
    with atomic_path(path) as tmp:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)


def dumps_json(obj: Any, indent: int | None = 2) -> str:
    """JSON text of ``obj``; numpy values become plain numbers; NaN/inf are refused with a
    ValueError naming the key (``waypoints[3][2] is nan``), never written as null."""
    try:
        return json.dumps(obj, indent=indent, allow_nan=False, default=_json_default) + "\n"
    except ValueError:
        bad = _first_non_finite(obj, "")
        if bad is None:
            raise
        raise ValueError(f"cannot write JSON: {bad[0] or 'value'} is {bad[1]}, not a finite "
                         "number") from None


def _first_non_finite(obj: Any, where: str):
    if isinstance(obj, np.ndarray):
        obj = obj.tolist()
    if isinstance(obj, (float, np.floating)) and not math.isfinite(obj):
        return where, float(obj)
    if isinstance(obj, dict):
        for k, v in obj.items():
            found = _first_non_finite(v, f"{where}.{k}" if where else str(k))
            if found:
                return found
    if isinstance(obj, (list, tuple)):
        for i, v in enumerate(obj):
            found = _first_non_finite(v, f"{where}[{i}]")
            if found:
                return found
    return None


def write_json_atomic(path: PathLike, obj: Any, indent: int | None = 2) -> None:
    """Write ``obj`` as JSON to ``path`` atomically (NaN/inf are refused, not written)."""
    write_text_atomic(path, dumps_json(obj, indent))


def _json_default(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"{type(value).__name__} is not JSON serializable")
