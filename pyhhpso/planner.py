"""Planning from Python: :func:`plan` runs HHPSO (or an ablation) in the C++ core.

>>> import pyhhpso
>>> r = pyhhpso.plan("scenario4", seed=1)
>>> r.strict_success, r.waypoints.shape
(True, (35, 3))
"""

from __future__ import annotations

import math
import numbers
from typing import Any, Mapping

from ._core import (
    Cancelled,
    CancelToken,
    CipdeOptions,
    CipsoOptions,
    ConstraintMargins,
    GaOptions,
    JadeOptions,
    MwpsOptions,
    PlannerOptions,
    PsoOptions,
    RefineOptions,
    ResolutionOptions,
    Result,
    algorithm_names,
)
from ._core import plan as _core_plan
from .evaluate import as_lead_in
from .interruptible import run_interruptibly
from .scenarios import ScenarioLike, load_scenario

#: The algorithm names plan() accepts.
ALGORITHMS = tuple(algorithm_names())

_INT_OPTIONS = ("particles", "iterations", "restarts", "threads", "evaluation_budget")
#: The problem sizes, set on PlannerOptions.problem.
_SIZE_OPTIONS = ("waypoints", "control_points")
_BOOL_OPTIONS = ("feasibility_first", "segment_checks", "strict_archive", "feasible_archive",
                 "repair", "until_strict")
#: Settings of the PSO loop (hhpso, heuristic-pso, hybrid-pso), set on PlannerOptions.pso.
_PSO_FLOATS = ("w", "c1", "c2", "velocity_clamp", "cauchy_scale", "injection_decay",
               "mission_margin", "route_share")
#: The pieces of HHPSO: None lets the algorithm decide, a bool overrides it.
_PIECES = ("heuristic_init", "penalty_schedule", "mutation", "injection")
_PSO_OPTIONS = _PSO_FLOATS + _PIECES + ("first_injection", "init_clearance_floor",
                                         "init_lateral_band", "route_seed")
_MARGIN_KEYS = ("altitude", "slope", "turn", "nfz")
#: The baselines' settings, passed as one dict per algorithm (e.g. ``jade={"c": 0.1}``) and
#: set on PlannerOptions.<name>: the integer fields, then the real ones.
_BASELINE_FIELDS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "ga": ((), ("crossover", "mutation", "elite_percent", "mutation_scale")),
    "cipso": ((), ("w_max", "w_min", "c_max", "c_min", "mutation_rate", "mutation_scale",
                   "velocity_clamp")),
    "jade": ((), ("mu_cr", "mu_f", "c", "p", "archive_factor")),
    "cipde": (("collective",), ("mu_f", "mu_cr", "c", "archive_factor")),
    "mwps": (("eliminated", "scouts", "directions"), ("step_fraction",)),
    # Not a baseline: the local refinement every algorithm's runs end with.
    "refine": (("evaluations", "population", "budget_population", "swarm_runs", "strict_swarm_runs"),
               ("initial_step", "budget_step", "tolerance", "altitude_margin")),
    # The refinement's finer resolutions (knot insertion, then refinement again).
    "resolution": (("doublings", "unbudgeted_doublings", "evaluations", "max_control_points"), ()),
}
_BOUNDS = ("clamp", "reflect", "random")

OPTION_NAMES = tuple(sorted(_INT_OPTIONS + _SIZE_OPTIONS + _BOOL_OPTIONS + _PSO_OPTIONS +
                            ("auto_size", "bounds", "margins", "lead_in") + tuple(_BASELINE_FIELDS)))


_INT_MIN, _INT_MAX = -(2**31), 2**31 - 1


def _integer(name: str, value: Any, low: int = _INT_MIN, high: int = _INT_MAX) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{name} must be an integer, got {value!r}")
    value = int(value)
    if not low <= value <= high:  # before pybind11 sees it: a named error
        raise ValueError(f"{name} must be an integer in [{low}, {high}], got {value}")
    return value


def _number(name: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} must be a number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return value


def _flag(name: str, value: Any) -> bool:
    if not isinstance(value, bool):
        raise ValueError(f"{name} must be True or False, got {value!r}")
    return value


def _margins(value: Any) -> ConstraintMargins:
    if isinstance(value, ConstraintMargins):
        return value
    if not isinstance(value, Mapping):
        raise ValueError("margins must be a ConstraintMargins or a dict with keys "
                         f"{', '.join(_MARGIN_KEYS)}, got {value!r}")
    unknown = sorted(set(value) - set(_MARGIN_KEYS))
    if unknown:
        raise ValueError(f"margins: unknown key {unknown[0]!r}; valid keys: "
                         f"{', '.join(_MARGIN_KEYS)}")
    m = ConstraintMargins()
    for key, v in value.items():
        setattr(m, key, _number(f"margins.{key}", v))
    return m


def _baseline(o: PlannerOptions, name: str, value: Any) -> None:
    integers, reals = _BASELINE_FIELDS[name]
    if not isinstance(value, Mapping):
        raise ValueError(f"{name} must be a dict with keys {', '.join(integers + reals)}, "
                         f"got {value!r}")
    target = getattr(o, name)
    for key, v in value.items():
        if name == "refine" and key == "enabled":
            target.enabled = _flag("refine.enabled", v)
        elif key in integers:
            setattr(target, key, _integer(f"{name}.{key}", v))
        elif key in reals:
            setattr(target, key, _number(f"{name}.{key}", v))
        else:
            raise ValueError(f"{name}: unknown key {key!r}; valid keys: "
                             f"{', '.join(integers + reals + (('enabled',) if name == 'refine' else ()))}")


def planner_options(algorithm: str = "hhpso", seed: int = 0, *, paper: bool = False,
                    time_budget_ms: float | None = None, **options: Any) -> PlannerOptions:
    """Checked :class:`PlannerOptions` from keyword arguments (see :func:`plan`).

    Raises ValueError naming the first bad option and its value.
    """
    if not isinstance(algorithm, str) or algorithm not in ALGORITHMS:
        raise ValueError(f"algorithm must be one of {', '.join(ALGORITHMS)}, got {algorithm!r}")
    o = PlannerOptions.paper(algorithm) if _flag("paper", paper) else PlannerOptions()
    o.algorithm = algorithm
    o.seed = _integer("seed", seed, 0, 2**64 - 1)
    if time_budget_ms is not None:
        budget = _number("time_budget_ms", time_budget_ms)
        if budget <= 0:
            raise ValueError(f"time_budget_ms must be > 0 when given, got {time_budget_ms!r}")
        o.time_budget_ms = budget
    for name, value in options.items():
        if name in _INT_OPTIONS:
            setattr(o, name, _integer(name, value))
        elif name in _SIZE_OPTIONS:  # a size given is used as given: no auto-sizing of it
            if value is None:  # not given: the default (waypoints fitted to the world)
                continue
            setattr(o.problem, name, _integer(name, value))
            if name == "waypoints":
                o.auto_size = False
        elif name == "auto_size":
            o.auto_size = _flag(name, value) and o.auto_size
        elif name in _BOOL_OPTIONS:
            setattr(o, name, _flag(name, value))
        elif name in _PSO_FLOATS:
            setattr(o.pso, name, _number(name, value))
        elif name in ("init_clearance_floor", "route_seed"):
            setattr(o.pso, name, _flag(name, value))
        elif name == "init_lateral_band":
            if value not in ("clamp", "truncate"):
                raise ValueError(f"init_lateral_band must be 'clamp' or 'truncate', got {value!r}")
            o.pso.init_lateral_band = value
        elif name == "first_injection":  # None: half the swarm
            o.pso.first_injection = None if value is None else _number(name, value)
        elif name in _PIECES:
            setattr(o.pso, name, None if value is None else _flag(name, value))
        elif name == "bounds":
            if value not in _BOUNDS:
                raise ValueError(f"bounds must be one of {', '.join(_BOUNDS)}, got {value!r}")
            o.bounds = value
        elif name == "margins":
            o.margins = _margins(value)
        elif name in _BASELINE_FIELDS:
            _baseline(o, name, value)
        elif name == "lead_in":
            o.problem.lead_in = as_lead_in(value)
        else:
            raise ValueError(f"unknown option {name!r}; valid options: algorithm, seed, paper, "
                             f"time_budget_ms, {', '.join(OPTION_NAMES)}")
    o.validate()  # the C++ rules: ranges, counts, names
    return o


def plan(scenario: ScenarioLike, algorithm: str = "hhpso", seed: int = 0, *,
         paper: bool = False, time_budget_ms: float | None = None,
         options: PlannerOptions | None = None, **kwargs: Any) -> Result:
    """Plan a path on ``scenario`` and return the :class:`Result`.

    ``scenario`` is a :class:`Scenario`, a built-in name ("1".."4", "scenario1".."scenario4")
    or a scenario JSON file. ``algorithm`` is "hhpso", "heuristic-pso", "hybrid-pso" or one
    of the paper's baselines "ga", "cipso", "jade", "cipde", "mwps" (:data:`ALGORITHMS`);
    ``seed`` fixes the run (the same seed gives the same result, whatever ``threads``).
    ``time_budget_ms`` (> 0) lets the planner iterate until the wall-clock budget is spent.
    ``paper=True`` starts from the paper-exact configuration (no margins, pure penalty,
    no segment checks, no archives, no repair). Other keywords set :class:`PlannerOptions`
    fields. Shared by every algorithm: particles (the population size), iterations,
    waypoints, control_points (set on ``options.problem``; waypoints given are used as
    given, else their count is fitted to the world: :class:`AutoSize`), auto_size (False:
    the default 35 waypoints), evaluation_budget (fitness evaluations for the whole plan:
    a budget that gives the same plan on any machine), until_strict (with a budget: spend it
    on the portfolio of refined short runs even with refinement off; every budgeted plan does
    so while ``refine`` is on), restarts,
    threads, bounds, margins (dict or ConstraintMargins), feasibility_first, segment_checks,
    strict_archive, feasible_archive, repair, lead_in (a (k, 3) array of points flown before
    the start, k <= LIMITS["max_lead_in"]: the turn at the start after them joins f5 and g3,
    as in the paper's replanning). The PSO loop's (set on ``options.pso``): w, c1, c2,
    velocity_clamp, cauchy_scale, injection_decay, first_injection (None: N/2),
    mission_margin, init_clearance_floor, init_lateral_band ("clamp" or "truncate"),
    route_seed (seed part of the swarm with :class:`RouteSeed` routes where the world needs
    them; on by default, off with ``paper``), route_share (that part, 1/3), heuristic_init, penalty_schedule, mutation,
    injection. The baselines' settings are one dict each, set on ``options.<name>``:
    ``ga={"crossover", "mutation", "elite_percent", "mutation_scale"}``, ``cipso={"w_max",
    "w_min", "c_max", "c_min", "mutation_rate", "mutation_scale", "velocity_clamp"}``,
    ``jade={"mu_cr", "mu_f", "c", "p", "archive_factor"}``, ``cipde={"mu_f", "mu_cr", "c",
    "collective", "archive_factor"}``, ``mwps={"eliminated", "scouts", "directions",
    "step_fraction"}``, e.g. ``plan(s, "jade", 1, jade={"c": 0.1})``; the local refinement
    every run ends with is ``refine={"enabled", "evaluations", "initial_step", "population",
    "budget_step", "budget_population", "tolerance", "altitude_margin", "swarm_runs",
    "strict_swarm_runs"}`` (off with ``paper``),
    and its finer resolutions ``resolution={"doublings", "unbudgeted_doublings",
    "evaluations", "max_control_points"}`` (the plan's control
    polygon doubled by knot insertion, the same curve, and refined again). A ready ``options``
    object may be passed instead of keywords.

    Raises ValueError for a bad scenario or option (the message names it). The GIL is
    released while planning, so Python threads can plan in parallel.
    """
    s = load_scenario(scenario)
    if options is not None:
        if not isinstance(options, PlannerOptions):
            raise ValueError(f"options must be a PlannerOptions, got {type(options).__name__}")
        if kwargs or algorithm != "hhpso" or seed != 0 or paper or time_budget_ms is not None:
            raise ValueError("pass either options=PlannerOptions(...) or keyword options, "
                             "not both")
        options.validate()
        return _plan_interruptibly(s, options)
    return _plan_interruptibly(s, planner_options(algorithm, seed, paper=paper,
                                                  time_budget_ms=time_budget_ms, **kwargs))


def _plan_interruptibly(scenario, options: PlannerOptions) -> Result:
    """The C++ plan, stopped by Ctrl-C (:func:`pyhhpso.interruptible.run_interruptibly`):
    with the caller's own CancelToken in ``options.cancel``, or one of its own for the run."""
    own_token = options.cancel is None

    def work(token: CancelToken) -> Result:
        options.cancel = token
        return _core_plan(scenario, options)

    try:
        return run_interruptibly(work, None if own_token else options.cancel)
    finally:
        if own_token:
            options.cancel = None


__all__ = ["ALGORITHMS", "OPTION_NAMES", "CancelToken", "Cancelled", "CipdeOptions",
           "CipsoOptions", "ConstraintMargins",
           "GaOptions", "JadeOptions", "MwpsOptions", "PlannerOptions", "PsoOptions",
           "RefineOptions", "ResolutionOptions", "Result",
           "plan", "planner_options"]
