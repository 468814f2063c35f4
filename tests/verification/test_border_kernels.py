"""The bordered active set (one factorisation per film) against the direct solves."""

from __future__ import annotations

import numpy as np
import pytest

from crankfilm.film import _border_kernels, _deriv_twin, _reynolds_twin, reynolds
from crankfilm.film.journal import Grid, JournalState, journal_position_fields, journal_problem
from tests.conftest import MU, OMEGA

GRID = Grid(72, 24)
# A film and the same film a step later: the warm start's set is a few nodes off.
BEFORE = JournalState(x=4e-6, y=-3e-6, alpha=2e-4, beta=-1.5e-4, dx=2e-3, dy=-1e-3)
AFTER = JournalState(x=4.3e-6, y=-3.2e-6, alpha=2.1e-4, beta=-1.4e-4, dx=2.2e-3, dy=-1.4e-3,
                     dalpha=0.02, dbeta=-0.01)


def _rel(a, b) -> float:
    return float(np.abs(a - b).max() / np.abs(b).max())


@pytest.mark.parametrize("feed", ["none", "hmax"])
def test_bordered_active_set_equals_the_numpy_twin_on_the_final_set(main_bearing, feed):
    warm = reynolds.solve(journal_problem(main_bearing, GRID, BEFORE, OMEGA, MU, feed)[0])
    prob, _ = journal_problem(main_bearing, GRID, AFTER, OMEGA, MU, feed)
    sol, factor = reynolds.solve_factored(prob, warm=warm)
    assert factor.border is not None and factor.border[0].shape[0] > 0  # the border ran
    ref = _reynolds_twin.solve_reference(prob)
    assert np.array_equal(sol.cavitated, ref.cavitated)
    assert _rel(sol.p, ref.p) < 1e-12
    for k in range(4):
        assert _rel(sol.dp[k], ref.dp[k]) < 1e-12
    fields = journal_position_fields(main_bearing, GRID, AFTER, OMEGA, MU)
    dp = reynolds.factor_derivative(factor, *fields)
    dp_ref = _deriv_twin.position_derivative_reference(prob, ref, *fields)
    for k in range(4):
        assert _rel(dp[k], dp_ref[k]) < 1e-12


def test_bordered_active_set_factorises_afresh_past_its_rank_and_agrees(main_bearing):
    # From a cold set far from the solution every update is large: new factorisations.
    prob, _ = journal_problem(main_bearing, GRID, AFTER, OMEGA, MU)
    cav = np.zeros(prob.held.shape, bool)
    out = _border_kernels.active_set_border(prob.gt, prob.ga, prob.f, prob.p_lo, prob.p_hi,
                                            prob.held, cav, 60, 2)
    assert out[2] == _border_kernels.OK and out[-1] > 1
    ref = _reynolds_twin.solve_reference(prob)
    assert np.array_equal(cav, ref.cavitated)
    assert _rel(out[0][0], ref.p) < 1e-12
    assert _rel(out[0][1:], ref.dp) < 1e-12
