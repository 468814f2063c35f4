"""Compiled Patir–Cheng factors and film-problem fields of the rough journal film (numba).

:func:`face_factors` evaluates every field of
:class:`crankfilm.film.journal_rough.FaceFactors` (the conductance factors φ h_T³ on the
θ and axial faces, the Couette gap h_T + σ φ_s on the θ faces, dh_T/dh and d²h_T/dh² at
the nodes, with their h-derivatives) point by point from the scalar kernels of
:mod:`crankfilm.film.rough._factor_kernels`, which the skirt film shares: the formulas
are written once. :func:`rough_sources` and :func:`position_fields` make the film
problem's source fields and the position derivatives of the conductances and source
from them; :func:`journal_gap` is the film thickness of the nodes or faces (smooth or rough).
Every finite rough journal solve runs them, where the numpy forms'
temporaries cost more than the arithmetic. Their numpy twins are
:func:`crankfilm.film.journal_rough.face_factors_reference`,
:func:`~crankfilm.film.journal_rough.rough_sources_reference` and
:func:`~crankfilm.film.journal_rough.rough_position_fields_reference` and
:func:`crankfilm.film.journal.gap_reference`.
"""

from __future__ import annotations

import numpy as np

from crankfilm.film._jit import njit
from crankfilm.film.rough._factor_kernels import mean_gap, phi_x, shear_flow

#: Rows of the θ-face block of :func:`face_factors`.
T_GT, T_DGT, T_COUETTE, T_DCOUETTE = range(4)
#: Rows of its axial-face block and of its node block.
A_GA, A_DGA = range(2)
N_SLOPE, N_CURVATURE = range(2)


@njit(cache=True)
def journal_gap(clearance, x, y, alpha, beta, c, s, z):
    """h = C - (x + ζ β) cos θ - (y - ζ α) sin θ [m] on (θ, ζ): ``c``, ``s`` cos θ and
    sin θ as (n_θ, 1), ``z`` ζ (n_ζ,) [m]; the numpy twin's operations in its order."""
    n, m = c.shape[0], z.shape[0]
    out = np.empty((n, m))
    for i in range(n):
        ci = c[i, 0]
        si = s[i, 0]
        for j in range(m):
            out[i, j] = clearance - (x + z[j] * beta) * ci - (y - z[j] * alpha) * si
    return out


@njit(cache=True)
def _conductance(h, sigma, rows):
    """φ h_T³ [m³], its h-derivative [m²] and (h_T/σ, dh_T/dh) at the gap ``h`` [m]."""
    H = h / sigma
    phi, dphi = phi_x(H, rows)
    g, dg, _ = mean_gap(H)
    ht = sigma * g
    h3 = ht**3
    return phi * h3, dphi / sigma * h3 + 3.0 * phi * ht**2 * dg, g, dg


@njit(cache=True)
def face_factors(h_tf, h_af, h, sigma, px, py, sf, vr):
    """The rough journal film's factors at the θ faces, axial faces and nodes.

    Parameters
    ----------
    h_tf, h_af, h : ndarray
        Nominal gaps at the θ faces, the axial faces and the nodes [m].
    sigma : float
        Combined roughness σ [m].
    px, py, sf : ndarray
        :func:`~crankfilm.film.rough._factor_kernels.pressure_rows` of γ and of 1/γ and
        :func:`~crankfilm.film.rough._factor_kernels.shear_flow_rows` of γ.
    vr : float
        Variance ratio [-] (0: no shear flow).

    Returns
    -------
    T : ndarray, shape (4,) + h_tf.shape
        Rows ``T_*``: φ_x h_T³ [m³], its h-derivative [m²], h_T + σ φ_s [m], its
        h-derivative [-].
    A : ndarray, shape (2,) + h_af.shape
        Rows ``A_*``: φ_y h_T³ [m³] and its h-derivative [m²].
    N : ndarray, shape (2,) + h.shape
        Rows ``N_*``: dh_T/dh [-] and d²h_T/dh² [1/m].
    """
    T = np.empty((4,) + h_tf.shape)
    A = np.empty((2,) + h_af.shape)
    N = np.empty((2,) + h.shape)
    for i in range(h_tf.shape[0]):
        for j in range(h_tf.shape[1]):
            gt, dgt, g, dg = _conductance(h_tf[i, j], sigma, px)
            T[T_GT, i, j] = gt
            T[T_DGT, i, j] = dgt
            c, dc = sigma * g, dg
            if vr != 0.0:  # equal roughness: no shear flow
                fs, dfs = shear_flow(h_tf[i, j] / sigma, sf)
                c, dc = c + sigma * vr * fs, dc + vr * dfs
            T[T_COUETTE, i, j] = c
            T[T_DCOUETTE, i, j] = dc
    for i in range(h_af.shape[0]):
        for j in range(h_af.shape[1]):
            ga, dga, _, _ = _conductance(h_af[i, j], sigma, py)
            A[A_GA, i, j] = ga
            A[A_DGA, i, j] = dga
    for i in range(h.shape[0]):
        for j in range(h.shape[1]):
            _, dg, d2 = mean_gap(h[i, j] / sigma)
            N[N_SLOPE, i, j] = dg
            N[N_CURVATURE, i, j] = d2 / sigma
    return T, A, N


@njit(cache=True)
def rough_sources(couette, slope, unit, v, k_couette, k_squeeze):
    """Source fields of the rough film, shape (5, n_θ, n_ζ): field 0 at the state (the
    wedge ``k_couette`` times the difference of the θ faces' ``couette`` across each node,
    plus the squeeze at the velocities ``v``), 1-4 the squeeze ``k_squeeze`` dh_T/dh per
    unit of (dx, dy, dalpha, dbeta) (``unit`` the smooth ∂h/∂t fields, (4, n_θ, n_ζ))."""
    nq, nt, nn = unit.shape
    f = np.empty((nq + 1, nt, nn))
    for i in range(nt):
        for j in range(nn):
            s = k_squeeze * slope[i, j]
            acc = 0.0
            for q in range(nq):
                u = s * unit[q, i, j]
                f[q + 1, i, j] = u
                acc += v[q] * u
            f[0, i, j] = k_couette * (couette[i, j] - couette[i - 1, j]) + acc
    return f


@njit(cache=True)
def position_fields(dgt, dga, dcouette, curvature, u_tf, u_af, u_n, v, unit, k_wedge,
                    dtheta, k_squeeze, scale_t, scale_a):
    """∂(gt, ga, f_0)/∂q of the rough film for the position unit fields ``u_tf``, ``u_af``,
    ``u_n`` (n_q, ...): the factors' h-derivatives times the unit fields, the wedge
    ``k_wedge``/Δθ times the difference of the θ faces' Couette derivative across each
    node and, where the journal moves, the squeeze ``k_squeeze`` d²h_T/dh² ∂h/∂t(v)."""
    nq = u_tf.shape[0]
    nt, nn = dcouette.shape
    out_t = np.empty(u_tf.shape)
    out_a = np.empty(u_af.shape)
    df = np.empty(u_tf.shape)
    dhdt = np.zeros((nt, nn))
    moving = False
    for i in range(nt):
        for j in range(nn):
            acc = 0.0
            for k in range(unit.shape[0]):
                acc += v[k] * unit[k, i, j]
            dhdt[i, j] = acc
            moving = moving or acc != 0.0
    for q in range(nq):
        for i in range(nt):
            for j in range(nn):
                out_t[q, i, j] = dgt[i, j] * u_tf[q, i, j] * scale_t
                wedge = dcouette[i, j] * u_tf[q, i, j] - dcouette[i - 1, j] * u_tf[q, i - 1, j]
                d = k_wedge * wedge / dtheta
                if moving:  # the squeeze moves with the gap where the journal moves
                    d = d + k_squeeze * curvature[i, j] * dhdt[i, j] * u_n[q, i, j]
                df[q, i, j] = d
            for j in range(u_af.shape[2]):
                out_a[q, i, j] = dga[i, j] * u_af[q, i, j] * scale_a
    return out_t, out_a, df
