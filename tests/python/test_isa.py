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


def test_a_bad_environment_value_is_named(tmp_path):
    import os
    import subprocess
    import sys
    code = "import pyhhpso\ntry:\n    pyhhpso.active_isa()\nexcept ValueError as e:\n    print(e)\n"
    env = dict(os.environ, HHPSO_ISA="sse9")
    out = subprocess.run([sys.executable, "-c", code], env=env, cwd=tmp_path, capture_output=True, text=True,
                         check=True).stdout
    assert "HHPSO_ISA must be baseline or avx2, got 'sse9'" in out
