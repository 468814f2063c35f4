"""The journal film on rough surfaces (Patir–Cheng average flow; Theory, "Mixed lubrication").

With ``JournalBearing.surface`` rough (σ > 0) the Reynolds equation of the nominal gap h
(:mod:`crankfilm.film.journal`) becomes

    (1/R²) ∂/∂θ(φ_x h_T³ ∂p/∂θ) + ∂/∂ζ(φ_y h_T³ ∂p/∂ζ)
        = 6 μ ω ∂h_T/∂θ + 6 μ ω σ ∂φ_s/∂θ + 12 μ ∂h_T/∂t,

sliding circumferential: φ_x (along) on the θ faces, φ_y (across) on the axial faces,
γ = ``surface.pattern_ratio``; h_T the mean gap and φ_s = ``variance_ratio`` Φ_s
(:mod:`crankfilm.film.rough.flow_factors`). The source stays conservative (differences of
face values, as the smooth film's); ∂h_T/∂t = (dh_T/dh) ∂h/∂t at the nodes, so the
unit-velocity fields are the smooth ones times dh_T/dh. Under JFO the Couette flux of
face i+1/2 is ``6 μ ω (h_T + σ φ_s) θ_i / Δθ`` and the content h_T θ.

Every field comes with its derivative per unit position (for the exact stiffness and
tangents): d(φ h_T³)/dh = φ' h_T³/σ + 3 φ h_T² dh_T/dh,
d(h_T + σφ_s)/dh = dh_T/dh + variance_ratio Φ_s′,
and the squeeze ``12 μ (dh_T/dh) ∂h/∂t(v)`` moves with d²h_T/dh² = ϕ(H)/σ.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from crankfilm.film import _journal_face_kernels as _k
from crankfilm.film.rough import _factor_kernels as _fk
from crankfilm.film.rough.flow_factors import along_flow_factor, mean_gap, shear_flow_factor
from crankfilm.film.rough.surface import Roughness

__all__ = ["FaceFactors", "face_factors", "face_factors_reference", "gap_factors",
           "rough_couette", "rough_position_fields", "rough_position_fields_reference",
           "rough_sources", "rough_sources_reference"]


@dataclass(frozen=True, eq=False)
class FaceFactors:
    """Rough-film factors of one journal film at one position.

    Attributes
    ----------
    gt, ga : ndarray
        Conductance factors φ_x h_T³ (θ faces) and φ_y h_T³ (axial faces) [m³]: the
        pressure flow on the mean gap (h_T -> h as H grows; positive where h closes).
    dgt, dga : ndarray
        Their derivatives with respect to h [m²].
    couette : ndarray
        h_T + σ φ_s on the θ faces [m]: what the Couette flow carries per unit ωR/2.
    dcouette : ndarray
        Its derivative with respect to h [-].
    slope, curvature : ndarray
        dh_T/dh [-] and d²h_T/dh² [1/m] at the nodes.
    """

    gt: np.ndarray
    ga: np.ndarray
    dgt: np.ndarray
    dga: np.ndarray
    couette: np.ndarray
    dcouette: np.ndarray
    slope: np.ndarray
    curvature: np.ndarray


@lru_cache(maxsize=16)
def _constants(surface: Roughness) -> tuple:
    """What :func:`face_factors`'s kernel needs of the surface, once per surface: σ, the
    table rows around γ and 1/γ (φ_x, φ_y) and of Φ_s with their weights in ln γ, and
    the variance ratio."""
    g = float(surface.pattern_ratio)
    rows = (_fk.pressure_rows(g), _fk.pressure_rows(1.0 / g), _fk.shear_flow_rows(g))
    for a in rows:  # shared by every call on this surface
        a.flags.writeable = False
    return (float(surface.sigma), *rows, float(surface.variance_ratio))


def face_factors(surface: Roughness, h_tf: np.ndarray, h_af: np.ndarray,
                 h: np.ndarray) -> FaceFactors:
    """The :class:`FaceFactors` of the gaps on the θ faces ``h_tf``, the axial faces ``h_af``
    and the nodes ``h`` [m].

    One compiled pass (:func:`crankfilm.film._journal_face_kernels.face_factors`); the
    numpy twin is :func:`face_factors_reference`.
    """
    T, A, N = _k.face_factors(np.ascontiguousarray(h_tf, dtype=float),
                              np.ascontiguousarray(h_af, dtype=float),
                              np.ascontiguousarray(h, dtype=float), *_constants(surface))
    return FaceFactors(gt=T[_k.T_GT], ga=A[_k.A_GA], dgt=T[_k.T_DGT], dga=A[_k.A_DGA],
                       couette=T[_k.T_COUETTE], dcouette=T[_k.T_DCOUETTE],
                       slope=N[_k.N_SLOPE], curvature=N[_k.N_CURVATURE])


def face_factors_reference(surface: Roughness, h_tf: np.ndarray, h_af: np.ndarray,
                           h: np.ndarray) -> FaceFactors:
    """:func:`face_factors` in numpy (the twin of its compiled kernel)."""
    s, g = surface.sigma, surface.pattern_ratio
    H_tf, H_af = h_tf / s, h_af / s
    px, dpx = along_flow_factor(H_tf, g)
    py, dpy = along_flow_factor(H_af, 1.0 / g)  # φ_y(H, γ) = φ_x(H, 1/γ)
    c, dc, _ = mean_gap(H_tf)
    couette, dcouette = s * c, dc
    if surface.variance_ratio != 0.0:  # equal roughness: no shear flow
        fs, dfs = shear_flow_factor(H_tf, g)
        couette = couette + s * surface.variance_ratio * fs
        dcouette = dcouette + surface.variance_ratio * dfs
    _, slope, d2 = mean_gap(h / s)
    # The pressure flow on the mean gap, φ h_T³: h_T -> h as H grows and stays positive
    # where the nominal gap closes (the asperities then carry the load).
    ht, dht = s * c, dc
    ha, dha, _ = mean_gap(H_af)
    ha = s * ha
    h3t, h3a = ht**3, ha**3
    return FaceFactors(gt=px * h3t, ga=py * h3a, dgt=dpx / s * h3t + 3.0 * px * ht**2 * dht,
                       dga=dpy / s * h3a + 3.0 * py * ha**2 * dha, couette=couette,
                       dcouette=dcouette, slope=slope, curvature=d2 / s)


def gap_factors(surface: Roughness, h: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """h_T [m], dh_T/dh [-] and d²h_T/dh² [1/m] of the nodal gaps ``h`` [m]."""
    g, dg, d2 = mean_gap(h / surface.sigma)
    return surface.sigma * g, dg, d2 / surface.sigma


def rough_sources(ff: FaceFactors, unit: np.ndarray, velocities: np.ndarray, omega: float,
                  viscosity: float, dtheta: float) -> np.ndarray:
    """Source fields of the rough film, shape (5, n_θ, n_ζ): field 0 at the state, 1-4 per
    unit of (dx, dy, dalpha, dbeta) (``unit`` the smooth ∂h/∂t fields, (4, n_θ, n_ζ)).

    One compiled pass (:func:`crankfilm.film._journal_face_kernels.rough_sources`); the
    numpy twin is :func:`rough_sources_reference`.
    """
    c = np.ascontiguousarray
    return _k.rough_sources(c(ff.couette, dtype=float), c(ff.slope, dtype=float),
                            c(unit, dtype=float), c(velocities, dtype=float),
                            6.0 * viscosity * omega / dtheta, 12.0 * viscosity)


def rough_sources_reference(ff: FaceFactors, unit: np.ndarray, velocities: np.ndarray,
                            omega: float, viscosity: float, dtheta: float) -> np.ndarray:
    """:func:`rough_sources` in numpy (the twin of its compiled kernel)."""
    f = np.empty((unit.shape[0] + 1,) + unit.shape[1:])
    np.multiply(12.0 * viscosity * ff.slope, unit, out=f[1:])
    f[0] = rough_couette(ff.couette, omega, viscosity, dtheta, difference=True)
    f[0] += np.tensordot(velocities, f[1:], axes=1)
    return f


def rough_couette(face: np.ndarray, omega: float, viscosity: float, dtheta: float,
                  difference: bool = False) -> np.ndarray:
    """``6 μ ω face / Δθ`` (the JFO Couette coefficient), or with ``difference`` its
    difference across each node's control volume (the Reynolds wedge source)."""
    k = 6.0 * viscosity * omega / dtheta
    if difference:
        return k * (face - np.roll(face, 1, axis=0))
    return k * face


def rough_position_fields(ff: FaceFactors, u_tf: np.ndarray, u_af: np.ndarray,
                          u_n: np.ndarray, velocities: np.ndarray, unit: np.ndarray,
                          omega: float, viscosity: float, scale_t: float, scale_a: float,
                          dtheta: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """∂(gt, ga, f_0)/∂q of the rough film for the position unit fields ``u_tf`` (θ faces),
    ``u_af`` (axial faces), ``u_n`` (nodes), each (n_q, ...); ``scale_t``, ``scale_a`` the
    conductances' 1/(RΔθ)², 1/Δζ²; ``unit`` the four ∂h/∂t unit fields at the nodes.

    One compiled pass (:func:`crankfilm.film._journal_face_kernels.position_fields`); the
    numpy twin is :func:`rough_position_fields_reference`.
    """
    c = np.ascontiguousarray
    return _k.position_fields(c(ff.dgt, dtype=float), c(ff.dga, dtype=float),
                              c(ff.dcouette, dtype=float), c(ff.curvature, dtype=float),
                              c(u_tf, dtype=float), c(u_af, dtype=float),
                              c(u_n, dtype=float), c(velocities, dtype=float),
                              c(unit, dtype=float), 6.0 * viscosity * omega, float(dtheta),
                              12.0 * viscosity, float(scale_t), float(scale_a))


def rough_position_fields_reference(ff: FaceFactors, u_tf: np.ndarray, u_af: np.ndarray,
                                    u_n: np.ndarray, velocities: np.ndarray,
                                    unit: np.ndarray, omega: float, viscosity: float,
                                    scale_t: float, scale_a: float,
                                    dtheta: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`rough_position_fields` in numpy (the twin of its compiled kernel)."""
    dgt = ff.dgt * u_tf * scale_t
    dga = ff.dga * u_af * scale_a
    dc = ff.dcouette * u_tf
    df = 6.0 * viscosity * omega * (dc - np.roll(dc, 1, axis=1)) / dtheta
    # The squeeze 12 μ (dh_T/dh) ∂h/∂t(v) moves with the gap where the journal moves.
    dhdt = np.tensordot(velocities, unit, axes=1)
    if np.any(dhdt):
        df = df + 12.0 * viscosity * ff.curvature * dhdt * u_n
    return dgt, dga, df
