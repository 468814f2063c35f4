"""Asperity contact of two rough surfaces (Greenwood & Tripp 1970; Theory, "Asperity contact").

With the film parameter H = h/σ (h the nominal, smooth-surface gap) the asperities carry,
on the nominal area,

    p_c = K′ E′ F_{5/2}(H),     A_c / A = π² (σβη)² F₂(H),

with F_n(H) = (2π)^-½ ∫_H^∞ (s - H)ⁿ e^{-s²/2} ds, evaluated exactly (a compiled
quadrature, :mod:`._asperity_kernels`, and its numpy twin :func:`gt_integrals_reference`),
not by the common power-law fit. dF_n/dH = -n F_{n-1}, so ∂p_c/∂h = -(5/2) K′E′ F_{3/2}/σ.
The films evaluate them at every node of every solve, from a table of that quadrature
(:func:`gt_integrals_fast`, within 1e-12 of it; numpy twin :func:`gt_fast_reference`).
"""

from __future__ import annotations

import numpy as np

from crankfilm.film.rough import _asperity_kernels as _k
from crankfilm.film.rough.surface import Roughness

__all__ = ["asperity_fields", "asperity_pressure", "boundary_shear", "contact_area_ratio",
           "gt_fast_reference", "gt_integral", "gt_integrals", "gt_integrals_fast",
           "gt_integrals_reference"]

_ORDERS = (1.5, 2.0, 2.5)


def gt_integrals(H: np.ndarray) -> np.ndarray:
    """F_{3/2}(H), F₂(H), F_{5/2}(H), stacked on a new first axis, shape (3,) + H.shape [-].

    Parameters
    ----------
    H : array_like
        Film parameter h/σ [-]; exact for H ≥ -5 (below, the surfaces would be pressed
        through each other by five roughness heights), 0 above 12 (under 1e-30 of the
        value at contact).
    """
    H = np.asarray(H, dtype=float)
    flat = np.ascontiguousarray(H.ravel())
    out = _k.gt_integrals_flat(flat, _k.GL_X, _k.GL_W, _k.H_ZERO, _k.SPAN)
    return out.reshape((3,) + H.shape)


def gt_integrals_reference(H: np.ndarray) -> np.ndarray:
    """Numpy twin of :func:`gt_integrals` (the same quadrature, vectorised) [-]."""
    H = np.asarray(H, dtype=float)
    out = _k.quadrature(H.ravel(), (4, 5, 6)).reshape((3,) + H.shape)  # u^(2n+1)
    return np.where(H >= _k.H_ZERO, 0.0, out)


def gt_integrals_fast(H: np.ndarray) -> np.ndarray:
    """:func:`gt_integrals` from the compiled table of ln F_n (within 1e-12 relative), as
    the films evaluate them, shape (3,) + H.shape [-]."""
    H = np.asarray(H, dtype=float)
    flat = np.ascontiguousarray(H.ravel())
    out = _k.gt_fields_flat(flat, _k.GT_TABLE, _k.GL_X, _k.GL_W, _k.H_ZERO, _k.SPAN)
    return out.reshape((3,) + H.shape)


def gt_fast_reference(H: np.ndarray) -> np.ndarray:
    """Numpy twin of :func:`gt_integrals_fast` (the same table and Hermite basis) [-]."""
    H = np.asarray(H, dtype=float)
    tab, step = _k.GT_TABLE, _k.GT_STEP
    u = (np.clip(H, _k.GT_LOW, _k.H_ZERO) - _k.GT_LOW) / step
    i = np.minimum(u.astype(np.intp), tab.shape[2] - 2)
    t = u - i
    t2, t3 = t * t, t * t * t
    h00, h10, h01, h11 = 2 * t3 - 3 * t2 + 1, t3 - 2 * t2 + t, -2 * t3 + 3 * t2, t3 - t2
    ln_f = (h00 * tab[:, 0, i] + h10 * step * tab[:, 1, i] + h01 * tab[:, 0, i + 1]
            + h11 * step * tab[:, 1, i + 1])
    out = np.where(H < _k.GT_LOW, gt_integrals_reference(H), np.exp(ln_f))
    return np.where(H >= _k.H_ZERO, 0.0, out)


def gt_integral(n: float, H: np.ndarray) -> np.ndarray:
    """F_n(H) for n in {3/2, 2, 5/2} [-] (:func:`gt_integrals`)."""
    if n not in _ORDERS:
        raise ValueError(f"n = {n}: the Greenwood–Tripp integrals here are of order 3/2, 2 "
                         "and 5/2")
    return gt_integrals(H)[_ORDERS.index(n)]


def asperity_pressure(h: np.ndarray, surface: Roughness | None) -> tuple[np.ndarray, np.ndarray]:
    """Asperity contact pressure p_c on the nominal area and ∂p_c/∂h.

    Parameters
    ----------
    h : array_like
        Nominal (smooth-surface) gap [m].
    surface
        The film's surfaces; None or σ = 0: smooth, no contact.

    Returns
    -------
    p_c : ndarray
        Contact pressure [Pa], ≥ 0.
    dp_dh : ndarray
        Its derivative with respect to the gap [Pa/m], ≤ 0.
    """
    h = np.asarray(h, dtype=float)
    if surface is None or surface.sigma <= 0.0:
        return np.zeros_like(h), np.zeros_like(h)
    return asperity_fields(h, surface)


def asperity_fields(h: np.ndarray, surface: Roughness) -> tuple[np.ndarray, np.ndarray]:
    """p_c [Pa] and ∂p_c/∂h [Pa/m] of a rough film's gaps ``h`` [m]: one evaluation of
    the integrals (tabulated, :func:`gt_integrals_fast`) for value and derivative, only
    where H < 12 (0 above, to 1e-30)."""
    H = np.asarray(h, dtype=float) / surface.sigma
    live = H < _k.H_ZERO
    p, dp = np.zeros_like(H), np.zeros_like(H)
    if live.any():
        f = _k.gt_fields_flat(np.ascontiguousarray(H[live]), _k.GT_TABLE, _k.GL_X,
                              _k.GL_W, _k.H_ZERO, _k.SPAN)
        scale = surface.contact_scale
        p[live] = scale * f[2]
        dp[live] = -2.5 * scale / surface.sigma * f[0]
    return p, dp


def contact_area_ratio(h: np.ndarray, surface: Roughness | None) -> np.ndarray:
    """Real contact area per nominal area, A_c/A = π² (σβη)² F₂(h/σ) [-]."""
    h = np.asarray(h, dtype=float)
    if surface is None or surface.sigma <= 0.0:
        return np.zeros_like(h)
    return surface.area_scale * gt_integrals(h / surface.sigma)[1]


def boundary_shear(p_c: np.ndarray, speed: float | np.ndarray,
                   surface: Roughness | None) -> np.ndarray:
    """Boundary (asperity) shear stress, μ_b p_c tanh(u / u_s), along the sliding [Pa].

    Coulomb friction on the asperity load, regularised below the slip speed u_s so that
    it reverses smoothly where the sliding does (the piston's dead centres).

    Parameters
    ----------
    p_c : array_like
        Asperity pressure [Pa].
    speed : float or array_like
        Sliding speed of one surface on the other, signed [m/s].
    surface
        The film's surfaces (μ_b, u_s); None: no boundary shear.
    """
    p_c = np.asarray(p_c, dtype=float)
    if surface is None:
        return np.zeros_like(p_c)
    return surface.boundary_friction * p_c * np.tanh(np.asarray(speed) / surface.slip_speed)
