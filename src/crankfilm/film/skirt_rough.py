"""Rough skirt film (Theory, "Mixed lubrication"): Patir–Cheng average flow and
Greenwood–Tripp asperity contact on the skirt.

With H = h/σ (h the nominal gap of :mod:`crankfilm.film.skirt_geometry`) the skirt's
Reynolds equation takes the pressure-flow factors φ_x (axial faces: the bore slides
along x′) and φ_y (circumferential faces) in its conductances, the Couette flux on the
mean gap plus the shear flow, ``V_p (h_T + σ φ_s)/2`` (φ_s = variance_ratio Φ_s), and
the squeeze on h_T. The shear stress on the skirt is
``τ = μ V_p/h (φ_f + φ_fs) - φ_fp (h/2) ∂p/∂x′`` (the Couette part times θ under jfo).

The asperities carry p_c(h) (:func:`crankfilm.film.rough.asperity.asperity_pressure`)
with the same resultants as the film pressure, and a boundary shear
``μ_b p_c tanh(V_p/u_s)`` along +x′ like the Couette shear. Both depend on the position
only, through h: their derivatives are local, ``∂p_c/∂h ∂h/∂q``.

Every coefficient is evaluated once per geometry, with its derivative with respect to h,
in one compiled pass that also gives the Reynolds problem (:func:`rough_film`; the
Greenwood–Tripp integrals only where H < 12); the numpy twins are in
:mod:`crankfilm.film._skirt_twin`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from crankfilm.film import _skirt_kernels as _k
from crankfilm.film.rough import _asperity_kernels as _ak
from crankfilm.film.rough import _factor_kernels as _fk
from crankfilm.film.rough.flow_factors import shear_stress_factors
from crankfilm.film.rough.surface import Roughness
from crankfilm.film.skirt_geometry import _Geometry, cosines


@dataclass(frozen=True)
class RoughGeometry:
    """Rough-film coefficients of one skirt geometry; every ``d*`` is ∂/∂h [per m].

    Attributes
    ----------
    surface : Roughness
    phi_t, dphi_t : ndarray, shape (n_t, n_x + 1)
        φ_y at the circumferential faces [-].
    phi_a, dphi_a : ndarray, shape (n_t, n_x)
        φ_x at the axial faces [-].
    cond_t, dcond_t, cond_a, dcond_a : ndarray
        Conductance factors φ h_T³ of the circumferential and axial faces [m³] and their
        h-derivatives [m²]: the pressure flow on the mean gap, positive where the
        nominal gap closes (h_T → h as H grows).
    gap_a, dgap_a : ndarray, shape (n_t, n_x)
        Couette gap h_T + σ φ_s at the axial faces [m].
    gap_n, dgap_n, d2gap_n : ndarray, shape (n_t, n_x + 1)
        Mean gap h_T at the nodes [m] and its first two h-derivatives.
    shear, dshear : ndarray
        (φ_f + φ_fs)/h at the nodes [1/m].
    dlever : ndarray
        ∂(φ_fp h)/∂h at the nodes [-] (the lever itself is the geometry's ``lever``).
    p_c, dp_c : ndarray
        Asperity pressure [Pa] and ∂p_c/∂h [Pa/m] at the nodes.
    edge_phi, edge_gap, edge_cond : ndarray, shape (n_t, 2) or None
        φ_x, the Couette gap h_T + σ φ_s and φ_x h_T³ at the top and bottom edge nodes
        [-, m, m³] (for the edge flows; None from the numpy twin).
    """

    surface: Roughness
    phi_t: np.ndarray
    dphi_t: np.ndarray
    phi_a: np.ndarray
    dphi_a: np.ndarray
    cond_t: np.ndarray
    dcond_t: np.ndarray
    cond_a: np.ndarray
    dcond_a: np.ndarray
    gap_a: np.ndarray
    dgap_a: np.ndarray
    gap_n: np.ndarray
    dgap_n: np.ndarray
    d2gap_n: np.ndarray
    shear: np.ndarray
    dshear: np.ndarray
    dlever: np.ndarray
    p_c: np.ndarray
    dp_c: np.ndarray
    edge_phi: np.ndarray | None = None
    edge_gap: np.ndarray | None = None
    edge_cond: np.ndarray | None = None


@lru_cache(maxsize=16)
def _constants(surface: Roughness) -> tuple:
    """What the rough-film kernel needs of the surface, once per surface: the table rows
    around its γ (and 1/γ for φ_y) with their weights in ln γ, the shear-stress table."""
    g, vr = float(surface.pattern_ratio), float(surface.variance_ratio)
    rows = (_fk.pressure_rows(g), _fk.pressure_rows(1.0 / g), _fk.shear_flow_rows(g))
    fp = _fk.shear_pressure_rows(g)
    for a in (*rows, fp):  # shared by every call on this surface
        a.flags.writeable = False
    return (*rows, vr, fp, _shear_table(g, vr), float(_TABLE_H[1]), _fk.SERIES,
            float(surface.contact_scale), _ak.GT_TABLE, _ak.GL_X, _ak.GL_W, float(_ak.SPAN),
            float(_ak.H_ZERO))


def rough_film(surface: Roughness, geo: _Geometry, width: float, mu: float, v: np.ndarray,
               v_p: float) -> tuple[_Geometry, np.ndarray, np.ndarray, np.ndarray]:
    """``geo`` with its rough-film coefficients and lever φ_fp h, and the rough Reynolds
    problem's conductances gt, ga and source fields (3, n_t, n_x + 1) (``width`` = R Δθ
    [m], ``mu`` [Pa s], ``v`` (ė_t, ė_b) [m/s], ``v_p`` [m/s]).

    One compiled pass (:func:`crankfilm.film._skirt_kernels.rough_film`); the numpy twin
    is :func:`crankfilm.film._skirt_twin.rough_film_reference`.
    """
    N, T, A, E = _k.rough_film(geo.h, geo.h_tf, geo.h_af, geo.shape_n, float(surface.sigma),
                               *_constants(surface), float(width), float(geo.dx), float(mu),
                               float(v[0]), float(v[1]), float(v_p))
    rg = RoughGeometry(
        surface=surface, phi_t=T[_k.T_PHI], dphi_t=T[_k.T_DPHI], phi_a=A[_k.A_PHI],
        dphi_a=A[_k.A_DPHI], cond_t=T[_k.T_COND], dcond_t=T[_k.T_DCOND],
        cond_a=A[_k.A_COND], dcond_a=A[_k.A_DCOND], gap_a=A[_k.A_GAP], dgap_a=A[_k.A_DGAP],
        gap_n=N[_k.N_GAP], dgap_n=N[_k.N_DGAP], d2gap_n=N[_k.N_D2GAP], shear=N[_k.N_SHEAR],
        dshear=N[_k.N_DSHEAR], dlever=N[_k.N_DLEVER], p_c=N[_k.N_PC], dp_c=N[_k.N_DPC],
        edge_phi=E[0], edge_gap=E[1], edge_cond=E[2])
    out = _Geometry(x=geo.x, dx=geo.dx, h=geo.h, h_tf=geo.h_tf, h_af=geo.h_af,
                    shape_n=geo.shape_n, shape_tf=geo.shape_tf, shape_af=geo.shape_af,
                    slope=geo.slope, lever=N[_k.N_LEVER], rough=rg)
    return out, T[_k.T_G], A[_k.A_G], N[_k.N_F:_k.N_F + 3]

#: Knots of the shear-stress factor tables (:func:`shear_factors`) [-].
_TABLE_H = np.linspace(0.0, 40.0, 8001)


@lru_cache(maxsize=16)
def _shear_table(gamma: float, variance_ratio: float) -> np.ndarray:
    """φ_f + φ_fs, φ_fp and their H-derivatives just right (row 0) and just left (row 1)
    of each knot, shape (2, 4, knots): the fits' kinks (H = 1) and the end of Φ_fs
    (H = 7) are knots, so each interval is smooth from its own sides."""
    out = []
    for side in (1e-9, -1e-9):
        f, df, fs, dfs, fp, dfp = shear_stress_factors(_TABLE_H + side, gamma)
        out.append(np.stack([f + variance_ratio * fs, df + variance_ratio * dfs, fp, dfp]))
    out = np.stack(out)
    out.flags.writeable = False
    return out


def shear_factors(H: np.ndarray, gamma: float, variance_ratio: float):
    """φ_f + φ_fs, its H-derivative, φ_fp and its H-derivative at ``H`` [-].

    The exact factors (:func:`~crankfilm.film.rough.flow_factors.shear_stress_factors`,
    a series of thirty terms per node) cost several times a film solve on a fine grid:
    on 0 ≤ H < 40 they come from a cubic Hermite interpolant on knots 0.005 apart of
    the exact values and slopes (within 2e-9 in value; the derivative returned is the
    interpolant's own, so value and slope stay consistent), elsewhere exact.
    """
    tab = _shear_table(float(gamma), float(variance_ratio))
    step = _TABLE_H[1]
    inside = (H >= 0.0) & (H < _TABLE_H[-1])
    if not inside.all():
        with np.errstate(over="ignore", invalid="ignore"):  # the fits far beyond H = 7
            f, df, fs, dfs, fp, dfp = shear_stress_factors(H, gamma)
        exact = (f + variance_ratio * fs, df + variance_ratio * dfs, fp, dfp)
        if not inside.any():
            return exact
    u = np.where(inside, H, 0.0) / step
    i = np.minimum(u.astype(np.intp), _TABLE_H.size - 2)
    t = u - i
    t2, t3 = t * t, t * t * t
    h00, h10, h01, h11 = 2 * t3 - 3 * t2 + 1, t3 - 2 * t2 + t, -2 * t3 + 3 * t2, t3 - t2
    d00, d10, d01, d11 = 6 * t2 - 6 * t, 3 * t2 - 4 * t + 1, -6 * t2 + 6 * t, 3 * t2 - 2 * t
    out = []
    for k in (0, 2):
        y0, y1 = tab[0, k][i], tab[1, k][i + 1]
        m0, m1 = tab[0, k + 1][i] * step, tab[1, k + 1][i + 1] * step
        out += [h00 * y0 + h10 * m0 + h01 * y1 + h11 * m1,
                (d00 * y0 + d10 * m0 + d01 * y1 + d11 * m1) / step]
    if not inside.all():
        out = [np.where(inside, a, b) for a, b in zip(out, exact, strict=True)]
    return tuple(out)


def conductances(geo: _Geometry, width: float):
    """gt, ga of the rough film and their q-derivatives (2, ...) (``width`` = R Δθ)."""
    rg = geo.rough
    ct, ca = 1.0 / width**2, 1.0 / geo.dx**2
    gt, ga = rg.cond_t * ct, rg.cond_a * ca
    dgt = (rg.dcond_t * ct) * geo.shape_tf
    dga = (rg.dcond_a * ca) * geo.shape_af
    return gt, ga, dgt, dga


def _node_difference(face: np.ndarray, dx: float) -> np.ndarray:
    """(face_{j+1/2} - face_{j-1/2})/Δx′ at the interior nodes, 0 on the edges."""
    out = np.zeros(face.shape[:-1] + (face.shape[-1] + 1,))
    out[..., 1:-1] = (face[..., 1:] - face[..., :-1]) / dx
    return out


def reynolds_source_derivative(geo: _Geometry, mu: float, v: np.ndarray,
                               v_p: float) -> np.ndarray:
    """∂f_0/∂(e_t, e_b) of :func:`reynolds_sources`, shape (2, n_t, n_x + 1)."""
    rg = geo.rough
    couette = 6.0 * mu * v_p * _node_difference(rg.dgap_a * geo.shape_af, geo.dx)
    rate = v[0] * geo.shape_n[0] + v[1] * geo.shape_n[1]
    return couette + (12.0 * mu * rg.d2gap_n * rate) * geo.shape_n


@dataclass(frozen=True)
class ContactLoads:
    """The asperities' loads on the piston and their position derivatives.

    Attributes
    ----------
    force : float
        Lateral asperity force [N] (sign as the film force).
    moment : float
        Its moment about the centre of mass, normal and boundary-friction parts [N m].
    friction : float
        Boundary friction F_b,X along +X [N] (as F_f,X).
    stiffness : ndarray, shape (2, 2)
        ∂(force, moment)/∂(e_t, e_b) [N/m, N].
    friction_q : ndarray, shape (2,)
        ∂friction/∂(e_t, e_b) [N/m].
    min_parameter : float
        Smallest h/σ over the engaged film [-].
    """

    force: float
    moment: float
    friction: float
    stiffness: np.ndarray
    friction_q: np.ndarray
    min_parameter: float


def contact_loads(par, geo: _Geometry, v_p: float) -> ContactLoads:
    """Asperity force, moment and boundary friction of ``geo`` (``par``: PistonParams).

    Compiled (:func:`crankfilm.film._skirt_kernels.contact_sums`); the numpy twin is
    :func:`crankfilm.film._skirt_twin.contact_loads_reference`.
    """
    rg, s = geo.rough, geo.rough.surface
    slide = s.boundary_friction * math.tanh(v_p / s.slip_speed)  # τ_b = slide p_c along +x′
    out = _k.contact_sums(rg.p_c, rg.dp_c, geo.shape_n, geo.x, float(geo.dx),
                          float(par.com), float(par.radius), float(par.grid.dtheta),
                          cosines(par.grid), float(slide))
    return ContactLoads(force=float(out[0, 0]), moment=float(out[1, 0]),
                        friction=float(out[2, 0]), stiffness=out[:2, 1:],
                        friction_q=out[2, 1:],
                        min_parameter=float(geo.h.min() / s.sigma))
