"""Waypoint files (JSON or CSV) and atomic writes.

A waypoint file is either JSON, ``{"waypoints": [[x, y, z], ...]}``, or CSV with one
``x,y,z`` row per waypoint and an optional header row. Output files are written whole or
not at all: to a temporary file in the same folder, then renamed over the target.
"""

from __future__ import annotations

import contextlib
import csv
import io as _io
import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any, Iterator, Union

import numpy as np

from .evaluate import as_points

PathLike = Union[str, "os.PathLike[str]"]


# --- atomic writes -------------------------------------------------------------------------

@contextlib.contextmanager
def atomic_path(path: PathLike, suffix: str | None = None) -> Iterator[str]:
    """Yield a temporary path beside ``path``; on success it replaces ``path``.

    If the body raises, the temporary file is removed and ``path`` is left untouched.
    """
    target = Path(os.fspath(path))
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        raise FileNotFoundError(f"cannot write {os.fspath(path)}: no such directory {folder}")
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=suffix or ".tmp",
                               dir=folder)
    os.close(fd)
    try:
        yield tmp
        os.chmod(tmp, _mode_for(target))
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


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
    """JSON text of ``obj``; numpy values become plain numbers; NaN/inf are refused."""
    return json.dumps(obj, indent=indent, allow_nan=False, default=_json_default) + "\n"


def write_json_atomic(path: PathLike, obj: Any, indent: int | None = 2) -> None:
    """Write ``obj`` as JSON to ``path`` atomically (NaN/inf are refused, not written)."""
    write_text_atomic(path, dumps_json(obj, indent))


def _json_default(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"{type(value).__name__} is not JSON serializable")


# --- waypoint files ------------------------------------------------------------------------

def _reject_constant(token: str) -> float:
    raise ValueError(f"non-finite number {token} is not allowed")


def parse_waypoints_json(text: str, source: str = "waypoints JSON") -> np.ndarray:
    """Waypoints from JSON text ``{"waypoints": [[x, y, z], ...]}``."""
    try:
        doc = json.loads(text, parse_constant=_reject_constant)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{source}: malformed JSON: {exc}") from None
    except ValueError as exc:
        raise ValueError(f"{source}: {exc}") from None
    if not isinstance(doc, dict) or "waypoints" not in doc:
        raise ValueError(f'{source}: expected an object with the key "waypoints"')
    rows = doc["waypoints"]
    if not isinstance(rows, list):
        raise ValueError(f"{source}: waypoints must be a list of [x, y, z], "
                         f"got {type(rows).__name__}")
    for i, row in enumerate(rows):
        if not isinstance(row, list) or len(row) != 3:
            raise ValueError(f"{source}: waypoints[{i}] must be [x, y, z], got {row!r}")
        for j, v in enumerate(row):
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise ValueError(f"{source}: waypoints[{i}][{j}] must be a number, got {v!r}")
            if not math.isfinite(v):
                raise ValueError(f"{source}: waypoints[{i}][{j}] must be finite, got {v}")
    if len(rows) < 2:
        raise ValueError(f"{source}: waypoints must hold at least 2 points, got {len(rows)}")
    return as_points(np.array(rows, dtype=np.float64).reshape(len(rows), 3),
                     f"{source}: waypoints")


def parse_waypoints_csv(text: str, source: str = "waypoints CSV") -> np.ndarray:
    """Waypoints from CSV text: rows ``x,y,z``, an optional header row first."""
    rows: list[list[float]] = []
    reader = csv.reader(_io.StringIO(text))
    for line_no, fields in enumerate(reader, start=1):
        if not fields or all(not f.strip() for f in fields):
            continue
        if fields[0].lstrip().startswith("#"):
            continue
        values = []
        for f in fields:
            try:
                values.append(float(f))
            except ValueError:
                values = None
                break
        if values is None:
            if not rows and line_no == _first_content_line(text):
                continue  # a header row
            raise ValueError(f"{source} line {line_no}: expected 3 numbers x,y,z, got "
                             f"{','.join(fields)!r}")
        if len(values) != 3:
            raise ValueError(f"{source} line {line_no}: expected 3 numbers x,y,z, got "
                             f"{len(values)} fields")
        for j, v in enumerate(values):
            if not math.isfinite(v):
                raise ValueError(f"{source} line {line_no}: {'xyz'[j]} must be finite, got "
                                 f"{fields[j].strip()}")
        rows.append(values)
    if len(rows) < 2:
        raise ValueError(f"{source}: waypoints must hold at least 2 points, got {len(rows)}")
    return as_points(np.array(rows, dtype=np.float64), f"{source}: waypoints")


def _first_content_line(text: str) -> int:
    for n, line in enumerate(text.splitlines(), start=1):
        if line.strip() and not line.lstrip().startswith("#"):
            return n
    return 0


def read_waypoints(path: PathLike) -> np.ndarray:
    """Read an (n, 3) waypoint array from a JSON or CSV file.

    The format follows the extension (``.json``, ``.csv``); other extensions are sniffed
    (JSON if the text starts with ``{``). Raises ValueError naming the file and the field.
    """
    name = os.fspath(path)
    try:
        with open(name, encoding="utf-8") as f:
            text = f.read()
    except UnicodeDecodeError:
        raise ValueError(f"{name}: not a text file") from None
    ext = Path(name).suffix.lower()
    if ext == ".json" or (ext != ".csv" and text.lstrip().startswith(("{", "["))):
        return parse_waypoints_json(text, name)
    return parse_waypoints_csv(text, name)


def write_waypoints(path: PathLike, waypoints, **extra: Any) -> None:
    """Write waypoints atomically as JSON (``.json``; ``extra`` keys are added) or CSV."""
    points = as_points(waypoints)
    if Path(os.fspath(path)).suffix.lower() == ".csv":
        out = _io.StringIO()
        out.write("x,y,z\n")
        for x, y, z in points.tolist():
            out.write(f"{x!r},{y!r},{z!r}\n")
        write_text_atomic(path, out.getvalue())
    else:
        write_json_atomic(path, {"waypoints": points.tolist(), **extra})


__all__ = ["atomic_path", "dumps_json", "parse_waypoints_csv", "parse_waypoints_json",
           "read_waypoints", "write_json_atomic", "write_text_atomic", "write_waypoints"]
