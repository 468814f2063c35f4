"""Compiled kernel of the film's parameter derivative (numba), beside
:mod:`crankfilm.film._kernels`.

On a fixed cavitation set the discrete film equation at a free node is
``sum_faces g (p_nb - p) = f``. Differentiating with respect to a parameter q (a
journal or skirt position coordinate) gives, on the same free nodes,

    sum_faces g (dp_nb - dp) = df/dq - sum_faces (dg/dq) (p_nb - p),

with dp = 0 on the fixed nodes and the edges: the same matrix, one more right-hand side
per parameter. The pure-numpy twin is
:func:`crankfilm.film._deriv_twin.position_derivative_reference`.
"""

from __future__ import annotations

import numpy as np

from crankfilm.film._jit import njit
from crankfilm.film._kernels import (
    NOT_CONVERGED,
    OK,
    _assemble,
    _cholesky_band,
    _number_free,
    _ring_order,
    _solve_band,
)


@njit(cache=True)
def flux_change_rhs(dgt, dga, p, df):
    """``sum_faces dg_k (p_nb - p) - df_k`` at every interior node, (n_q, n_t, n_a - 1):
    edges included; row by row (the ring neighbours found once per row, the inner loop
    over contiguous slices)."""
    n_q = df.shape[0]
    n_t, n_nodes = p.shape
    n_j = n_nodes - 2
    b = np.empty((n_q, n_t, n_j))
    for k in range(n_q):
        for i in range(n_t):
            im = (i - 1) % n_t
            ip = (i + 1) % n_t
            g0, g1, a0 = dgt[k, i], dgt[k, im], dga[k, i]
            p0, pp, pm, d0, out = p[i], p[ip], p[im], df[k, i], b[k, i]
            for jj in range(n_j):
                j = jj + 1
                out[jj] = (g0[j] * (pp[j] - p0[j]) + g1[j] * (pm[j] - p0[j])
                           + a0[j] * (p0[j + 1] - p0[j]) + a0[j - 1] * (p0[j - 1] - p0[j])
                           ) - d0[j]
    return b


@njit(cache=True)
def derivative_fields(gt, ga, f0, p_lo, p_hi, fixed, p, dgt, dga, df, relinearise):
    """Pressure derivatives on a fixed set: one factorisation, one solve per parameter.

    Parameters
    ----------
    gt, ga, f0, p_lo, p_hi
        The film problem (field 0 only), as in :func:`crankfilm.film._kernels.solve_film`.
    fixed : ndarray of bool, shape (n_t, n_a - 1)
        Interior nodes held at zero (held and cavitated).
    p : ndarray, shape (n_t, n_a + 1)
        The solution on that set (edges included); overwritten by the linear solution
        when ``relinearise`` is set.
    dgt, dga, df : ndarray
        Derivatives of the conductances and of field 0's source per parameter, shapes
        ``(n_q,) + gt.shape``, ``(n_q,) + ga.shape``, ``(n_q,) + f0.shape``.
    relinearise : bool
        Solve field 0 again on the set first (Gümbel: the stored pressure is clipped,
        while the derivative needs the linear solution it was clipped from).

    Returns
    -------
    dp : ndarray, shape (n_q, n_t, n_a + 1)
    status : int
    """
    n_q = df.shape[0]
    n_t, n_nodes = p.shape
    n_a = n_nodes - 1
    n_j = n_a - 1
    blocked_col = np.empty(n_t, dtype=np.bool_)
    for i in range(n_t):
        allb = True
        for jj in range(n_j):
            if not fixed[i, jj]:
                allb = False
                break
        blocked_col[i] = allb
    pos, count, band = _number_free(~fixed, _ring_order(blocked_col))
    a = _assemble(gt, ga, pos, count, band)
    if not _cholesky_band(a, band):
        return np.zeros((n_q, n_t, n_nodes)), NOT_CONVERGED
    if relinearise:
        x0 = np.zeros((1, count))
        for i in range(n_t):
            for jj in range(n_j):
                q = pos[i, jj]
                if q >= 0:
                    x0[0, q] = -f0[i, jj + 1]
                    if jj == 0:
                        x0[0, q] += ga[i, 0] * p_lo[i]
                    if jj == n_j - 1:
                        x0[0, q] += ga[i, n_a - 1] * p_hi[i]
        _solve_band(a, band, x0)
        for i in range(n_t):
            p[i, 0] = p_lo[i]
            p[i, n_a] = p_hi[i]
            for jj in range(n_j):
                q = pos[i, jj]
                p[i, jj + 1] = x0[0, q] if q >= 0 else 0.0
    return derivative_from_factor(a, pos, band, dgt, dga, df, p), OK


@njit(cache=True)
def derivative_from_factor(a, pos, band, dgt, dga, df, p):
    """Derivative fields with a factorisation already made on the set (``pos``, ``band``).

    ``p`` is the linear solution on that set (edges included). Returns ``dp`` of shape
    ``(n_q, n_t, n_a + 1)``, zero on the fixed nodes and the edges.
    """
    n_q = df.shape[0]
    n_t, n_nodes = p.shape
    n_j = n_nodes - 2
    count = a.shape[0]
    rhs = flux_change_rhs(dgt, dga, p, df)
    b = np.zeros((n_q, count))
    for k in range(n_q):
        for i in range(n_t):
            for jj in range(n_j):
                q = pos[i, jj]
                if q >= 0:
                    b[k, q] = rhs[k, i, jj]
    _solve_band(a, band, b)
    dp = np.zeros((n_q, n_t, n_nodes))
    for k in range(n_q):
        for i in range(n_t):
            for jj in range(n_j):
                q = pos[i, jj]
                if q >= 0:
                    dp[k, i, jj + 1] = b[k, q]
    return dp
