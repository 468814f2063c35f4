"""Compiled short-bearing film (numba): pressure, resultants and position derivative of
one film in one call (:func:`short_film`), and the tilted columns' quadrature.

The numpy twins (today's numpy forms, for the tests) are in :mod:`crankfilm.film._short_twin`.
"""

from __future__ import annotations

import numpy as np

from crankfilm.film._jit import njit
from crankfilm.film._resultant_kernels import resultant_sums
from crankfilm.film._short_sums_kernels import exact_sums, harmonics, nodal_sums


@njit(cache=True, fastmath=True)
def tilted_columns(h_lo, h_slope, f_lo, f_slope, dh_lo, dh_slope, df_lo, df_slope, z, gl_x,
                   gl_w):
    """Short-bearing pressure of tilted columns, ``(h³ p')' = f`` with p = 0 at both ends,
    and the forward-mode derivative of field 0.

    Per column ``i`` the film is ``h = h_lo[i] + h_slope[i] u`` and each source field
    ``f_k = f_lo[k, i] + f_slope[k, i] u`` with ``u = ζ - z[0]``; then ``p = I1 + c I0``
    with ``I1 = ∫ F/h³``, ``I0 = ∫ 1/h³``, ``F = ∫ f`` (exact), by Gauss–Legendre points
    ``gl_x``/``gl_w`` on every grid interval. ``dh_lo``, ``dh_slope``, ``df_lo``,
    ``df_slope`` (n_q, n_t) are the derivatives of field 0's column data per parameter;
    the quadrature is differentiated alongside (forward mode), so ``dp`` is the exact
    derivative of the same discrete formula (n_q = 0: none). F is a quadratic in u, so
    every field's integrals are combinations of the moments ``∫ u^m/h³`` (m ≤ 2), and
    the derivative's of ``∫ u^m/h⁴`` (m ≤ 3): the quadrature runs once per column.

    Returns
    -------
    p : ndarray, shape (n_f, n_t, n_z)
    dp : ndarray, shape (n_q, n_t, n_z)
    """
    n_f, n_t = f_lo.shape
    n_q = dh_lo.shape[0]
    n_z = z.shape[0]
    p = np.zeros((n_f, n_t, n_z))
    dp = np.zeros((n_q, n_t, n_z))
    m = np.zeros((3, n_z))  # cumulative ∫ u^m / h³
    r = np.zeros((4, n_z))  # cumulative ∫ u^m / h⁴
    A = np.zeros(n_z)
    B = np.zeros(n_z)
    for i in range(n_t):
        m0 = m1 = m2 = 0.0
        r0 = r1 = r2 = r3 = 0.0
        for j in range(n_z - 1):
            half = 0.5 * (z[j + 1] - z[j])
            mid = 0.5 * (z[j + 1] + z[j]) - z[0]
            for g in range(gl_x.shape[0]):
                u = mid + half * gl_x[g]
                inv = 1.0 / (h_lo[i] + h_slope[i] * u)
                w = half * gl_w[g] * inv * inv * inv
                m0 += w
                m1 += w * u
                m2 += w * u * u
                if n_q:
                    wr = w * inv
                    r0 += wr
                    r1 += wr * u
                    r2 += wr * u * u
                    r3 += wr * u * u * u
            m[0, j + 1], m[1, j + 1], m[2, j + 1] = m0, m1, m2
            r[0, j + 1], r[1, j + 1], r[2, j + 1], r[3, j + 1] = r0, r1, r2, r3
        for k in range(n_f):
            a0, a1 = f_lo[k, i], 0.5 * f_slope[k, i]
            c = -(a0 * m1 + a1 * m2) / m0
            for j in range(1, n_z - 1):
                p[k, i, j] = a0 * m[1, j] + a1 * m[2, j] + c * m[0, j]
        a0, a1 = f_lo[0, i], 0.5 * f_slope[0, i]
        s1 = a0 * m1 + a1 * m2
        c = -s1 / m0
        # dp = dI1 + dc I0 + c dI0 with dI0 = e0 R0 + e1 R1 and dI1 = g0 M1 + g1 M2 +
        # a0 (e0 R1 + e1 R2) + a1 (e0 R2 + e1 R3): dp = g0 M1 + g1 M2 + e0 A + e1 B + dc M0
        if n_q:
            for j in range(1, n_z - 1):
                A[j] = a0 * r[1, j] + a1 * r[2, j] + c * r[0, j]
                B[j] = a0 * r[2, j] + a1 * r[3, j] + c * r[1, j]
        for q in range(n_q):
            e0, e1 = -3.0 * dh_lo[q, i], -3.0 * dh_slope[q, i]
            g0, g1 = df_lo[q, i], 0.5 * df_slope[q, i]
            ds0 = e0 * r0 + e1 * r1
            # d∫F/h³ = ∫ dF/h³ - 3 ∫ F dh/h⁴ for F = a0 u + a1 u²
            ds1 = g0 * m1 + g1 * m2 + a0 * (e0 * r1 + e1 * r2) + a1 * (e0 * r2 + e1 * r3)
            dc = -(ds1 * m0 - s1 * ds0) / (m0 * m0)
            for j in range(1, n_z - 1):
                dp[q, i, j] = (g0 * m[1, j] + g1 * m[2, j] + e0 * A[j] + e1 * B[j]
                               + dc * m[0, j])
    return p, dp


@njit(cache=True)
def short_columns(h_lo, h_slope, f_lo, f_slope, z, gl_x, gl_w):
    """The pressure of :func:`tilted_columns` alone, shape (n_f, n_t, n_z)."""
    none = np.zeros((0, h_lo.shape[0]))
    return tilted_columns(h_lo, h_slope, f_lo, f_slope, none, none, none, none, z, gl_x,
                          gl_w)[0]


@njit(cache=True, inline="always")
def _source(k, cs, sn, zeta, st, w6, w12):
    """Source field k at (θ, ζ): ``f_0 = 6 μ ω ∂h/∂θ + 12 μ ∂h/∂t``, then per unit
    velocity ``12 μ ∂h/∂(dx, dy, dalpha, dbeta)`` (``w6 = 6 μ ω``, ``w12 = 12 μ``)."""
    if k == 0:
        dh_dtheta = (st[0] + zeta * st[3]) * sn - (st[1] - zeta * st[2]) * cs
        return w6 * dh_dtheta + (st[4] * (-w12 * cs) + st[5] * (-w12 * sn)
                                 + st[6] * (w12 * zeta * sn) + st[7] * (-w12 * zeta * cs))
    if k == 1:
        return -w12 * cs
    if k == 2:
        return -w12 * sn
    if k == 3:
        return w12 * zeta * sn
    return -w12 * zeta * cs


@njit(cache=True)
def _column_data(C, L, st, omega, mu, cos, sin, z0, z1, n_f, position):
    """Film and sources of every column as ``lo + slope u`` (u = ζ - z0, z1 the far edge),
    and with ``position`` field 0's derivatives per (x, y, alpha, beta)."""
    n_t = cos.shape[0]
    w6, w12 = 6.0 * mu * omega, 12.0 * mu
    h_lo, h_slope = np.empty(n_t), np.empty(n_t)
    f_lo, f_slope = np.empty((n_f, n_t)), np.empty((n_f, n_t))
    n_q = 4 if position else 0
    d = np.zeros((4, n_q, n_t))  # dh_lo, dh_slope, df_lo, df_slope
    for i in range(n_t):
        c, s = cos[i], sin[i]
        h_lo[i] = C - (st[0] + z0 * st[3]) * c - (st[1] - z0 * st[2]) * s
        h_slope[i] = (C - (st[0] + z1 * st[3]) * c - (st[1] - z1 * st[2]) * s - h_lo[i]) / L
        for k in range(n_f):
            f_lo[k, i] = _source(k, c, s, z0, st, w6, w12)
            f_slope[k, i] = (_source(k, c, s, z1, st, w6, w12) - f_lo[k, i]) / L
        if position:  # h = C - (x + ζβ) cos θ - (y - ζα) sin θ
            # and f_0 = 6 μ ω ((x + ζβ) sin θ - (y - ζα) cos θ) + (velocity terms)
            d[0, 0, i], d[0, 1, i], d[0, 2, i], d[0, 3, i] = -c, -s, z0 * s, -z0 * c
            d[1, 2, i], d[1, 3, i] = s, -c
            d[2, 0, i], d[2, 1, i] = w6 * s, -w6 * c
            d[2, 2, i], d[2, 3, i] = w6 * z0 * c, w6 * z0 * s
            d[3, 2, i], d[3, 3, i] = w6 * c, w6 * s
    return h_lo, h_slope, f_lo, f_slope, d


@njit(cache=True)
def _aligned_fields(C, L, st, omega, mu, cos, sin, z, n_f):
    """Closed-form pressure of an aligned journal, ``p = a/(2h³)(ζ² - L²/4) + b/(6h³)(ζ³
    - ζ L²/4)`` for ``f = a + b ζ``; shape (n_f, n_t, n_z)."""
    n_t, n_z = cos.shape[0], z.shape[0]
    w6, w12 = 6.0 * mu * omega, 12.0 * mu
    p = np.empty((n_f, n_t, n_z))
    P2 = np.empty(n_z)
    P3 = np.empty(n_z)
    for j in range(n_z):
        P2[j] = 0.5 * (z[j] * z[j] - 0.25 * L * L)
        P3[j] = (z[j] * z[j] * z[j] - 0.25 * L * L * z[j]) / 6.0
    for i in range(n_t):
        c, s = cos[i], sin[i]
        inv_h = 1.0 / (C - st[0] * c - st[1] * s)
        inv = inv_h * inv_h * inv_h
        for k in range(n_f):
            a = _source(k, c, s, 0.0, st, w6, w12)
            b = (_source(k, c, s, 1.0, st, w6, w12) - a) * inv
            a *= inv
            for j in range(n_z):
                p[k, i, j] = a * P2[j] + b * P3[j]
    return p


@njit(cache=True)
def _full_film(p0, tol):
    """Weights of :func:`crankfilm.film.reynolds.gumbel_weight` of the field ``p0``: 1 where
    ``p0 > tol``, 1/2 where ``|p0| ≤ tol``, else 0."""
    wt = np.empty_like(p0)
    for i in range(p0.shape[0]):
        for j in range(p0.shape[1]):
            v = p0[i, j]
            wt[i, j] = 1.0 if v > tol else (0.5 if v >= -tol else 0.0)
    return wt


@njit(cache=True)
def _cavitate(p):
    """The Reynolds/Gümbel condition per node: clipped field 0, the unit fields weighted
    by their full film (1e-10 of the largest ``|p_0|`` the boundary's tolerance), the
    cavitated interior."""
    n_f, n_t, n_z = p.shape
    wt = _full_film(p[0], 1e-10 * np.abs(p[0]).max())
    p0 = np.maximum(p[0], 0.0)
    dp = np.empty((n_f - 1, n_t, n_z))
    for k in range(1, n_f):
        dp[k - 1] = p[k] * wt
    cav = p[0, :, 1:n_z - 1] <= 0.0
    return p0, dp, cav, wt


@njit(cache=True)
def short_film(C, L, R, st, omega, mu, cos, sin, z, wz, dth, gl_x, gl_w, fields, position):
    """One short-bearing film: pressure, resultants and position Jacobian.

    Parameters
    ----------
    C, L, R
        Clearance, length, radius [m].
    st : ndarray, shape (8,)
        (x, y, alpha, beta, dx, dy, dalpha, dbeta) [m, rad, m/s, rad/s].
    omega, mu
        Journal speed [rad/s], viscosity [Pa s].
    cos, sin, z, wz, dth
        cos θ, sin θ of the nodes, ζ nodes [m], axial weights [m], Δθ [rad].
    gl_x, gl_w
        Gauss–Legendre rule on [-1, 1] (the tilted columns and the θ panels).
    fields, position : bool
        Compute the pressure fields and their resultants; the position Jacobian.

    Returns
    -------
    p0, dp, cav, h
        Cavitated pressure (n_t, n_z) [Pa], unit-velocity fields (4, n_t, n_z) [Pa/unit]
        (none without ``fields``), cavitated interior (n_t, n_z - 2), film at the nodes
        (n_t, n_z) [m].
    res : ndarray, shape (5, 4)
        Resultants of the film and per unit velocity [N, N m, ...] (zeros without ``fields``).
    jac : ndarray, shape (4, 4)
        ∂(F_X, F_Y, M_X, M_Y)/∂(x, y, alpha, beta) (zeros without ``position``).
    """
    n_t, n_z = cos.shape[0], z.shape[0]
    aligned = st[2] == 0.0 and st[3] == 0.0
    n_f = 5 if fields else 1
    h = np.empty((n_t, n_z))
    for i in range(n_t):
        for j in range(n_z):
            h[i, j] = C - (st[0] + z[j] * st[3]) * cos[i] - (st[1] - z[j] * st[2]) * sin[i]
    h_lo, h_slope, f_lo, f_slope, d = _column_data(C, L, st, omega, mu, cos, sin, z[0],
                                                   z[n_z - 1], n_f, position)
    if aligned:  # the closed form; the tilt columns of the Jacobian by the quadrature
        p = _aligned_fields(C, L, st, omega, mu, cos, sin, z, n_f)
        p_q, dpos = p, np.zeros((0, n_t, n_z))
        if position:
            p_q, dpos = tilted_columns(h_lo, h_slope, f_lo[:1], f_slope[:1], d[0], d[1],
                                       d[2], d[3], z, gl_x, gl_w)
    else:
        p, dpos = tilted_columns(h_lo, h_slope, f_lo, f_slope, d[0], d[1], d[2], d[3], z,
                                 gl_x, gl_w)
        p_q = p
    p0, dp, cav, wt = _cavitate(p)
    a_h, b_h, h_h, da, dh = harmonics(C, st, omega, mu)
    exact, d_exact = exact_sums(a_h[:n_f], b_h[:n_f], h_h, da, dh, L, R, dth, gl_x, gl_w,
                                position)
    nodal, d_nodal = exact, d_exact  # (aligned: the correction vanishes)
    if not aligned:  # the aligned film's nodal sums at mid-plane: its quadrature error
        nodal, d_nodal = nodal_sums(a_h[:n_f], b_h[:n_f], h_h, da, dh, cos, sin, z, wz, dth,
                                    L, R, position)
    res = np.zeros((5, 4))
    if fields and aligned:
        res[:] = exact
    elif fields:  # nodal sums + the aligned film's quadrature correction
        res[0] = resultant_sums(p0.reshape(1, n_t, n_z), cos, sin, wz, z)[0] * (R * dth)
        res[1:] = resultant_sums(dp, cos, sin, wz, z) * (R * dth)
        res += exact - nodal
    jac = np.zeros((4, 4))
    if position:
        wt_q = wt if not aligned else _full_film(p_q[0], 1e-10 * np.abs(p_q[0]).max())
        jac[:] = resultant_sums(dpos * wt_q, cos, sin, wz, z).T * (R * dth)
        if aligned:
            jac[:, :2] = d_exact
        else:
            jac[:, :2] += d_exact - d_nodal
    return p0, dp, cav, h, res, jac
