"""Output names checked as click callbacks, so that a name that cannot be written fails
before the work (a plan, a flight), not after it."""

from __future__ import annotations

from typing import Callable

import click


def checked_output(check: Callable[[str], object]) -> Callable:
    """A click callback that passes an output name through ``check`` (which raises
    ValueError for a name it cannot write) and turns its error into the option's usage
    error (one line, exit 2)."""
    def callback(ctx, param, value: str | None) -> str | None:
        if value is not None:
            try:
                check(value)
            except ValueError as exc:
                raise click.BadParameter(str(exc)) from None
        return value

    return callback
