"""Checked evaluation of waypoint arrays and the control points -> waypoints helper."""

from __future__ import annotations

import numbers

import numpy as np

from ._core import LIMITS, BSpline, CostModel, Evaluation, Scenario
from .scenarios import ScenarioLike, load_scenario

#: Most waypoints of a path (hhpso::Limits::kMaxWaypoints).
MAX_WAYPOINTS = LIMITS["max_waypoints"]

#: The keys of :meth:`Evaluation.to_dict` that the issue fixes (more follow them:
#: fitness, conditions_met, first_segment_in_nfz, min_polyline_clearance).
EVALUATION_KEYS = (
    "f1_length", "f2_altitude", "f3_radar", "f4_missile", "f5_smoothness",
    "g1_climb", "g2_glide", "g3_turn", "g4_altitude", "h1_nfz",
    "constraint_value", "objective", "success", "strict_success",
)


_KIND_NAMES = {"b": "bool", "c": "complex", "U": "string", "S": "bytes", "O": "object",
               "M": "datetime", "m": "timedelta", "V": "structured"}


def real_array(values, name: str, what: str = "an array") -> np.ndarray:
    """``values`` as a float64 array, accepting only real numbers: float arrays as they are,
    integer arrays when exact (|v| <= 2**53); bool, complex, string and object values are
    rejected with a ValueError naming ``name``, never cast."""
    try:
        array = np.asarray(values)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be {what} of numbers: {exc}") from None
    kind = array.dtype.kind
    if kind not in "fiu":
        got = _KIND_NAMES.get(kind, str(array.dtype))
        hint = " (ragged rows, or integers too large?)" if kind == "O" else ""
        raise ValueError(f"{name} must be {what} of real numbers, got a {got} array{hint}")
    if kind in "iu" and array.size and (array.min() < -2**53 or array.max() > 2**53):
        raise ValueError(f"{name} holds integers beyond +-2**53, which have no exact float value")
    if not isinstance(values, np.ndarray) and array.size:
        # numpy turns True into 1.0 inside a list of numbers: look at the items themselves.
        items = np.asarray(values, dtype=object).ravel()
        for v in items:
            if isinstance(v, (bool, np.bool_)):
                raise ValueError(f"{name} must hold real numbers, got the bool {v!r}")
    return array.astype(np.float64, copy=False)


def as_points(values, name: str = "waypoints", min_rows: int = 2) -> np.ndarray:
    """``values`` as a float64 (n, 3) array with n >= min_rows and every entry finite.

    Only real numbers are accepted (see :func:`real_array`). Raises ValueError naming
    ``name`` and the offending shape or value.
    """
    array = real_array(values, name, "an (n, 3) array")
    if array.ndim != 2 or array.shape[1] != 3 or array.shape[0] < min_rows:
        raise ValueError(
            f"{name} must be an (n, 3) array with n >= {min_rows}, got shape {array.shape}"
        )
    bad = np.argwhere(~np.isfinite(array))
    if bad.size:
        i, j = bad[0]
        raise ValueError(f"{name}[{i}][{j}] must be finite, got {array[i, j]}")
    return np.ascontiguousarray(array)


def evaluate(scenario: ScenarioLike | CostModel, waypoints, strict: bool = True,
             lead_in=None) -> Evaluation:
    """The paper's full breakdown of a path given as an (n, 3) waypoint array (n >= 2).

    ``scenario`` is a Scenario, a built-in name or file path, or a prepared CostModel (reuse
    one to evaluate many paths). With ``strict=False`` the segment-level checks of strict
    success are skipped. ``lead_in`` ((k, 3), k <= LIMITS["max_lead_in"]) are points flown
    before the first waypoint: the turn there joins f5 and g3 (as in a replanned leg).
    Raises ValueError for bad waypoints.
    """
    if not isinstance(strict, bool):
        raise ValueError(f"strict must be True or False, got {strict!r}")
    points = as_points(waypoints)
    lead = as_lead_in(lead_in)
    model = scenario if isinstance(scenario, CostModel) else CostModel(load_scenario(scenario))
    return model.evaluate(points, strict, lead if len(lead) else None)


def as_lead_in(values) -> np.ndarray:
    """A lead-in as a float64 (k, 3) array: None or an empty list give (0, 3). Raises
    ValueError naming ``lead_in`` for a bad shape or value (the count limit and the world
    box are checked by the core)."""
    if values is None:
        return np.zeros((0, 3))
    array = real_array(values, "lead_in", "a (k, 3) array")
    if array.size == 0:
        return np.zeros((0, 3))
    return as_points(array, "lead_in", min_rows=1)


def waypoints_from_control_points(control_points, n_waypoints: int = 35) -> np.ndarray:
    """Sample the clamped uniform cubic B-spline of a full control polygon.

    ``control_points`` is (m + 1, 3) with the start first and the goal last; the result is
    (n_waypoints, 3), its first row the start and its last the goal.
    """
    control = as_points(control_points, "control_points", min_rows=2)
    if isinstance(n_waypoints, bool) or not isinstance(n_waypoints, numbers.Integral) \
            or not 2 <= n_waypoints <= MAX_WAYPOINTS:
        raise ValueError(f"n_waypoints must be an integer in [2, {MAX_WAYPOINTS}], "
                         f"got {n_waypoints!r}")
    return BSpline(control.shape[0], int(n_waypoints)).evaluate(control)


__all__ = ["EVALUATION_KEYS", "MAX_WAYPOINTS", "as_lead_in", "as_points", "real_array", "evaluate", "waypoints_from_control_points",
           "Scenario"]
