"""The rules every fuzz target shares (tests/fuzz/harness.py, flight_targets.py): a broken
promise is a Finding; an error message must be one line; scratch files go to one folder."""

from __future__ import annotations


class Finding(AssertionError):
    """A broken promise (as opposed to a rejected input, which is fine)."""


def _one_line(exc: BaseException) -> None:
    text = str(exc)
    if "\n" in text.strip() or not text.strip():
        raise Finding(f"error message is not one line: {text!r}")


_SCRATCH: list[str] = []


def _scratch() -> str:
    if not _SCRATCH:
        import tempfile

        _SCRATCH.append(tempfile.mkdtemp(prefix="hhpso-fuzz-"))
    return _SCRATCH[0]
