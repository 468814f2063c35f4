"""Average flow in a rough film (Patir & Cheng 1978, 1979; Theory, "Rough-film flow").

For a film a few roughness heights thick, the Reynolds equation of the nominal gap h
takes flow factors:

    ∇·(φ h³ ∇p) = 6 μ U ∂h_T/∂x + 6 μ U σ ∂φ_s/∂x + 12 μ ∂h_T/∂t,

with φ_x along the sliding and φ_y across it (pressure-flow factors), φ_s the shear-flow
factor and h_T the mean gap. The shear stress on the surfaces is
``τ = μ U/h (φ_f ± φ_fs) - φ_fp (h/2) ∂p/∂x``.

The factors are Patir & Cheng's fitted forms for Gaussian roughness, tabulated for the
Peklenik numbers γ = 1/9, 1/6, 1/3, 1, 3, 6, 9; between two tabulated γ a factor is
interpolated linearly in ln γ. The fits hold for H ≥ 1 (at smaller H the factor of the
most transverse pattern turns negative): below, each factor keeps its H = 1 value. φ_f
and h_T are exact for Gaussian heights. Every function returns the factor and its
derivative with respect to H, for the Newton matrices and the step tangents.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

__all__ = ["FIT_MIN", "GAMMAS", "SHEAR_MIN", "along_flow_factor", "mean_gap",
           "pressure_flow_factors", "shear_flow_factor", "shear_stress_factors"]

#: Tabulated Peklenik numbers γ.
GAMMAS = np.array([1 / 9, 1 / 6, 1 / 3, 1.0, 3.0, 6.0, 9.0])
#: Smallest H of the fitted forms; below, a factor keeps its value there.
FIT_MIN = 1.0
#: Film parameter below which the rough films' Couette shear (φ_f + φ_fs)/h keeps its
#: value (φ_f ~ 1.7 H, so the shear is finite where the nominal gap closes) [-].
SHEAR_MIN = 0.05

# Pressure-flow factor φ_x = 1 - C e^{-rH} (γ ≤ 1), 1 + C H^{-r} (γ > 1): (C, r).
_PRESSURE = np.array([[1.48, 0.42], [1.38, 0.42], [1.18, 0.42], [0.90, 0.56],
                      [0.225, 1.5], [0.520, 1.5], [0.870, 1.5]])
# Shear-flow factor Φ_s = A1 H^a1 e^{-a2 H + a3 H²} (H ≤ 5), A2 e^{-0.25 H} (H > 5).
_SHEAR_FLOW = np.array([[2.046, 1.12, 0.78, 0.03, 1.856], [1.962, 1.08, 0.77, 0.03, 1.754],
                        [1.858, 1.01, 0.76, 0.03, 1.561], [1.899, 0.98, 0.92, 0.05, 1.126],
                        [1.560, 0.85, 1.13, 0.08, 0.556], [1.290, 0.62, 1.09, 0.08, 0.388],
                        [1.011, 0.54, 1.07, 0.08, 0.295]])
# Shear-stress factors Φ_fs = A3 H^a4 e^{-a5 H + a6 H²} (H ≤ 7, else 0) and
# φ_fp = 1 - D e^{-sH}: (A3, a4, a5, a6, D, s).
_SHEAR_STRESS = np.array([[14.1, 2.45, 2.30, 0.10, 1.51, 0.52],
                          [13.4, 2.42, 2.30, 0.10, 1.51, 0.54],
                          [12.3, 2.32, 2.30, 0.10, 1.47, 0.58],
                          [11.1, 2.31, 2.38, 0.11, 1.40, 0.66],
                          [9.8, 2.25, 2.80, 0.18, 0.98, 0.79],
                          [10.1, 2.25, 2.90, 0.18, 0.97, 0.91],
                          [8.7, 2.15, 2.97, 0.18, 0.73, 0.91]])
#: Smallest gap of the Gaussian height distribution's cut-off in φ_f, as a share of 3σ.
_EPS = 1.0 / 300.0


@lru_cache(maxsize=64)
def _bracket(gamma: float) -> tuple[int, int, float]:
    """Table rows around γ and the weight of the upper one (linear in ln γ)."""
    lg = np.log(GAMMAS)
    x = float(np.clip(np.log(gamma), lg[0], lg[-1]))
    i = int(min(np.searchsorted(lg, x, side="right") - 1, len(lg) - 2))
    return i, i + 1, (x - lg[i]) / (lg[i + 1] - lg[i])


def _blend(gamma: float, row_value):
    """Interpolate ``row_value(i) -> (value, derivative)`` between the rows around γ."""
    i, j, w = _bracket(gamma)
    (a, da), (b, db) = row_value(i), row_value(j)
    return (1.0 - w) * a + w * b, (1.0 - w) * da + w * db


def _clip(H):
    H = np.asarray(H, dtype=float)
    return np.maximum(H, FIT_MIN), H > FIT_MIN


def _phi_x_row(i: int, Hc, live):
    c, r = _PRESSURE[i]
    if GAMMAS[i] <= 1.0:
        e = c * np.exp(-r * Hc)
        return 1.0 - e, np.where(live, r * e, 0.0)
    p = c * Hc ** (-r)
    return 1.0 + p, np.where(live, -r * p / Hc, 0.0)


def pressure_flow_factors(H: np.ndarray, gamma: float = 1.0):
    """Pressure-flow factors along (φ_x) and across (φ_y) the sliding, and dφ/dH.

    Parameters
    ----------
    H : array_like
        Film parameter h/σ [-].
    gamma : float
        Peklenik number γ of the roughness, along the sliding [-].

    Returns
    -------
    phi_x, dphi_x, phi_y, dphi_y : ndarray
        φ_y(H, γ) = φ_x(H, 1/γ) [-, per unit H].
    """
    Hc, live = _clip(H)
    px, dpx = _blend(gamma, lambda i: _phi_x_row(i, Hc, live))
    py, dpy = _blend(1.0 / gamma, lambda i: _phi_x_row(i, Hc, live))
    return px, dpx, py, dpy


def along_flow_factor(H: np.ndarray, gamma: float = 1.0):
    """φ_x(H, γ) and dφ_x/dH alone (:func:`pressure_flow_factors` gives φ_x and φ_y), the
    table rows with no weight skipped (one row at a tabulated γ): the films call it at
    every solve. φ_y(H, γ) = φ_x(H, 1/γ)."""
    Hc, live = _clip(H)
    i, j, w = _bracket(gamma)
    if w in (0.0, 1.0):
        return _phi_x_row(i if w == 0.0 else j, Hc, live)
    return _blend(gamma, lambda k: _phi_x_row(k, Hc, live))


def shear_flow_factor(H: np.ndarray, gamma: float = 1.0):
    """Shear-flow factor Φ_s(H, γ) of Patir & Cheng and dΦ_s/dH [-].

    φ_s = (σ₁² - σ₂²)/σ² Φ_s, surface 1 the moving one.
    """
    Hc, live = _clip(H)

    def row(i):
        a1, e1, e2, e3, a2 = _SHEAR_FLOW[i]
        low = a1 * Hc**e1 * np.exp(-e2 * Hc + e3 * Hc**2)
        dlow = low * (e1 / Hc - e2 + 2.0 * e3 * Hc)
        high = a2 * np.exp(-0.25 * Hc)
        near = Hc <= 5.0
        return (np.where(near, low, high),
                np.where(live, np.where(near, dlow, -0.25 * high), 0.0))

    return _blend(gamma, row)


def _phi_f(H):
    """Couette shear-stress factor φ_f of Gaussian heights (exact) and dφ_f/dH."""
    H = np.asarray(H, dtype=float)
    z = np.atleast_1d(np.maximum(H, 1e-12) / 3.0)
    k = 35.0 / 32.0
    far = z > 1.0
    zf = np.where(far, z, 2.0)  # each branch on its own range (no log of a negative)
    zn = np.where(far, 0.5, z)
    # z > 1 (H > 3)
    L = np.log((zf + 1.0) / (zf - 1.0))
    onef = 1.0 - zf * zf
    A_f = onef**3 * L + zf / 15.0 * (66.0 + zf * zf * (30.0 * zf * zf - 80.0))
    dA_f = (-6.0 * zf * onef**2 * L + 2.0 * onef**2
            + (66.0 + 150.0 * zf**4 - 240.0 * zf * zf) / 15.0)
    # z ≤ 1 (H ≤ 3)
    onen = 1.0 - zn * zn
    Ln = np.log((zn + 1.0) / _EPS)
    P = -55.0 + zn * (132.0 + zn * (345.0 + zn * (-160.0 + zn * (-405.0
                                                             + zn * (60.0 + 147.0 * zn)))))
    dP = 132.0 + zn * (690.0 + zn * (-480.0 + zn * (-1620.0 + zn * (300.0 + 882.0 * zn))))
    A_n = onen**3 * Ln + P / 60.0
    dA_n = -6.0 * zn * onen**2 * Ln + onen**3 / (zn + 1.0) + dP / 60.0
    A, dA = np.where(far, A_f, A_n), np.where(far, dA_f, dA_n)
    f, df = k * z * A, k * (A + z * dA) / 3.0
    # Beyond z = 2 the closed form cancels large terms: its series in 1/z² instead,
    # φ_f = (35/32) Σ c_j z^-2j with c_j = 2 Σ_k binom(3, k)(-1)^k / (2j + 2k + 1).
    big = z >= 2.0
    if big.any():  # Horner in w = 1/z² for the value and for Σ j c_j w^j
        zb = z[big]
        w = 1.0 / (zb * zb)
        val, der = np.full_like(w, _C[-1]), np.full_like(w, (_SERIES - 1) * _C[-1])
        for j in range(_SERIES - 2, -1, -1):
            val = _C[j] + w * val
            der = j * _C[j] + w * der
        f[big] = k * val
        df[big] = k * (-2.0 * der / zb) / 3.0
    return f, df


_SERIES = 30
_C = np.array([2.0 * (1 / (2 * j + 1) - 3 / (2 * j + 3) + 3 / (2 * j + 5) - 1 / (2 * j + 7))
               for j in range(_SERIES)])


def shear_stress_factors(H: np.ndarray, gamma: float = 1.0):
    """Shear-stress factors φ_f, Φ_fs, φ_fp and their H-derivatives.

    τ = μU/h (φ_f ± φ_fs) - φ_fp (h/2) ∂p/∂x, with φ_fs = (σ₁² - σ₂²)/σ² Φ_fs.

    Returns
    -------
    phi_f, dphi_f, Phi_fs, dPhi_fs, phi_fp, dphi_fp : ndarray [-, per unit H]
    """
    f, df = _phi_f(H)
    Hc, live = _clip(H)

    def fs_row(i):
        a3, e4, e5, e6 = _SHEAR_STRESS[i, :4]
        v = np.where(Hc <= 7.0, a3 * Hc**e4 * np.exp(-e5 * Hc + e6 * Hc**2), 0.0)
        return v, np.where(live, v * (e4 / Hc - e5 + 2.0 * e6 * Hc), 0.0)

    def fp_row(i):
        d, s = _SHEAR_STRESS[i, 4:]
        e = d * np.exp(-s * Hc)
        return 1.0 - e, np.where(live, s * e, 0.0)

    fs, dfs = _blend(gamma, fs_row)
    fp, dfp = _blend(gamma, fp_row)
    return f, df, fs, dfs, fp, dfp


def mean_gap(H: np.ndarray):
    """Mean gap of Gaussian heights h_T/σ = H Φ(H) + ϕ(H), and its derivative Φ(H).

    Φ, ϕ: the standard normal distribution and density. h_T → h as H grows, and stays
    positive (σ/√(2π) at H = 0) where the nominal gap closes. Above H = 8.3 it equals H
    to rounding (ϕ < 1e-15), and is returned as H without evaluating erf.

    Returns
    -------
    gap, dgap, d2gap : ndarray
        h_T/σ and its first two H-derivatives [-].
    """
    H = np.asarray(H, dtype=float)
    near = H < _GAP_EXACT
    if near.all():
        return _mean_gap(H)
    gap, dgap, d2gap = H.copy(), np.ones_like(H), np.zeros_like(H)
    if near.any():
        gap[near], dgap[near], d2gap[near] = _mean_gap(H[near])
    return gap, dgap, d2gap


#: Film parameter above which the mean gap is the nominal one to rounding [-].
_GAP_EXACT = 8.3


def _mean_gap(H: np.ndarray):
    from scipy.special import erf  # here: scipy.special costs 0.2 s to import

    cdf = 0.5 * (1.0 + erf(H / np.sqrt(2.0)))
    pdf = np.exp(-0.5 * H * H) / np.sqrt(2.0 * np.pi)
    return H * cdf + pdf, cdf, pdf
