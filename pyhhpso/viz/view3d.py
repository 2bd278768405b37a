"""The 3D view: the world, a plan, a flight and a mission in one interactive plotly figure,
written as one self-contained HTML file (plotly.js embedded: it opens offline).

>>> import pyhhpso
>>> from pyhhpso.viz.view import view, save_view
>>> fig = view("scenario4", plan=pyhhpso.plan("scenario4"))   # a plotly Figure
>>> save_view(fig, "view.html")                                # doctest: +SKIP

Layers (each a legend entry that toggles it; every trace's ``meta`` names its layer and
how many things it draws): the terrain as a shaded surface, the no-fly zones as
translucent prisms over their altitude bands, radar and missile ranges as translucent
domes, start and goal, the plan's waypoints (hover: index, altitude, clearance, the
constraint closest to breaking, from :func:`pyhhpso.viz.explain.explain_waypoints`), its
B-spline and control polygon, the flown path coloured by tracking error, and a mission's
legs, checkpoints and capture spheres. Every coordinate is in scenario metres: a flight's
positions (the vehicle's metres) are divided by its scale, which the title states.

Worlds of any size stay responsive because what the browser draws is bounded (the meshes:
:mod:`pyhhpso.viz.view_meshes`); the plan, flight and mission given are read and checked by
:mod:`pyhhpso.viz.view_inputs`.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from .._core import BSpline, Result, Scenario
from ..io.files import PathLike, atomic_path, check_output
from ..scenarios import ScenarioLike, load_scenario
from .view_inputs import (
    FLIGHT_COLUMNS,
    FlownPath,
    MissionView,
    _xyz,
    flown_path_of,
    mission_view_of,
    plan_of,
    read_flight_csv,
)
from .view_meshes import (
    PATH_MAX_POINTS,
    TERRAIN_MAX_TRIANGLES,
    ZONE_MAX_SIDES,
    decimate_path,
    decimated_terrain,
    decimation_stride,
    sphere_mesh,
    zone_prism,
)

#: Samples of the plan's B-spline drawn between two waypoints.
SPLINE_SAMPLES_PER_WAYPOINT = 8
#: Headroom above the highest thing drawn, where zones without a ceiling end (m).
CEILING_HEADROOM_M = 10.0
#: Vertical exaggeration is applied when the world is flatter than this (height / width).
MIN_VERTICAL_ASPECT = 0.25

# The colours of the 2D figures (pyhhpso.viz.plots), as plotly takes them.
_RADAR, _MISSILE, _ZONE, _PATH = "#ff7f0e", "#d62728", "#9467bd", "#1f77b4"
_LEG_COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
               "#e377c2", "#7f7f7f", "#bcbd22", "#17becf")


def _plotly():
    try:
        import plotly.graph_objects as go
    except ImportError:
        raise ValueError("the 3D view needs plotly: pip install 'hhpso[view]'") from None
    return go


# --- the figure ---------------------------------------------------------------------------

def _mesh(go, vertices, triangles, *, name, color, opacity, layer, count, hover,
          showlegend=True, legendgroup=None):
    vertices = vertices.astype(np.float32)  # drawn, not measured: half the bytes of float64
    return go.Mesh3d(x=vertices[:, 0], y=vertices[:, 1], z=vertices[:, 2],
                     i=triangles[:, 0], j=triangles[:, 1], k=triangles[:, 2],
                     color=color, opacity=opacity, flatshading=True, name=name,
                     legendgroup=legendgroup or layer, showlegend=showlegend,
                     hovertext=hover, hoverinfo="text",
                     meta={"layer": layer, "count": count, "triangles": len(triangles)})


def _merged(parts):
    """Meshes [(vertices, triangles, hover text)] as one mesh (one trace a layer: a world
    of hundreds of zones is a handful of traces, not hundreds)."""
    vertices, triangles, hover, offset = [], [], [], 0
    for v, t, text in parts:
        vertices.append(v)
        triangles.append(t + offset)
        hover += [text] * len(v)
        offset += len(v)
    return np.vstack(vertices), np.vstack(triangles), hover


def _lines(go, loops, **kwargs):
    """Polylines as one Scatter3d trace (None between them)."""
    xyz = [[], [], []]
    for loop in loops:
        for k in range(3):
            xyz[k] += list(loop[:, k]) + [None]
    return go.Scatter3d(x=xyz[0], y=xyz[1], z=xyz[2], mode="lines", **kwargs)


def _ceiling(scenario: Scenario, things) -> float:
    tops = [float(scenario.terrain.max_height), float(scenario.start[2]),
            float(scenario.goal[2])]
    tops += [float(np.max(np.asarray(p)[:, 2])) for p in things if len(p)]
    tops += [float(s.position[2] + s.range) for s in list(scenario.radars) + list(scenario.missiles)]
    return min(float(scenario.bounds.z_max), max(tops) + CEILING_HEADROOM_M)


def view(scenario: ScenarioLike, plan=None, flight=None, mission=None, *,
         checkpoints=None, capture_radius: float = 3.0, title: str | None = None):
    """The 3D view of ``scenario`` (a Scenario, built-in name or file) as a plotly Figure,
    with ``plan`` (a Result or plan JSON file), ``flight`` (a Flight or flight CSV) and
    ``mission`` (a Mission, or a mission CSV with its ``checkpoints`` and
    ``capture_radius``) when given. ValueError for a plan or flight of another scenario
    or a CSV without the columns the view needs."""
    go = _plotly()
    s = load_scenario(scenario)
    result = plan_of(plan, s) if plan is not None else None
    flown = None
    if flight is not None:
        flown = (read_flight_csv(flight, s) if isinstance(flight, (str, os.PathLike))
                 else flown_path_of(flight))
    legs = mission_view_of(mission, s, checkpoints, capture_radius) if mission is not None else None
    drawn = [np.asarray(result.waypoints)] if result is not None else []
    drawn += [f.position for f in (flown, legs.flown if legs else None) if f is not None]
    if legs is not None:
        drawn += [legs.checkpoints + [0, 0, legs.capture_radius]]
    floor = float(s.terrain.min_height)
    ceiling = _ceiling(s, drawn)
    traces = [_terrain_trace(go, s)]
    traces += _zone_traces(go, s, floor, ceiling)
    traces += _threat_traces(go, s)
    traces += _endpoint_traces(go, s)
    if result is not None:
        traces += _plan_traces(go, s, result)
    if flown is not None:
        traces += _flown_traces(go, flown, "flight", show_reference=result is None)
    if legs is not None:
        traces += _mission_traces(go, legs)
    scales = {f.scale for f in (flown, legs.flown if legs else None) if f is not None}
    fig = go.Figure(traces)
    _layout(fig, s, floor, ceiling, title, scales)
    return fig


def _terrain_trace(go, s: Scenario):
    xs, ys, heights, stride = decimated_terrain(s)
    from matplotlib import colormaps

    from .plots import TERRAIN_CMAP

    cmap = colormaps[TERRAIN_CMAP]
    scale = [[t, "#%02x%02x%02x" % tuple(int(255 * c) for c in cmap(0.2 + 0.6 * t)[:3])]
             for t in np.linspace(0.0, 1.0, 9)]
    kind = "flat" if stride == 0 else ("full grid" if stride == 1 else f"every {stride}th node")
    return go.Surface(x=xs, y=ys, z=heights.astype(np.float32), colorscale=scale, showscale=False, name="terrain",
                      showlegend=True, legendgroup="terrain", opacity=1.0,
                      hovertemplate="terrain %{z:.1f} m at (%{x:.1f}, %{y:.1f})<extra></extra>",
                      lighting={"ambient": 0.6, "diffuse": 0.8},
                      meta={"layer": "terrain", "count": 1, "stride": stride, "drawn": kind,
                            "triangles": 2 * (len(xs) - 1) * (len(ys) - 1)})


def _zone_traces(go, s: Scenario, floor: float, ceiling: float):
    zones = list(s.no_fly_zones)
    if not zones:
        return []
    # One prism a zone of the scenario file: a non-convex polygon's pieces draw as its whole
    # outline (Scenario.zone_sources), as the 2D plots do.
    by_source: dict[int, list] = {}
    for zone, source in zip(zones, s.zone_sources()):
        by_source.setdefault(source, []).append(zone)
    parts, loops = [], []
    for k, pieces in by_source.items():
        zone = pieces[0]
        v, t = zone_prism(zone, floor, ceiling, pieces=pieces if zone.is_piece else ())
        band = (f"z {'-inf' if zone.z_min <= -1e4 else f'{zone.z_min:g}'} to "
                f"{'+inf' if zone.z_max >= 1e4 else f'{zone.z_max:g}'} m")
        name = "polygon" if zone.is_piece else zone.shape_name
        parts.append((v, t, f"no-fly zone {k} ({name}), {band}"))
        m = len(zone.whole_vertices) if zone.is_piece else min(len(zone.outline()), ZONE_MAX_SIDES)
        loops += [np.vstack([v[:m], v[:1]]), np.vstack([v[m:2 * m], v[m:m + 1]])]
    v, t, hover = _merged(parts)
    return [_mesh(go, v, t, name=f"no-fly zones ({len(by_source)})", color=_ZONE, opacity=0.35,
                  layer="zones", count=len(by_source), hover=hover),
            _lines(go, loops, line={"color": "#3b2a55", "width": 2}, legendgroup="zones",
                   showlegend=False, hoverinfo="skip", name="zone edges",
                   meta={"layer": "zone edges", "count": len(by_source)})]


def _threat_traces(go, s: Scenario):
    traces = []
    for kind, sites, color in (("radars", list(s.radars), _RADAR),
                               ("missiles", list(s.missiles), _MISSILE)):
        if not sites:
            continue
        what = kind[:-1]
        parts = [(*sphere_mesh(site.position, site.range),
                  f"{what} {k}: range {site.range:g} m")
                 for k, site in enumerate(sites)]
        v, t, hover = _merged(parts)
        traces.append(_mesh(go, v, t, name=f"{what} ranges ({len(sites)})", color=color,
                            opacity=0.18, layer=kind, count=len(sites), hover=hover))
    return traces


def _endpoint_traces(go, s: Scenario):
    out = []
    for name, p, symbol, color in (("start", s.start, "circle", "#2ca02c"),
                                   ("goal", s.goal, "diamond", "#ffd700")):
        out.append(go.Scatter3d(x=[p[0]], y=[p[1]], z=[p[2]], mode="markers", name=name,
                                marker={"size": 7, "symbol": symbol, "color": color,
                                        "line": {"color": "black", "width": 1}},
                                hovertemplate=f"{name} {_xyz(p)}<extra></extra>",
                                meta={"layer": name, "count": 1}))
    return out


def _plan_traces(go, s: Scenario, result: Result):
    from .explain import explain_waypoints

    w = np.asarray(result.waypoints)
    control = np.asarray(result.control_points)
    samples = min(len(w) * SPLINE_SAMPLES_PER_WAYPOINT, 4000)
    curve = BSpline(len(control), samples).evaluate(control)
    margins = explain_waypoints(s, w)
    hover = ["<br>".join(m.describe()) for m in margins]
    return [
        go.Scatter3d(x=curve[:, 0], y=curve[:, 1], z=curve[:, 2], mode="lines",
                     name="plan (B-spline)", legendgroup="plan", hoverinfo="skip",
                     line={"color": _PATH, "width": 5},
                     meta={"layer": "plan spline", "count": samples}),
        go.Scatter3d(x=w[:, 0], y=w[:, 1], z=w[:, 2], mode="markers",
                     name=f"plan waypoints ({len(w)})", legendgroup="plan",
                     marker={"size": 3, "color": ["#d62728" if m.broken else _PATH
                                                  for m in margins]},
                     hovertext=hover, hoverinfo="text",
                     meta={"layer": "plan waypoints", "count": len(w)}),
        go.Scatter3d(x=control[:, 0], y=control[:, 1], z=control[:, 2], mode="lines+markers",
                     name="control polygon", visible="legendonly",
                     line={"color": "#7f7f7f", "width": 2, "dash": "dot"},
                     marker={"size": 3, "symbol": "square", "color": "#7f7f7f"},
                     hovertemplate="control point %{pointNumber}<extra></extra>",
                     meta={"layer": "control polygon", "count": len(control)}),
    ]


def _flown_traces(go, flown: FlownPath, layer: str, show_reference: bool):
    keep = decimate_path(flown.position, flown.error)
    p, e = flown.position[keep], flown.error[keep]
    leg_text = (["leg %d" % k for k in flown.leg[keep]] if flown.leg is not None
                else [""] * len(keep))
    hover = [f"{layer} {t}<br>tracking error {err:.3g} m (vehicle)".replace("  ", " ")
             for t, err in zip(leg_text, e)]
    traces = [go.Scatter3d(
        x=p[:, 0], y=p[:, 1], z=p[:, 2], mode="lines", name=f"{layer}: flown path",
        legendgroup=layer, hovertext=hover, hoverinfo="text",
        line={"color": e, "colorscale": "Viridis", "width": 6, "cmin": 0.0,
              "cmax": float(max(flown.error.max(), 1e-9)),
              # Bottom left, clear of the legend (top right).
              "colorbar": {"title": {"text": "tracking error<br>(vehicle m)"}, "len": 0.4,
                           "x": 0.01, "xanchor": "left", "y": 0.02, "yanchor": "bottom",
                           "thickness": 15}},
        meta={"layer": f"{layer} flown", "count": len(keep), "samples": len(flown.error),
              "scale": flown.scale})]
    if show_reference:
        r = flown.reference[decimate_path(flown.reference, flown.error)]
        traces.append(go.Scatter3d(x=r[:, 0], y=r[:, 1], z=r[:, 2], mode="lines",
                                   name=f"{layer}: reference", legendgroup=layer,
                                   line={"color": "#555555", "width": 2, "dash": "dash"},
                                   hoverinfo="skip",
                                   meta={"layer": f"{layer} reference", "count": len(r)}))
    return traces


def _mission_traces(go, legs: MissionView):
    traces = _flown_traces(go, legs.flown, "mission", show_reference=not legs.plans)
    for k, w in enumerate(legs.plans):
        w = np.asarray(w)
        traces.append(go.Scatter3d(
            x=w[:, 0], y=w[:, 1], z=w[:, 2], mode="lines+markers", name=f"leg {k} plan",
            legendgroup="mission legs", line={"color": _LEG_COLORS[k % 10], "width": 4},
            marker={"size": 2, "color": _LEG_COLORS[k % 10]},
            hovertemplate=f"leg {k} waypoint %{{pointNumber}}, z %{{z:.1f}} m<extra></extra>",
            meta={"layer": "mission leg", "count": len(w), "leg": k}))
    c = legs.checkpoints
    if len(c):
        traces.append(go.Scatter3d(
            x=c[:, 0], y=c[:, 1], z=c[:, 2], mode="markers+text", text=legs.labels,
            name=f"checkpoints ({len(c)})", legendgroup="checkpoints",
            marker={"size": 6, "symbol": "diamond", "color": "#2ca02c"},
            hovertemplate="checkpoint %{text} (%{x:.1f}, %{y:.1f}, %{z:.1f})<extra></extra>",
            meta={"layer": "checkpoints", "count": len(c)}))
        parts = [(*sphere_mesh(p, legs.capture_radius, dome=False),
                  f"checkpoint {label}: capture radius {legs.capture_radius:g} m")
                 for p, label in zip(c, legs.labels)]
        v, t, hover = _merged(parts)
        traces.append(_mesh(go, v, t, name="capture spheres", color="#2ca02c", opacity=0.2,
                            layer="capture spheres", count=len(c), hover=hover,
                            legendgroup="checkpoints", showlegend=False))
    return traces


def _layout(fig, s: Scenario, floor: float, ceiling: float, title: str | None, scales) -> None:
    b = s.bounds
    dx, dy, dz = b.x_max - b.x_min, b.y_max - b.y_min, max(ceiling - floor, 1e-6)
    width = max(dx, dy)
    exaggeration = max(1.0, MIN_VERTICAL_ASPECT * width / dz)
    units = "all coordinates in scenario m"
    if scales:
        units += "; flown at scale " + ", ".join(f"{v:g}" for v in sorted(scales)) + \
                 " (positions divided by it)"
    if exaggeration > 1.0:
        units += f"; heights exaggerated x{exaggeration:.1f}"
    n = (len(s.radars), len(s.missiles), len(s.no_fly_zones))
    heading = title or f"{s.name}: {n[0]} radars, {n[1]} missiles, {n[2]} no-fly zones"
    fig.update_layout(
        title={"text": f"{heading}<br><sub>{units}</sub>"},
        scene={"xaxis": {"title": {"text": "x (m)"}, "range": [b.x_min, b.x_max]},
               "yaxis": {"title": {"text": "y (m)"}, "range": [b.y_min, b.y_max]},
               "zaxis": {"title": {"text": "z (m)"}, "range": [floor, ceiling]},
               "aspectmode": "manual",
               "aspectratio": {"x": dx / width, "y": dy / width,
                               "z": dz * exaggeration / width}},
        legend={"groupclick": "togglegroup", "itemsizing": "constant"},
        margin={"l": 0, "r": 0, "t": 60, "b": 0},
        meta={"units": "scenario m", "scales": sorted(scales), "scenario": s.name,
              "vertical_exaggeration": exaggeration})


# --- files --------------------------------------------------------------------------------

#: The element id of the plot in a written view (the browser test waits for it).
DIV_ID = "hhpso-view"


def check_view_path(path: PathLike) -> str:
    """``path`` if a view can be written there (an .html name that
    :func:`pyhhpso.io.files.check_output` lets through, plotly installed), else ValueError
    or OSError naming it: call it before any work."""
    name = os.fspath(path)
    if Path(name).suffix.lower() not in (".html", ".htm"):
        raise ValueError(f"output {name!r}: a view is an .html file")
    check_output(name)
    _plotly()
    return name


def check_png_path(path: PathLike) -> str:
    """``path`` if the static view can be written there (a .png name, kaleido installed),
    else ValueError naming it: call it before any work."""
    name = os.fspath(path)
    if Path(name).suffix.lower() != ".png":
        raise ValueError(f"output {name!r}: the static view is a .png file")
    check_output(name)
    try:
        import kaleido  # noqa: F401
    except ImportError:
        raise ValueError("the PNG view needs kaleido: pip install 'hhpso[view]'") from None
    return name


def view_html(fig) -> str:
    """The figure as one self-contained HTML page (plotly.js embedded, no network)."""
    return fig.to_html(include_plotlyjs=True, full_html=True, div_id=DIV_ID,
                       config={"displaylogo": False, "responsive": True})


def save_view(fig, path: PathLike, *, outputs=None) -> None:
    """Write the figure as HTML to ``path`` atomically, or stage it in ``outputs`` (a
    :class:`pyhhpso.io.files.Outputs`) to land with a command's other files."""
    check_view_path(path)
    text = view_html(fig)
    if outputs is not None:
        outputs.write_text(path, text)
        return
    with atomic_path(path, suffix=".html") as tmp:
        Path(tmp).write_text(text, encoding="utf-8")


def save_view_png(fig, path: PathLike, width: int = 1200, height: int = 900, *,
                  outputs=None) -> None:
    """The same 3D scene as a static PNG (for papers) through kaleido, which renders it in
    an installed Chromium or Chrome: without one it cannot be made, and this raises
    ValueError saying so."""
    name = check_png_path(path)
    try:
        data = fig.to_image(format="png", width=width, height=height)
    except Exception as exc:  # kaleido's errors when no browser can be started
        raise ValueError(f"cannot make {name}: kaleido needs Chromium or Chrome to render the "
                         f"3D scene ({' '.join(str(exc).split())[:200]})") from None
    if outputs is not None:
        with open(outputs.path(name, suffix=".png"), "wb") as f:
            f.write(data)
        return
    with atomic_path(name, suffix=".png") as tmp:
        Path(tmp).write_bytes(data)


def write_view(path: PathLike, scenario, *, outputs=None, **layers) -> None:
    """:func:`view` of ``scenario`` with ``layers`` (plan, flight, mission, ...), saved to
    ``path`` (see :func:`save_view`): what ``--view FILE.html`` of a command writes."""
    save_view(view(scenario, **layers), path, outputs=outputs)


__all__ = ["DIV_ID", "FLIGHT_COLUMNS", "FlownPath", "MissionView", "PATH_MAX_POINTS",
           "TERRAIN_MAX_TRIANGLES", "ZONE_MAX_SIDES", "check_png_path", "check_view_path", "decimate_path",
           "decimated_terrain", "decimation_stride", "flown_path_of", "mission_view_of",
           "plan_of", "read_flight_csv", "save_view", "save_view_png", "sphere_mesh", "view",
           "view_html", "write_view", "zone_prism"]
