"""Compiled kernels of the rough journal film's friction (numba).

:func:`couette_stress_factor` is φ_f, the Couette shear-stress factor of Gaussian
heights, node by node: the exact closed forms of
:func:`crankfilm.film.rough.flow_factors._phi_f` up to H = 6, their series in 1/z² beyond
(z = H/3), and from H = 30 the series' first seven terms, as
:func:`crankfilm.film.journal_contact._stress_factors` takes them. Its numpy twin is
:func:`crankfilm.film.journal_contact.couette_stress_factor_reference`.
:func:`rough_friction` is the film's friction torque and side leakage in one pass (twin:
:func:`crankfilm.film.journal_contact.rough_friction_reference`). The rough friction
runs at every film solve, where the numpy form's temporaries cost more than the
arithmetic.
"""

from __future__ import annotations

import numpy as np

from crankfilm.film._jit import njit
from crankfilm.film.rough._factor_kernels import mean_gap, phi_fp, phi_x


@njit(cache=True)
def _series(w, c, n):
    # Horner in w = 1/z² of Σ_{j<n} c_j w^j.
    val = c[n - 1]
    for j in range(n - 2, -1, -1):
        val = c[j] + w * val
    return val


@njit(cache=True)
def couette_stress_factor(H, c, eps, far, far_terms):
    """φ_f(H) [-] of every element of ``H`` (any shape, float64).

    Parameters
    ----------
    H : ndarray
        Film parameter h/σ [-].
    c : ndarray
        The series coefficients c_j of φ_f = (35/32) Σ c_j z^-2j.
    eps : float
        The height distribution's cut-off gap, as a share of 3σ.
    far : float
        H beyond which only ``far_terms`` terms of the series are summed.
    far_terms : int
    """
    flat = H.ravel()
    out = np.empty(flat.size)
    for i in range(flat.size):
        out[i] = _couette_point(flat[i], c, eps, far, far_terms)
    return out.reshape(H.shape)


@njit(cache=True)
def _couette_point(h, c, eps, far, far_terms):
    """φ_f at one film parameter ``h`` [-] (:func:`couette_stress_factor`)."""
    k = 35.0 / 32.0
    n = c.shape[0]
    if h > far:
        z = h / 3.0
        return k * _series(1.0 / (z * z), c, far_terms)
    z = max(h, 1e-12) / 3.0
    if z >= 2.0:
        return k * _series(1.0 / (z * z), c, n)
    one = 1.0 - z * z
    if z > 1.0:
        L = np.log((z + 1.0) / (z - 1.0))
        A = one**3 * L + z / 15.0 * (66.0 + z * z * (30.0 * z * z - 80.0))
        return k * z * A
    Ln = np.log((z + 1.0) / eps)
    P = -55.0 + z * (132.0 + z * (345.0 + z * (-160.0 + z * (-405.0
                                                          + z * (60.0 + 147.0 * z)))))
    A = one**3 * Ln + P / 60.0
    return k * z * A


@njit(cache=True)
def rough_friction(p, h, fill, wz, fs, sigma, c, eps, far, far_terms, fp_rows, py_rows,
                   shear_min, R, dth, dz, omega, mu):
    """Viscous friction torque [N m] and side leakage [m³/s] of a rough journal film.

    The arithmetic of :func:`crankfilm.film.journal_contact.rough_friction_reference` in
    one pass: ``fs`` is variance_ratio Φ_fs at max(H, ``shear_min``) (no rows: equal
    roughness), ``fp_rows``, ``py_rows`` the packed rows of φ_fp(γ) and φ_x(1/γ)
    (:mod:`crankfilm.film.rough._factor_kernels`).
    """
    nt, nn = h.shape
    torque = 0.0
    q = 0.0
    shear = mu * omega * R
    for i in range(nt):
        up = i + 1 if i + 1 < nt else 0
        row = 0.0
        for j in range(nn):
            H = h[i, j] / sigma
            # (φ_f + φ_fs)/h keeps its value at H = shear_min below it (finite at contact)
            Hs = max(H, shear_min)
            couette = _couette_point(Hs, c, eps, far, far_terms)
            if fs.shape[0]:
                couette = couette + fs[i, j]
            fp = phi_fp(Hs, fp_rows)[0]
            h_t = sigma * mean_gap(H)[0]
            dp_dth = (p[up, j] - p[i - 1, j]) / (2.0 * dth)
            tau = shear * fill[i, j] * couette / (sigma * Hs) + fp * h_t / (2.0 * R) * dp_dth
            row += tau * wz[j]
        torque += row
        # the side leakage: -φ_y h_T³/(12μ) ∂p/∂ζ at both ends, one-sided gradients
        g_hi = (3.0 * p[i, nn - 1] - 4.0 * p[i, nn - 2] + p[i, nn - 3]) / (2.0 * dz)
        g_lo = -(-3.0 * p[i, 0] + 4.0 * p[i, 1] - p[i, 2]) / (2.0 * dz)
        hi = sigma * mean_gap(h[i, nn - 1] / sigma)[0]
        lo = sigma * mean_gap(h[i, 0] / sigma)[0]
        q -= (phi_x(h[i, nn - 1] / sigma, py_rows)[0] * hi**3 * g_hi
              + phi_x(h[i, 0] / sigma, py_rows)[0] * lo**3 * g_lo)
    return R * R * dth * torque, R * dth * q / (12.0 * mu)
