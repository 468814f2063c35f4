"""Shared fixtures: reference data and a baseline-like bearing."""

from __future__ import annotations

import csv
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
