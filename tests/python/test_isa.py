"""The batch kernels' instruction sets give the same plans, and bad names are refused."""
import numpy as np
import pytest

import pyhhpso


def test_every_level_gives_the_same_plan_to_the_last_bit():
    before = pyhhpso.active_isa()
    levels = ["baseline"] + (["avx2"] if pyhhpso.best_isa() == "avx2" else [])
    plans = []
    try:
        for level in levels:
            pyhhpso.set_active_isa(level)
            assert pyhhpso.active_isa() == level
            plans.append(pyhhpso.plan("scenario4", seed=3))
    finally:
        pyhhpso.set_active_isa(before)
    for other in plans[1:]:
        assert other.fitness == plans[0].fitness
        assert np.array_equal(other.waypoints, plans[0].waypoints)


def test_unknown_or_unsupported_levels_are_refused():
    with pytest.raises(ValueError, match="'sse9'"):
        pyhhpso.set_active_isa("sse9")
    if pyhhpso.best_isa() == "baseline":
        with pytest.raises(ValueError, match="not supported"):
            pyhhpso.set_active_isa("avx2")
