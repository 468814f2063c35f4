"""Shared fixtures: a baseline-like bearing, its speed and viscosity; one quick reproduce."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from crankfilm.film.journal import JournalBearing


@pytest.fixture
def main_bearing() -> JournalBearing:
    return JournalBearing(radius=8e-3, length=19.5e-3, clearance=11e-6)


OMEGA = 3570 * 2 * np.pi / 60
MU = 5e-3


@pytest.fixture(scope="session")
def quick_reproduce(tmp_path_factory):
    """The output directory of one ``crankfilm reproduce --quick`` (minutes), shared by
    test_reproduce and the browser test of its report."""
    out = tmp_path_factory.mktemp("reproduce-quick")
    r = subprocess.run([sys.executable, "-m", "crankfilm", "reproduce", "--quick", "--out",
                        str(out), "--workers", "2"], capture_output=True, text=True,
                       timeout=1200)
    assert r.returncode == 0, r.stderr[-3000:]
    return out
