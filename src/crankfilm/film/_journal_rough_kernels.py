"""Compiled kernel of the rough journal film's friction (numba).

:func:`couette_stress_factor` is φ_f, the Couette shear-stress factor of Gaussian
heights, node by node: the exact closed forms of
:func:`crankfilm.film.rough.flow_factors._phi_f` up to H = 6, their series in 1/z² beyond
(z = H/3), and from H = 30 the series' first seven terms, as
:func:`crankfilm.film.journal_contact._stress_factors` takes them. The rough friction
runs it at every film solve, where the numpy form's temporaries cost more than the
arithmetic. Its numpy twin is
:func:`crankfilm.film.journal_contact.couette_stress_factor_reference`.
"""

from __future__ import annotations

import numpy as np
from numba import njit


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
    k = 35.0 / 32.0
    flat = H.ravel()
    out = np.empty(flat.size)
    n = c.shape[0]
    for i in range(flat.size):
        h = flat[i]
        if h > far:
            z = h / 3.0
            out[i] = k * _series(1.0 / (z * z), c, far_terms)
            continue
        z = max(h, 1e-12) / 3.0
        if z >= 2.0:
            out[i] = k * _series(1.0 / (z * z), c, n)
        elif z > 1.0:
            L = np.log((z + 1.0) / (z - 1.0))
            one = 1.0 - z * z
            A = one**3 * L + z / 15.0 * (66.0 + z * z * (30.0 * z * z - 80.0))
            out[i] = k * z * A
        else:
            one = 1.0 - z * z
            Ln = np.log((z + 1.0) / eps)
            P = -55.0 + z * (132.0 + z * (345.0 + z * (-160.0 + z * (-405.0
                                                                  + z * (60.0 + 147.0 * z)))))
            A = one**3 * Ln + P / 60.0
            out[i] = k * z * A
    return out.reshape(H.shape)
