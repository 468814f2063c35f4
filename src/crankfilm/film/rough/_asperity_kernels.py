"""Compiled Greenwood–Tripp integrals (numba); :mod:`crankfilm.film.rough.asperity` holds
the numpy twins and the public functions.

Two evaluations: the quadrature (:func:`gt_point`, 40 exponentials per film parameter),
the definition; and a cubic Hermite table of ln F_n on knots 1/128 apart (:func:`gt_fast`,
one exponential per integral), built from that quadrature with the exact slopes
dF_n/dH = -n F_{n-1}, for the film kernels, which evaluate the integrals at every node of
every solve. The table is within 1e-12 of the quadrature (relative; 6e-13 measured) on
``GT_LOW <= H < H_ZERO``; below ``GT_LOW`` :func:`gt_fast` is the quadrature.
"""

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
#: First knot of the table of ln F_n [-] (an accepted film has H > -3).
GT_LOW = -5.0
#: Knot spacing of the table [-]: the Hermite error of ln F_n, ~ step⁴/384 max|(ln F)⁗|,
#: is then at the quadrature's rounding.
GT_STEP = 1.0 / 128.0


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


def quadrature(H: np.ndarray, powers: tuple[int, ...]) -> np.ndarray:
    """(2π)^-½ ∫_0^u_max 2 u^k exp(-(u² + H)²/2) du for each power ``k`` (= 2n + 1, F_n)
    at each ``H`` (1-D): the rule of :func:`gt_point` for any order, in numpy, shape
    (len(powers), n). The numpy twin of the quadrature and the table's source."""
    h = H[:, None]
    u2 = np.where(h >= 0.0, -h + np.sqrt(h * h + SPAN), -h + np.sqrt(SPAN))
    half = 0.5 * np.sqrt(u2)
    u = half * (1.0 + GL_X)
    g = GL_W * np.exp(-0.5 * (u * u + h) ** 2)
    c = 2.0 / np.sqrt(2.0 * np.pi) * half[:, 0]
    return np.stack([c * (g * u**k).sum(-1) for k in powers])


def gt_table() -> np.ndarray:
    """ln F_n and d ln F_n/dH (= -n F_{n-1}/F_n) for n = 3/2, 2, 5/2 at the knots
    ``GT_LOW + GT_STEP i`` up to ``H_ZERO``, shape (3, 2, knots), read-only."""
    knots = int(round((H_ZERO - GT_LOW) / GT_STEP)) + 1
    H = GT_LOW + GT_STEP * np.arange(knots)
    f = quadrature(H, (2, 3, 4, 5, 6))  # F_1/2, F_1, F_3/2, F_2, F_5/2
    out = np.empty((3, 2, knots))
    for k, n in enumerate((1.5, 2.0, 2.5)):
        out[k, 0] = np.log(f[k + 2])
        out[k, 1] = -n * f[k] / f[k + 2]
    out.flags.writeable = False
    return out


#: The table of :func:`gt_fast` (built once, at import: a few milliseconds).
GT_TABLE = gt_table()


@njit(cache=True)
def _ln_f(tab, k, i, h00, h10, h01, h11):
    return (h00 * tab[k, 0, i] + h10 * GT_STEP * tab[k, 1, i] + h01 * tab[k, 0, i + 1]
            + h11 * GT_STEP * tab[k, 1, i + 1])


@njit(cache=True)
def gt_hermite(h, tab):
    """F_{3/2}, F₂ and F_{5/2} at ``GT_LOW <= h < H_ZERO`` from the table ``tab``
    (:data:`GT_TABLE`): cubic Hermite in ln F_n, then its exponential."""
    u = (h - GT_LOW) / GT_STEP
    i = min(int(u), tab.shape[2] - 2)
    t = u - i
    t2 = t * t
    t3 = t2 * t
    h00, h10, h01, h11 = 2 * t3 - 3 * t2 + 1, t3 - 2 * t2 + t, -2 * t3 + 3 * t2, t3 - t2
    return (math.exp(_ln_f(tab, 0, i, h00, h10, h01, h11)),
            math.exp(_ln_f(tab, 1, i, h00, h10, h01, h11)),
            math.exp(_ln_f(tab, 2, i, h00, h10, h01, h11)))


@njit(cache=True)
def gt_fast(h, tab, x_g, w_g, span):
    """F_{3/2}, F₂ and F_{5/2} of ``h < H_ZERO``: the table from ``GT_LOW`` on, the
    quadrature below (surfaces pressed more than five roughness heights together)."""
    if h >= GT_LOW:
        return gt_hermite(h, tab)
    return gt_point(h, x_g, w_g, span)


@njit(cache=True)
def gt_fields_flat(H, tab, x_g, w_g, h_zero, span):
    """:func:`gt_integrals_flat` by :func:`gt_fast`, shape (3, n)."""
    n = H.shape[0]
    out = np.zeros((3, n))
    for i in range(n):
        if H[i] >= h_zero:
            continue
        out[0, i], out[1, i], out[2, i] = gt_fast(H[i], tab, x_g, w_g, span)
    return out
