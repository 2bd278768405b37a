"""The meshes of the 3D view (:mod:`pyhhpso.viz.view3d`), each bounded in size so that worlds
of any size stay responsive: :data:`TERRAIN_MAX_TRIANGLES` for the terrain,
:data:`ZONE_MAX_SIDES` and :data:`DOME_BANDS` x :data:`DOME_SECTORS` for each prism and dome,
and :data:`PATH_MAX_POINTS` for each flown path.
"""

from __future__ import annotations

import math

import numpy as np

from .._core import Scenario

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
