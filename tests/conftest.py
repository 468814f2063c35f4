"""Shared fixtures: a baseline-like bearing, its speed and viscosity."""

from __future__ import annotations

import numpy as np
import pytest

from crankfilm.film.journal import JournalBearing


@pytest.fixture
def main_bearing() -> JournalBearing:
    return JournalBearing(radius=8e-3, length=19.5e-3, clearance=11e-6)


OMEGA = 3570 * 2 * np.pi / 60
MU = 5e-3

