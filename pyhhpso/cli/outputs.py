"""The click callbacks of every output option (``-o``, ``--plot``, ``--save-plan``, ...): a
path that cannot be written, or an image name of no known format, fails with one line
before the command's work, not after it (the outputs themselves are staged and committed
together at the end, :class:`pyhhpso.io.files.Outputs`)."""

from __future__ import annotations

import click


def _refused(check, value: str) -> None:
    # The check's one line becomes the option's usage error (exit 2).
    try:
        check(value)
    except (OSError, ValueError) as exc:
        raise click.BadParameter(str(exc)) from None


def output_file(ctx, param, value: str | None) -> str | None:
    """An output file path that can be written (or None)."""
    if value is not None:
        from pyhhpso.io.files import check_output

        _refused(check_output, value)
    return value


def image_file(ctx, param, value: str | None) -> str | None:
    """An image output path (png, pdf, svg, ...) that can be written (or None)."""
    if value is not None:
        from pyhhpso.viz.plots import image_format

        _refused(image_format, value)
    return output_file(ctx, param, value)


def view_file(ctx, param, value: str | None) -> str | None:
    """A 3D view's output path (.html, plotly installed) that can be written (or None)."""
    if value is not None:
        from pyhhpso.viz.view3d import check_view_path  # plotly only when a view is asked for

        _refused(check_view_path, value)
    return value


def png_file(ctx, param, value: str | None) -> str | None:
    """The static 3D view's output path (.png, kaleido installed) that can be written."""
    if value is not None:
        from pyhhpso.viz.view3d import check_png_path

        _refused(check_png_path, value)
    return value


__all__ = ["image_file", "output_file", "png_file", "view_file"]
