"""Compiled kernels of the Reynolds solvers (numba), kept in one place.

Every kernel works on the discrete film problem of :mod:`crankfilm.film.reynolds`:

* nodes ``(i, j)``: ``i`` runs around the periodic circumferential direction
  (``n_t`` nodes), ``j`` along the axial direction (``n_a + 1`` nodes, ``j = 0`` and
  ``j = n_a`` carry prescribed edge pressures);
* ``gt[i, j]`` is the conductance of the circumferential face between ``i`` and
  ``i + 1`` (mod ``n_t``) at axial node ``j``; ``ga[i, j]`` that of the axial face
  between ``j`` and ``j + 1`` at circumferential node ``i``;
* the equation at a free interior node is ``sum_faces g (p_nb - p) = f``.

The pure-numpy twin that the tests compare against lives in
:func:`crankfilm.film._reynolds_twin.solve_reference`.
"""

from __future__ import annotations

import numpy as np

# Kept importable from here: the band algebra, the SOR kernels, the short-bearing columns.
from crankfilm.film._band import cholesky_band_loop as _cholesky_band
from crankfilm.film._band import lapack_cholesky, solve_band_columns  # noqa: F401
from crankfilm.film._band import solve_band as _solve_band
from crankfilm.film._jit import njit
from crankfilm.film._short_kernels import short_columns  # noqa: F401
from crankfilm.film._sor_kernels import NOT_CONVERGED, OK, projected_sweeps, sor_film  # noqa: F401

# Status codes returned by the kernels (OK, NOT_CONVERGED) are defined with the SOR kernels.
#: From this many interior nodes per column (half the band of the factor) the solver takes
#: LAPACK's blocked factorisation, called from a Python loop (:func:`active_set_wide`):
#: the band where LAPACK catches up with the compiled loop (``_band.LAPACK_BAND``).
WIDE_BAND = 56


@njit(cache=True)
def _ring_order(blocked_col: np.ndarray) -> np.ndarray:
    """Order in which the circumferential columns are numbered.

    If a column is entirely blocked (held or cavitated) the ring is cut there and the
    columns are numbered consecutively after it (band = one column); otherwise they
    are numbered zig-zag (0, 1, n-1, 2, n-2, ...) so ring neighbours are at most two
    columns apart (band = two columns).
    """
    n = blocked_col.shape[0]
    order = np.empty(n, dtype=np.int64)
    cut = -1
    for i in range(n):
        if blocked_col[i]:
            cut = i
            break
    if cut >= 0:
        for k in range(n):
            order[k] = (cut + 1 + k) % n
    else:
        order[0] = 0
        k = 1
        lo = 1
        hi = n - 1
        while lo <= hi:
            order[k] = lo
            k += 1
            if hi != lo:
                order[k] = hi
                k += 1
            lo += 1
            hi -= 1
    return order


@njit(cache=True)
def _number_free(free: np.ndarray, order: np.ndarray) -> tuple[np.ndarray, int, int]:
    """Number the free interior nodes column by column; return positions, count, band."""
    n_t, n_j = free.shape
    pos = np.full((n_t, n_j), -1, dtype=np.int64)
    count = 0
    for k in range(n_t):
        i = order[k]
        for j in range(n_j):
            if free[i, j]:
                pos[i, j] = count
                count += 1
    band = 0
    for i in range(n_t):
        ip = (i + 1) % n_t
        for j in range(n_j):
            p = pos[i, j]
            if p < 0:
                continue
            q = pos[ip, j]
            if q >= 0:
                d = abs(q - p)
                if d > band:
                    band = d
            if j + 1 < n_j:
                q = pos[i, j + 1]
                if q >= 0 and q - p > band:
                    band = q - p
    return pos, count, band


@njit(cache=True)
def _assemble(gt, ga, pos, count, band):
    """Upper band storage ``a[r, k] = A[r, r + k]`` of the system on the free nodes."""
    n_t = gt.shape[0]
    n_j = pos.shape[1]
    a = np.zeros((count, band + 1))
    for i in range(n_t):
        im = (i - 1) % n_t
        ip = (i + 1) % n_t
        for jj in range(n_j):
            p = pos[i, jj]
            if p < 0:
                continue
            j = jj + 1  # axial node index including the edge node j = 0
            a[p, 0] = gt[i, j] + gt[im, j] + ga[i, j] + ga[i, j - 1]
            q = pos[ip, jj]
            if q >= 0:
                if q > p:
                    a[p, q - p] -= gt[i, j]
                else:
                    a[q, p - q] -= gt[i, j]
            if jj + 1 < n_j:
                q = pos[i, jj + 1]
                if q >= 0:
                    if q > p:
                        a[p, q - p] -= ga[i, j]
                    else:
                        a[q, p - q] -= ga[i, j]
    return a


@njit(cache=True)
def _rhs(gt, ga, f, p_lo, p_hi, pos, count, k_lo, k_hi):
    """Right-hand sides of fields ``k_lo`` to ``k_hi - 1`` on the free nodes, (k_hi - k_lo,
    count); edge pressures enter field 0 only."""
    n_t = gt.shape[0]
    n_j = pos.shape[1]
    n_a = n_j + 1
    b = np.zeros((k_hi - k_lo, count))
    for i in range(n_t):
        for jj in range(n_j):
            p = pos[i, jj]
            if p < 0:
                continue
            j = jj + 1
            for c in range(k_hi - k_lo):
                k = k_lo + c
                b[c, p] = -f[k, i, j]
                if k == 0:
                    if j == 1:
                        b[c, p] += ga[i, 0] * p_lo[i]
                    if j == n_a - 1:
                        b[c, p] += ga[i, n_a - 1] * p_hi[i]
    return b


@njit(cache=True)
def _scatter(x, pos, out, k, c):
    n_t, n_j = pos.shape
    for i in range(n_t):
        for jj in range(n_j):
            p = pos[i, jj]
            out[k, i, jj + 1] = x[c, p] if p >= 0 else 0.0


@njit(cache=True)
def _multiplier(gt, ga, f0, p_lo, p_hi, p, i, j):
    """Residual ``(A p - b)`` of the unconstrained equation at node (i, j), edges included."""
    n_t = gt.shape[0]
    im = (i - 1) % n_t
    ip = (i + 1) % n_t
    s = (
        gt[i, j] * (p[ip, j] - p[i, j])
        + gt[im, j] * (p[im, j] - p[i, j])
        + ga[i, j] * (p[i, j + 1] - p[i, j])
        + ga[i, j - 1] * (p[i, j - 1] - p[i, j])
    )
    return f0[i, j] - s


@njit(cache=True)
def solve_film(gt, ga, f, p_lo, p_hi, held, cav, complementarity, max_iter):
    """Solve the discrete film problem: :func:`active_set` without its factorisation."""
    out, it, status, _, _, _ = active_set(gt, ga, f, p_lo, p_hi, held, cav, complementarity,
                                          max_iter)
    return out, it, status


@njit(cache=True)
def _set_matrix(gt, ga, held, cav):
    """Numbering and band matrix of the free nodes (neither held nor cavitated)."""
    n_t, n_j = cav.shape
    blocked_col = np.empty(n_t, dtype=np.bool_)
    free = np.empty((n_t, n_j), dtype=np.bool_)  # a loop: ~(held | cav) compiles broadcasting
    for i in range(n_t):
        allb = True
        for jj in range(n_j):
            free[i, jj] = not (held[i, jj] or cav[i, jj])
            allb = allb and not free[i, jj]
        blocked_col[i] = allb
    pos, count, band = _number_free(free, _ring_order(blocked_col))
    return _assemble(gt, ga, pos, count, band), pos, count, band


@njit(cache=True)
def _solve_and_update(gt, ga, f, p_lo, p_hi, held, cav, a, pos, count, band, out,
                      complementarity):
    """Field 0 on the factorised set, then the primal-dual update of ``cav``; True if changed.

    Free nodes with p < 0 cavitate; cavitated nodes whose multiplier is negative (they
    would draw oil in) re-fill.
    """
    x = _rhs(gt, ga, f, p_lo, p_hi, pos, count, np.int64(0), np.int64(1))
    _solve_band(a, band, x)
    _scatter(x, pos, out, 0, 0)
    if not complementarity:
        return False
    return update_set(gt, ga, f, p_lo, p_hi, held, cav, out)


@njit(cache=True)
def _max(x, absolute):
    """``np.abs(x).max()`` (``absolute``) or ``x.max()`` of a 2-d array, NaN first as numpy
    has it: a loop, where numba's ``max`` compiles an iterator and ``take``."""
    n_0, n_1 = x.shape
    if n_0 * n_1 == 0:
        raise ValueError("zero-size array to reduction operation maximum which has no "
                         "identity")
    m = abs(x[0, 0]) if absolute else x[0, 0]
    for i in range(n_0):
        for j in range(n_1):
            v = abs(x[i, j]) if absolute else x[i, j]
            if np.isnan(v):
                return v
            if v > m:
                m = v
    return m


@njit(cache=True)
def update_set(gt, ga, f, p_lo, p_hi, held, cav, out):
    """The primal-dual update of ``cav`` from field 0 of ``out``; True if it changed."""
    n_t, n_j = cav.shape
    changed = False
    yes, no = np.bool_(True), np.bool_(False)  # not literals: one compiled _max, not two
    pscale = _max(out[0], yes)
    tol = 1e-13 * pscale
    lam_tol = 1e-12 * (_max(f[0], yes) + (_max(gt, no) + _max(ga, no)) * pscale)
    p0 = out[0]
    for i in range(n_t):
        for jj in range(n_j):
            if held[i, jj]:
                continue
            if cav[i, jj]:
                lam = _multiplier(gt, ga, f[0], p_lo, p_hi, p0, i, jj + 1)
                if lam < -lam_tol:
                    cav[i, jj] = False
                    changed = True
            elif p0[i, jj + 1] < -tol:
                cav[i, jj] = True
                changed = True
    return changed


@njit(cache=True)
def _new_output(f, p_lo, p_hi):
    n_f, n_t, n_nodes = f.shape
    out = np.zeros((n_f, n_t, n_nodes))
    for i in range(n_t):
        out[0, i, 0] = p_lo[i]
        out[0, i, n_nodes - 1] = p_hi[i]
    return out


@njit(cache=True)
def _finish_fields(gt, ga, f, p_lo, p_hi, a, pos, count, band, out, status, complementarity):
    """The unit-velocity fields on the final set with the final factor; clip field 0."""
    n_f, n_t, n_nodes = f.shape
    if status == OK and n_f > 1:
        b = _rhs(gt, ga, f, p_lo, p_hi, pos, count, np.int64(1), n_f)
        xt = np.empty((count, n_f - 1))  # the fields as columns (copies, no .T: one layout)
        for c in range(n_f - 1):
            for q in range(count):
                xt[q, c] = b[c, q]
        solve_band_columns(a, band, xt)
        for i in range(n_t):
            for jj in range(n_nodes - 2):
                q = pos[i, jj]
                for c in range(n_f - 1):
                    out[c + 1, i, jj + 1] = xt[q, c] if q >= 0 else 0.0
    if complementarity:
        for i in range(n_t):
            for j in range(1, n_nodes - 1):
                if out[0, i, j] < 0.0:
                    out[0, i, j] = 0.0


@njit(cache=True)
def active_set(gt, ga, f, p_lo, p_hi, held, cav, complementarity, max_iter):
    """Solve the discrete film problem with the active-set (primal-dual) method.

    The whole loop (numbering, assembly, band Cholesky, solve, set update) stays inside
    numba, so no iteration crosses back into Python. For wide bands
    :func:`active_set_wide` runs the same steps with LAPACK's factorisation.

    Parameters
    ----------
    gt, ga : ndarray
        Face conductances, shapes ``(n_t, n_a + 1)`` and ``(n_t, n_a)``.
    f : ndarray
        Source fields ``(n_f, n_t, n_a + 1)``; field 0 is the actual state, fields
        1.. are unit responses solved on the final cavitation set.
    p_lo, p_hi : ndarray
        Edge pressures at ``j = 0`` and ``j = n_a`` (field 0 only), shape ``(n_t,)``.
    held : ndarray of bool
        Interior nodes held at zero pressure (oil feed line), ``(n_t, n_a - 1)``.
    cav : ndarray of bool
        Initial cavitation set (warm start), ``(n_t, n_a - 1)``; updated in place.
    complementarity : bool
        True: exact LCP ``p >= 0, A p - b >= 0``; False: linear solve on the given set.
    max_iter : int
        Limit on active-set iterations.

    Returns
    -------
    p : ndarray
        Pressures ``(n_f, n_t, n_a + 1)`` including the edge nodes.
    iterations : int
    status : int
        ``OK`` or ``NOT_CONVERGED``.
    a, pos, band
        The final factorisation, node numbering and band (for more right-hand sides).
    """
    out = _new_output(f, p_lo, p_hi)
    status = NOT_CONVERGED
    it = 0
    a, pos, count, band = _set_matrix(gt, ga, held, cav)
    for it in range(1, max_iter + 1):
        if it > 1:
            a, pos, count, band = _set_matrix(gt, ga, held, cav)
        if not _cholesky_band(a, band):
            return out, it, NOT_CONVERGED, a, pos, band
        if not _solve_and_update(gt, ga, f, p_lo, p_hi, held, cav, a, pos, count, band, out,
                                 complementarity):
            status = OK
            break
    _finish_fields(gt, ga, f, p_lo, p_hi, a, pos, count, band, out, status, complementarity)
    return out, it, status, a, pos, band


def active_set_wide(gt, ga, f, p_lo, p_hi, held, cav, complementarity, max_iter):
    """:func:`active_set` with LAPACK's banded Cholesky (:mod:`crankfilm.film._band`).

    The loop runs in Python (a few crossings per iteration, negligible at the bands where
    LAPACK's blocked factorisation is worth it); same arguments and results.
    """
    out = _new_output(f, p_lo, p_hi)
    status = NOT_CONVERGED
    it = 0
    for it in range(1, max_iter + 1):  # noqa: B007 (it is reported)
        a, pos, count, band = _set_matrix(gt, ga, held, cav)
        if not lapack_cholesky(a, band):
            return out, it, NOT_CONVERGED, a, pos, band
        if not _solve_and_update(gt, ga, f, p_lo, p_hi, held, cav, a, pos, count, band, out,
                                 complementarity):
            status = OK
            break
    _finish_fields(gt, ga, f, p_lo, p_hi, a, pos, count, band, out, status, complementarity)
    return out, it, status, a, pos, band


def solve_set(gt, ga, f, p_lo, p_hi, held, cav, complementarity, max_iter):
    """:func:`active_set` or :func:`active_set_wide`, whichever is faster for the grid."""
    wide = cav.shape[1] >= WIDE_BAND
    return (active_set_wide if wide else active_set)(gt, ga, f, p_lo, p_hi, held, cav,
                                                     complementarity, max_iter)
