"""Compiled Greenwood–Tripp integrals (numba); :mod:`crankfilm.film.rough.asperity` holds
the numpy twin and the public functions."""

from __future__ import annotations

import math

import numpy as np

from crankfilm.film._jit import njit

#: Gauss–Legendre points of the u-integral (t = u² makes the integrand smooth at t = 0).
GAUSS_POINTS = 40
GL_X, GL_W = np.polynomial.legendre.leggauss(GAUSS_POINTS)
#: Above this film parameter every F_n is below 1e-30 of its value at H = 0: returned as 0.
H_ZERO = 12.0
#: The u-range ends where the integrand has fallen by e^-50 from its largest value.
SPAN = 100.0


@njit(cache=True, fastmath=False)
def gt_point(h, x_g, w_g, span):
    """F_{3/2}, F₂ and F_{5/2} of one film parameter ``h < H_ZERO`` (see
    :func:`gt_integrals_flat`), for the kernels that evaluate them node by node."""
    c = 2.0 / math.sqrt(2.0 * math.pi)
    u2 = -h + math.sqrt(h * h + span) if h >= 0.0 else -h + math.sqrt(span)
    half = 0.5 * math.sqrt(u2)
    s3 = 0.0
    s4 = 0.0
    s5 = 0.0
    for k in range(x_g.shape[0]):
        u = half * (1.0 + x_g[k])
        uu = u * u
        a = uu + h
        g = w_g[k] * math.exp(-0.5 * a * a) * u * uu * uu  # u^(2n+1), n = 2
        s3 += g / u  # n = 3/2
        s4 += g
        s5 += g * u  # n = 5/2
    return c * half * s3, c * half * s4, c * half * s5


@njit(cache=True, fastmath=False)
def gt_integrals_flat(H, x_g, w_g, h_zero, span):
    """F_{3/2}, F₂ and F_{5/2} of each film parameter ``H`` (1-D), shape (3, n).

    F_n(H) = (2π)^-½ ∫_0^∞ 2 u^{2n+1} exp(-(u² + H)²/2) du (t = u² in the definition),
    by Gauss–Legendre on [0, u_max] with u_max² = -H + √(H² + span) (H ≥ 0) or
    -H + √span (H < 0); 0 from ``h_zero`` on.
    """
    n = H.shape[0]
    out = np.zeros((3, n))
    for i in range(n):
        if H[i] >= h_zero:
            continue
        out[0, i], out[1, i], out[2, i] = gt_point(H[i], x_g, w_g, span)
    return out
