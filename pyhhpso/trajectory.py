"""Flyable trajectories: a plan's B-spline re-timed for a vehicle's limits (C++ core).

>>> import pyhhpso
>>> r = pyhhpso.plan("scenario1", seed=0)
>>> tr = pyhhpso.make_trajectory(r, "crazyflie")       # scaled 1:10, Crazyflie limits
>>> s = tr.sample_at_rate(50)                           # dict of numpy arrays
>>> round(float(abs(s["velocity"]).max()), 3) <= 1.0
True

Built-in vehicle profiles (``data/vehicles/*.json`` in the source tree, installed as
``pyhhpso/data/vehicles/*.json``): ``generic`` (a 1 kg
quadrotor at the scenario's own scale) and ``crazyflie`` (a Crazyflie 2.1, scenario scaled
1:10). A profile file of the same form gives your own vehicle.
"""

from __future__ import annotations

import numbers
import os
from pathlib import Path
from typing import Union

import numpy as np

from ._core import LIMITS, Result, Trajectory, VehicleProfile, motion_components
from .io.files import PathLike

VehicleLike = Union[str, "os.PathLike[str]", VehicleProfile]
PlanLike = Union[Result, np.ndarray, str, "os.PathLike[str]"]

VEHICLES_DIR = Path(__file__).resolve().parent / "data" / "vehicles"


def load_vehicle(vehicle: VehicleLike = "generic") -> VehicleProfile:
    """A :class:`VehicleProfile`: a built-in name (``generic``, ``crazyflie``), a profile
    JSON file, or a profile (returned as is). ValueError naming the field on bad input."""
    if isinstance(vehicle, VehicleProfile):
        return vehicle
    return VehicleProfile.named_or_file(os.fspath(vehicle))


def read_plan(path: PathLike) -> Result:
    """The :class:`Result` in a plan file written by ``hhpso plan -o plan.json`` (``"-"``:
    standard input)."""
    from .io.files import display_name, read_text_file

    text = read_text_file(path, int(LIMITS["max_document_bytes"]))
    name = display_name(path)
    try:
        return Result.from_json(text)
    except ValueError as exc:
        raise ValueError(f"{name}: {exc}") from None


def control_points_of(plan: PlanLike) -> np.ndarray:
    """The control polygon of a Result, of a plan file, or an (m + 1, 3) array as is."""
    if isinstance(plan, Result):
        return np.asarray(plan.control_points)
    if isinstance(plan, (str, os.PathLike)):
        return np.asarray(read_plan(plan).control_points)
    points = np.asarray(plan)
    if points.dtype.kind not in "fiu":  # complex, bool, strings, objects: never cast
        raise ValueError(f"control points must be real numbers, got an array of {points.dtype}")
    return points.astype(np.float64)


PROFILES = tuple(Trajectory.PROFILES)  # "time-optimal", "smooth"


def make_trajectory(plan: PlanLike, vehicle: VehicleLike = "generic",
                    scale: float | None = None, initial_speed: float = 0.0,
                    profile: str = "time-optimal",
                    total_acceleration_cap: bool = False) -> Trajectory:
    """The :class:`Trajectory` of a plan for a vehicle, its control points scaled by
    ``scale`` (default: the vehicle's scale).

    ``profile="time-optimal"`` (bang-bang, as fast as the limits allow) starts at rest or at
    the path speed ``initial_speed`` (vehicle m/s, clamped to what the limits allow there);
    ``profile="smooth"`` goes from hover to hover with continuous acceleration and jerk
    within the vehicle's ``j_max`` (``total_acceleration_cap``: |a| <= a_max for tangential
    and normal acceleration together)."""
    for name, value in (("scale", scale), ("initial_speed", initial_speed)):
        if value is not None and (isinstance(value, bool) or not isinstance(value, numbers.Real)):
            raise ValueError(f"{name} must be a number, got {value!r}")
    return Trajectory(control_points_of(plan), load_vehicle(vehicle), scale,
                      initial_speed=initial_speed, profile=profile,
                      total_acceleration_cap=bool(total_acceleration_cap))


def path_speed_at_start(velocity, control_points) -> float:
    """The part of ``velocity`` along the start of the path of ``control_points`` (the
    B-spline's tangent there: its first control segment), >= 0: the ``initial_speed`` a leg
    flown on from a moving vehicle starts with (0 when the vehicle moves away from the path's
    direction, or the path has no direction there)."""
    control = np.asarray(control_points, dtype=np.float64)
    tangent = control[1] - control[0]
    length = float(np.linalg.norm(tangent))
    if length == 0:
        return 0.0
    return max(0.0, float(np.asarray(velocity, dtype=np.float64) @ tangent) / length)


def speed_and_accelerations(samples: dict) -> dict:
    """Speed |v|, tangential acceleration a·v/|v| and normal acceleration |a − a_t v/|v||
    of trajectory samples (at rest along the nearest moving sample's direction; C++
    ``hhpso::motion_components``)."""
    return motion_components(np.asarray(samples["velocity"], dtype=np.float64),
                             np.asarray(samples["acceleration"], dtype=np.float64))


__all__ = ["PROFILES", "VEHICLES_DIR", "Trajectory", "VehicleProfile", "control_points_of", "load_vehicle",
           "make_trajectory", "path_speed_at_start", "read_plan", "speed_and_accelerations"]
