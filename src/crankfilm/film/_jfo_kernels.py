"""Compiled kernel of the JFO solver (numba): the film content marched through a cavity.

On a cavitated node the JFO balance (:mod:`crankfilm.film.jfo`) is
``d_i θ_i - u_i θ_{i-1} = r_i`` (``d = c + s`` its outflow and squeeze, ``u = c_{i-1}`` the
Couette inflow from the node upstream, which enters only if that node is cavitated too),
so along every axial row the content follows from the upstream one: a lower-bidiagonal
solve in the direction of the Couette flow. A row cavitated all the way round closes on
itself (a cyclic bidiagonal system, solved exactly).
"""

from __future__ import annotations

import numpy as np

from crankfilm.film._band import MANY_RHS, solve_band, solve_band_columns
from crankfilm.film._jit import njit


@njit(cache=True)
def _advance(cav, d, u, r, out, k, i, j, prev):
    """One node of the march: θ from the upstream content ``prev`` (0 off the cavity)."""
    if not cav[i, j]:
        return 0.0
    prev = (r[k, i, j] + u[i, j] * prev) / d[i, j]
    out[k, i, j] = prev
    return prev


@njit(cache=True)
def march(cav, d, u, r, direction=0):
    """θ on the cavitated nodes for each right-hand side.

    ``direction``: 0 the Couette flow runs round (``i`` increasing, periodic: a journal),
    1 along ``j`` increasing, 2 along ``j`` decreasing (a sliding skirt; the content
    entering through the edge is in ``r``).

    Parameters
    ----------
    cav : ndarray of bool, shape (n_t, n_j)
        Cavitated interior nodes.
    d, u : ndarray, shape (n_t, n_j)
        Diagonal ``c + s`` and upstream coefficient ``c_{i-1}`` of each node.
    r : ndarray, shape (m, n_t, n_j)
        Right-hand sides (zero off the cavitated nodes is not required; ignored there).

    Returns
    -------
    ndarray, shape (m, n_t, n_j)
        θ on the cavitated nodes, 0 elsewhere.
    """
    m, n_t, n_j = r.shape
    out = np.zeros((m, n_t, n_j))
    if direction != 0:
        for i in range(n_t):
            for k in range(m):
                prev = 0.0
                for step in range(n_j):
                    j = step if direction == 1 else n_j - 1 - step
                    prev = _advance(cav, d, u, r, out, k, i, j, prev)
        return out
    for j in range(n_j):
        start = -1
        for i in range(n_t):
            if not cav[i, j]:
                start = i
                break
        if start < 0:
            # The whole row is cavitated: θ_0 = α θ_0 + β after one turn.
            for k in range(m):
                alpha = 1.0
                beta = 0.0
                for i in range(n_t):
                    beta = (r[k, i, j] + u[i, j] * beta) / d[i, j]
                    alpha *= u[i, j] / d[i, j]
                # θ at node n_t - 1 is β + α θ_{-1}; θ_{-1} is that same node
                last = beta / (1.0 - alpha)
                prev = last
                for i in range(n_t):
                    prev = (r[k, i, j] + u[i, j] * prev) / d[i, j]
                    out[k, i, j] = prev
            continue
        for k in range(m):
            prev = 0.0
            for step in range(1, n_t + 1):
                prev = _advance(cav, d, u, r, out, k, (start + step) % n_t, j, prev)
    return out


@njit(cache=True)
def pressure_inflow(g_e, g_w, g_n, g_s, p):
    """``sum_faces g p_nb`` at every interior node for fields p (m, n_t, n_j) (periodic in i,
    zero beyond the axial ends): the pressure flow the unknown pressures drive into a node."""
    m, n_t, n_j = p.shape
    out = np.zeros((m, n_t, n_j))
    for k in range(m):
        for i in range(n_t):
            ip = (i + 1) % n_t
            im = (i - 1) % n_t
            for j in range(n_j):
                s = g_e[i, j] * p[k, ip, j] + g_w[i, j] * p[k, im, j]
                if j + 1 < n_j:
                    s += g_n[i, j] * p[k, i, j + 1]
                if j > 0:
                    s += g_s[i, j] * p[k, i, j - 1]
                out[k, i, j] = s
    return out


@njit(cache=True)
def banded_apply_inverse(a, band, pos, b):
    """A⁻¹ b on the free nodes (``pos >= 0``) for fields b (m, n_t, n_j), 0 elsewhere.

    Gathers the right-hand sides, solves with the banded factor ``a`` (a few as rows, in
    groups of four; many as columns, :mod:`crankfilm.film._band`) and scatters back.
    """
    m, n_t, n_j = b.shape
    x = np.zeros((m, a.shape[0]))
    for k in range(m):
        for i in range(n_t):
            for j in range(n_j):
                q = pos[i, j]
                if q >= 0:
                    x[k, q] = b[k, i, j]
    if m >= MANY_RHS:
        xt = np.ascontiguousarray(x.T)
        solve_band_columns(a, band, xt)
        x = np.ascontiguousarray(xt.T)
    else:
        solve_band(a, band, x)
    out = np.zeros((m, n_t, n_j))
    for k in range(m):
        for i in range(n_t):
            for j in range(n_j):
                q = pos[i, j]
                if q >= 0:
                    out[k, i, j] = x[k, q]
    return out
