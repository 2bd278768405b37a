"""The repository's style, as its configuration says it (pyproject's [tool.ruff], .clang-format):
checked here so that the test command fails on a file that strays."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _tool(name: str) -> str:
    found = shutil.which(name, path=str(Path(sys.executable).parent)) or shutil.which(name)
    if not found:
        pytest.fail(f"{name} is installed by the test setup (.ci/setup)")
    return found


def test_python_passes_ruff():
    r = subprocess.run([_tool("ruff"), "check", "--no-cache", "."], cwd=ROOT, capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stdout + r.stderr


def test_cpp_follows_clang_format():
    """Every tracked C++ file is as .clang-format lays it out (`clang-format -i` on the file fixes it)."""
    listed = subprocess.run(["git", "ls-files", "*.cpp", "*.hpp", "*.h"], cwd=ROOT, capture_output=True,
                            text=True)
    if listed.returncode != 0:
        pytest.skip("not a git checkout: the tracked C++ files are unknown")
    files = listed.stdout.split()
    assert files, "git lists no C++ file"
    r = subprocess.run([_tool("clang-format"), "--style=file", "--dry-run", "--Werror", *files], cwd=ROOT,
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[:4000]
