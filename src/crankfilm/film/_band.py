"""Banded symmetric positive definite linear algebra of the film solvers (numba).

Storage: ``a[r, k] = U[r, r + k]`` (``0 <= k <= band``) for the upper band of the
matrix, and after factorisation of ``U`` with ``A = U^T U``. Read as a Fortran array of
shape ``(band + 1, n)`` the same memory is LAPACK's lower band storage
(``ab[k, j] = A[j + k, j]``), so the factorisation is LAPACK's ``dpbtrf`` (blocked, BLAS 3
on wide bands: about half the time of a plain loop at a band of 47), called without a
copy; from Python only (the solver's loop for wide bands runs there).

The solves stay compiled: one right-hand side as one forward and one backward sweep;
a few as groups of four swept together (each factor entry read once for four); many
as columns of one array (the inner loop over them).
"""

from __future__ import annotations

import numpy as np

from crankfilm.film._jit import njit

#: Above this many right-hand sides the column layout beats groups of four.
MANY_RHS = 12
#: From this half-bandwidth up the factorisation goes to LAPACK.
LAPACK_BAND = 16


def lapack_cholesky(a: np.ndarray, band: int) -> bool:
    """``A = U^T U`` in place by LAPACK ``dpbtrf``; False if A is not positive definite.

    Parameters
    ----------
    a : ndarray, shape (n, band + 1), C order
        Upper band of A (see the module docstring), overwritten by U.
    band : int
        Half-bandwidth.
    """
    from scipy.linalg import lapack

    if a.shape[0] == 0:
        return True
    ab = a.T  # Fortran-ordered view: LAPACK's lower band storage
    c, info = lapack.dpbtrf(ab, lower=1, overwrite_ab=1)
    if not np.shares_memory(c, a):  # scipy made a copy after all: bring it back
        a[:] = c.T
    return info == 0


def cholesky_band(a: np.ndarray, band: int) -> bool:
    """In-place banded Cholesky ``A = U^T U`` from Python; False if A is not positive definite.

    LAPACK (:func:`lapack_cholesky`) from a band of ``LAPACK_BAND`` up, below it the
    compiled loop (:func:`cholesky_band_loop`), which is as fast there and has no call
    overhead. (Compiled code calls the loop: LAPACK from numba would be an ``objmode``
    block, which numba's cache does not keep reliably.)
    """
    if band >= LAPACK_BAND:
        return lapack_cholesky(a, band)
    return bool(cholesky_band_loop(a, band))


@njit(cache=True, fastmath=True)
def cholesky_band_loop(a, band):
    """The same factorisation as a plain compiled loop (the tests' check of the LAPACK path)."""
    n = a.shape[0]
    for r in range(n):
        s = a[r, 0]
        if s <= 0.0:
            return False
        d = np.sqrt(s)
        a[r, 0] = d
        inv = 1.0 / d
        mmax = min(band, n - 1 - r)
        for m in range(1, mmax + 1):
            a[r, m] *= inv
        for p in range(1, mmax + 1):
            u = a[r, p]
            if u != 0.0:
                for q in range(p, mmax + 1):
                    a[r + p, q - p] -= u * a[r, q]
    return True


@njit(cache=True, fastmath=True)
def _sweep_one(a, band, xc):
    n = a.shape[0]
    for r in range(n):
        ar = a[r]
        v = xc[r] / ar[0]
        xc[r] = v
        for k in range(1, min(band, n - 1 - r) + 1):
            xc[r + k] -= ar[k] * v
    for r in range(n - 1, -1, -1):
        ar = a[r]
        s = xc[r]
        for k in range(1, min(band, n - 1 - r) + 1):
            s -= ar[k] * xc[r + k]
        xc[r] = s / ar[0]


@njit(cache=True, fastmath=True)
def _sweep_four(a, band, x0, x1, x2, x3):
    n = a.shape[0]
    for r in range(n):
        ar = a[r]
        inv = 1.0 / ar[0]
        v0 = x0[r] * inv
        v1 = x1[r] * inv
        v2 = x2[r] * inv
        v3 = x3[r] * inv
        x0[r] = v0
        x1[r] = v1
        x2[r] = v2
        x3[r] = v3
        for k in range(1, min(band, n - 1 - r) + 1):
            f = ar[k]
            x0[r + k] -= f * v0
            x1[r + k] -= f * v1
            x2[r + k] -= f * v2
            x3[r + k] -= f * v3
    for r in range(n - 1, -1, -1):
        ar = a[r]
        s0 = x0[r]
        s1 = x1[r]
        s2 = x2[r]
        s3 = x3[r]
        for k in range(1, min(band, n - 1 - r) + 1):
            f = ar[k]
            s0 -= f * x0[r + k]
            s1 -= f * x1[r + k]
            s2 -= f * x2[r + k]
            s3 -= f * x3[r + k]
        inv = 1.0 / ar[0]
        x0[r] = s0 * inv
        x1[r] = s1 * inv
        x2[r] = s2 * inv
        x3[r] = s3 * inv


@njit(cache=True)
def solve_band(a, band, x):
    """Solve ``U^T U y = x`` in place for each row of ``x`` (shape (nrhs, n))."""
    m = x.shape[0]
    c = 0
    while c + 4 <= m:
        _sweep_four(a, band, x[c], x[c + 1], x[c + 2], x[c + 3])
        c += 4
    while c < m:
        _sweep_one(a, band, x[c])
        c += 1


@njit(cache=True, fastmath=True)
def _solve_columns(a, band, x):
    n = a.shape[0]
    m = x.shape[1]
    for r in range(n):
        d = a[r, 0]
        for c in range(m):
            x[r, c] /= d
        for k in range(1, min(band, n - 1 - r) + 1):
            f = a[r, k]
            if f != 0.0:
                for c in range(m):
                    x[r + k, c] -= f * x[r, c]
    for r in range(n - 1, -1, -1):
        for k in range(1, min(band, n - 1 - r) + 1):
            f = a[r, k]
            if f != 0.0:
                for c in range(m):
                    x[r, c] -= f * x[r + k, c]
        d = a[r, 0]
        for c in range(m):
            x[r, c] /= d


@njit(cache=True)
def solve_band_columns(a, band, x):
    """:func:`solve_band` for right-hand sides stored as columns, ``x`` (n, nrhs), in place.

    Many right-hand sides are swept together along the rows of ``x`` (the inner loop runs
    over them, contiguous); a few are transposed and swept in groups of four.
    """
    if x.shape[1] >= MANY_RHS:
        _solve_columns(a, band, x)
        return
    n, m = x.shape
    xt = np.empty((m, n))  # copies by loops: a slice assignment compiles numba's shape check
    for r in range(n):
        for c in range(m):
            xt[c, r] = x[r, c]
    solve_band(a, band, xt)
    for r in range(n):
        for c in range(m):
            x[r, c] = xt[c, r]
