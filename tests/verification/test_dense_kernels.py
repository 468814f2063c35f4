"""The compiled dense solve (LAPACK dgesv by name) against ``np.linalg.solve``."""

from __future__ import annotations

import numpy as np
import pytest
from numba import njit

from crankfilm.film._dense_kernels import dense_solve


@njit
def _numba_solve(a, b):
    return np.linalg.solve(a, b)


@pytest.mark.parametrize("m, nrhs", [(1, 1), (2, 3), (5, 1), (13, 4), (24, 2)])
def test_dense_solve_is_numbas_np_linalg_solve_to_the_bit(m, nrhs):
    rng = np.random.default_rng(m * 31 + nrhs)
    a = rng.standard_normal((m, m)) + m * np.eye(m) * rng.uniform(0.0, 1.0)
    b = rng.standard_normal((m, nrhs))
    a0, b0 = a.copy(), b.copy()
    x = dense_solve(a, b)
    assert np.array_equal(x, _numba_solve(a, b))
    np.testing.assert_allclose(x, np.linalg.solve(a, b), rtol=1e-12, atol=1e-12)
    assert np.array_equal(a, a0) and np.array_equal(b, b0)  # inputs left alone


def test_dense_solve_of_an_empty_system_is_empty():
    assert dense_solve(np.zeros((0, 0)), np.zeros((0, 3))).shape == (0, 3)


@pytest.mark.parametrize("a, message", [
    (np.array([[1.0, 2.0], [2.0, 4.0]]), "singular"),
    (np.array([[1.0, np.nan], [0.0, 1.0]]), "infs or NaNs"),
])
def test_dense_solve_raises_as_np_linalg_solve_does(a, message):
    with pytest.raises(np.linalg.LinAlgError, match=message):
        dense_solve(a, np.ones((2, 1)))
