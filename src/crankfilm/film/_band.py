"""Banded symmetric positive definite linear algebra of the film solvers (numba).

Storage: ``a[r, k] = U[r, r + k]`` (``0 <= k <= band``) for the upper band of the
matrix, and after factorisation of ``U`` with ``A = U^T U``. Read as a Fortran array of
shape ``(band + 1, n)`` the same memory is LAPACK's lower band storage
(``ab[k, j] = A[j + k, j]``), so the factorisation can also be LAPACK's ``dpbtrf``, called
without a copy from Python. The compiled loop is faster on the films' bands (it updates
contiguous row slices, which vectorise); LAPACK's blocked factorisation catches up only
on bands past about a hundred (``python benchmarks/bench_band.py``).

The solves stay compiled: one right-hand side as one forward and one backward sweep;
two or four swept together (each factor entry read once for all of them); many as
columns of one array (the inner loop over them).
"""

from __future__ import annotations

import numpy as np

from crankfilm.film._jit import njit

#: Above this many right-hand sides the column layout beats groups of four.
MANY_RHS = 12
#: From this half-bandwidth up the factorisation goes to LAPACK (measured crossover).
LAPACK_BAND = 112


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
    compiled loop (:func:`cholesky_band_loop`), which is faster there. (Compiled code
    calls the loop.)
    """
    if band >= LAPACK_BAND:
        return lapack_cholesky(a, band)
    return bool(cholesky_band_loop(a, band))


@njit(cache=True, fastmath=True)
def cholesky_band_loop(a, band):
    """The factorisation as a compiled loop: right-looking, two trailing rows per pass.

    Each row's update of the rows below it runs on contiguous slices (row views), which
    the compiler vectorises, and the two target rows of a pass share one read of the
    pivot row: about twice the speed of an element-indexed loop, and ahead of LAPACK's
    ``dpbtrf`` below a band of ``LAPACK_BAND`` (``benchmarks/bench_band.py``).
    """
    n = a.shape[0]
    for r in range(n):
        row = a[r]
        s = row[0]
        if s <= 0.0:
            return False
        d = np.sqrt(s)
        row[0] = d
        inv = 1.0 / d
        mmax = min(band, n - 1 - r)
        for m in range(1, mmax + 1):
            row[m] *= inv
        # Row r + p loses u_p u_q at its entry q - p, for q = p .. mmax.
        p = 1
        while p + 1 <= mmax:
            u0 = row[p]
            u1 = row[p + 1]
            t0 = a[r + p]
            t1 = a[r + p + 1]
            t0[0] -= u0 * u0
            src = row[p + 1:mmax + 1]
            for j in range(mmax - p):
                sj = src[j]
                t0[j + 1] -= u0 * sj
                t1[j] -= u1 * sj
            p += 2
        if p <= mmax:
            a[r + p, 0] -= row[p] * row[p]
    return True


@njit(cache=True, fastmath=True)
def _sweep_one(a, band, xc):
    n = a.shape[0]
    for r in range(n):
        ar = a[r]
        v = xc[r] / ar[0]
        xc[r] = v
        km = min(band, n - 1 - r)
        seg = xc[r + 1:r + 1 + km]  # slices: the compiler vectorises the inner loops
        co = ar[1:km + 1]
        for k in range(km):
            seg[k] -= co[k] * v
    for r in range(n - 1, -1, -1):
        ar = a[r]
        km = min(band, n - 1 - r)
        seg = xc[r + 1:r + 1 + km]
        co = ar[1:km + 1]
        s = 0.0
        for k in range(km):
            s += co[k] * seg[k]
        xc[r] = (xc[r] - s) / ar[0]


@njit(cache=True, fastmath=True)
def _sweep_two(a, band, x0, x1):
    n = a.shape[0]
    for r in range(n):
        ar = a[r]
        inv = 1.0 / ar[0]
        v0 = x0[r] * inv
        v1 = x1[r] * inv
        x0[r] = v0
        x1[r] = v1
        km = min(band, n - 1 - r)
        co = ar[1:km + 1]
        s0 = x0[r + 1:r + 1 + km]
        s1 = x1[r + 1:r + 1 + km]
        for k in range(km):
            f = co[k]
            s0[k] -= f * v0
            s1[k] -= f * v1
    for r in range(n - 1, -1, -1):
        ar = a[r]
        km = min(band, n - 1 - r)
        co = ar[1:km + 1]
        s0 = x0[r + 1:r + 1 + km]
        s1 = x1[r + 1:r + 1 + km]
        t0 = 0.0
        t1 = 0.0
        for k in range(km):
            f = co[k]
            t0 += f * s0[k]
            t1 += f * s1[k]
        inv = 1.0 / ar[0]
        x0[r] = (x0[r] - t0) * inv
        x1[r] = (x1[r] - t1) * inv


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
        km = min(band, n - 1 - r)
        co = ar[1:km + 1]
        s0 = x0[r + 1:r + 1 + km]
        s1 = x1[r + 1:r + 1 + km]
        s2 = x2[r + 1:r + 1 + km]
        s3 = x3[r + 1:r + 1 + km]
        for k in range(km):
            f = co[k]
            s0[k] -= f * v0
            s1[k] -= f * v1
            s2[k] -= f * v2
            s3[k] -= f * v3
    for r in range(n - 1, -1, -1):
        ar = a[r]
        km = min(band, n - 1 - r)
        co = ar[1:km + 1]
        s0 = x0[r + 1:r + 1 + km]
        s1 = x1[r + 1:r + 1 + km]
        s2 = x2[r + 1:r + 1 + km]
        s3 = x3[r + 1:r + 1 + km]
        t0 = 0.0
        t1 = 0.0
        t2 = 0.0
        t3 = 0.0
        for k in range(km):
            f = co[k]
            t0 += f * s0[k]
            t1 += f * s1[k]
            t2 += f * s2[k]
            t3 += f * s3[k]
        inv = 1.0 / ar[0]
        x0[r] = (x0[r] - t0) * inv
        x1[r] = (x1[r] - t1) * inv
        x2[r] = (x2[r] - t2) * inv
        x3[r] = (x3[r] - t3) * inv


@njit(cache=True)
def solve_band(a, band, x):
    """Solve ``U^T U y = x`` in place for each row of ``x`` (shape (nrhs, n))."""
    m = x.shape[0]
    c = 0
    while c + 4 <= m:
        _sweep_four(a, band, x[c], x[c + 1], x[c + 2], x[c + 3])
        c += 4
    if c + 2 <= m:
        _sweep_two(a, band, x[c], x[c + 1])
        c += 2
    if c < m:
        _sweep_one(a, band, x[c])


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
