"""Compiled resultants of the aligned short film (numba): the exact boundary-following
sums of :mod:`crankfilm.film.short_loads` and the nodal rule's, each with its forward-mode
derivative in the journal position (x, y).

The numpy twins are in :mod:`crankfilm.film._short_twin` (``aligned_sums_reference``
under a complex step, the nodal rule of :mod:`crankfilm.film.loads` on the closed form).
"""

from __future__ import annotations

import numpy as np

from crankfilm.film._jit import njit

_TWO_PI = 2.0 * np.pi


@njit(cache=True)
def harmonics(C, st, omega, mu):
    """Harmonic coefficients of the aligned film at the mid-plane position of ``st``.

    ``st`` = (x, y, alpha, beta, dx, dy, dalpha, dbeta) [m, rad, m/s, rad/s]. Every source
    is ``f_k = a_k + b_k ζ`` with ``a_k = a_k(0) cos θ + a_k(π/2) sin θ`` (``b_k`` alike);
    ``h = h_0 + h_c cos θ + h_s sin θ``. Returns ``a_h, b_h`` (5, 2), ``h_h`` (3,) and the
    derivatives ``da`` (2, 2) of ``a_h[0]`` and ``dh`` (2, 3) of ``h_h`` per (x, y).
    """
    x, y = st[0], st[1]
    w6, w12 = 6.0 * mu * omega, 12.0 * mu
    a_h = np.zeros((5, 2))
    b_h = np.zeros((5, 2))
    da = np.zeros((2, 2))
    for m in range(2):  # θ = 0, π/2
        c = np.cos(0.5 * np.pi * m)
        s = np.sin(0.5 * np.pi * m)
        # f_0 = 6 μ ω ∂h/∂θ + 12 μ ∂h/∂t at ζ = 0, and its change to ζ = 1
        a_h[0, m] = w6 * (x * s - y * c) + (st[4] * (-w12 * c) + st[5] * (-w12 * s))
        b_h[0, m] = st[6] * (w12 * s) + st[7] * (-w12 * c)
        a_h[1, m], a_h[2, m] = -w12 * c, -w12 * s
        b_h[3, m], b_h[4, m] = w12 * s, -w12 * c
        da[0, m], da[1, m] = w6 * s, -w6 * c
    hq = np.empty(3)
    dq = np.empty((2, 3))
    for m in range(3):  # θ = 0, π/2, π
        c = np.cos(0.5 * np.pi * m)
        s = np.sin(0.5 * np.pi * m)
        hq[m] = C - x * c - y * s
        dq[0, m], dq[1, m] = -c, -s
    mean = 0.5 * (hq[0] + hq[2])
    h_h = np.array([mean, 0.5 * (hq[0] - hq[2]), hq[1] - mean])
    dh = np.empty((2, 3))
    for q in range(2):
        dm = 0.5 * (dq[q, 0] + dq[q, 2])
        dh[q, 0], dh[q, 1], dh[q, 2] = dm, 0.5 * (dq[q, 0] - dq[q, 2]), dq[q, 1] - dm
    return a_h, b_h, h_h, da, dh


@njit(cache=True)
def cuts(a0, b0, half):
    """Angles in [0, 2π), sorted, where ``a0 ± b0 L/6`` vanish (first harmonics given at
    θ = 0 and π/2): where the columns change from empty to full."""
    out = np.empty(4)
    n = 0
    for sign in (1.0, -1.0):
        c0 = a0[0] + sign * b0[0] * half / 3.0  # the cos coefficient
        c1 = a0[1] + sign * b0[1] * half / 3.0  # the sin coefficient
        if c0 == 0.0 and c1 == 0.0:
            continue
        root = np.arctan2(-c0, c1)  # c0 cos θ + c1 sin θ = 0
        out[n] = root % _TWO_PI
        out[n + 1] = (root + np.pi) % _TWO_PI
        n += 2
    return np.sort(out[:n])


@njit(cache=True)
def exact_sums(a_h, b_h, h_h, da, dh, L, R, dth, gl_x, gl_w, derivative):
    """(F_X, F_Y, M_X, M_Y) of the cavitated aligned short film, exact ζ integrals between
    the film's boundaries and Gauss–Legendre panels (no wider than ``dth``) on the arcs
    between its cuts; with ``derivative``, also ∂(row 0)/∂(x, y) at fixed limits (the
    pressure vanishes at them). Returns ``out`` (5, 4) and ``dout`` (4, 2)."""
    n_f = a_h.shape[0]
    out = np.zeros((n_f, 4))
    dout = np.zeros((4, 2))
    cut = cuts(a_h[0], b_h[0], 0.5 * L)
    n_c = cut.shape[0]
    for arc in range(max(n_c, 1)):
        lo = cut[arc] if n_c else 0.0
        hi = (cut[arc + 1] if arc + 1 < n_c else cut[0] + _TWO_PI) if n_c else _TWO_PI
        span = hi - lo
        if span <= 0.0:
            continue
        n = max(1, int(np.ceil(span / dth - 1e-9)))
        width = span / n
        half = 0.5 * width
        for k in range(n):
            mid = lo + (k + 0.5) * width
            for g in range(gl_x.shape[0]):
                _point(mid + half * gl_x[g], half * gl_w[g], a_h, b_h, h_h, da, dh, L, R,
                       derivative, out, dout)
    return out, dout


@njit(cache=True, inline="always")
def _point(th, w, a_h, b_h, h_h, da, dh, L, R, derivative, out, dout):
    """One quadrature point of :func:`exact_sums`, added to ``out`` (and ``dout``)."""
    half = 0.5 * L
    q = half * half
    third = 1.0 / 3.0  # (multiplications: this runs at ~300 points per film)
    cs = np.cos(th)
    sn = np.sin(th)
    a0 = a_h[0, 0] * cs + a_h[0, 1] * sn
    c0 = (b_h[0, 0] * cs + b_h[0, 1] * sn) * third
    # Where field 0 is positive: a0 + c0 ζ < 0.
    if c0 > 0.0:
        z1, z2 = -half, min(max(-a0 / c0, -half), half)
    elif c0 < 0.0:
        z1, z2 = min(max(-a0 / c0, -half), half), half
    else:
        z1, z2 = -half, (half if a0 < 0.0 else -half)
    s1, s2 = z1 * z1, z2 * z2
    i0 = z2 * (s2 * third - q) - z1 * (s1 * third - q)
    i1 = s2 * (0.25 * s2 - 0.5 * q) - s1 * (0.25 * s1 - 0.5 * q)
    i2 = z2 * s2 * (0.2 * s2 - q * third) - z1 * s1 * (0.2 * s1 - q * third)
    inv_h = 1.0 / (h_h[0] + h_h[1] * cs + h_h[2] * sn)
    scale = 0.5 * w * inv_h * inv_h * inv_h
    for k in range(a_h.shape[0]):
        a = a_h[k, 0] * cs + a_h[k, 1] * sn
        c = (b_h[k, 0] * cs + b_h[k, 1] * sn) * third
        col = (a * i0 + c * i1) * scale
        colz = (a * i1 + c * i2) * scale
        out[k, 0] -= R * col * cs
        out[k, 1] -= R * col * sn
        out[k, 2] += R * colz * sn
        out[k, 3] -= R * colz * cs
    if derivative:
        col = (a0 * i0 + c0 * i1) * scale
        colz = (a0 * i1 + c0 * i2) * scale
        for p in range(2):
            d_a = da[p, 0] * cs + da[p, 1] * sn
            rel = -3.0 * (dh[p, 0] + dh[p, 1] * cs + dh[p, 2] * sn) * inv_h  # of 1/h³
            dcol = d_a * i0 * scale + col * rel
            dcolz = d_a * i1 * scale + colz * rel
            dout[0, p] -= R * dcol * cs
            dout[1, p] -= R * dcol * sn
            dout[2, p] += R * dcolz * sn
            dout[3, p] -= R * dcolz * cs


@njit(cache=True)
def nodal_sums(a_h, b_h, h_h, da, dh, cos, sin, z, wz, dth, L, R, derivative):
    """The nodal rule's resultants of the cavitated aligned short film (clipped field 0,
    unit fields weighted as :func:`crankfilm.film.reynolds.gumbel_weight` does, 1/2 on
    the boundary); with ``derivative``, ∂(row 0)/∂(x, y) of the same masked sums.
    Returns ``out`` (5, 4) and ``dout`` (4, 2)."""
    n_f = a_h.shape[0]
    n_t, n_z = cos.shape[0], z.shape[0]
    p = np.empty((n_f, n_t, n_z))
    dp = np.zeros((2, n_t, n_z))
    # ζ profiles of the closed form, p = (a P2 + b P3)/h³ for f = a + b ζ
    P2 = np.empty(n_z)
    P3 = np.empty(n_z)
    for j in range(n_z):
        P2[j] = 0.5 * (z[j] * z[j] - 0.25 * L * L)
        P3[j] = (z[j] * z[j] * z[j] - 0.25 * L * L * z[j]) / 6.0
    pmax = 0.0
    for i in range(n_t):
        cs, sn = cos[i], sin[i]
        inv_h = 1.0 / (h_h[0] + h_h[1] * cs + h_h[2] * sn)
        inv = inv_h * inv_h * inv_h
        for k in range(n_f):
            a = (a_h[k, 0] * cs + a_h[k, 1] * sn) * inv
            b = (b_h[k, 0] * cs + b_h[k, 1] * sn) * inv
            for j in range(n_z):
                p[k, i, j] = a * P2[j] + b * P3[j]
        if derivative:  # b_0 does not move with (x, y): only a_0 and h do
            for q in range(2):
                d_a = (da[q, 0] * cs + da[q, 1] * sn) * inv
                rel = -3.0 * (dh[q, 0] + dh[q, 1] * cs + dh[q, 2] * sn) * inv_h
                for j in range(n_z):
                    dp[q, i, j] = d_a * P2[j] + p[0, i, j] * rel
        for j in range(n_z):
            pmax = max(pmax, abs(p[0, i, j]))
    tol = 1e-10 * pmax
    out = np.zeros((n_f, 4))
    dout = np.zeros((4, 2))
    wt = np.empty(n_z)  # the unit fields' weights
    wp = np.empty(n_z)  # the clipped film's
    for i in range(n_t):
        for j in range(n_z):
            v = p[0, i, j]
            wt[j] = 1.0 if v > tol else (0.5 if v >= -tol else 0.0)
            wp[j] = 1.0 if v > 0.0 else 0.0
        _add_column(out[0], p[0, i], wp, wz, z, cos[i], sin[i])
        for k in range(1, n_f):
            _add_column(out[k], p[k, i], wt, wz, z, cos[i], sin[i])
        if derivative:
            for q in range(2):
                _add_column(dout[:, q], dp[q, i], wt, wz, z, cos[i], sin[i])
    return out * (R * dth), dout * (R * dth)


@njit(cache=True, inline="always")
def _add_column(out, v, wt, wz, z, cs, sn):
    """One column's nodal sums (F_X, F_Y, M_X, M_Y) of the field ``v`` weighted by ``wt``,
    added to ``out``."""
    col = 0.0
    colz = 0.0
    for j in range(v.shape[0]):
        u = v[j] * wt[j] * wz[j]
        col += u
        colz += u * z[j]
    out[0] -= col * cs
    out[1] -= col * sn
    out[2] += colz * sn
    out[3] -= colz * cs
