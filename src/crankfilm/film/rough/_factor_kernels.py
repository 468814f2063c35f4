"""Compiled Patir–Cheng factors and mean gap at one film parameter (numba).

Scalar versions, node by node, of :mod:`crankfilm.film.rough.flow_factors` (the numpy
twin) for the films' compiled kernels. The table rows around the case's Peklenik number
and their weight in ln γ come packed in small arrays (:func:`pressure_rows`,
:func:`shear_flow_rows`, :func:`shear_pressure_rows`), computed once per surface.
"""

from __future__ import annotations

import math

import numpy as np

from crankfilm.film._jit import njit
from crankfilm.film.rough import flow_factors as _ff

#: Film parameter above which the mean gap is the nominal one to rounding [-].
GAP_EXACT = 8.3


def pressure_rows(gamma: float) -> np.ndarray:
    """φ_x(γ) packed for :func:`phi_x`: (C, r, power law?) of the rows i, j and the
    weight of j, shape (7,)."""
    i, j, w = _ff._bracket(float(gamma))
    rows = [[*_ff._PRESSURE[k], 0.0 if _ff.GAMMAS[k] <= 1.0 else 1.0] for k in (i, j)]
    return np.array([*rows[0], *rows[1], w])


def shear_flow_rows(gamma: float) -> np.ndarray:
    """Φ_s(γ) packed for :func:`shear_flow`: the rows i, j (5 each) and the weight of j."""
    i, j, w = _ff._bracket(float(gamma))
    return np.array([*_ff._SHEAR_FLOW[i], *_ff._SHEAR_FLOW[j], w])


def shear_pressure_rows(gamma: float) -> np.ndarray:
    """φ_fp(γ) packed for :func:`phi_fp`: (D, s) of the rows i, j and the weight of j."""
    i, j, w = _ff._bracket(float(gamma))
    return np.array([*_ff._SHEAR_STRESS[i, 4:], *_ff._SHEAR_STRESS[j, 4:], w])


#: Coefficients of the series of φ_f in 1/z² beyond z = 2 (:func:`phi_f_far`).
SERIES = _ff._C.copy()


@njit(cache=True)
def _phi_x_row(c, r, power, hc, live):
    if power == 0.0:
        e = c * math.exp(-r * hc)
        return 1.0 - e, r * e if live else 0.0
    p = c * hc ** (-r)
    return 1.0 + p, -r * p / hc if live else 0.0


@njit(cache=True)
def phi_x(H, rows):
    """φ_x and dφ_x/dH at ``H`` from :func:`pressure_rows` (φ_y: the rows of 1/γ)."""
    hc = max(H, 1.0)
    live = H > 1.0
    w = rows[6]
    # At a tabulated γ one row has no weight: skipped (the blend is that row exactly).
    if w == 0.0:
        return _phi_x_row(rows[0], rows[1], rows[2], hc, live)
    if w == 1.0:
        return _phi_x_row(rows[3], rows[4], rows[5], hc, live)
    a, da = _phi_x_row(rows[0], rows[1], rows[2], hc, live)
    b, db = _phi_x_row(rows[3], rows[4], rows[5], hc, live)
    return (1.0 - w) * a + w * b, (1.0 - w) * da + w * db


@njit(cache=True)
def _shear_flow_row(rows, k, hc, live):
    a1, e1, e2, e3, a2 = rows[k], rows[k + 1], rows[k + 2], rows[k + 3], rows[k + 4]
    if hc <= 5.0:
        low = a1 * hc**e1 * math.exp(-e2 * hc + e3 * hc**2)
        return low, low * (e1 / hc - e2 + 2.0 * e3 * hc) if live else 0.0
    high = a2 * math.exp(-0.25 * hc)
    return high, -0.25 * high if live else 0.0


@njit(cache=True)
def shear_flow(H, rows):
    """Φ_s and dΦ_s/dH at ``H`` from :func:`shear_flow_rows`."""
    hc = max(H, 1.0)
    live = H > 1.0
    w = rows[10]
    k0, k1 = np.int64(0), np.int64(5)  # not literals: one compiled _shear_flow_row, not two
    if w == 0.0:
        return _shear_flow_row(rows, k0, hc, live)
    if w == 1.0:
        return _shear_flow_row(rows, k1, hc, live)
    a, da = _shear_flow_row(rows, k0, hc, live)
    b, db = _shear_flow_row(rows, k1, hc, live)
    return (1.0 - w) * a + w * b, (1.0 - w) * da + w * db


@njit(cache=True)
def mean_gap(H):
    """h_T/σ and its first two H-derivatives at ``H`` (exactly H, 1, 0 from 8.3 on)."""
    if H >= GAP_EXACT:
        return H, 1.0, 0.0
    cdf = 0.5 * (1.0 + math.erf(H / math.sqrt(2.0)))
    pdf = math.exp(-0.5 * H * H) / math.sqrt(2.0 * math.pi)
    return H * cdf + pdf, cdf, pdf


@njit(cache=True)
def phi_f_far(H, series):
    """φ_f and dφ_f/dH from its series in 1/z² (z = H/3 ≥ 2, i.e. H ≥ 6)."""
    z = max(H, 1e-12) / 3.0
    w = 1.0 / (z * z)
    n = series.shape[0]
    val = series[n - 1]
    der = (n - 1) * series[n - 1]
    for j in range(n - 2, -1, -1):
        val = series[j] + w * val
        der = j * series[j] + w * der
    k = 35.0 / 32.0
    return k * val, k * (-2.0 * der / z) / 3.0


@njit(cache=True)
def phi_fp(H, rows):
    """φ_fp and dφ_fp/dH at ``H`` from :func:`shear_pressure_rows`."""
    hc = max(H, 1.0)
    live = H > 1.0
    e = rows[0] * math.exp(-rows[1] * hc)
    a, da = 1.0 - e, rows[1] * e if live else 0.0
    e = rows[2] * math.exp(-rows[3] * hc)
    b, db = 1.0 - e, rows[3] * e if live else 0.0
    w = rows[4]
    return (1.0 - w) * a + w * b, (1.0 - w) * da + w * db


@njit(cache=True)
def shear_table(H, tab, step):
    """φ_f + φ_fs, its H-derivative, φ_fp and its H-derivative at ``0 ≤ H < 40`` from the
    cubic Hermite table of :func:`crankfilm.film.skirt_rough.shear_factors`."""
    u = H / step
    i = min(int(u), tab.shape[2] - 2)
    t = u - i
    t2, t3 = t * t, t * t * t
    h00, h10, h01, h11 = 2 * t3 - 3 * t2 + 1, t3 - 2 * t2 + t, -2 * t3 + 3 * t2, t3 - t2
    d00, d10, d01, d11 = 6 * t2 - 6 * t, 3 * t2 - 4 * t + 1, -6 * t2 + 6 * t, 3 * t2 - 2 * t
    y0, y1 = tab[0, 0, i], tab[1, 0, i + 1]
    m0, m1 = tab[0, 1, i] * step, tab[1, 1, i + 1] * step
    c = h00 * y0 + h10 * m0 + h01 * y1 + h11 * m1
    dc = (d00 * y0 + d10 * m0 + d01 * y1 + d11 * m1) / step
    y0, y1 = tab[0, 2, i], tab[1, 2, i + 1]
    m0, m1 = tab[0, 3, i] * step, tab[1, 3, i + 1] * step
    fp = h00 * y0 + h10 * m0 + h01 * y1 + h11 * m1
    dfp = (d00 * y0 + d10 * m0 + d01 * y1 + d11 * m1) / step
    return c, dc, fp, dfp
