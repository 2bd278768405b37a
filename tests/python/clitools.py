"""Helpers to run the hhpso CLI in-process (click's CliRunner) and as the installed script."""

from __future__ import annotations

import inspect
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

from click.testing import CliRunner

from pyhhpso.cli.main import cli


@dataclass
class Run:
    code: int
    out: str
    err: str


def run(*args: str) -> Run:
    """Run ``hhpso ARGS`` in-process with stdout and stderr kept apart."""
    kwargs = {"mix_stderr": False} if "mix_stderr" in inspect.signature(CliRunner).parameters \
        else {}
    result = CliRunner(**kwargs).invoke(cli, [str(a) for a in args], prog_name="hhpso",
                                        catch_exceptions=False)
    return Run(result.exit_code, result.stdout, result.stderr)


def hhpso_executable() -> str:
    beside = Path(sys.executable).with_name("hhpso")
    if beside.exists():
        return str(beside)
    found = shutil.which("hhpso")
    assert found, "the hhpso console script is not installed"
    return found


def run_script(*args: str) -> Run:
    """Run the installed ``hhpso`` console script in a subprocess."""
    p = subprocess.run([hhpso_executable(), *map(str, args)], capture_output=True, text=True,
                       timeout=120)
    return Run(p.returncode, p.stdout, p.stderr)


def assert_one_line_error(r: Run, *fragments: str, code: int = 2) -> None:
    """Exit ``code``, nothing on stdout, exactly one stderr line holding every fragment."""
    assert r.code == code, (r.code, r.out, r.err)
    lines = r.err.strip().splitlines()
    assert len(lines) == 1, r.err
    assert lines[0].startswith("Error: ")
    assert "Traceback" not in r.err
    for f in fragments:
        assert f in lines[0], (f, lines[0])
