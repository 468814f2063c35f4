"""Asperity contact and rough-film friction of a journal bearing (Theory, "Mixed lubrication").

Where the nominal gap h falls to a few roughness heights the asperities carry the
Greenwood–Tripp pressure p_c(h) (:func:`crankfilm.film.rough.asperity_pressure`). It acts
on the journal like the film pressure: the same resultant integrals and quadrature
(:func:`crankfilm.film.loads.pressure_resultants`), and, being local, its position
derivative is the nodal ``∂p_c/∂h ∂h/∂q``, one more resultant per coordinate. The
asperities also carry the boundary shear ``μ_b p_c tanh(ωR/u_s)``, which adds to the
friction torque ``∬ τ R² dθ dζ`` and the power.

The Greenwood–Tripp integrals are evaluated once per film, and only at the nodes where
H = h/σ < 12 (above, every F_n is below 1e-30 of its value at contact: exactly 0 here).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from crankfilm.film.rough.asperity import asperity_fields
from crankfilm.film.rough.flow_factors import (
    SHEAR_MIN,
    along_flow_factor,
    mean_gap,
    shear_stress_factors,
)

__all__ = ["Contact", "contact", "rough_friction", "rough_friction_reference"]


@dataclass(frozen=True, eq=False)
class Contact:
    """The asperity contact of one journal film at one instant.

    Attributes
    ----------
    resultants : ndarray, shape (4,)
        (F_X, F_Y, M_X, M_Y) of the asperity pressure on the journal [N, N m].
    stiffness : ndarray, shape (4, 4)
        ∂resultants/∂(x, y, alpha, beta) [N/m, N/m, N/rad, N/rad; N m/m, ..., N m/rad].
    pressure : ndarray, shape (n_theta, n_axial + 1)
        p_c at the nodes [Pa].
    torque : float
        Boundary friction torque ∬ μ_b p_c tanh(ωR/u_s) R² dθ dζ [N m].
    """

    resultants: np.ndarray
    stiffness: np.ndarray
    pressure: np.ndarray
    torque: float


def contact(bearing, grid, h: np.ndarray, omega: float, unit: np.ndarray, resultants,
            wz: np.ndarray) -> Contact:
    """:class:`Contact` of a rough journal film with nodal gaps ``h`` [m] at speed ``omega``
    [rad/s]; ``unit`` the ∂h/∂q fields of the nodes (4, n_theta, n_axial + 1);
    ``resultants`` and ``wz`` the film's resultant integrals and axial weights [m]
    (:func:`crankfilm.film.loads.pressure_resultants`, passed in: the loads call this)."""
    s = bearing.surface
    p, dp = asperity_fields(h, s)
    if not p.any():
        zero = np.zeros(4)
        return Contact(zero, np.zeros((4, 4)), p, 0.0)
    both = resultants(np.concatenate([p[None], dp[None] * unit]), bearing, grid)
    dth = grid.dtheta
    R = bearing.radius
    mu_b = s.boundary_friction * np.tanh(omega * R / s.slip_speed)
    torque = float(mu_b * R * R * dth * (p @ wz).sum())
    return Contact(both[0], both[1:].T, p, torque)


def rough_friction(bearing, grid, p: np.ndarray, h: np.ndarray, fill: np.ndarray,
                   omega: float, viscosity: float, wz: np.ndarray) -> tuple[float, float]:
    """Viscous friction torque [N m] and side leakage [m³/s] of a rough film: one compiled
    pass (:func:`crankfilm.film._journal_rough_kernels.rough_friction`) of what
    :func:`rough_friction_reference`, its numpy twin, evaluates."""
    from crankfilm.film import _journal_rough_kernels as _k

    s = bearing.surface
    fs = _NO_ROWS
    if s.variance_ratio != 0.0:  # Φ_fs: numpy (no compiled form; not the default surfaces)
        Hs = np.maximum(h / s.sigma, SHEAR_MIN)
        with np.errstate(over="ignore"):  # Φ_fs's fit, evaluated (and discarded) past H = 7
            fs = s.variance_ratio * shear_stress_factors(Hs, s.pattern_ratio)[2]
    c = np.ascontiguousarray
    torque, leak = _k.rough_friction(
        c(p, dtype=float), c(h, dtype=float), c(fill, dtype=float), c(wz, dtype=float),
        c(fs, dtype=float), *_friction_constants(s), float(bearing.radius),
        float(grid.dtheta), float(bearing.length / grid.n_axial), float(omega),
        float(viscosity))
    return float(torque), float(leak)


#: ``fs`` of :func:`rough_friction`'s kernel on equal roughness (no shear-flow rows).
_NO_ROWS = np.zeros((0, 0))


@lru_cache(maxsize=16)
def _friction_constants(surface) -> tuple:
    """What the friction kernel needs of the surface, once per surface: σ, the φ_f series,
    its cut-off and far terms, the packed rows of φ_fp(γ) and φ_x(1/γ), SHEAR_MIN."""
    from crankfilm.film.rough import _factor_kernels as _fk
    from crankfilm.film.rough import flow_factors as ff

    g = float(surface.pattern_ratio)
    rows = (_fk.shear_pressure_rows(g), _fk.pressure_rows(1.0 / g))
    for a in rows:  # shared by every call on this surface
        a.flags.writeable = False
    return (float(surface.sigma), ff._C, float(ff._EPS), _FAR, _FAR_TERMS, *rows,
            float(SHEAR_MIN))


def rough_friction_reference(bearing, grid, p: np.ndarray, h: np.ndarray, fill: np.ndarray,
                             omega: float, viscosity: float,
                             wz: np.ndarray) -> tuple[float, float]:
    """Viscous friction torque [N m] and side leakage [m³/s] of a rough film, in numpy
    (the twin of :func:`rough_friction`'s kernel).

    ``τ = μωR θ (φ_f + φ_fs)/h + φ_fp (h/2R) ∂p/∂θ`` (the smooth film's sign convention,
    :mod:`crankfilm.film.loads`; φ_fs = variance_ratio Φ_fs), and the side leakage with the
    axial pressure-flow factor, ``-φ_y h³/(12μ) ∂p/∂ζ`` at both ends (same one-sided
    gradients as the smooth film's).
    """
    s = bearing.surface
    R = bearing.radius
    dth = grid.dtheta
    H = h / s.sigma
    # Where the nominal gap closes the Couette shear (φ_f + φ_fs)/h keeps its value at
    # H = SHEAR_MIN (φ_f ~ 1.7 H: finite as h -> 0) and the Poiseuille lever is h_T.
    Hs = np.maximum(H, SHEAR_MIN)
    phi_f, phi_fp = _stress_factors(Hs, s.pattern_ratio)
    couette = phi_f
    if s.variance_ratio != 0.0:
        with np.errstate(over="ignore"):  # Φ_fs's fit, evaluated (and discarded) past H = 7
            couette = couette + s.variance_ratio * shear_stress_factors(Hs, s.pattern_ratio)[2]
    h_t = s.sigma * mean_gap(H)[0]
    dp_dth = (np.roll(p, -1, axis=0) - np.roll(p, 1, axis=0)) / (2.0 * dth)
    tau = (viscosity * omega * R * fill * couette / (s.sigma * Hs)
           + phi_fp * h_t / (2.0 * R) * dp_dth)
    torque = float(R * R * dth * (tau @ wz).sum())
    dz = bearing.length / grid.n_axial
    phi_y = along_flow_factor(H[:, [0, -1]], 1.0 / s.pattern_ratio)[0]
    g_hi = (3.0 * p[:, -1] - 4.0 * p[:, -2] + p[:, -3]) / (2.0 * dz)
    g_lo = -(-3.0 * p[:, 0] + 4.0 * p[:, 1] - p[:, 2]) / (2.0 * dz)
    q = -(phi_y[:, 1] * h_t[:, -1] ** 3 * g_hi + phi_y[:, 0] * h_t[:, 0] ** 3 * g_lo)
    return torque, float(R * dth * q.sum() / (12.0 * viscosity))


def _stress_factors(H: np.ndarray, gamma: float) -> tuple[np.ndarray, np.ndarray]:
    """φ_f and φ_fp of :func:`~crankfilm.film.rough.shear_stress_factors`, the exact φ_f
    where H ≤ 30 and its series' first terms 1 + 1/H² ... beyond, where the two agree to
    rounding (this runs at every film solve: φ_f is compiled,
    :func:`crankfilm.film._journal_rough_kernels.couette_stress_factor`)."""
    from crankfilm.film._journal_rough_kernels import couette_stress_factor
    from crankfilm.film.rough import flow_factors as ff

    phi_f = couette_stress_factor(np.ascontiguousarray(H, dtype=float), ff._C, ff._EPS, _FAR,
                                  _FAR_TERMS)
    i, j, wt = ff._bracket(gamma)
    Hc = np.maximum(H, ff.FIT_MIN)

    def fp(k):
        d, r = ff._SHEAR_STRESS[k, 4:]
        return 1.0 - d * np.exp(-r * Hc)

    phi_fp = fp(i) if wt == 0.0 else ((1.0 - wt) * fp(i) + wt * fp(j))
    return phi_f, phi_fp


def couette_stress_factor_reference(H: np.ndarray) -> np.ndarray:
    """φ_f [-] as :func:`_stress_factors` takes it, in numpy: the twin of the compiled
    :func:`crankfilm.film._journal_rough_kernels.couette_stress_factor`."""
    from crankfilm.film.rough import flow_factors as ff

    H = np.asarray(H, dtype=float)
    phi_f = np.empty_like(H)
    near = H <= _FAR
    if near.any():
        phi_f[near] = ff._phi_f(H[near])[0]
    far = ~near
    if far.any():  # (35/32) Σ c_j z^-2j, z = H/3 ≥ 10: seven terms reach rounding
        w = (3.0 / H[far]) ** 2
        acc = np.full_like(w, ff._C[_FAR_TERMS - 1])
        for c in ff._C[_FAR_TERMS - 2::-1]:
            acc = c + w * acc
        phi_f[far] = 35.0 / 32.0 * acc
    return phi_f


#: Film parameter beyond which φ_f is taken from its series' leading terms, and how many.
_FAR = 30.0
_FAR_TERMS = 7
