"""The inputs of the 3D view (:mod:`pyhhpso.viz.view3d`): a plan checked against its
scenario, a flight or mission CSV read back, and the flown path and mission legs as the view
draws them, in scenario metres.
"""

from __future__ import annotations

import csv
import os
from dataclasses import dataclass

import numpy as np

from .._core import Result, Scenario
from ..io.files import PathLike, read_text_file

#: The columns a flight CSV (``hhpso simulate -o``) must have for the view; a mission CSV
#: (``hhpso mission -o``) has ``leg`` too.
FLIGHT_COLUMNS = ("t", "x", "y", "z", "x_ref", "y_ref", "z_ref", "error")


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
