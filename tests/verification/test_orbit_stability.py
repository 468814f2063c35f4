"""Monodromy matrices of the piston and the shaft, and the piston orbit that attracts."""

from __future__ import annotations

import numpy as np
import pytest

from crankfilm import adapters, validation
from crankfilm.config import load_case
from crankfilm.dynamics import crankshaft as cs
from crankfilm.dynamics import shaft_orbit as so
from crankfilm.dynamics.piston_orbit import piston_cycle_map
from crankfilm.dynamics.shaft_orbit import shaft_cycle_map
from crankfilm.film.journal import Grid

COARSE = ["numerics.piston_grid=24x10", "numerics.steps_per_cycle=180"]


def _fd_monodromy(cycle, x0, h):
    return np.column_stack([(cycle(x0 + e, False).end - cycle(x0 - e, False).end) / (2 * h)
                            for e in h * np.eye(x0.size)])


def test_piston_monodromy_equals_finite_differences_of_whole_cycles():
    case = load_case(None, COARSE)
    par = adapters.piston_params(case)
    cycle = piston_cycle_map(par, adapters.cycle_inputs(case, 180))
    x0 = np.array([0.3, 0.1, 0.0, 0.0])
    m = cycle(x0, True).monodromy
    fd = _fd_monodromy(cycle, x0, 1e-5)
    assert np.abs(m - fd).max() <= 1e-4 * np.abs(fd).max()


@pytest.mark.slow
@pytest.mark.parametrize("model", ["finite", "short"])
def test_shaft_monodromy_equals_finite_differences_of_whole_cycles(model):
    case = load_case()
    # A tight Newton tolerance per step, so the marched map is the exact implicit map the
    # tangent differentiates.
    par = adapters.shaft_params(case, model=model, grid=Grid(36, 12), newton_tol=1e-10)
    n = 90
    pins = adapters.pin_force(case)(2 * np.pi * np.arange(1, n + 1) / n)
    cycle, _ = shaft_cycle_map(par, pins, lambda c, t: cs.shaft_cycle(par, pins, c, t))
    x0 = so.run_crankshaft(par, pins, steps=n).result.orbit.state
    m = cycle(x0, True).monodromy
    fd = _fd_monodromy(cycle, x0, 1e-5)
    assert np.abs(m - fd).max() <= 1e-4 * np.abs(fd).max()


@pytest.mark.slow
def test_piston_orbit_equals_the_end_of_a_long_plain_march(validation_rows):
    """The orbit a real piston settles on: plain marching from concentric at rest.

    On a grid where the search starts on the coarse level (12x6, 90 steps), so the
    coarse-to-fine path is the one checked. The rows are the validation page's.
    """
    check = validation.long_plain_march("24x12", 180)
    validation_rows("long_plain_march", check.rows)
    run = check.run
    assert run.converged and run.max_multiplier < 1.0
    assert "started from the attracting orbit on 12x6, 90 steps" in run.message
    assert check.changes[-1] < 1e-6
    assert [(c.tolerance, c.kind) for c in check.rows] == [
        (2e-3, "abs"), (5e-3, "rel"), (5e-3, "rel"), (0.01, "abs")]
    for c in check.rows:
        assert c.holds, c
