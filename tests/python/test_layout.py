"""The package laid out by role: the module names of earlier versions lead to their new
homes, lazily; pyhhpso.io keeps the names of pyhhpso.io.files; ``python -m pyhhpso`` is the
CLI."""

from __future__ import annotations

import subprocess
import sys
import tempfile

import pytest

import pyhhpso
import pyhhpso.io
from pyhhpso.io import files

OLD_NAMES = {
    "hard_worlds": "pyhhpso.bench.hard_worlds",
    "lcm_export": "pyhhpso.io.lcm",
    "lcm_state": "pyhhpso.flight.lcm_state",
    "mission": "pyhhpso.flight.mission",
    "plots": "pyhhpso.viz.plots",
    "sim": "pyhhpso.flight.sim",
    "sim_serve": "pyhhpso.flight.serve",
}


@pytest.mark.parametrize("old, new", sorted(OLD_NAMES.items()))
def test_old_module_names_lead_to_the_new_homes(old, new):
    module = getattr(pyhhpso, old)
    assert module is sys.modules[new] and module.__name__ == new
    namespace: dict = {}
    exec(f"from pyhhpso import {old}", namespace)
    assert namespace[old] is module


def test_unknown_names_are_still_attribute_errors():
    with pytest.raises(AttributeError, match="no attribute 'simulator'"):
        pyhhpso.simulator  # noqa: B018


def test_io_keeps_the_names_of_its_files_module():
    assert pyhhpso.io.__all__ == files.__all__
    for name in files.__all__:
        assert getattr(pyhhpso.io, name) is getattr(files, name)


def _run(code: str) -> str:
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=120, cwd=tempfile.gettempdir())
    assert p.returncode == 0, p.stderr
    return p.stdout


def test_import_pulls_in_no_plotting_flight_or_cli():
    loaded = _run("import sys, pyhhpso; print(' '.join(sorted(sys.modules)))").split()
    assert "matplotlib" not in loaded
    assert not [m for m in loaded if m.startswith(("pyhhpso.flight", "pyhhpso.cli"))]
    # Asked for, an old name imports its module then.
    assert _run("import sys, pyhhpso; pyhhpso.plots; print('matplotlib' in sys.modules)") \
        .strip() == "True"


def test_python_m_pyhhpso_is_the_cli():
    p = subprocess.run([sys.executable, "-m", "pyhhpso", "scenario", "list"],
                       capture_output=True, text=True, timeout=120,
                       cwd=tempfile.gettempdir())
    assert p.returncode == 0, p.stderr
    assert "scenario1" in p.stdout
