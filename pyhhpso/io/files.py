"""Waypoint files (JSON or CSV) and reading text files; the atomic writes and the outputs
of a command are :mod:`pyhhpso.io.atomic`'s, whose names this module keeps too.

A waypoint file is UTF-8 text (a UTF-8 byte-order mark is allowed): either JSON,
``{"waypoints": [[x, y, z], ...]}``, or CSV with one ``x,y,z`` row per waypoint and an
optional header row ``x,y,z``.
"""

from __future__ import annotations

import csv
import io as _io
import json
import math
import os
import re
from pathlib import Path
from typing import Any

import numpy as np

from ..evaluate import MAX_WAYPOINTS, as_points
from .atomic import (
    STANDARD_STREAM,
    Outputs,
    PathLike,
    atomic_path,
    check_output,
    dumps_json,
    remove_live_temps,
    write_json_atomic,
    write_text_atomic,
)

# --- waypoint files ------------------------------------------------------------------------

#: Largest waypoint file read (bytes); the waypoint count itself is bounded by the C++ side.
MAX_WAYPOINT_FILE_BYTES = 64 << 20
#: The one CSV header recognized (fields compared without surrounding spaces, any case).
CSV_HEADER = ("x", "y", "z")
# A decimal number as written by people and programs: no underscores, no hex, no inf/nan.
_NUMBER = re.compile(r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?")


def parse_number(text: str) -> float:
    """A decimal number as people and programs write it (``-3``, ``2.5e1``), or ValueError:
    unlike float(), no underscores (``3_0``), no hex, no inf or nan, no surrounding junk."""
    token = str(text).strip()
    if not _NUMBER.fullmatch(token):
        raise ValueError(f"not a decimal number: {text!r}")
    value = float(token)
    if not math.isfinite(value):
        raise ValueError(f"not a finite number: {text!r}")
    return value


def _reject_constant(token: str) -> float:
    raise ValueError(f"non-finite number {token} is not allowed")


def decode_text(data: bytes, source: str) -> str:
    """``data`` as UTF-8 text (a leading byte-order mark dropped), or ValueError naming
    ``source``: UTF-16/UTF-32, binary and invalid UTF-8 are refused."""
    if data.startswith(b"\xef\xbb\xbf"):
        data = data[3:]
    elif data.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise ValueError(f"{source}: UTF-16 or UTF-32 text (byte-order mark); hhpso reads UTF-8")
    nul = data.find(b"\x00")
    if nul >= 0:
        raise ValueError(f"{source}: not UTF-8 text (NUL byte at offset {nul}: binary, UTF-16 "
                         "or UTF-32?)")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{source}: not valid UTF-8 text (byte 0x{data[exc.start]:02X} at "
                         f"offset {exc.start})") from None


def parse_waypoints_json(text: str, source: str = "waypoints JSON") -> np.ndarray:
    """Waypoints from JSON text ``{"waypoints": [[x, y, z], ...]}``."""
    try:
        # Numbers beyond the float range become inf, which the checks below name.
        doc = json.loads(text, parse_constant=_reject_constant, parse_int=float,
                         parse_float=float)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{source}: malformed JSON: {exc}") from None
    except RecursionError:
        raise ValueError(f"{source}: JSON nested too deeply (a waypoint file needs 3 levels)") \
            from None
    except ValueError as exc:
        raise ValueError(f"{source}: {exc}") from None
    if not isinstance(doc, dict) or "waypoints" not in doc:
        raise ValueError(f'{source}: expected an object with the key "waypoints"')
    rows = doc["waypoints"]
    if not isinstance(rows, list):
        raise ValueError(f"{source}: waypoints must be a list of [x, y, z], "
                         f"got {type(rows).__name__}")
    if len(rows) > MAX_WAYPOINTS:
        raise ValueError(f"{source}: waypoints must hold at most {MAX_WAYPOINTS} points, "
                         f"got {len(rows)}")
    for i, row in enumerate(rows):
        if not isinstance(row, list) or len(row) != 3:
            shown = repr(row) if not isinstance(row, (list, dict)) else type(row).__name__ + \
                f" of {len(row)}"
            raise ValueError(f"{source}: waypoints[{i}] must be [x, y, z], got {shown}")
        for j, v in enumerate(row):
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                shown = repr(v) if not isinstance(v, (list, dict)) else type(v).__name__
                raise ValueError(f"{source}: waypoints[{i}][{j}] must be a number, got {shown}")
            if not math.isfinite(v):  # NaN and Infinity are refused above: an overflow
                raise ValueError(f"{source}: waypoints[{i}][{j}] must be finite: the number "
                                 "is too large for a float")
    if len(rows) < 2:
        raise ValueError(f"{source}: waypoints must hold at least 2 points, got {len(rows)}")
    return as_points(np.array(rows, dtype=np.float64).reshape(len(rows), 3),
                     f"{source}: waypoints")


def parse_waypoints_csv(text: str, source: str = "waypoints CSV") -> np.ndarray:
    """Waypoints from CSV text: rows ``x,y,z`` of decimal numbers, optionally the header
    ``x,y,z`` first; blank lines and lines starting with ``#`` are skipped.

    Any other non-numeric first row is an error naming its row and column (a header with a
    typo is not taken as a header). Raises ValueError naming ``source``.
    """
    if text.startswith("\ufeff"):
        text = text[1:]
    rows: list[list[float]] = []
    reader = csv.reader(_io.StringIO(text))
    first = True
    try:
        for fields in reader:
            line_no = reader.line_num
            if not fields or all(not f.strip() for f in fields):
                continue
            if fields[0].lstrip().startswith("#"):
                continue
            if first:
                first = False
                names = tuple(f.strip().lower() for f in fields)
                if names == CSV_HEADER:
                    continue
                if not any(_NUMBER.fullmatch(f.strip()) for f in fields):
                    # Meant as a header? Point at where it differs from x,y,z.
                    j = next((k for k in range(len(names))
                              if k >= 3 or names[k] != CSV_HEADER[k]), len(names))
                    shown = fields[j].strip() if j < len(fields) else ""
                    raise ValueError(f"{source} row {line_no}, column {j + 1}: {shown!r} is "
                                     "neither a number nor the header x,y,z")
            if len(fields) != 3:
                raise ValueError(f"{source} row {line_no}: expected 3 numbers x,y,z, got "
                                 f"{len(fields)} fields")
            values = []
            for j, f in enumerate(fields):
                token = f.strip()
                if not _NUMBER.fullmatch(token):
                    shown = token if len(token) <= 24 else token[:20] + "..."
                    raise ValueError(f"{source} row {line_no}, column {j + 1} "
                                     f"({'xyz'[j]}): {shown!r} is not a number")
                value = float(token)
                if not math.isfinite(value):
                    raise ValueError(f"{source} row {line_no}, column {j + 1} ({'xyz'[j]}): "
                                     f"{token[:24]} is too large for a float")
                values.append(value)
            rows.append(values)
            if len(rows) > MAX_WAYPOINTS:
                raise ValueError(f"{source}: waypoints must hold at most {MAX_WAYPOINTS} "
                                 "points")
    except csv.Error as exc:
        raise ValueError(f"{source} row {reader.line_num}: {exc}") from None
    if len(rows) < 2:
        raise ValueError(f"{source}: waypoints must hold at least 2 points, got {len(rows)}")
    return as_points(np.array(rows, dtype=np.float64), f"{source}: waypoints")


def display_name(path: PathLike) -> str:
    """How messages name a file: its path, or "standard input" / "standard output" for "-"
    (the caller knows which)."""
    name = os.fspath(path)
    return "standard input" if name == STANDARD_STREAM else name


def read_text_file(path: PathLike, max_bytes: int = MAX_WAYPOINT_FILE_BYTES) -> str:
    """The UTF-8 text of a file (see :func:`decode_text`), at most ``max_bytes`` long;
    errors name the file. ``-`` is standard input."""
    name = os.fspath(path)
    if name == STANDARD_STREAM:  # "-": standard input, read to its end
        import sys

        name = "standard input"
        stream = getattr(sys.stdin, "buffer", None)
        data = stream.read(max_bytes + 1) if stream is not None else sys.stdin.read(max_bytes + 1).encode()
        if len(data) > max_bytes:
            raise ValueError(f"{name}: larger than {max_bytes} bytes")
        return decode_text(data, name)
    if os.path.exists(name) and not os.path.isfile(name):  # a FIFO or a device never ends
        raise ValueError(f"{name}: not a regular file (a FIFO or a device is never read)")
    with open(name, "rb") as f:
        data = f.read(max_bytes + 1)
    if len(data) > max_bytes:
        raise ValueError(f"{name}: file larger than {max_bytes} bytes")
    return decode_text(data, name)


def read_waypoints(path: PathLike) -> np.ndarray:
    """Read an (n, 3) waypoint array from a JSON or CSV file.

    The format follows the extension (``.json``, ``.csv``); other extensions are sniffed
    (JSON if the text starts with ``{``). Raises ValueError naming the file and the field.
    """
    text = read_text_file(path)
    name = display_name(path)
    ext = Path(os.fspath(path)).suffix.lower()
    if ext == ".json" or (ext != ".csv" and text.lstrip("\ufeff \t\r\n").startswith(("{", "["))):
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


__all__ = ["STANDARD_STREAM", "display_name", "check_output", "parse_number", "CSV_HEADER", "MAX_WAYPOINTS", "Outputs", "atomic_path", "decode_text", "dumps_json",
           "parse_waypoints_csv", "parse_waypoints_json", "read_text_file", "read_waypoints",
           "remove_live_temps", "write_json_atomic", "write_text_atomic", "write_waypoints"]
