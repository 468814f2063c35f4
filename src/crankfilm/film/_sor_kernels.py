"""Successive over-relaxation kernels of the Reynolds problem (numba).

The discrete problem and its node and face conventions are those of
:mod:`crankfilm.film._kernels`: projected SOR as the reference solver (the paper's
method, for cross-checks) and red-black projected sweeps as the smoother of the
multilevel start (:mod:`crankfilm.film.multilevel`).
"""

from __future__ import annotations

import numpy as np

from crankfilm.film._jit import njit

# Status codes of every film kernel (re-exported by crankfilm.film._kernels).
OK = 0
NOT_CONVERGED = 1


@njit(cache=True, fastmath=True)
def projected_sweeps(gt, ga, f0, held, omega, sweeps, p):
    """Red-black projected SOR sweeps on ``p`` (edges set, ``(n_t, n_a + 1)``), in place.

    A smoother, not a solver (no convergence test): the nodes of one colour
    (``(i + j)`` even, then odd) do not depend on each other, so each half-sweep runs
    without a chain of divisions; held nodes stay at 0. Field 0 of the problem.
    """
    n_t, n_nodes = p.shape
    n_a = n_nodes - 1
    dinv = np.empty((n_t, n_nodes))
    keep = np.zeros((n_t, n_nodes))
    for i in range(n_t):
        im = (i - 1) % n_t
        for j in range(1, n_a):
            dinv[i, j] = 1.0 / (gt[i, j] + gt[im, j] + ga[i, j] + ga[i, j - 1])
            keep[i, j] = 0.0 if held[i, j - 1] else 1.0
    for _ in range(sweeps):
        for colour in range(2):
            for i in range(n_t):
                im = (i - 1) % n_t
                ip = (i + 1) % n_t
                for j in range(1 + (i + 1 + colour) % 2, n_a, 2):
                    s = (gt[i, j] * p[ip, j] + gt[im, j] * p[im, j] + ga[i, j] * p[i, j + 1]
                         + ga[i, j - 1] * p[i, j - 1] - f0[i, j])
                    new = p[i, j] + omega * (s * dinv[i, j] - p[i, j])
                    p[i, j] = max(new, 0.0) * keep[i, j]


@njit(cache=True)
def sor_film(gt, ga, f0, p_lo, p_hi, held, complementarity, omega, tol, max_sweeps, p):
    """Projected successive over-relaxation on the same discrete problem (field 0 only).

    ``p`` (``(n_t, n_a + 1)``, edges set) is the start and is overwritten. Convergence:
    the largest change in a sweep below ``tol`` times the largest pressure.

    Returns
    -------
    sweeps : int
    status : int
    """
    n_t, n_nodes = p.shape
    n_a = n_nodes - 1
    for i in range(n_t):
        p[i, 0] = p_lo[i]
        p[i, n_a] = p_hi[i]
    for sweep in range(1, max_sweeps + 1):
        dmax = 0.0
        pmax = 0.0
        for i in range(n_t):
            im = (i - 1) % n_t
            ip = (i + 1) % n_t
            for j in range(1, n_a):
                if held[i, j - 1]:
                    p[i, j] = 0.0
                    continue
                d = gt[i, j] + gt[im, j] + ga[i, j] + ga[i, j - 1]
                s = (
                    gt[i, j] * p[ip, j]
                    + gt[im, j] * p[im, j]
                    + ga[i, j] * p[i, j + 1]
                    + ga[i, j - 1] * p[i, j - 1]
                    - f0[i, j]
                )
                new = p[i, j] + omega * (s / d - p[i, j])
                if complementarity and new < 0.0:
                    new = 0.0
                ch = abs(new - p[i, j])
                if ch > dmax:
                    dmax = ch
                p[i, j] = new
                if abs(new) > pmax:
                    pmax = abs(new)
        if dmax <= tol * max(pmax, 1e-300):
            return sweep, OK
    return max_sweeps, NOT_CONVERGED
