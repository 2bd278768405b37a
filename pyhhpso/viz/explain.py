"""Why a plan is not strictly successful, in words a user can act on.

:func:`explain` looks at the world (start and goal clearance, the climb or glide the
straight line would need) and at the plan's waypoints, segment by segment (slopes against
α(z) and β(z), turning angles, clearance above the terrain, no-fly zones at the waypoints
and between them), and returns one :class:`Reason` per blocking cause, the worst first
within each kind, each naming where it is and what to try.

>>> import pyhhpso
>>> s = pyhhpso.load_scenario("scenario1")
>>> pyhhpso.explain(s, pyhhpso.plan(s))   # a strict plan: nothing blocks
[]
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from .._core import CostModel, Scenario
from ..evaluate import as_points, evaluate
from ..scenarios import ScenarioLike, load_scenario

#: Samples per metre of segment when looking for zone cuts between waypoints.
_ZONE_SAMPLES_PER_M = 4.0
#: Zones listed one by one; the rest are counted in one line.
_MAX_ZONE_REASONS = 5


@dataclass
class Reason:
    """One blocking cause: ``kind`` (a short key), ``message`` (the words for the user),
    ``where`` (segment or waypoint index, or None for the world itself) and ``value``
    (the violation, in the unit the message uses)."""

    kind: str
    message: str
    where: int | None = None
    value: float | None = None

    def to_dict(self) -> dict:
        return asdict(self)

    def __str__(self) -> str:
        return self.message


def _world_reasons(s: Scenario) -> list[Reason]:
    reasons = []
    lim = s.limits
    for label, p in (("start", s.start), ("goal", s.goal)):
        clearance = float(p[2] - s.terrain.height(float(p[0]), float(p[1])))
        if clearance < lim.h_safe:
            reasons.append(Reason(
                f"{label}_below_h_safe",
                f"{label} is {clearance:.1f} m above terrain, below H_safe = {lim.h_safe:g} m: "
                f"no path can be strictly successful; raise the {label} to at least "
                f"{p[2] + lim.h_safe - clearance:.1f} m", None, lim.h_safe - clearance))
    dz = float(s.goal[2] - s.start[2])
    distance = float(np.hypot(*(s.goal[:2] - s.start[:2])))
    z_low = float(min(s.start[2], s.goal[2]))
    z_high = float(max(s.start[2], s.goal[2]))
    if dz > 0:
        slope = min(lim.max_climb(z_low), lim.max_climb(z_high))
        need = dz / slope
        if need > distance:
            reasons.append(Reason(
                "climb_too_steep",
                f"goal is {dz:.1f} m above start but only {distance:.0f} m away: the climb "
                f"limit {slope:.2f} needs at least {need:.0f} m of horizontal path (the "
                f"path must detour; try --time-budget-ms 200)", None,
                need - distance))
    elif dz < 0:
        slope = min(-lim.min_glide(z_low), -lim.min_glide(z_high))
        need = -dz / slope
        if need > distance:
            reasons.append(Reason(
                "descent_too_steep",
                f"goal is {-dz:.1f} m below start but only {distance:.0f} m away: the glide "
                f"limit {slope:.2f} needs at least {need:.0f} m of horizontal path (the "
                f"path must detour; try --time-budget-ms 200)", None,
                need - distance))
    return reasons


def _turn_angles(w: np.ndarray) -> np.ndarray:
    d = np.diff(w[:, :2], axis=0)
    a, b = d[:-1], d[1:]
    cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return np.abs(np.arctan2(cross, np.einsum("ij,ij->i", a, b)))


def _suggest_waypoints(n: int, length: float, width: float) -> int:
    """Waypoints that make every segment at most half of ``width`` on a path of ``length``."""
    return max(2 * n, int(math.ceil(length / max(0.5 * width, 0.1))) + 1)


def _zone_width(zone) -> float:
    name = zone.shape_name
    if name == "cylinder":
        return 2.0 * zone.radius
    if name == "box":
        return min(zone.length, zone.width)
    lower, upper = zone.lower, zone.upper
    return float(min(upper[0] - lower[0], upper[1] - lower[1]))


def _path_reasons(s: Scenario, w: np.ndarray) -> list[Reason]:
    lim = s.limits
    n = len(w)
    reasons: list[Reason] = []
    d = np.diff(w, axis=0)
    horizontal = np.maximum(np.hypot(d[:, 0], d[:, 1]), 1e-6)
    slope = d[:, 2] / horizontal
    alpha = np.array([lim.max_climb(float(z)) for z in w[:-1, 2]])
    beta = np.array([lim.min_glide(float(z)) for z in w[:-1, 2]])
    # The steepest climb above α(z) and the steepest descent below β(z), each named once.
    for kind, excess, says in (
            ("climb", slope - alpha, lambda i: f"climbs at slope {slope[i]:.3f} > α(z) = "
                                               f"{alpha[i]:.3f}"),
            ("glide", beta - slope, lambda i: f"descends at slope {slope[i]:.3f} < β(z) = "
                                              f"{beta[i]:.3f}")):
        if excess.max() > 0:
            i = int(np.argmax(excess))
            reasons.append(Reason(
                kind, f"segment {i} {says(i)} at z = {w[i, 2]:.1f} m "
                      f"({int((excess > 0).sum())} segment(s) too steep)", i, float(excess[i])))
    if n >= 3:
        turn = _turn_angles(w) - lim.theta_max
        if turn.max() > 0:
            i = int(np.argmax(turn)) + 1
            reasons.append(Reason(
                "turn", f"waypoint {i} turns by {math.degrees(turn[i - 1] + lim.theta_max):.1f}°"
                        f" > θ_max = {math.degrees(lim.theta_max):.1f}°", i, float(turn[i - 1])))
    ground = s.terrain.heights(w)
    clearance = w[:, 2] - ground
    seg_clear = np.array([s.terrain.min_clearance_along(w[i], w[i + 1]) for i in range(n - 1)])
    if seg_clear.min() < lim.h_safe:
        i = int(np.argmin(seg_clear))
        at_waypoint = min(clearance[i], clearance[i + 1]) <= seg_clear[i] + 1e-9
        where = (f"at waypoint {i if clearance[i] <= clearance[i + 1] else i + 1}"
                 if at_waypoint else "between its waypoints (terrain rises in between)")
        reasons.append(Reason(
            "terrain", f"segment {i} is {seg_clear[i]:.1f} m above terrain {where}, below "
                       f"H_safe = {lim.h_safe:g} m", i, float(lim.h_safe - seg_clear[i])))
    length = float(np.linalg.norm(d, axis=1).sum())
    seg_lo = np.minimum(w[:-1, :2], w[1:, :2])
    seg_hi = np.maximum(w[:-1, :2], w[1:, :2])
    zone_reasons: list[Reason] = []
    for k, zone in enumerate(s.no_fly_zones):
        inside = np.asarray(zone.contains(w[1:-1]), dtype=bool).reshape(-1)
        if inside.any():
            i = int(np.argmax(inside)) + 1
            zone_reasons.append(Reason(
                "zone_waypoint", f"waypoint {i} is inside zone {k} ({zone.shape_name}) "
                                 f"({int(inside.sum())} waypoint(s) inside it)", i,
                float(inside.sum())))
            continue
        lower, upper = np.asarray(zone.lower)[:2], np.asarray(zone.upper)[:2]
        near = np.all((seg_hi >= lower) & (seg_lo <= upper), axis=1)  # footprint boxes meet
        for i in np.flatnonzero(near):
            i = int(i)
            m = max(3, int(math.ceil(np.linalg.norm(d[i]) * _ZONE_SAMPLES_PER_M)))
            t = np.linspace(0.0, 1.0, m)[1:-1, None]
            if t.size == 0:
                continue
            pts = np.ascontiguousarray(w[i] + t * d[i])
            if np.asarray(zone.contains(pts), dtype=bool).any():
                zone_reasons.append(Reason(
                    "zone_cut", f"segment {i} cuts zone {k} ({zone.shape_name}, "
                                f"{_zone_width(zone):.1f} m wide) between waypoints: try "
                                f"--waypoints {_suggest_waypoints(n, length, _zone_width(zone))}",
                    i, None))
                break
    if len(zone_reasons) > _MAX_ZONE_REASONS:
        more = len(zone_reasons) - _MAX_ZONE_REASONS
        zone_reasons = zone_reasons[:_MAX_ZONE_REASONS] + [Reason(
            "zone_more", f"and {more} more zone(s) met by the path", None, float(more))]
    return reasons + zone_reasons


#: The path reason that locates each constraint of the evaluation (eq. 13–20).
_CONSTRAINT_KINDS = (("g1_climb", "climb"), ("g2_glide", "glide"), ("g3_turn", "turn"),
                     ("g4_altitude", "terrain"), ("h1_nfz", "zone_waypoint"))


def _worst(evaluation, path_reasons: list[Reason]) -> Reason | None:
    """The worst constraint: the largest term of CV (max(0, g)² for g1..g4, h1), located
    by its path reason; when CV is 0 the strict segment checks (a zone cut between
    waypoints, terrain between waypoints) are what fails."""
    by_kind = {r.kind: r for r in path_reasons}
    terms = []
    for name, kind in _CONSTRAINT_KINDS:
        g = float(getattr(evaluation, name))
        term = g if name == "h1_nfz" else max(0.0, g) ** 2
        if term > 0 and kind in by_kind:
            terms.append((term, name, g, by_kind[kind]))
    if terms:
        _, name, g, r = max(terms, key=lambda t: t[0])
        return Reason("worst", f"worst constraint: {name} = {g:.3g}, where {r.message}",
                      r.where, g)
    for kind, what in (("zone_cut", "a zone cut between waypoints"),
                       ("terrain", "terrain between waypoints")):
        if kind in by_kind:
            r = by_kind[kind]
            return Reason("worst", f"worst constraint: {what} (the strict check), where "
                                   f"{r.message}", r.where, r.value)
    return None


def explain(scenario: ScenarioLike, result) -> list[Reason]:
    """The blocking reasons of ``result`` (a planner Result or an (n, 3) waypoint array)
    in ``scenario``; empty when the path is strictly successful.

    World-level reasons (a start or goal below H_safe, a climb or descent steeper than the
    limits over the straight distance) come first, then the worst constraint (kind
    ``worst``: the largest term of CV, or the strict segment check that fails) and where it
    is, then the path's reasons, each kind with its worst instance and where it is.
    """
    s = load_scenario(scenario)
    waypoints = as_points(getattr(result, "waypoints", result))
    evaluation = evaluate(s, waypoints)
    if evaluation.strict_success:
        return []
    path = _path_reasons(s, waypoints)
    worst = _worst(evaluation, path)
    reasons = _world_reasons(s) + ([worst] if worst else []) + path
    if not reasons:
        reasons.append(Reason("unknown", "the path is not strictly successful but no single "
                                         "constraint stands out; try a --time-budget-ms"))
    return reasons


#: The constraints a waypoint is measured against (:func:`explain_waypoints`): what each
#: is called in words, and the unit of its value g (<= 0 holds).
_WAYPOINT_CONSTRAINTS = {"g1_climb": ("climb slope", ""), "g2_glide": ("glide slope", ""),
                         "g3_turn": ("turn", " rad"), "g4_altitude": ("height above terrain", " m"),
                         "h1_nfz": ("no-fly zone", "")}


@dataclass
class WaypointMargin:
    """How close one waypoint of a path comes to breaking each constraint.

    ``constraints`` maps the names of :class:`Evaluation` (g1_climb, g2_glide: the segment
    from this waypoint, the goal's the one into it; g3_turn, g4_altitude, h1_nfz: at the
    interior waypoints only, which they constrain) to the core's value for this waypoint,
    <= 0 when it holds. ``headroom`` is the share of each limit left (g over the limit:
    α(z), |β(z)|, θ_max, H_safe; < 0 broken; -1 inside a zone), ``closest`` the constraint
    with the least of it."""

    index: int
    altitude: float
    clearance: float
    constraints: dict
    headroom: dict
    closest: str
    end: str | None = None

    @property
    def broken(self) -> bool:
        return self.headroom[self.closest] < 0

    def describe(self) -> list[str]:
        """The waypoint in words, one line each: which, where, the closest constraint."""
        name = self.closest
        label, unit = _WAYPOINT_CONSTRAINTS[name]
        g = self.constraints[name]
        if name == "h1_nfz" and g > 0:
            closest = "breaks it: inside a no-fly zone (h1_nfz = 1)"
        elif self.broken:
            closest = f"breaks the {label}: {name} = {g:.3g}{unit} > 0"
        else:
            closest = (f"closest to breaking: the {label}, {name} = {g:.3g}{unit} "
                       f"({100 * self.headroom[name]:.0f} % of the limit left)")
        return [f"waypoint {self.index}" + (f" ({self.end})" if self.end else ""),
                f"altitude {self.altitude:.1f} m, clearance {self.clearance:.1f} m above terrain",
                closest]


def explain_waypoints(scenario: ScenarioLike, waypoints) -> list[WaypointMargin]:
    """One :class:`WaypointMargin` per waypoint of a path: the core's evaluation
    (:func:`pyhhpso.evaluate`) of the segment that leaves the waypoint (slopes) and of the
    waypoint between its neighbours (turn, clearance, zones), so each number is the one the
    planner's constraints see there."""
    s = load_scenario(scenario)
    w = as_points(getattr(waypoints, "waypoints", waypoints))
    model = CostModel(s)
    lim = s.limits
    clearance = w[:, 2] - np.asarray(s.terrain.heights(w)).ravel()
    n = len(w)
    out = []
    for i in range(n):
        a = min(i, n - 2)
        segment = evaluate(model, w[a:a + 2], strict=False)
        g = {"g1_climb": segment.g1_climb, "g2_glide": segment.g2_glide}
        limit = {"g1_climb": lim.max_climb(float(w[a, 2])),
                 "g2_glide": -lim.min_glide(float(w[a, 2]))}
        if 0 < i < n - 1:
            here = evaluate(model, w[i - 1:i + 2], strict=False)
            g.update(g3_turn=here.g3_turn, g4_altitude=here.g4_altitude, h1_nfz=here.h1_nfz)
            limit.update(g3_turn=lim.theta_max, g4_altitude=lim.h_safe)
        headroom = {k: -float(g[k]) / max(abs(v), 1e-12) for k, v in limit.items()}
        if "h1_nfz" in g:
            headroom["h1_nfz"] = -1.0 if g["h1_nfz"] > 0 else math.inf
        closest = min(headroom, key=headroom.get)
        out.append(WaypointMargin(i, float(w[i, 2]), float(clearance[i]),
                                  {k: float(v) for k, v in g.items()}, headroom, closest,
                                  "start" if i == 0 else "goal" if i == n - 1 else None))
    return out


__all__ = ["Reason", "WaypointMargin", "explain", "explain_waypoints"]
