"""Human-readable text: a scenario summary and an evaluation breakdown (used by the CLI)."""

from __future__ import annotations

import math

import numpy as np

from .._core import (
    FINAL_PENALTY,
    SUCCESS_MAX_CONSTRAINT_VALUE,
    SUCCESS_MIN_CONDITIONS,
    Evaluation,
    Scenario,
    ViolationKind,
)
from ..evaluate import as_points
from .explain import constraint_terms

_OBJECTIVES = (
    ("f1_length", "path length / straight-line distance"),
    ("f2_altitude", "mean height above terrain (m)"),
    ("f3_radar", "sum of radar detection probabilities"),
    ("f4_missile", "sum of missile kill probabilities"),
    ("f5_smoothness", "mean turning angle (rad)"),
)


def _xyz(p) -> str:
    return "(" + ", ".join(f"{v:.1f}" for v in p) + ")"


def _terrain_line(scenario: Scenario) -> str:
    t = scenario.terrain
    kind = {"Flat": "flat", "Perlin": "perlin", "Grid": "explicit grid"}[t.source.name]
    extra = ""
    if t.source.name == "Perlin":
        extra = f" (seed {t.seed}, {len(t.layers)} layers)"
    return (f"{kind}{extra}, {t.cols} x {t.rows} nodes at {t.spacing:g} m, "
            f"heights {t.min_height:.1f}..{t.max_height:.1f} m")


def scenario_summary(scenario: Scenario) -> str:
    """A readable multi-line summary of a scenario."""
    s = scenario
    b = s.bounds
    t = s.terrain
    v = s.limits
    rm = s.radar_model
    lines = [
        f"scenario {s.name}",
        f"  map           x {b.x_min:g}..{b.x_max:g} m, y {b.y_min:g}..{b.y_max:g} m, "
        f"ceiling z {b.z_max:g} m",
        f"  start         {_xyz(s.start)}, {s.start[2] - t.height(s.start[0], s.start[1]):.1f} m "
        "above ground",
        f"  goal          {_xyz(s.goal)}, {s.goal[2] - t.height(s.goal[0], s.goal[1]):.1f} m "
        "above ground",
        f"  distance      {float(np.linalg.norm(s.goal - s.start)):.1f} m",
        f"  terrain       {_terrain_line(s)}",
    ]
    for label, sites in (("radars", s.radars), ("missiles", s.missiles)):
        lines.append(f"  {label:<13} {len(sites)}")
        for k, site in enumerate(sites):
            lines.append(f"    [{k}] at {_xyz(site.position)}, range {site.range:g} m")
    lines.append(f"  no-fly zones  {len(s.no_fly_zones)}")
    for k, z in enumerate(s.no_fly_zones):
        c = z.center
        if z.shape_name == "box":
            # The yaw as the geometry sees it: any finite angle, shown in (-180, 180].
            yaw = math.degrees(math.remainder(z.yaw, 2 * math.pi))
            shape = f"box {z.length:.1f} x {z.width:.1f} m, yaw {yaw:.0f} deg"
        elif z.shape_name == "cylinder":
            shape = f"cylinder radius {z.radius:.1f} m"
        else:
            shape = f"polygon of {len(z.vertices)} vertices"
        zr = ""
        if z.z_min > -1e4 or z.z_max < 1e4:
            zr = f", z {z.z_min:g}..{z.z_max:g} m"
        lines.append(f"    [{k}] {shape} at ({c[0]:.1f}, {c[1]:.1f}), area {z.area():.1f} m^2{zr}")
    lines += [
        f"  vehicle       H_safe {v.h_safe:g} m, collision radius {v.collision_radius:g} m, "
        f"theta_max {math.degrees(v.theta_max):g} deg, "
        f"climb {list(v.climb)}, glide {list(v.glide)}",
        f"  radar model   sigma {rm.sigma:.4g} m^2 ({10 * math.log10(rm.sigma):.1f} dBsm), "
        f"zeta1 {rm.zeta1:g}, zeta2 {rm.zeta2:g}",
        "  weights       " + ", ".join(
            f"{n} {w:g}" for n, w in zip(("length", "altitude", "radar", "missile",
                                           "smoothness"), s.weights)),
    ]
    return "\n".join(lines)


def _violation_details(scenario: Scenario, w: np.ndarray, ev: Evaluation) -> dict[str, str]:
    """Where each violated constraint is worst (waypoint or segment index), from the core's
    violations of the path (:func:`pyhhpso.viz.explain.constraint_terms`)."""
    terms = constraint_terms(scenario, w)
    found = terms.violations()

    def worst(kind):
        of_kind = [v for v in found if v.kind == kind]
        return max(of_kind, key=lambda v: v.value) if of_kind else None

    details: dict[str, str] = {}
    lines = {
        "g1_climb": (ViolationKind.Climb, lambda v: f"segment {v.index} climbs at slope "
                     f"{v.measured:.3g}, limit alpha(z) = {v.limit:.3g}"),
        "g2_glide": (ViolationKind.Glide, lambda v: f"segment {v.index} descends at slope "
                     f"{v.measured:.3g}, limit beta(z) = {v.limit:.3g}"),
        "g3_turn": (ViolationKind.Turn, lambda v: f"waypoint {v.index} turns "
                    f"{math.degrees(v.measured):.1f} deg, limit {math.degrees(v.limit):g} deg"),
        "g4_altitude": (ViolationKind.Altitude, lambda v: f"waypoint {v.index} is "
                        f"{v.measured:.2f} m above the terrain, H_safe {v.limit:g} m"),
    }
    for key, (kind, says) in lines.items():
        v = worst(kind)
        if v is not None:
            details[key] = says(v)
    inside = []
    for v in found:
        if v.kind == ViolationKind.ZoneWaypoint:
            zones = [k for k, held in enumerate(terms.zone_waypoints) if v.index in held]
            inside.append(f"{v.index} (zone {','.join(map(str, zones))})")
    if inside:
        shown = ", ".join(inside[:6]) + (", ..." if len(inside) > 6 else "")
        details["h1_nfz"] = f"waypoints inside no-fly zones: {shown}"
    return details


def evaluation_report(ev: Evaluation, scenario: Scenario | None = None,
                      waypoints=None) -> str:
    """A readable breakdown of an evaluation: success or why not, constraints, objectives."""
    lines: list[str] = []
    w = as_points(waypoints) if waypoints is not None else None
    if w is not None:
        length = float(np.linalg.norm(np.diff(w, axis=0), axis=1).sum())
        lines.append(f"path          {len(w)} waypoints, length {length:.1f} m")
    met = ev.conditions_met()
    if ev.success:
        lines.append(f"success       yes (paper criterion: CV {ev.constraint_value:.4g} <= "
                     f"{SUCCESS_MAX_CONSTRAINT_VALUE:g}, {met} of 5 conditions hold)")
    else:
        why = []
        if ev.constraint_value > SUCCESS_MAX_CONSTRAINT_VALUE:
            why.append(f"CV {ev.constraint_value:.4g} > {SUCCESS_MAX_CONSTRAINT_VALUE:g}")
        if met < SUCCESS_MIN_CONDITIONS:
            why.append(f"only {met} of 5 conditions hold (need {SUCCESS_MIN_CONDITIONS})")
        lines.append("success       NO: " + "; ".join(why or ["see constraints"]))
    if ev.strict_success:
        lines.append("strict        yes (all 5 conditions; every segment clear of no-fly zones "
                     "and above H_safe)")
    else:
        why = []
        if met < 5:
            why.append(f"{5 - met} condition(s) violated")
        if ev.first_segment_in_nfz >= 0:
            why.append(f"segment {ev.first_segment_in_nfz} touches a no-fly zone")
        if scenario is not None and ev.min_polyline_clearance < scenario.limits.terrain_clearance:
            why.append(f"clearance along the path drops to {ev.min_polyline_clearance:.2f} m "
                       f"< H_safe + collision radius {scenario.limits.terrain_clearance:g} m")
        lines.append("strict        NO: " + "; ".join(why or ["not checked"]))

    details = _violation_details(scenario, w, ev) if scenario is not None and w is not None \
        else {}
    lines.append("constraints   (each <= 0 when it holds)")
    units = {"g1_climb": "", "g2_glide": "", "g3_turn": " rad", "g4_altitude": " m"}
    for key, unit in units.items():
        g = getattr(ev, key)
        status = "ok" if g <= 0 else f"VIOLATED by {g:.4g}{unit}"
        extra = f": {details[key]}" if key in details else ""
        lines.append(f"  {key:<16}{g:+12.4f}  {status}{extra}")
    h1 = ev.h1_nfz
    status = "ok" if h1 == 0 else f"VIOLATED: {h1} interior waypoint(s) in a no-fly zone"
    extra = f": {details['h1_nfz']}" if "h1_nfz" in details else ""
    lines.append(f"  {'h1_nfz':<16}{h1:>12d}  {status}{extra}")
    lines.append(f"  {'constraint_value':<16}{ev.constraint_value:12.4f}  "
                 "(sum of max(0, g)^2 + h1)")
    lines.append("objectives    (value x weight)")
    weights = scenario.weights if scenario is not None else [float("nan")] * 5
    for (key, meaning), wk in zip(_OBJECTIVES, weights):
        f = getattr(ev, key)
        lines.append(f"  {key:<16}{f:12.4f}  x {wk:g} = {f * wk:.4f}   {meaning}")
    lines.append(f"  {'objective':<16}{ev.objective:12.4f}  (F = sum of weighted objectives)")
    lines.append(f"  {'fitness':<16}{ev.fitness(FINAL_PENALTY):12.4f}  "
                 f"(F + {FINAL_PENALTY:g} CV)")
    return "\n".join(lines)


def certification_report(certification, scenario: Scenario | None = None) -> str:
    """One line: FCL's certification of the flown polyline and its smallest clearances
    (docs/model.md, "Certification")."""
    c = certification

    def metres(d: float) -> str:
        return "no zone" if math.isinf(d) else "not measured" if math.isnan(d) else f"{d:.2f} m"

    radius = f" (collision radius {scenario.limits.collision_radius:g} m)" if scenario is not None else ""
    zone = f" (zone {c.nearest_zone})" if c.nearest_zone >= 0 else ""
    return (f"certified     {'yes' if c.certified else 'NO'} by FCL{radius}: nearest zone "
            f"{metres(c.zone_clearance)}{zone}, terrain {metres(c.terrain_clearance)} (Euclidean)")


__all__ = ["certification_report", "evaluation_report", "scenario_summary"]
