"""Plots: the artists drawn match the scenario; files are written atomically."""

from __future__ import annotations

import os

import numpy as np
import pytest
from matplotlib.patches import Circle, Polygon

from pyhhpso.viz import plots


def test_top_view_artists(scenarios):
    s = scenarios[3]
    fig = plots.new_figure()
    ax = fig.add_subplot()
    path = np.linspace(s.start, s.goal, 12)
    art = plots.draw_scenario(ax, s, path)
    assert len(art["radars"]) == len(s.radars) and len(art["missiles"]) == len(s.missiles)
    assert len(art["zones"]) == len(s.no_fly_zones)
    circles = [p for p in ax.patches if isinstance(p, Circle)]
    assert sorted(c.radius for c in circles) == sorted(
        [r.range for r in s.radars] + [m.range for m in s.missiles])
    centers = {tuple(np.round(c.center, 9)) for c in art["radars"]}
    assert centers == {tuple(np.round(r.position[:2], 9)) for r in s.radars}
    for poly, zone in zip(art["zones"], s.no_fly_zones):
        assert isinstance(poly, Polygon)
        assert np.allclose(poly.get_xy()[: len(zone.outline())], zone.outline())
    line = art["path"][0]
    assert np.array_equal(line.get_xdata(), path[:, 0])
    assert np.array_equal(line.get_ydata(), path[:, 1])
    assert ax.get_xlim() == (0, 100) and ax.get_ylim() == (0, 100)
    assert not art["terrain"]  # flat terrain: no shading


def test_rugged_terrain_is_shaded(scenarios):
    fig = plots.plot_scenario(scenarios[4])
    ax = fig.axes[0]
    assert len(ax.images) == 1
    assert np.array_equal(ax.images[0].get_array(), scenarios[4].terrain.grid)
    assert "scenario4" in ax.get_title()


def test_save_png_atomically(tmp_path, scenarios):
    out = tmp_path / "s.png"
    plots.save_scenario_plot(scenarios[4], out, np.linspace(scenarios[4].start,
                                                            scenarios[4].goal, 5))
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert os.listdir(tmp_path) == ["s.png"]
    with pytest.raises(ValueError, match="unsupported image format"):
        plots.save_scenario_plot(scenarios[1], tmp_path / "s.xyz")
    assert os.listdir(tmp_path) == ["s.png"]
