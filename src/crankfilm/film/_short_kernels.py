"""Compiled kernel of the short-bearing columns (numba), out of :mod:`crankfilm.film._kernels`."""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, fastmath=True, inline="always")
def _gauss_point(z, j, x_g, w_g, h_lo, h_slope):
    """Gauss point of interval j: ζ - ζ_0, the weight of 1/h³ there, and h."""
    half = 0.5 * (z[j + 1] - z[j])
    u = 0.5 * (z[j + 1] + z[j]) - z[0] + half * x_g
    h = h_lo + h_slope * u
    return u, half * w_g / (h * h * h), h


@njit(cache=True, fastmath=True)
def short_columns(h_lo, h_slope, f_lo, f_slope, z, gl_x, gl_w):
    """Short-bearing pressure of tilted columns: ``(h³ p')' = f`` with p = 0 at both ends.

    Per column ``i`` the film is ``h = h_lo[i] + h_slope[i] u`` and each source field
    ``f_k = f_lo[k, i] + f_slope[k, i] u`` with ``u = ζ - z[0]``; then
    ``p = I1 + c I0`` with ``I1 = ∫ F/h³``, ``I0 = ∫ 1/h³``, ``F = ∫ f`` (exact), and
    Gauss–Legendre points ``gl_x``/``gl_w`` on every grid interval.

    Returns
    -------
    p : ndarray, shape (n_f, n_t, n_z)
    """
    n_f, n_t = f_lo.shape
    n_z = z.shape[0]
    p = np.zeros((n_f, n_t, n_z))
    i1 = np.empty(n_z)
    for i in range(n_t):
        for k in range(n_f):
            a0 = f_lo[k, i]
            a1 = f_slope[k, i]
            s0 = 0.0
            s1 = 0.0
            i1[0] = 0.0
            for j in range(n_z - 1):
                for g in range(gl_x.shape[0]):
                    u, w, _ = _gauss_point(z, j, gl_x[g], gl_w[g], h_lo[i], h_slope[i])
                    s0 += w
                    s1 += (a0 * u + 0.5 * a1 * u * u) * w
                i1[j + 1] = s1
                p[k, i, j + 1] = s0  # I0 so far; combined below
            c = -s1 / s0
            for j in range(1, n_z - 1):
                p[k, i, j] = i1[j] + c * p[k, i, j]
            p[k, i, n_z - 1] = 0.0
    return p


@njit(cache=True, fastmath=True)
def short_columns_tangent(h_lo, h_slope, f_lo, f_slope, dh_lo, dh_slope, df_lo, df_slope, z,
                          gl_x, gl_w):
    """Pressure of field 0 of :func:`short_columns` and its derivatives (forward mode).

    ``dh_lo``, ``dh_slope``, ``df_lo``, ``df_slope`` (n_q, n_t) are the derivatives of the
    column data per unit of each parameter q; every accumulation of the quadrature is
    differentiated alongside (dual numbers by hand), so the result is the exact
    derivative of the same discrete formula. Loops over columns and Gauss points, like
    :func:`short_columns`; the complex step through :func:`crankfilm.film.short_bearing._tilted`
    is its test twin.

    Returns
    -------
    p : ndarray, shape (n_t, n_z)
    dp : ndarray, shape (n_q, n_t, n_z)
    """
    n_q, n_t = dh_lo.shape
    n_z = z.shape[0]
    p = np.zeros((n_t, n_z))
    dp = np.zeros((n_q, n_t, n_z))
    i0 = np.empty(n_z)
    i1 = np.empty(n_z)
    di0 = np.empty((n_q, n_z))
    di1 = np.empty((n_q, n_z))
    ds0 = np.empty(n_q)
    ds1 = np.empty(n_q)
    for i in range(n_t):
        a0 = f_lo[i]
        a1 = f_slope[i]
        s0 = 0.0
        s1 = 0.0
        ds0[:] = 0.0
        ds1[:] = 0.0
        i0[0] = 0.0
        i1[0] = 0.0
        di0[:, 0] = 0.0
        di1[:, 0] = 0.0
        for j in range(n_z - 1):
            for g in range(gl_x.shape[0]):
                u, w, h = _gauss_point(z, j, gl_x[g], gl_w[g], h_lo[i], h_slope[i])
                F = a0 * u + 0.5 * a1 * u * u
                s0 += w
                s1 += F * w
                for k in range(n_q):
                    dw = -3.0 * w * (dh_lo[k, i] + dh_slope[k, i] * u) / h
                    dF = df_lo[k, i] * u + 0.5 * df_slope[k, i] * u * u
                    ds0[k] += dw
                    ds1[k] += dF * w + F * dw
            i0[j + 1] = s0
            i1[j + 1] = s1
            for k in range(n_q):
                di0[k, j + 1] = ds0[k]
                di1[k, j + 1] = ds1[k]
        c = -s1 / s0
        for j in range(1, n_z - 1):
            p[i, j] = i1[j] + c * i0[j]
        for k in range(n_q):
            dc = -(ds1[k] * s0 - s1 * ds0[k]) / (s0 * s0)
            for j in range(1, n_z - 1):
                dp[k, i, j] = di1[k, j] + dc * i0[j] + c * di0[k, j]
    return p, dp
