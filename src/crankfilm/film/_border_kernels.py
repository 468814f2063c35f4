"""The active set on one factorisation: later sets by a bordered (low-rank) solve (numba).

The primal-dual active set of :mod:`crankfilm.film._kernels` factorises the film matrix
anew whenever the cavitation set changes, typically by one to five nodes. Here the
first set's factor (free nodes F) serves every later set F' (F less S, plus R): the nodes S
that cavitated are held at zero by multipliers μ, the nodes R that re-filled enter as a
border. With W = [B, E_S] (B: the film matrix's coupling of F to R, E_S: unit columns at
S) and y = (p_R, μ),

    A p_F + W y = b_F,   [Bᵀ; E_Sᵀ] p_F + D y = [b_R; 0],   D = [[C, 0], [0, 0]],

so that with Z = A⁻¹ W (one back-substitution per border node)
``(Wᵀ Z - D) y = Wᵀ A⁻¹ b_F - [b_R; 0]`` and ``p_F = A⁻¹ b_F - Z y``: exact to rounding,
for one back-substitution per border node and a small dense solve instead of a factorisation.
Past ``max_rank`` border nodes the set is factorised afresh. Every right-hand side of
the final set (the unit-velocity fields, the position derivatives) is solved the same
way. The numpy twin is the direct solve on the final set
(:func:`crankfilm.film._reynolds_twin.solve_reference`, and
:func:`crankfilm.film._deriv_twin.position_derivative_reference`).
"""

from __future__ import annotations

import numpy as np

from crankfilm.film._band import solve_band
from crankfilm.film._dense_kernels import dense_solve
from crankfilm.film._deriv_kernels import flux_change_rhs
from crankfilm.film._jit import njit
from crankfilm.film._kernels import (
    NOT_CONVERGED,
    OK,
    _cholesky_band,
    _new_output,
    _set_matrix,
    update_set,
)

#: Border nodes past which the bordered active set factorises the set afresh (each costs
#: a back-substitution; a factorisation of the default grid costs about ten).
MAX_RANK = 8


@njit(cache=True)
def _border_nodes(pos, held, cav):
    """Nodes (i, jj) of the border: R (re-filled: not in the factor, now free), then S
    (cavitated since: in the factor, now fixed). Returns the nodes (m, 2) and how many
    are R nodes."""
    n_t, n_j = cav.shape
    n_r = 0
    n_s = 0
    for i in range(n_t):
        for jj in range(n_j):
            if pos[i, jj] < 0:
                if not (held[i, jj] or cav[i, jj]):
                    n_r += 1
            elif cav[i, jj]:
                n_s += 1
    nodes = np.empty((n_r + n_s, 2), dtype=np.int64)
    kr = 0
    ks = n_r
    for i in range(n_t):
        for jj in range(n_j):
            if pos[i, jj] < 0:
                if not (held[i, jj] or cav[i, jj]):
                    nodes[kr, 0] = i
                    nodes[kr, 1] = jj
                    kr += 1
            elif cav[i, jj]:
                nodes[ks, 0] = i
                nodes[ks, 1] = jj
                ks += 1
    return nodes, n_r


@njit(cache=True)
def _face(gt, ga, i, jj, f):
    """Face ``f`` (0-3: θ+, θ-, axial+, axial-) of the interior node (i, jj): the neighbour
    (i, jj) and the face conductance (jj = -1 or n_j: an edge node, not an unknown).
    Scalars, where small arrays would compile numba's array constructor and sum."""
    n_t = gt.shape[0]
    j = jj + 1
    if f == 0:
        return (i + 1) % n_t, jj, gt[i, j]
    if f == 1:
        im = (i - 1) % n_t
        return im, jj, gt[im, j]
    if f == 2:
        return i, jj + 1, ga[i, j]
    return i, jj - 1, ga[i, j - 1]


@njit(cache=True)
def _border_matrix(gt, ga, pos, count, nodes, n_r):
    """W (m, count), its columns as rows, and D (m, m) of the border ``nodes``."""
    m = nodes.shape[0]
    n_j = pos.shape[1]
    w = np.zeros((m, count))
    d = np.zeros((m, m))
    for k in range(n_r):
        i, jj = nodes[k, 0], nodes[k, 1]
        s = 0.0  # the sum of the four faces, in the order g.sum() added them
        for f in range(4):
            s += _face(gt, ga, i, jj, f)[2]
        d[k, k] = s
        for f in range(4):
            ni, nj, g = _face(gt, ga, i, jj, f)
            if nj < 0 or nj >= n_j:
                continue
            q = pos[ni, nj]
            if q >= 0:
                w[k, q] -= g
            else:
                for r in range(n_r):
                    if nodes[r, 0] == ni and nodes[r, 1] == nj:
                        d[k, r] -= g
    for k in range(n_r, m):
        w[k, pos[nodes[k, 0], nodes[k, 1]]] = 1.0
    return w, d


#: Reassociation lets the compiler vectorise the border's dot products over the free nodes
#: (their sums then differ from a sequential loop's by rounding); NaN and infinity keep
#: their meaning.
_SUMS = {"reassoc", "contract"}


@njit(cache=True, fastmath=_SUMS)
def border_factor(a, band, gt, ga, pos, count, nodes, n_r):
    """The border ``nodes`` (the ``n_r`` R nodes first) against the factor ``a`` on ``pos``:
    the nodes, ``n_r``, W, Z = A⁻¹ W and the capacitance matrix Wᵀ Z - D."""
    w, d = _border_matrix(gt, ga, pos, count, nodes, n_r)
    z = w.copy()
    m = nodes.shape[0]
    if m > 0:
        solve_band(a, band, z)
    cap = np.empty((m, m))  # -d + Wᵀ Z by a loop: -d would compile an array expression
    for k in range(m):
        for c in range(m):
            s = 0.0
            for q in range(count):
                s += w[k, q] * z[c, q]
            cap[k, c] = -d[k, c] + s
    return nodes, n_r, w, z, cap


@njit(cache=True, fastmath=_SUMS)
def border_solve(a, band, pos, nodes, n_r, w, z, cap, b):
    """Solve the film equation on the bordered set for right-hand sides ``b`` given at
    every interior node, (n_rhs, n_t, n_j); returns the solution there (0 where fixed)."""
    n_rhs, n_t, n_j = b.shape
    count = a.shape[0]
    m = nodes.shape[0]
    x = np.zeros((n_rhs, count))
    for i in range(n_t):
        for jj in range(n_j):
            q = pos[i, jj]
            if q >= 0:
                for c in range(n_rhs):
                    x[c, q] = b[c, i, jj]
    solve_band(a, band, x)
    out = np.zeros((n_rhs, n_t, n_j))
    if m > 0:
        rhs = np.zeros((m, n_rhs))
        for k in range(m):
            for c in range(n_rhs):
                s = 0.0
                for q in range(count):
                    s += w[k, q] * x[c, q]
                rhs[k, c] = s - (b[c, nodes[k, 0], nodes[k, 1]] if k < n_r else 0.0)
        y = dense_solve(cap, rhs)
        for c in range(n_rhs):
            for k in range(m):
                yk = y[k, c]
                for q in range(count):
                    x[c, q] -= z[k, q] * yk
        for k in range(n_r):
            for c in range(n_rhs):
                out[c, nodes[k, 0], nodes[k, 1]] = y[k, c]
    for i in range(n_t):
        for jj in range(n_j):
            q = pos[i, jj]
            if q >= 0:
                for c in range(n_rhs):
                    out[c, i, jj] = x[c, q]
    for k in range(n_r, m):  # held at zero by their multipliers
        for c in range(n_rhs):
            out[c, nodes[k, 0], nodes[k, 1]] = 0.0
    return out


@njit(cache=True)
def _source_rhs(gt, ga, f, p_lo, p_hi, k_lo, k_hi):
    """Right-hand sides of fields ``k_lo`` to ``k_hi - 1`` at every interior node,
    (k_hi - k_lo, n_t, n_j); the edge pressures enter field 0 only. (Callers pass the
    bounds as ``np.int64``: a literal constant would compile a variant of its own.)"""
    n_t, n_nodes = f.shape[1], f.shape[2]
    n_j = n_nodes - 2
    b = np.empty((k_hi - k_lo, n_t, n_j))
    for c in range(k_hi - k_lo):
        k = k_lo + c
        for i in range(n_t):
            for jj in range(n_j):
                b[c, i, jj] = -f[k, i, jj + 1]
            if k == 0:
                b[c, i, 0] += ga[i, 0] * p_lo[i]
                b[c, i, n_j - 1] += ga[i, n_j] * p_hi[i]
    return b


@njit(cache=True)
def _put_interior(out, x, k_lo):
    """``out[k_lo + c, :, 1:-1] = x[c]`` for every field ``c`` of ``x`` (n_c, n_t, n_j), as a
    loop: a slice assignment compiles numba's shape check and its formatted message."""
    n_c, n_t, n_j = x.shape
    for c in range(n_c):
        for i in range(n_t):
            for jj in range(n_j):
                out[k_lo + c, i, jj + 1] = x[c, i, jj]


@njit(cache=True)
def active_set_border(gt, ga, f, p_lo, p_hi, held, cav, max_iter, max_rank):
    """:func:`crankfilm.film._kernels.active_set` (complementarity) on one factorisation.

    Same arguments (``max_rank``: the most border nodes before the set is factorised
    afresh) and results, with the bordered factor of the final set after ``band``:
    ``nodes, n_r, w, z, cap`` (:func:`border_factor`), and last the number of
    factorisations made.
    """
    n_f, n_t, n_nodes = f.shape
    out = _new_output(f, p_lo, p_hi)
    a, pos, count, band = _set_matrix(gt, ga, held, cav)
    b0 = _source_rhs(gt, ga, f, p_lo, p_hi, np.int64(0), np.int64(1))
    nodes, n_r = _border_nodes(pos, held, cav)  # none yet
    nodes, n_r, w, z, cap = border_factor(a, band, gt, ga, pos, count, nodes, n_r)
    if not _cholesky_band(a, band):
        return out, 1, NOT_CONVERGED, a, pos, band, nodes, n_r, w, z, cap, 1
    status = NOT_CONVERGED
    it = 0
    n_fac = 1
    for it in range(1, max_iter + 1):
        if it > 1:
            nodes, n_r = _border_nodes(pos, held, cav)
            if nodes.shape[0] > max_rank:  # cheaper to factorise the set afresh
                a, pos, count, band = _set_matrix(gt, ga, held, cav)
                n_fac += 1
                if not _cholesky_band(a, band):
                    return out, it, NOT_CONVERGED, a, pos, band, nodes, n_r, w, z, cap, n_fac
                nodes, n_r = _border_nodes(pos, held, cav)
            nodes, n_r, w, z, cap = border_factor(a, band, gt, ga, pos, count, nodes, n_r)
        x = border_solve(a, band, pos, nodes, n_r, w, z, cap, b0)
        _put_interior(out, x, np.int64(0))
        if not update_set(gt, ga, f, p_lo, p_hi, held, cav, out):
            status = OK
            break
    if status == OK and n_f > 1:
        b = _source_rhs(gt, ga, f, p_lo, p_hi, np.int64(1), n_f)
        _put_interior(out, border_solve(a, band, pos, nodes, n_r, w, z, cap, b), np.int64(1))
    for i in range(n_t):
        for j in range(1, n_nodes - 1):
            if out[0, i, j] < 0.0:
                out[0, i, j] = 0.0
    return out, it, status, a, pos, band, nodes, n_r, w, z, cap, n_fac


@njit(cache=True)
def border_derivative(a, band, pos, nodes, n_r, w, z, cap, dgt, dga, df, p):
    """:func:`crankfilm.film._deriv_kernels.derivative_from_factor` on a bordered factor:
    ``dp`` (n_q, n_t, n_a + 1) of the solution ``p`` on the bordered set."""
    b = flux_change_rhs(dgt, dga, p, df)
    dp = np.zeros((df.shape[0],) + p.shape)
    _put_interior(dp, border_solve(a, band, pos, nodes, n_r, w, z, cap, b), np.int64(0))
    return dp
