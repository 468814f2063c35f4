"""Compiled kernel of the JFO solver (numba): the film content marched through a cavity.

On a cavitated node the JFO balance (:mod:`crankfilm.film.jfo`) is
``d_i θ_i - u_i θ_{i-1} = r_i`` (``d = c + s`` its outflow and squeeze, ``u = c_{i-1}`` the
Couette inflow from the node upstream, which enters only if that node is cavitated too),
so along every axial row the content follows from the upstream one: a lower-bidiagonal
solve in the direction of the Couette flow. A row cavitated all the way round closes on
itself (a cyclic bidiagonal system, solved exactly).

:func:`balance_residual` is the mass balance of every interior node, which each solve
and each position derivative evaluates, and :func:`known_flow` the pressure flow from the
nodes of known pressure (numpy twins :func:`crankfilm.film.jfo.residual_reference` and
:func:`crankfilm.film.jfo.known_flow_reference`).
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


#: Codes of :attr:`crankfilm.film.jfo.JFOTerms.direction` for :func:`balance_residual`.
DIRECTIONS = {"theta": 0, "+axial": 1, "-axial": 2}


@njit(cache=True)
def _content(couette, squeeze, constant, theta, direction, theta_edge, i, j):
    """c θ - (c θ) upstream + s θ + s0 at the interior node (i, j), θ's inflow edge at
    ``theta_edge[i]``; the numpy twin's operations in its order."""
    n = theta.shape[1]
    th = theta[i, j]
    if direction == 0:
        iu, ju = i - 1, j  # periodic: i - 1 = -1 is the last row
    elif direction == 1:
        iu, ju = i, j - 1
    else:
        iu, ju = i, j + 1
    th_u = theta[iu, ju]
    if (direction == 1 and ju == 0) or (direction == 2 and ju == n - 1):
        th_u = theta_edge[i]
    return couette[i, j] * th - couette[iu, ju] * th_u + squeeze[i, j] * th + constant[i, j]


@njit(cache=True)
def balance_residual(gt, ga, p, theta, couette, squeeze, constant, direction, theta_edge):
    """Mass-balance residual of every interior node, (n_t, n_a - 1) in problem units:
    ``sum g (p_nb - p) - (c θ - c_up θ_up + s θ + s0)`` (``direction``: a code of
    :data:`DIRECTIONS`; ``theta_edge`` (n_t,) the content entering an axial flow's edge,
    row by row)."""
    n_t, n = p.shape
    out = np.empty((n_t, n - 2))
    for i in range(n_t):
        ip = i + 1 if i + 1 < n_t else 0
        for j in range(1, n - 1):
            pc = p[i, j]
            flux = gt[i, j] * (p[ip, j] - pc) + gt[i - 1, j] * (p[i - 1, j] - pc)
            flux += ga[i, j] * (p[i, j + 1] - pc) + ga[i, j - 1] * (p[i, j - 1] - pc)
            out[i, j - 1] = flux - _content(couette, squeeze, constant, theta, direction,
                                            theta_edge, i, j)
    return out


@njit(cache=True)
def known_flow(gt, ga, pk, p_lo, p_hi):
    """Pressure flow into every interior node (n_t, n_a - 1) from the nodes of known
    pressure: ``pk`` the held nodes' pressures (0 elsewhere), ``p_lo``, ``p_hi`` the edges'."""
    n_t, n_j = pk.shape
    out = np.empty((n_t, n_j))
    for i in range(n_t):
        ip = i + 1 if i + 1 < n_t else 0
        for m in range(n_j):
            j = m + 1
            v = gt[i, j] * pk[ip, m] + gt[i - 1, j] * pk[i - 1, m]
            if m < n_j - 1:
                v += ga[i, j] * pk[i, m + 1]
            if m > 0:
                v += ga[i, m] * pk[i, m - 1]
            if m == 0:
                v += ga[i, 0] * p_lo[i]
            if m == n_j - 1:
                v += ga[i, n_j] * p_hi[i]
            out[i, m] = v
    return out
