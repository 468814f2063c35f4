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

Every coefficient is evaluated once per geometry (:func:`rough_geometry`) with its
derivative with respect to h; the Greenwood–Tripp integrals only where H < 12.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from crankfilm.film.rough.asperity import asperity_fields
from crankfilm.film.rough.flow_factors import (
    SHEAR_MIN,
    along_flow_factor,
    mean_gap,
    pressure_flow_factors,
    shear_flow_factor,
    shear_stress_factors,
)
from crankfilm.film.rough.surface import Roughness
from crankfilm.film.skirt_geometry import _Geometry, _weights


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


def rough_geometry(surface: Roughness, geo: _Geometry) -> _Geometry:
    """``geo`` with its rough-film coefficients and the rough Poiseuille lever φ_fp h."""
    s, gamma, vr = surface.sigma, surface.pattern_ratio, surface.variance_ratio
    H_n, H_a = geo.h / s, geo.h_af / s
    phi_t, dphi_t = along_flow_factor(geo.h_tf / s, 1.0 / gamma)  # φ_y(γ) = φ_x(1/γ)
    phi_a, dphi_a = along_flow_factor(H_a, gamma)
    ga, dga, _ = mean_gap(H_a)
    gap_a, dgap_a = s * ga, dga
    if vr != 0.0:  # the shear flow V_p σ φ_s/2 rides with the Couette flux
        fs, dfs = shear_flow_factor(H_a, gamma)
        gap_a, dgap_a = gap_a + s * vr * fs, dgap_a + vr * dfs
    cond_t, dcond_t = _conductance_factor(phi_t, dphi_t, geo.h_tf / s, s)
    cond_a, dcond_a = _conductance_factor(phi_a, dphi_a, H_a, s)
    gn, dgn, d2gn = mean_gap(H_n)
    # The Couette shear (φ_f + φ_fs)/h stays finite as h -> 0 (φ_f ~ 1.7 H): below
    # H = SHEAR_MIN it keeps its value there, where the nominal gap closes.
    Hs = np.maximum(H_n, SHEAR_MIN)
    c, dc, fp, dfp = shear_factors(Hs, gamma, vr)
    live = H_n > SHEAR_MIN
    p_c, dp_c = asperity_fields(geo.h, surface)
    rg = RoughGeometry(
        surface=surface, phi_t=phi_t, dphi_t=dphi_t / s, phi_a=phi_a, dphi_a=dphi_a / s,
        cond_t=cond_t, dcond_t=dcond_t, cond_a=cond_a, dcond_a=dcond_a,
        gap_a=gap_a, dgap_a=dgap_a, gap_n=s * gn, dgap_n=dgn, d2gap_n=d2gn / s,
        shear=c / (s * Hs), dshear=np.where(live, (dc / Hs - c / Hs**2) / s**2, 0.0),
        dlever=np.where(live, dfp, 0.0) * gn + fp * dgn, p_c=p_c, dp_c=dp_c)
    # The Poiseuille lever φ_fp h on the mean gap too (positive where h closes).
    return dataclasses.replace(geo, lever=fp * s * gn, rough=rg)


def _conductance_factor(phi, dphi_dH, H, sigma):
    """φ h_T³ [m³] and its h-derivative [m²] from φ(H), dφ/dH and H at faces."""
    g, dg, _ = mean_gap(H)
    hT = sigma * g
    return phi * hT**3, dphi_dH / sigma * hT**3 + 3.0 * phi * hT**2 * dg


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


def reynolds_sources(geo: _Geometry, mu: float, v: np.ndarray, v_p: float) -> np.ndarray:
    """Source fields (3, n_t, n_x + 1) of the rough Reynolds film: field 0 the actual
    state (Couette on h_T + σφ_s, conservative; squeeze on h_T), 1, 2 per unit ė_k."""
    rg = geo.rough
    f = np.empty((3,) + geo.h.shape)
    f[1:] = 12.0 * mu * rg.dgap_n * geo.shape_n
    f[0] = 6.0 * mu * v_p * _node_difference(rg.gap_a, geo.dx) + v[0] * f[1] + v[1] * f[2]
    return f


def reynolds_source_derivative(geo: _Geometry, mu: float, v: np.ndarray,
                               v_p: float) -> np.ndarray:
    """∂f_0/∂(e_t, e_b) of :func:`reynolds_sources`, shape (2, n_t, n_x + 1)."""
    rg = geo.rough
    couette = 6.0 * mu * v_p * _node_difference(rg.dgap_a * geo.shape_af, geo.dx)
    rate = v[0] * geo.shape_n[0] + v[1] * geo.shape_n[1]
    return couette + (12.0 * mu * rg.d2gap_n * rate) * geo.shape_n


def edge_flows(geo: _Geometry, p: np.ndarray, mu: float, v_p: float, width: float):
    """Flows along +x′ through the top and bottom edge nodes (rough Reynolds film) [m³/s]:
    the Couette flow on h_T + σφ_s, the pressure flow φ h_T³ as in the conductances."""
    rg, s = geo.rough, geo.rough.surface
    cols = [0, -1]
    H = geo.h[:, cols] / s.sigma
    phi = pressure_flow_factors(H, s.pattern_ratio)[0]
    h_t = rg.gap_n[:, cols]
    gap = h_t
    if s.variance_ratio != 0.0:
        gap = gap + s.sigma * s.variance_ratio * shear_flow_factor(H, s.pattern_ratio)[0]
    dpdx = np.gradient(p, geo.dx, axis=1)[:, cols]
    return width * (v_p * gap / 2.0 - phi * h_t**3 / (12.0 * mu) * dpdx).sum(axis=0)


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
    """Asperity force, moment and boundary friction of ``geo`` (``par``: PistonParams)."""
    rg, s = geo.rough, geo.rough.surface
    R, a_g, dth = par.radius, par.com, par.grid.dtheta
    cos_n = np.cos(par.grid.theta)
    w = _weights(geo)
    wm = w * (geo.x - a_g)
    slide = s.boundary_friction * np.tanh(v_p / s.slip_speed)  # τ_b = slide p_c along +x′
    fields = np.concatenate([rg.p_c[None], rg.dp_c[None] * geo.shape_n])  # p_c, ∂p_c/∂q
    lateral = -R * dth * ((fields @ w) @ cos_n)
    tilt = -R * dth * ((fields @ wm) @ cos_n)
    friction = -R * dth * slide * (fields @ w).sum(axis=1)
    tilt = tilt - R**2 * dth * slide * ((fields @ w) @ cos_n)  # lever R cos θ, like M_f
    return ContactLoads(force=float(lateral[0]), moment=float(tilt[0]),
                        friction=float(friction[0]),
                        stiffness=np.array([lateral[1:], tilt[1:]]),
                        friction_q=friction[1:],
                        min_parameter=float(geo.h.min() / s.sigma))
