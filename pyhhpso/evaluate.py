"""Checked evaluation of waypoint arrays and the control points -> waypoints helper."""

from __future__ import annotations

import numpy as np

from ._core import BSpline, CostModel, Evaluation, Scenario
from .scenarios import ScenarioLike, load_scenario

#: The keys of :meth:`Evaluation.to_dict` that the issue fixes (more follow them:
#: fitness, conditions_met, first_segment_in_nfz, min_polyline_clearance).
EVALUATION_KEYS = (
    "f1_length", "f2_altitude", "f3_radar", "f4_missile", "f5_smoothness",
    "g1_climb", "g2_glide", "g3_turn", "g4_altitude", "h1_nfz",
    "constraint_value", "objective", "success", "strict_success",
)


def as_points(values, name: str = "waypoints", min_rows: int = 2) -> np.ndarray:
    """``values`` as a float64 (n, 3) array with n >= min_rows and every entry finite.

    Raises ValueError naming ``name`` and the offending shape or value.
    """
    try:
        array = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be an (n, 3) array of numbers: {exc}") from None
    if array.ndim != 2 or array.shape[1] != 3 or array.shape[0] < min_rows:
        raise ValueError(
            f"{name} must be an (n, 3) array with n >= {min_rows}, got shape {array.shape}"
        )
    bad = np.argwhere(~np.isfinite(array))
    if bad.size:
        i, j = bad[0]
        raise ValueError(f"{name}[{i}][{j}] must be finite, got {array[i, j]}")
    return np.ascontiguousarray(array)


def evaluate(scenario: ScenarioLike | CostModel, waypoints, strict: bool = True) -> Evaluation:
    """The paper's full breakdown of a path given as an (n, 3) waypoint array (n >= 2).

    ``scenario`` is a Scenario, a built-in name or file path, or a prepared CostModel (reuse
    one to evaluate many paths). With ``strict=False`` the segment-level checks of strict
    success are skipped. Raises ValueError for bad waypoints.
    """
    points = as_points(waypoints)
    model = scenario if isinstance(scenario, CostModel) else CostModel(load_scenario(scenario))
    return model.evaluate(points, strict)


def waypoints_from_control_points(control_points, n_waypoints: int = 35) -> np.ndarray:
    """Sample the clamped uniform cubic B-spline of a full control polygon.

    ``control_points`` is (m + 1, 3) with the start first and the goal last; the result is
    (n_waypoints, 3), its first row the start and its last the goal.
    """
    control = as_points(control_points, "control_points", min_rows=2)
    if isinstance(n_waypoints, bool) or int(n_waypoints) != n_waypoints or n_waypoints < 2:
        raise ValueError(f"n_waypoints must be an integer >= 2, got {n_waypoints!r}")
    return BSpline(control.shape[0], int(n_waypoints)).evaluate(control)


__all__ = ["EVALUATION_KEYS", "as_points", "evaluate", "waypoints_from_control_points",
           "Scenario"]
