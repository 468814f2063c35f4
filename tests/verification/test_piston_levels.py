"""The piston's coarser levels change how its orbit is reached, not the orbit.

The search runs on half the grid and half the steps, then (under reynolds and gumbel) on
the case's grid with half its steps, before Newton on the case's own numerics. Searched
on the case's numerics alone from the same start (the concentric piston at rest), the
attracting orbit must be the same one, to the orbit tolerance.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from crankfilm import adapters
from crankfilm.config import load_case
from crankfilm.dynamics.piston_orbit import coarse_levels, periodic_piston

TOL = 1e-4


@pytest.fixture(scope="module")
def baseline():
    case = load_case(None, [])
    return adapters.piston_params(case), adapters.cycle_inputs(case, 360)


def _level(level) -> tuple[int, int, int]:
    par, inputs = level
    return par.grid.n_theta, par.grid.n_axial, inputs.phi.size


def test_levels_halve_grid_and_steps_then_keep_the_grid_on_half_the_steps(baseline):
    par, inputs = baseline
    assert [_level(lv) for lv in coarse_levels(par, inputs)] == [(18, 10, 180), (36, 20, 180)]
    # The level on the case's grid shares its steps' inputs with the search level.
    low, mid = coarse_levels(par, inputs)
    assert mid[0] is par and np.array_equal(mid[1].phi, low[1].phi)
    assert np.array_equal(mid[1].phi, inputs.phi[1::2])


def test_jfo_keeps_the_one_coarse_level_and_a_coarse_grid_has_none(baseline):
    par, inputs = baseline
    jfo = dataclasses.replace(par, cavitation="jfo")
    assert [_level(lv) for lv in coarse_levels(jfo, inputs)] == [(18, 10, 180)]
    coarse = dataclasses.replace(par, grid=dataclasses.replace(par.grid, n_theta=18,
                                                               n_axial=10))
    assert coarse_levels(coarse, inputs) == []


@pytest.mark.slow
def test_orbit_through_the_coarser_levels_is_the_one_found_on_the_case_numerics(baseline):
    par, inputs = baseline
    levels, _ = periodic_piston(par, inputs, TOL, 30)
    alone, _ = periodic_piston(par, inputs, TOL, 30, coarsen=False)
    assert levels.converged and alone.converged
    assert levels.orbit.attracts and alone.orbit.attracts
    # Both are within TOL of the same root (Newton's last correction, in scaled units).
    assert np.max(np.abs(levels.orbit.state - alone.orbit.state)) < 2 * TOL
    # ... and the levels leave the case's numerics two revolutions, against a search there.
    assert levels.cycles == 2 < alone.cycles
