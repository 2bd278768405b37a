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

from ._core import OPTION_FIELDS as _TABLES
from ._core import (
    Cancelled,
    CancelToken,
    CipdeOptions,
    CipsoOptions,
    ConstraintMargins,
    GaOptions,
    JadeOptions,
    MwpsOptions,
    OptionField,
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

#: Every options family's fields as the C++ field tables describe them (OptionField: name,
#: kind, doc, range), keyed as the PlannerOptions member that holds them: "planner" for the
#: shared settings, "pso" for the PSO loop's and "problem" for the sizes (all three given as
#: plain keywords), and one dict keyword per other family (``margins``, ``refine``,
#: ``resolution`` and each baseline's).
OPTION_FIELDS = {family: {f.name: f for f in fields} for family, fields in _TABLES.items()}
#: The problem sizes (waypoints, control_points), set on PlannerOptions.problem; the bounds
#: handling and the lead-in are the keywords read apart from the tables.
_SIZE_OPTIONS = tuple(OPTION_FIELDS["problem"])
#: The families given as one dict each (e.g. ``jade={"c": 0.1}``), set on PlannerOptions.<name>.
_DICT_FAMILIES = tuple(f for f in OPTION_FIELDS if f not in ("planner", "pso", "problem"))

OPTION_NAMES = tuple(sorted((set(OPTION_FIELDS["planner"]) - {"time_budget_ms"}) |
                            set(OPTION_FIELDS["pso"]) | set(_SIZE_OPTIONS) | {"bounds", "lead_in"} |
                            set(_DICT_FAMILIES)))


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


def _choice(name: str, value: Any, choices: list[str]) -> str:
    if not isinstance(value, str):
        raise ValueError(f"{name} must be one of {', '.join(choices)}, got {value!r}")
    return value  # the C++ setter names a name it does not know


def _set_field(target: Any, field: OptionField, name: str, value: Any) -> None:
    """Set ``field`` of ``target`` from a Python value checked by the field's kind (``name``
    is how errors call it); the ranges are the C++ validate()'s."""
    kind = field.kind
    if kind.startswith("optional ") and value is None:
        setattr(target, field.name, None)
        return
    check = {"real": _number, "integer": _integer, "flag": _flag}.get(kind.removeprefix("optional "))
    if check is None:
        value = _choice(name, value, field.choices)
    else:
        value = check(name, value)
    setattr(target, field.name, value)


def _family(o: PlannerOptions, name: str, value: Any) -> None:
    fields = OPTION_FIELDS[name]
    if name == "margins" and isinstance(value, ConstraintMargins):
        o.margins = value
        return
    if not isinstance(value, Mapping):
        raise ValueError(f"{name} must be a dict with keys {', '.join(fields)}, got {value!r}")
    target = getattr(o, name)
    for key, v in value.items():
        if key not in fields:
            raise ValueError(f"{name}: unknown key {key!r}; valid keys: {', '.join(fields)}")
        _set_field(target, fields[key], f"{name}.{key}", v)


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
        if name in _SIZE_OPTIONS:  # a size given is used as given: no auto-sizing of it
            if value is None:  # not given: the default (waypoints fitted to the world)
                continue
            _set_field(o.problem, OPTION_FIELDS["problem"][name], name, value)
            if name == "waypoints":
                o.auto_size = False
        elif name == "auto_size":
            o.auto_size = _flag(name, value) and o.auto_size
        elif name in OPTION_FIELDS["planner"] and name != "time_budget_ms":
            _set_field(o, OPTION_FIELDS["planner"][name], name, value)
        elif name in OPTION_FIELDS["pso"]:
            _set_field(o.pso, OPTION_FIELDS["pso"][name], name, value)
        elif name == "bounds":  # its names are the C++ setter's to check
            if not isinstance(value, str):
                raise ValueError(f"bounds must be a string, got {value!r}")
            o.bounds = value
        elif name in _DICT_FAMILIES:
            _family(o, name, value)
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
    fields, each checked by its kind and range as the C++ field tables declare them
    (:data:`OPTION_FIELDS`; every options class lists its own in its docstring and
    ``.fields``): the shared settings (``OPTION_FIELDS["planner"]``: particles, iterations,
    restarts, threads, evaluation_budget, until_strict, the strict machinery ...) and the
    PSO loop's (``OPTION_FIELDS["pso"]``, set on ``options.pso``) as plain keywords; waypoints and
    control_points (set on ``options.problem``; waypoints given are used as given, else
    their count is fitted to the world: :class:`AutoSize`), auto_size (False: the default
    35 waypoints), bounds ("clamp", "reflect" or "random") and lead_in (a (k, 3) array of
    points flown before the start, k <= LIMITS["max_lead_in"]: the turn at the start after
    them joins f5 and g3, as in the paper's replanning). Every other family is one dict,
    set on ``options.<name>``: margins (or a ConstraintMargins), refine (the local
    refinement every run ends with, off with ``paper``), resolution (its finer
    resolutions) and each baseline's, e.g. ``plan(s, "jade", 1, jade={"c": 0.1})``. A
    ready ``options`` object may be passed instead of keywords.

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


__all__ = ["ALGORITHMS", "OPTION_FIELDS", "OPTION_NAMES", "CancelToken", "Cancelled", "CipdeOptions",
           "CipsoOptions", "ConstraintMargins",
           "GaOptions", "JadeOptions", "MwpsOptions", "OptionField", "PlannerOptions", "PsoOptions",
           "RefineOptions", "ResolutionOptions", "Result",
           "plan", "planner_options"]
