"""Banded Cholesky and solves of the film solvers against dense numpy, and the smoother."""

from __future__ import annotations

import numpy as np
import pytest

from crankfilm.film import _band, _kernels, reynolds
from crankfilm.film.journal import Grid, JournalState, journal_problem
from tests.conftest import MU, OMEGA


def _film_matrix(bearing, grid):
    """The band of a film matrix on a cavitation set (a real one: the solver's own)."""
    st = JournalState(x=6e-6, y=-4e-6, dx=1e-2, dy=-2e-2)
    prob, _ = journal_problem(bearing, grid, st, OMEGA, MU, "hmax")
    sol = reynolds.solve(prob)
    fixed = prob.held | sol.cavitated
    pos, count, band = _kernels._number_free(~fixed, _kernels._ring_order(fixed.all(axis=1)))
    return _kernels._assemble(prob.gt, prob.ga, pos, count, band), band


def _dense(a, band):
    n = a.shape[0]
    A = np.zeros((n, n))
    for k in range(band + 1):
        idx = np.arange(n - k)
        A[idx, idx + k] = a[: n - k, k]
        A[idx + k, idx] = a[: n - k, k]
    return A


def _assert_factor(u, a, band):
    """U (its band in ``u``) factors the band matrix ``a``: U^T U = A to 1e-12."""
    U = np.zeros((a.shape[0],) * 2)
    for k in range(band + 1):
        idx = np.arange(a.shape[0] - k)
        U[idx, idx + k] = u[: a.shape[0] - k, k]
    A = _dense(a, band)
    assert np.abs(U.T @ U - A).max() <= 1e-12 * np.abs(A).max()


@pytest.mark.parametrize("grid", [Grid(36, 12), Grid(72, 24)])
def test_lapack_band_cholesky_equals_the_compiled_loop_and_factors_the_matrix(main_bearing,
                                                                               grid):
    a, band = _film_matrix(main_bearing, grid)
    lap, loop = a.copy(), a.copy()
    assert _band.lapack_cholesky(lap, band) and _band.cholesky_band_loop(loop, band)
    assert _band.cholesky_band(a.copy(), band)
    np.testing.assert_allclose(lap, loop, rtol=0, atol=1e-12 * np.abs(loop).max())
    _assert_factor(lap, a, band)


@pytest.mark.parametrize("grid", [Grid(36, 12), Grid(72, 24), Grid(72, 97)])
def test_compiled_band_cholesky_factors_the_film_matrix_on_any_band(main_bearing, grid):
    """The loop's two-row passes give U^T U = A on odd bands (11, 23: a row left over per
    pass) and even ones (96), through the short rows at the end of the band."""
    a, band = _film_matrix(main_bearing, grid)
    u = a.copy()
    assert _band.cholesky_band_loop(u, band)
    _assert_factor(u, a, band)


def test_band_cholesky_reports_a_matrix_that_is_not_positive_definite():
    a = np.zeros((6, 2))
    a[:, 0], a[:, 1] = 1.0, -2.0  # tridiagonal (−2, 1, −2): indefinite
    assert not _band.cholesky_band(a.copy(), 1)
    assert not _band.lapack_cholesky(a.copy(), 1)
    assert not _band.cholesky_band_loop(a.copy(), 1)


@pytest.mark.parametrize("nrhs", [1, 2, 3, 4, 5, 6, 7, 9, 12, 23])
def test_band_solves_equal_a_dense_solve_for_any_number_of_right_hand_sides(main_bearing, nrhs):
    a, band = _film_matrix(main_bearing, Grid(36, 12))
    A = _dense(a, band)
    _band.cholesky_band(a, band)
    rng = np.random.default_rng(nrhs)
    b = rng.standard_normal((a.shape[0], nrhs))
    ref = np.linalg.solve(A, b)
    cols = b.copy()
    _band.solve_band_columns(a, band, cols)
    rows = np.ascontiguousarray(b.T)
    _band.solve_band(a, band, rows)
    for got in (cols, rows.T):
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-10 * np.abs(ref).max())


def test_projected_sweeps_converge_to_the_complementarity_solution(main_bearing):
    """Enough red-black projected SOR sweeps reach the active-set solver's pressure."""
    grid = Grid(36, 12)
    st = JournalState(x=6e-6, y=-4e-6, dx=1e-2, dy=-2e-2)
    prob, _ = journal_problem(main_bearing, grid, st, OMEGA, MU, "hmax")
    exact = reynolds.solve(prob).p
    p = np.zeros_like(exact)
    p[:, 0], p[:, -1] = prob.p_lo, prob.p_hi
    _kernels.projected_sweeps(prob.gt, prob.ga, prob.f[0], prob.held, 1.8, 3000, p)
    assert p.min() >= 0.0 and np.all(p[:, 1:-1][prob.held] == 0.0)
    np.testing.assert_allclose(p, exact, rtol=0, atol=1e-8 * exact.max())


def test_wide_band_loop_with_lapack_solves_the_same_film_as_the_compiled_loop(main_bearing):
    st = JournalState(x=6e-6, y=-4e-6, dx=1e-2, dy=-2e-2)
    prob, _ = journal_problem(main_bearing, Grid(72, 24), st, OMEGA, MU, "none")
    args = (prob.gt, prob.ga, prob.f, prob.p_lo, prob.p_hi, prob.held)
    cav0 = prob.f[0, :, 1:-1] > 0.0
    c1, c2 = cav0.copy(), cav0.copy()
    r1 = _kernels.active_set(*args, c1, True, 60)
    r2 = _kernels.active_set_wide(*args, c2, True, 60)
    assert r1[2] == r2[2] == _kernels.OK and r1[1] == r2[1] > 2
    np.testing.assert_array_equal(c1, c2)
    np.testing.assert_allclose(r2[0], r1[0], rtol=0, atol=1e-11 * np.abs(r1[0]).max())


@pytest.mark.parametrize("cavitation", ["reynolds", "jfo"])
def test_compiled_load_sums_equal_their_numpy_twin(main_bearing, cavitation):
    from crankfilm.film.bearing import solve_bearing
    from crankfilm.film.journal import zeta_nodes
    from crankfilm.film.loads import _load_sums, _weights, load_sums_reference

    grid = Grid(48, 16)
    st = JournalState(x=4e-6, y=-3e-6, alpha=2e-4, beta=-1.5e-4, dx=2e-3, dy=-1e-3)
    bf = solve_bearing(main_bearing, grid, st, OMEGA, MU, "finite", cavitation, "hmax")
    sol, h = bf.solution, bf.h
    _, wz = _weights(grid, main_bearing)
    fill = getattr(sol, "theta", np.ones_like(h))
    res, torque, leak = _load_sums(sol.p, sol.dp, h, fill, np.cos(grid.theta),
                                   np.sin(grid.theta), wz, zeta_nodes(main_bearing, grid),
                                   main_bearing.radius, grid.dtheta,
                                   main_bearing.length / grid.n_axial,
                                   MU * OMEGA * main_bearing.radius, MU, True)
    ref = load_sums_reference(sol, h, main_bearing, grid, OMEGA, MU)
    np.testing.assert_allclose(res, ref[0], rtol=0, atol=1e-12 * np.abs(ref[0]).max())
    assert torque == pytest.approx(ref[1], rel=1e-12)
    assert leak == pytest.approx(ref[2], rel=1e-12)
    np.testing.assert_allclose(bf.loads.force, ref[0][0, :2], rtol=1e-12)


def test_compiled_pressure_resultants_equal_their_numpy_twin(main_bearing):
    from crankfilm.film.loads import pressure_resultants, pressure_resultants_reference

    grid = Grid(48, 16)
    p = np.random.default_rng(3).standard_normal((2, 3, 48, 17)) * 1e6
    got = pressure_resultants(p, main_bearing, grid)
    ref = pressure_resultants_reference(p, main_bearing, grid)
    assert got.shape == ref.shape == (2, 3, 4)
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * np.abs(ref).max())
