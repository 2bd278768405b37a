"""Shared fixtures. The tests run against the installed pyhhpso (``pip install .``).

``python -m pytest`` from the repository root puts the root on sys.path, where the source
folder ``pyhhpso/`` (without the compiled ``_core``) would shadow the installed package;
drop that entry before anything imports pyhhpso.
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

_ROOT = Path(__file__).resolve().parents[2]
sys.path[:] = [p for p in sys.path if Path(p or os.curdir).resolve() != _ROOT]

import numpy as np  # noqa: E402
import pytest  # noqa: E402

import pyhhpso  # noqa: E402

REPO = _ROOT


@pytest.fixture(scope="session")
def scenarios():
    """The four built-in scenarios, by number."""
    return {k: pyhhpso.load_scenario(k) for k in range(1, 5)}


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


def minimal_doc(**overrides):
    """A small valid scenario document (flat, one of each hazard), as a dict."""
    doc = {
        "name": "mini",
        "start": [5.0, 5.0, 10.0],
        "goal": [95.0, 95.0, 10.0],
        "radars": [{"position": [30.0, 60.0], "range": 10.0}],
        "missiles": [{"position": [60.0, 30.0], "range": 10.0}],
        "no_fly_zones": [{"shape": "box", "center": [50.0, 80.0], "size": [6.0, 4.0],
                          "yaw_deg": 30}],
    }
    doc.update(overrides)
    return doc


@pytest.fixture
def write_json(tmp_path):
    """Write a dict (or raw text) to a file in tmp_path and return its path."""
    def write(obj, name="doc.json"):
        path = tmp_path / name
        path.write_text(obj if isinstance(obj, str) else json.dumps(obj))
        return path
    return write
