"""hhpso: quadcopter path planning with the HHPSO algorithm (Drones 2024, 8(6), 221).

The C++ core (``pyhhpso._core``) holds the scenario model, the terrain, the threats, the
no-fly zones, the B-spline and the cost model; this package adds loading the built-in
scenarios, checked evaluation of waypoint arrays and planning, and by role the
subpackages ``io`` (files, Crazyflie, LCM), ``viz`` (plots, text reports, progress),
``flight`` (the simulated quadrotor, missions, the LCM simulator), ``bench`` (the paper's
comparison, hard worlds), ``geo`` (real worlds in and out) and ``cli`` (the ``hhpso`` command; ``python -m pyhhpso``).

>>> import numpy as np, pyhhpso
>>> s = pyhhpso.load_scenario("scenario1")
>>> ev = pyhhpso.evaluate(s, np.linspace(s.start, s.goal, 35))
>>> ev.f1_length
1.0
"""

from ._core import (
    FINAL_PENALTY,
    LIMITS,
    SUCCESS_MAX_CONSTRAINT_VALUE,
    SUCCESS_MIN_CONDITIONS,
    BSpline,
    CollisionWorld,
    CostModel,
    Evaluation,
    GeneratorOptions,
    InvalidInput,
    MapBounds,
    Missile,
    NoFlyZone,
    PerlinLayer,
    Problem,
    ProblemOptions,
    Radar,
    RadarModel,
    Scenario,
    Terrain,
    VehicleLimits,
    generate_scenario,
    missile_probability,
    paper_scenario_options,
    penalty_factor,
    radar_probability,
    write_file_atomically,
)
from . import io
from .evaluate import EVALUATION_KEYS, evaluate, waypoints_from_control_points
from .scenarios import BUILTIN_NAMES, builtin_path, load_scenario, paper_scenario

# Further parts of the API register here, one line each (e.g. the planner).
from .planner import (ALGORITHMS, CancelToken, Cancelled, ConstraintMargins, PlannerOptions,
                      PsoOptions, Result, plan, planner_options)
from .trajectory import Trajectory, VehicleProfile, load_vehicle, make_trajectory, read_plan
from .planner import CipdeOptions, CipsoOptions, GaOptions, JadeOptions, MwpsOptions, RefineOptions
from .planner import OPTION_FIELDS, OptionField, ResolutionOptions
from .viz.explain import Reason, explain, violations
from ._core import ConstraintTerms, Violation, ViolationKind
from ._core import AutoSize, AutoSizeScale
from ._core import RouteSeed
from ._core import CERTIFICATION_TOLERANCE, Certification, Certifier, certify, zone_distance
from ._core import active_isa, best_isa, set_active_isa
from .geo import import_scenario  # its GIS libraries (the geo extra) load when it runs

try:
    from importlib.metadata import version as _version

    __version__ = _version("hhpso")
except Exception:  # pragma: no cover - not installed as a distribution
    __version__ = "0+unknown"

__all__ = [name for name in dir() if not name.startswith("_")]

# The modules that the README named as pyhhpso.<name> before the package was laid out by
# role, found at their new homes when asked for (``pyhhpso.sim``, ``from pyhhpso import
# mission``), so code written against them keeps working; imported only then, since most
# pull in matplotlib or LCM.
_MOVED = {
    "hard_worlds": "pyhhpso.bench.hard_worlds",
    "lcm_export": "pyhhpso.io.lcm",
    "lcm_state": "pyhhpso.flight.lcm_state",
    "mission": "pyhhpso.flight.mission",
    "plots": "pyhhpso.viz.plots",
    "sim": "pyhhpso.flight.sim",
    "sim_serve": "pyhhpso.flight.serve",
}


def __getattr__(name: str):
    if name in _MOVED:
        import importlib

        return importlib.import_module(_MOVED[name])
    raise AttributeError(f"module 'pyhhpso' has no attribute {name!r}")
