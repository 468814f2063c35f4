"""Shared fixtures: reference data, a baseline-like bearing, and the command line run
in-process (:func:`run_cli`) or, for each command's one smoke test, as a process
(:func:`run_process`)."""

from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from crankfilm.film.journal import JournalBearing

HERE = Path(__file__).resolve().parent
SHARED = HERE.parent.parent / "shared" / "reference"
LOCAL = HERE / "data"


def reference_file(name: str) -> Path:
    """A reference file from ../shared/reference, or the copy kept beside the tests."""
    for d in (SHARED, LOCAL):
        if (d / name).exists():
            return d / name
    raise FileNotFoundError(name)


def raimondi_boyd_rows() -> list[dict[str, float]]:
    with reference_file("raimondi_boyd.csv").open() as fh:
        lines = [ln for ln in fh if not ln.startswith("#")]
    return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(lines)]


@pytest.fixture
def main_bearing() -> JournalBearing:
    return JournalBearing(radius=8e-3, length=19.5e-3, clearance=11e-6)


OMEGA = 3570 * 2 * np.pi / 60
MU = 5e-3


def run_cli(*args: str) -> subprocess.CompletedProcess:
    """``crankfilm ARGS`` in this process, through the app's guard (typer's CliRunner).

    Returns what :func:`run_process` would: the exit status, stdout and stderr.
    """
    from typer.testing import CliRunner

    from crankfilm.cli import app

    res = CliRunner().invoke(app, [str(a) for a in args])
    if res.exception is not None and not isinstance(res.exception, SystemExit):
        raise res.exception  # the guard lets nothing through: a bug in the test set-up
    return subprocess.CompletedProcess(["crankfilm", *args], res.exit_code, res.stdout,
                                       res.stderr)


def run_process(*args: str, timeout: float = 300, cwd=None) -> subprocess.CompletedProcess:
    """``python -m crankfilm ARGS`` as a real process: each command's one smoke test."""
    return subprocess.run([sys.executable, "-m", "crankfilm", *args], capture_output=True,
                          text=True, timeout=timeout, cwd=cwd)
