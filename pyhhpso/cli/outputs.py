"""The click callbacks of every output option (``-o``, ``--plot``, ``--save-plan``, ...): a
path that cannot be written, or an image name of no known format, fails with one line
before the command's work, not after it (the outputs themselves are staged and committed
together at the end, :class:`pyhhpso.io.files.Outputs`)."""

from __future__ import annotations

import click


def output_file(ctx, param, value: str | None) -> str | None:
    """An output file path that can be written (or None)."""
    if value is not None:
        from pyhhpso.io.files import check_output

        try:
            check_output(value)
        except (OSError, ValueError) as exc:
            raise click.BadParameter(str(exc)) from None
    return value


def image_file(ctx, param, value: str | None) -> str | None:
    """An image output path (png, pdf, svg, ...) that can be written (or None)."""
    if value is not None:
        from pyhhpso.viz.plots import image_format

        try:
            image_format(value)
        except ValueError as exc:
            raise click.BadParameter(str(exc)) from None
    return output_file(ctx, param, value)


__all__ = ["image_file", "output_file"]
