"""The mission's checkpoints: their names (A, B, ...), the text that gives them
(``"x,y,z; x,y,z"``) and the checks that each can be flown to."""

from __future__ import annotations

import numpy as np

from .. import _core
from ..io.files import parse_number


def checkpoint_label(index: int) -> str:
    """A, B, ..., Z, then P27, P28, ... (the paper names its checkpoints A to D)."""
    return chr(ord("A") + index) if index < 26 else f"P{index + 1}"


def parse_checkpoints(text: str) -> np.ndarray:
    """``"x,y,z; x,y,z; ..."`` as a (k, 3) float array; ValueError naming the bad item."""
    items = [item.strip() for item in str(text).split(";")]
    items = [item for item in items if item]
    if not items:
        raise ValueError(f"checkpoints must be x,y,z;x,y,z;... (at least one), got {text!r}")
    points = []
    for k, item in enumerate(items):
        try:
            values = [parse_number(p) for p in item.split(",")]
        except ValueError:
            values = []
        if len(values) != 3:
            raise ValueError(f"checkpoint {checkpoint_label(k)} must be x,y,z (three finite "
                             f"numbers), got {item!r}")
        points.append(values)
    return np.asarray(points, dtype=np.float64)


def as_checkpoints(checkpoints) -> np.ndarray:
    """Checkpoints given as text (:func:`parse_checkpoints`) or as a (k, 3) array of finite
    numbers, as a float array; ValueError naming the bad one otherwise."""
    if isinstance(checkpoints, str):
        return parse_checkpoints(checkpoints)
    try:
        array = np.asarray(checkpoints, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError("checkpoints must be a (k, 3) array of numbers or the text "
                         "x,y,z;x,y,z;...") from None
    if array.ndim != 2 or array.shape[1] != 3 or array.shape[0] < 1:
        raise ValueError(f"checkpoints must be a (k, 3) array with k >= 1, got shape "
                         f"{array.shape}")
    for k, p in enumerate(array):
        if not np.all(np.isfinite(p)):
            raise ValueError(f"checkpoint {checkpoint_label(k)} must be finite, got {list(p)}")
    return array


def check_checkpoints(scenario: _core.Scenario, checkpoints: np.ndarray,
                      capture_radius: float, clearance: float = 0.0,
                      loops: int = 1) -> None:
    """Raise ValueError naming the first checkpoint that cannot be flown to: outside the map
    or above its ceiling, below the terrain plus H_safe, inside a no-fly zone or within
    ``clearance`` (scenario metres) of one, or within two capture radii of the point flown
    from (the start, the previous checkpoint, the last one when looping), where it would be
    captured as soon as the leg begins."""
    b = scenario.bounds
    zones = scenario.no_fly_zones
    grown = zones
    if clearance > 0 and zones:
        grown = _core.tightened_scenario(
            scenario, _core.ConstraintMargins(nfz=clearance)).no_fly_zones
    h_safe = scenario.limits.h_safe
    for k, p in enumerate(checkpoints):
        name = f"checkpoint {checkpoint_label(k)} ({p[0]:g}, {p[1]:g}, {p[2]:g})"
        if not (b.x_min <= p[0] <= b.x_max and b.y_min <= p[1] <= b.y_max):
            raise ValueError(f"{name} is outside the map [{b.x_min:g}, {b.x_max:g}] x "
                             f"[{b.y_min:g}, {b.y_max:g}]")
        if p[2] > b.z_max:
            raise ValueError(f"{name} is above the map's ceiling z_max {b.z_max:g}")
        ground = scenario.terrain.height(float(p[0]), float(p[1]))
        if p[2] < ground + h_safe:
            raise ValueError(f"{name} is below the terrain plus H_safe ({ground:g} + "
                             f"{h_safe:g} m there)")
        for i, (zone, big) in enumerate(zip(zones, grown)):
            if zone.contains(p):
                raise ValueError(f"{name} is inside no_fly_zones[{i}]")
            if big.contains(p):
                raise ValueError(f"{name} is within {clearance:g} m (the vehicle's clearance) "
                                 f"of no_fly_zones[{i}]")
    if loops > 1 and len(checkpoints) == 1:
        raise ValueError("one checkpoint cannot be looped through: give at least two")
    # Each point flown to against the one flown from: the start, then the previous
    # checkpoint; when looping, A is flown to from the last checkpoint too.
    pairs = [(0, np.asarray(scenario.start), "the start")]
    pairs += [(k, checkpoints[k - 1], f"checkpoint {checkpoint_label(k - 1)}")
              for k in range(1, len(checkpoints))]
    if loops > 1:
        last = len(checkpoints) - 1
        pairs.append((0, checkpoints[last], f"checkpoint {checkpoint_label(last)}"))
    for k, q, qname in pairs:
        d = float(np.linalg.norm(checkpoints[k] - q))
        if d <= 2 * capture_radius:
            raise ValueError(
                f"checkpoint {checkpoint_label(k)} is {d:g} m from {qname}: points flown in "
                f"a row must be more than 2 x capture radius ({2 * capture_radius:g} m) apart")


__all__ = ["as_checkpoints", "check_checkpoints", "checkpoint_label", "parse_checkpoints"]
