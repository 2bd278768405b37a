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

Worlds of any size stay responsive because what the browser draws is bounded:
:data:`TERRAIN_MAX_TRIANGLES` for the terrain, :data:`ZONE_MAX_SIDES` and
:data:`DOME_BANDS` x :data:`DOME_SECTORS` for each prism and dome, and
:data:`PATH_MAX_POINTS` for each flown path.
"""

from __future__ import annotations

import csv
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._core import BSpline, Result, Scenario
from ..io.files import PathLike, atomic_path, check_output, read_text_file
from ..scenarios import ScenarioLike, load_scenario

#: Most terrain triangles drawn. 2 x 100 x 100: the paper's 100 m worlds keep their whole
#: 1 m grid (101 x 101 nodes), and a larger world is drawn on a grid of at most as many
#: nodes (a 2 km world at 5 m spacing: every 4th node, 20 m), which WebGL turns smoothly on
#: a laptop and which cost about 70 kB of the file (float32 heights).
TERRAIN_MAX_TRIANGLES = 20_000
#: Most sides of a no-fly-zone prism (a cylinder's 64-gon outline is drawn with 32).
ZONE_MAX_SIDES = 32
#: Latitude bands and longitude sectors of a threat dome (2 x 6 x 24 = 288 triangles); a
#: capture sphere has twice the bands.
DOME_BANDS = 6
DOME_SECTORS = 24
#: Most points of a flown path (a 100 Hz history of a 40 s flight has 4000); each kept
#: point is the one with the largest tracking error of its stretch, so peaks stay visible.
PATH_MAX_POINTS = 2000
#: Samples of the plan's B-spline drawn between two waypoints.
SPLINE_SAMPLES_PER_WAYPOINT = 8
#: Headroom above the highest thing drawn, where zones without a ceiling end (m).
CEILING_HEADROOM_M = 10.0
#: Vertical exaggeration is applied when the world is flatter than this (height / width).
MIN_VERTICAL_ASPECT = 0.25

#: The columns a flight CSV (``hhpso simulate -o``) must have for the view; a mission CSV
#: (``hhpso mission -o``) has ``leg`` too.
FLIGHT_COLUMNS = ("t", "x", "y", "z", "x_ref", "y_ref", "z_ref", "error")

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


# --- what is drawn ------------------------------------------------------------------------

@dataclass
class FlownPath:
    """A flown path in scenario metres: ``position`` and ``reference`` (n, 3), the tracking
    error (n,) in the vehicle's metres, ``leg`` (n,) for a mission (else None), and the
    ``scale`` the flight was flown at (vehicle metres = scenario metres x scale)."""

    position: np.ndarray
    reference: np.ndarray
    error: np.ndarray
    scale: float
    leg: np.ndarray | None = None


@dataclass
class MissionView:
    """What the view draws of a mission: the flown path, each leg's plan (None when only
    the CSV is known), the checkpoints (scenario m, may be empty), their labels and the
    capture radius (scenario m)."""

    flown: FlownPath
    plans: list
    checkpoints: np.ndarray
    labels: list
    capture_radius: float


def decimation_stride(rows: int, cols: int, max_triangles: int = TERRAIN_MAX_TRIANGLES) -> int:
    """The smallest stride s such that a rows x cols grid taken at every s-th node (the last
    row and column always kept) has at most ``max_triangles`` triangles."""
    s = 1
    while 2 * (_kept(rows, s) - 1) * (_kept(cols, s) - 1) > max_triangles:
        s += 1
    return s


def _kept(n: int, stride: int) -> int:
    return len(_kept_indices(n, stride))


def _kept_indices(n: int, stride: int) -> np.ndarray:
    idx = np.arange(0, n, stride)
    return idx if idx[-1] == n - 1 else np.append(idx, n - 1)


def decimated_terrain(scenario: Scenario, max_triangles: int = TERRAIN_MAX_TRIANGLES):
    """The terrain as drawn: (xs, ys, heights, stride). Every kept node carries the highest
    height of the grid cells around it, so the drawn surface is never below the terrain:
    a path that looks clear of it is clear (the hover gives the exact clearance)."""
    t = scenario.terrain
    if t.is_flat:
        b = scenario.bounds
        h = float(t.height(b.x_min, b.y_min))
        return (np.array([b.x_min, b.x_max]), np.array([b.y_min, b.y_max]),
                np.full((2, 2), h), 0)
    grid = np.asarray(t.grid)
    xs, ys = np.asarray(t.xs).ravel(), np.asarray(t.ys).ravel()
    stride = decimation_stride(grid.shape[0], grid.shape[1], max_triangles)
    if stride == 1:
        return xs, ys, grid, 1
    rows, cols = _kept_indices(grid.shape[0], stride), _kept_indices(grid.shape[1], stride)
    return xs[cols], ys[rows], _window_max(_window_max(grid, rows).T, cols).T, stride


def _window_max(grid: np.ndarray, kept: np.ndarray) -> np.ndarray:
    # Row k of the result: the maximum of the rows between the kept neighbours of kept[k],
    # which are all the rows of the coarse cells that touch it.
    lo = np.concatenate([[kept[0]], kept[:-1]])
    hi = np.concatenate([kept[1:], [kept[-1]]])
    return np.stack([grid[a:b + 1].max(axis=0) for a, b in zip(lo, hi)])


def zone_prism(zone, floor: float, ceiling: float, max_sides: int = ZONE_MAX_SIDES,
               pieces=()):
    """A zone's prism as a triangle mesh: (vertices, triangles (k, 3)), the first 2m
    vertices its outline's bottom and top rings, the outline cut to at most ``max_sides``
    sides and its band clipped to [floor, ceiling]; a cap is drawn only where the band ends
    inside that range (an open side: the zone goes on). A piece of a non-convex polygon
    draws the whole polygon: its outline's walls, and caps of ``pieces`` (all the polygon's
    convex pieces), one fan each."""
    if zone.is_piece:
        outline = np.asarray(zone.whole_vertices, dtype=float)
        caps = [np.asarray(p.vertices, dtype=float) for p in pieces] or [outline]
    else:
        outline = np.asarray(zone.outline(), dtype=float)
        if len(outline) > max_sides:
            outline = outline[np.linspace(0, len(outline), max_sides, endpoint=False).astype(int)]
        caps = [outline]
    m = len(outline)
    z_lo, z_hi = max(zone.z_min, floor), min(zone.z_max, ceiling)
    vertices = [np.column_stack([outline, np.full(m, z_lo)]),
                np.column_stack([outline, np.full(m, z_hi)])]
    k = np.arange(m)
    nxt = (k + 1) % m
    triangles = [np.column_stack([k, nxt, m + nxt]), np.column_stack([k, m + nxt, m + k])]
    count = 2 * m
    for cap in caps:  # convex (the core checks it): a fan covers each
        c = len(cap)
        fan = np.column_stack([np.zeros(c - 2, int), np.arange(1, c - 1), np.arange(2, c)])
        for ends_inside, z, up in ((zone.z_min > floor, z_lo, False), (zone.z_max < ceiling, z_hi, True)):
            if not ends_inside:
                continue
            if cap is outline:  # the ring itself
                first = m if up else 0
            else:
                first = count
                vertices.append(np.column_stack([cap, np.full(c, z)]))
                count += c
            triangles.append(fan + first if up else fan[:, ::-1] + first)
    return np.vstack(vertices), np.vstack(triangles)


def sphere_mesh(center, radius: float, dome: bool = True, bands: int = DOME_BANDS,
                sectors: int = DOME_SECTORS):
    """A dome (the upper half, for a threat's range above its site) or a whole sphere as a
    triangle mesh: (vertices, triangles), 2 x bands x sectors triangles (twice the bands
    for a sphere)."""
    n_bands = bands if dome else 2 * bands
    lat = np.linspace(0.0 if dome else -np.pi / 2, np.pi / 2, n_bands + 1)
    lon = np.linspace(0.0, 2 * np.pi, sectors, endpoint=False)
    la, lo = np.meshgrid(lat, lon, indexing="ij")
    vertices = np.asarray(center, float) + radius * np.column_stack(
        [(np.cos(la) * np.cos(lo)).ravel(), (np.cos(la) * np.sin(lo)).ravel(), np.sin(la).ravel()])
    i, j = np.meshgrid(np.arange(n_bands), np.arange(sectors), indexing="ij")
    a = (i * sectors + j).ravel()
    b = (i * sectors + (j + 1) % sectors).ravel()
    triangles = np.vstack([np.column_stack([a, b, b + sectors]),
                           np.column_stack([a, b + sectors, a + sectors])])
    return vertices, triangles


def decimate_path(values: np.ndarray, error: np.ndarray, max_points: int = PATH_MAX_POINTS):
    """The indices of a path's samples kept for drawing: all of them when there are at most
    ``max_points``, else the first, the last and of each stretch between them the one with
    the largest ``error``."""
    n = len(values)
    if n <= max_points:
        return np.arange(n)
    stretch = math.ceil((n - 2) / (max_points - 2))
    inner = np.arange(1, n - 1)
    picks = [chunk[np.argmax(error[chunk])] for chunk in np.array_split(
        inner, math.ceil(len(inner) / stretch))]
    return np.concatenate([[0], picks, [n - 1]]).astype(int)


# --- inputs -------------------------------------------------------------------------------

def plan_of(plan, scenario: Scenario, source: str = "plan") -> Result:
    """A plan (a :class:`Result` or a plan JSON file of ``hhpso plan -o``) checked against
    the scenario: ValueError naming the file when it was planned for another one."""
    if not isinstance(plan, Result):
        from ..trajectory import read_plan

        source = os.fspath(plan)
        plan = read_plan(plan)
    if plan.scenario and plan.scenario != scenario.name:
        raise ValueError(f"{source}: a plan for {plan.scenario!r}, not for {scenario.name!r}")
    w = np.asarray(plan.waypoints)
    for end, point, where in (("start", scenario.start, w[0]), ("goal", scenario.goal, w[-1])):
        if not np.allclose(where, point, rtol=0, atol=1e-6):
            raise ValueError(f"{source}: the plan's {end} {_xyz(where)} is not "
                             f"{scenario.name}'s {end} {_xyz(point)}")
    return plan


def _xyz(p) -> str:
    return "(" + ", ".join(f"{float(v):.3g}" for v in p) + ")"


def read_flight_csv(path: PathLike, scenario: Scenario, scale: float | None = None,
                    mission: bool = False) -> FlownPath:
    """A flight CSV (``hhpso simulate -o``) or, with ``mission``, a mission CSV (``hhpso
    mission -o``, with its ``leg`` column) as a :class:`FlownPath` in scenario metres.

    Without ``scale`` it is the one that puts the first reference point on the scenario's
    start (every flight starts there): a CSV whose reference starts elsewhere is refused,
    as a flight of another scenario. ValueError naming the file, row and column otherwise.
    """
    name = os.fspath(path)
    rows = list(csv.reader(read_text_file(name).splitlines()))
    if not rows:
        raise ValueError(f"{name}: empty, expected a header {','.join(FLIGHT_COLUMNS)}")
    header = [h.strip() for h in rows[0]]
    need = FLIGHT_COLUMNS + (("leg",) if mission else ())
    missing = [c for c in need if c not in header]
    if missing:
        what = "mission CSV (hhpso mission -o)" if mission else "flight CSV (hhpso simulate -o)"
        raise ValueError(f"{name}: missing column(s) {', '.join(missing)} of a {what}")
    cols = [header.index(c) for c in need]
    data = np.empty((len(rows) - 1, len(need)))
    for r, row in enumerate(rows[1:]):
        for k, c in enumerate(cols):
            try:
                data[r, k] = float(row[c])
            except (IndexError, ValueError):
                got = repr(row[c]) if c < len(row) else "nothing"
                raise ValueError(f"{name} row {r + 2}, column {need[k]}: expected a number, "
                                 f"got {got}") from None
    if len(data) < 2:
        raise ValueError(f"{name}: needs at least 2 rows of states, got {len(data)}")
    if not np.isfinite(data).all():
        r, k = np.argwhere(~np.isfinite(data))[0]
        raise ValueError(f"{name} row {r + 2}, column {need[k]}: not a finite number")
    reference = data[:, 4:7]
    if scale is None:
        start = np.asarray(scenario.start, float)
        scale = float(reference[0] @ start / (start @ start)) if start @ start > 0 else 1.0
        if not (scale > 0 and np.allclose(reference[0], scale * start, rtol=1e-6, atol=1e-6)):
            raise ValueError(f"{name}: the flight starts at {_xyz(reference[0])}, which is not "
                             f"{scenario.name}'s start {_xyz(start)} at any scale: a flight "
                             "of another scenario?")
    return FlownPath(data[:, 1:4] / scale, reference / scale, data[:, 7], float(scale),
                     data[:, 8].astype(int) if mission else None)


def flown_path_of(flight) -> FlownPath:
    """A :class:`pyhhpso.flight.sim.Flight` or :class:`pyhhpso.flight.mission.Mission` as a
    :class:`FlownPath`."""
    h = flight.history
    scale = float(flight.vehicle.scale if hasattr(flight, "vehicle") else flight.trajectory.scale)
    leg = np.asarray(h["leg"]).astype(int) if "leg" in h else None
    return FlownPath(np.asarray(h["position"]) / scale, np.asarray(h["reference"]) / scale,
                     np.asarray(h["tracking_error"]), scale, leg)


def mission_view_of(mission, scenario: Scenario, checkpoints=None,
                    capture_radius: float = 3.0) -> MissionView:
    """A :class:`pyhhpso.flight.mission.Mission`, or a mission CSV with the ``checkpoints``
    it flew to (scenario m) and its capture radius, as a :class:`MissionView`."""
    from ..flight.mission import checkpoint_label

    if isinstance(mission, (str, os.PathLike)):
        flown = read_flight_csv(mission, scenario, mission=True)
        points = np.zeros((0, 3)) if checkpoints is None else np.asarray(checkpoints, float)
        plans, radius = [], capture_radius
    else:
        flown, points = flown_path_of(mission), np.asarray(mission.checkpoints)
        plans, radius = [leg.result.waypoints for leg in mission.legs], mission.capture_radius
    points = points.reshape(-1, 3)
    return MissionView(flown, plans, points, [checkpoint_label(k) for k in range(len(points))],
                       float(radius))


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
