"""Why a plan is not strictly successful, in words a user can act on.

:func:`explain` puts in words what the core finds (:func:`violations`, the C++
``hhpso::violations``): the world (start and goal clearance, the climb or glide the straight
line would need) and the plan's waypoints, segment by segment (slopes against α(z) and β(z),
turning angles, clearance above the terrain, no-fly zones at the waypoints and between them,
by the planner's exact segment test), and returns one :class:`Reason` per blocking cause,
the worst first within each kind, each naming where it is and what to try.

>>> import pyhhpso
>>> s = pyhhpso.load_scenario("scenario1")
>>> pyhhpso.explain(s, pyhhpso.plan(s))   # a strict plan: nothing blocks
[]
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from .._core import ConstraintTerms, CostModel, Violation, ViolationKind, world_violations, worst_violation
from .._core import constraint_terms as _constraint_terms
from ..evaluate import as_lead_in, as_points
from ..scenarios import ScenarioLike, load_scenario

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


def _model(scenario: ScenarioLike | CostModel) -> CostModel:
    return scenario if isinstance(scenario, CostModel) else CostModel(load_scenario(scenario))


def constraint_terms(scenario: ScenarioLike | CostModel, waypoints,
                     lead_in=None) -> ConstraintTerms:
    """Every term of the constraints along a path (n, 3) flown after ``lead_in``, where it
    is, as the core computes it (:class:`pyhhpso._core.ConstraintTerms`)."""
    lead = as_lead_in(lead_in)
    return _constraint_terms(_model(scenario), as_points(waypoints), lead if len(lead) else None)


def violations(scenario: ScenarioLike | CostModel, waypoints, lead_in=None) -> list[Violation]:
    """Every :class:`pyhhpso._core.Violation` of a path (n, 3) flown after ``lead_in``: its
    kind (:class:`pyhhpso._core.ViolationKind`), segment or waypoint, zone and value; empty
    exactly when :func:`pyhhpso.evaluate` finds it strictly successful."""
    return constraint_terms(scenario, waypoints, lead_in).violations()


def _world_reasons(s, model: CostModel) -> list[Reason]:
    reasons = []
    ends = {ViolationKind.StartClearance: ("start", s.start),
            ViolationKind.GoalClearance: ("goal", s.goal)}
    near = {ViolationKind.StartZoneClearance: "start", ViolationKind.GoalZoneClearance: "goal"}
    floor = "H_safe" if s.limits.collision_radius == 0 else "H_safe + the collision radius"
    for v in world_violations(model):
        if v.kind in ends:
            label, p = ends[v.kind]
            reasons.append(Reason(
                f"{label}_below_h_safe",
                f"{label} is {v.measured:.1f} m above terrain, below {floor} = {v.limit:g} m: "
                f"no path can be strictly successful; raise the {label} to at least "
                f"{p[2] + v.value:.1f} m", None, v.value))
            continue
        if v.kind in near:
            label = near[v.kind]
            reasons.append(Reason(
                f"{label}_near_zone",
                f"{label} is {v.measured:.3g} m from zone {v.zone}, within the vehicle's collision "
                f"radius {v.limit:g} m: no path can be strictly successful; move the {label} at "
                f"least {v.value:.3g} m farther from the zone", None, v.value))
            continue
        # Climb or glide: the horizontal distance S-T (measured) against the least the slope
        # limit needs for the height difference (limit).
        dz = abs(float(s.goal[2] - s.start[2]))
        up = v.kind == ViolationKind.ClimbDistance
        reasons.append(Reason(
            "climb_too_steep" if up else "descent_too_steep",
            f"goal is {dz:.1f} m {'above' if up else 'below'} start but only "
            f"{v.measured:.0f} m away: the {'climb' if up else 'glide'} limit "
            f"{dz / v.limit:.2f} needs at least {v.limit:.0f} m of horizontal path (the "
            f"path must detour; try --time-budget-ms 200)", None, v.value))
    return reasons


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


def _worst_of(found: list[Violation], kind: ViolationKind) -> tuple[Violation | None, int]:
    """The largest violation of ``kind`` (the first of equals) and how many there are."""
    of_kind = [v for v in found if v.kind == kind]
    return (max(of_kind, key=lambda v: v.value) if of_kind else None), len(of_kind)


def _path_reasons(s, w: np.ndarray, terms: ConstraintTerms,
                  found: list[Violation]) -> list[Reason]:
    n = len(w)
    reasons: list[Reason] = []
    # The steepest climb above alpha(z) and the steepest descent below beta(z), each once.
    for kind, key, says in (
            (ViolationKind.Climb, "climb",
             lambda v: f"climbs at slope {v.measured:.3f} > α(z) = {v.limit:.3f}"),
            (ViolationKind.Glide, "glide",
             lambda v: f"descends at slope {v.measured:.3f} < β(z) = {v.limit:.3f}")):
        v, count = _worst_of(found, kind)
        if v is not None:
            reasons.append(Reason(
                key, f"segment {v.index} {says(v)} at z = {w[v.index, 2]:.1f} m "
                     f"({count} segment(s) too steep)", v.index, v.value))
    v, _ = _worst_of(found, ViolationKind.Turn)
    if v is not None:
        reasons.append(Reason(
            "turn", f"waypoint {v.index} turns by {math.degrees(v.measured):.1f}° > θ_max = "
                    f"{math.degrees(v.limit):.1f}°", v.index, v.value))
    v, _ = _worst_of(found, ViolationKind.TerrainSegment)
    if v is not None:
        i = v.index
        ends = terms.clearance[i:i + 2]
        where = (f"at waypoint {i if ends[0] <= ends[1] else i + 1}"
                 if ends.min() <= v.measured + 1e-9
                 else "between its waypoints (terrain rises in between)")
        reasons.append(Reason(
            "terrain", f"segment {i} is {v.measured:.1f} m above terrain {where}, below "
                       f"H_safe = {v.limit:g} m", i, v.value))
    length = float(np.linalg.norm(np.diff(w, axis=0), axis=1).sum())
    zone_reasons: list[Reason] = []
    # Zones by their index in the scenario file: the convex pieces of a non-convex polygon
    # are one zone there (Scenario.zone_sources).
    pieces: dict[int, list[int]] = {}
    for k, source in enumerate(s.zone_sources()):
        pieces.setdefault(source, []).append(k)
    radius = s.limits.collision_radius
    for source, ks in pieces.items():
        zone = s.no_fly_zones[ks[0]]
        name = "polygon" if len(ks) > 1 else zone.shape_name
        inside = sorted({i for k in ks for i in terms.zone_waypoints[k] if 0 < i < n - 1})
        cuts = sorted({i for k in ks for i in terms.zone_segments[k]})
        if inside:
            zone_reasons.append(Reason(
                "zone_waypoint", f"waypoint {inside[0]} is inside zone {source} ({name}) "
                                 f"({len(inside)} waypoint(s) inside it)", inside[0],
                float(len(inside))))
        elif cuts:  # no waypoint inside: the segment cuts it in between
            i = cuts[0]
            width = max(_zone_width(s.no_fly_zones[k]) for k in ks)
            how = (f"comes within the collision radius {radius:g} m of zone {source}" if radius > 0
                   else f"cuts zone {source}")
            zone_reasons.append(Reason(
                "zone_cut", f"segment {i} {how} ({name}, "
                            f"{width:.1f} m wide) between waypoints: try "
                            f"--waypoints {_suggest_waypoints(n, length, width)}",
                i, None))
    if len(zone_reasons) > _MAX_ZONE_REASONS:
        more = len(zone_reasons) - _MAX_ZONE_REASONS
        zone_reasons = zone_reasons[:_MAX_ZONE_REASONS] + [Reason(
            "zone_more", f"and {more} more zone(s) met by the path", None, float(more))]
    return reasons + zone_reasons


#: Each violation kind as the evaluation names its constraint, the path reason that locates
#: it and, for the strict checks, what it is in words.
_WORST = {ViolationKind.Climb: ("g1_climb", "climb"), ViolationKind.Glide: ("g2_glide", "glide"),
          ViolationKind.Turn: ("g3_turn", "turn"),
          ViolationKind.Altitude: ("g4_altitude", "terrain"),
          ViolationKind.ZoneWaypoint: ("h1_nfz", "zone_waypoint"),
          ViolationKind.ZoneSegment: ("a zone cut between waypoints", "zone_cut"),
          ViolationKind.TerrainSegment: ("terrain between waypoints", "terrain")}


def _worst(found: list[Violation], path_reasons: list[Reason]) -> Reason | None:
    """The worst constraint (:func:`pyhhpso._core.worst_violation`: the largest term of CV,
    else the strict segment check that fails), located by its path reason."""
    at = worst_violation(found)
    if at is None:
        return None
    v = found[at]
    name, kind = _WORST[v.kind]
    r = next((r for r in path_reasons if r.kind == kind), None)
    if r is None:
        return None
    if v.kind in (ViolationKind.ZoneSegment, ViolationKind.TerrainSegment):
        return Reason("worst", f"worst constraint: {name} (the strict check), where "
                               f"{r.message}", r.where, r.value)
    g = v.value if v.kind != ViolationKind.ZoneWaypoint else \
        float(sum(x.kind == ViolationKind.ZoneWaypoint for x in found))
    return Reason("worst", f"worst constraint: {name} = {g:.3g}, where {r.message}", r.where, g)


def explain(scenario: ScenarioLike, result) -> list[Reason]:
    """The blocking reasons of ``result`` (a planner Result or an (n, 3) waypoint array)
    in ``scenario``; empty when the path is strictly successful.

    World-level reasons (a start or goal below H_safe or within the vehicle's collision radius
    of a zone, a climb or descent steeper than the limits over the straight distance) come first, then the worst constraint (kind
    ``worst``: the largest term of CV, or the strict segment check that fails) and where it
    is, then the path's reasons, each kind with its worst instance and where it is. Every
    number is the core's (:func:`violations`); this only puts them in words.
    """
    s = load_scenario(scenario)
    waypoints = as_points(getattr(result, "waypoints", result))
    model = CostModel(s)
    terms = _constraint_terms(model, waypoints)
    found = terms.violations()
    if not found:
        return []
    path = _path_reasons(s, waypoints, terms, found)
    worst = _worst(found, path)
    reasons = _world_reasons(s, model) + ([worst] if worst else []) + path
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
    """One :class:`WaypointMargin` per waypoint of a path: the core's terms
    (:func:`constraint_terms`) of the segment that leaves the waypoint (slopes) and of the
    waypoint between its neighbours (turn, clearance, zones), so each number is the one the
    planner's constraints see there."""
    s = load_scenario(scenario)
    w = as_points(getattr(waypoints, "waypoints", waypoints))
    t = _constraint_terms(CostModel(s), w)
    n = len(w)
    out = []
    for i in range(n):
        a = min(i, n - 2)
        g = {"g1_climb": float(t.climb[a]), "g2_glide": float(t.glide[a])}
        limit = {"g1_climb": float(t.climb_limit[a]), "g2_glide": -float(t.glide_limit[a])}
        if 0 < i < n - 1:
            g.update(g3_turn=float(t.turn[i]), g4_altitude=float(t.altitude[i]),
                     h1_nfz=int(t.zone[i] >= 0))
            limit.update(g3_turn=t.theta_max, g4_altitude=t.h_safe)
        headroom = {k: -float(g[k]) / max(abs(v), 1e-12) for k, v in limit.items()}
        if "h1_nfz" in g:
            headroom["h1_nfz"] = -1.0 if g["h1_nfz"] > 0 else math.inf
        closest = min(headroom, key=headroom.get)
        out.append(WaypointMargin(i, float(w[i, 2]), float(t.clearance[i]),
                                  {k: float(v) for k, v in g.items()}, headroom, closest,
                                  "start" if i == 0 else "goal" if i == n - 1 else None))
    return out


__all__ = ["Reason", "WaypointMargin", "constraint_terms", "explain", "explain_waypoints",
           "violations"]
