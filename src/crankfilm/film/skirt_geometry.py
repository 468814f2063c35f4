"""Film thickness of the skirt at its nodes and faces, and the load integrals over it.

``h(θ, x′) = C_p + δ(θ, x′) - e(x′) cos θ`` over the engaged length, with the skirt
profile δ (:class:`crankfilm.film.rough.profile.SkirtProfile`: barrel, taper, ovality;
zero for the straight cylinder) and, for rough surfaces, the film's rough-surface
coefficients (:mod:`crankfilm.film.skirt_rough`, added by the skirt film once per
geometry).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from crankfilm.film import _skirt_kernels as _k
from crankfilm.film.journal import Grid
from crankfilm.film.rough.profile import SkirtProfile


@dataclass(frozen=True)
class _Geometry:
    """Film thickness at nodes and faces of one skirt position, and its q-derivatives.

    ``slope``: ∂δ/∂x′ of the profile at the nodes (n_x + 1,) [-], None for a straight
    skirt. ``lever``: the lever of the Poiseuille shear, h (smooth) or φ_fp h (rough)
    [m]. ``rough``: the rough film's coefficients, None for smooth surfaces.
    """

    x: np.ndarray
    dx: float
    h: np.ndarray
    h_tf: np.ndarray
    h_af: np.ndarray
    shape_n: np.ndarray  # ∂h/∂(e_t, e_b) at the nodes, (2, n_t, n_x)
    shape_tf: np.ndarray
    shape_af: np.ndarray
    slope: np.ndarray | None = None
    lever: np.ndarray | None = None
    rough: object | None = None  # crankfilm.film.skirt_rough.RoughGeometry


def eccentricity_at(q: np.ndarray, x: float | np.ndarray, skirt_length: float):
    """Skirt-axis displacement e(x′) = e_t + (e_b - e_t) x′/L_p [m]."""
    return q[..., 0] + (q[..., 1] - q[..., 0]) * np.asarray(x) / skirt_length


@lru_cache(maxsize=2048)
def _shapes(grid: Grid, skirt_length: float, l_p: float) -> tuple[np.ndarray, ...]:
    """x′ nodes and ∂h/∂(e_t, e_b) at nodes, θ-faces and x′-faces of one engaged length.

    Cached: the same few hundred engaged lengths recur every revolution and every Newton
    iteration.
    """
    L = skirt_length
    x = grid.s * l_p
    xf = grid.s_face * l_p
    cos_n, cos_f = np.cos(grid.theta)[:, None], np.cos(grid.theta_face)[:, None]

    def shapes(xs, cos):
        # h = C - [(1 - x/L) e_t + (x/L) e_b] cos θ
        return np.stack([-(1.0 - xs / L)[None, :] * cos, -(xs / L)[None, :] * cos])

    out = (x, shapes(x, cos_n), shapes(x, cos_f), shapes(xf, cos_n))
    for a in out:
        a.flags.writeable = False
    return out


@lru_cache(maxsize=2048)
def _offsets(profile: SkirtProfile, grid: Grid, l_p: float) -> tuple[np.ndarray, ...]:
    """The profile δ at nodes, θ-faces and x′-faces, and ∂δ/∂x′ at the nodes [m, -]."""
    x, xf = grid.s * l_p, grid.s_face * l_p
    out = (profile.offset(grid.theta, x), profile.offset(grid.theta_face, x),
           profile.offset(grid.theta, xf), profile.axial(x)[1])
    for a in out:
        a.flags.writeable = False
    return out


_STRAIGHT = np.zeros((0, 0))
_STRAIGHT.flags.writeable = False


def _geometry(par, q: np.ndarray, l_p: float) -> _Geometry:
    """The film of position ``q`` over the engaged length ``l_p`` (``par``: PistonParams).

    Compiled (:func:`crankfilm.film._skirt_kernels.film_gaps`, the same bits as its numpy
    twin :func:`geometry_reference`).
    """
    x, s_n, s_tf, s_af = _shapes(par.grid, par.skirt_length, float(l_p))
    d_n = d_tf = d_af = _STRAIGHT
    slope = None
    if par.profile is not None and not par.profile.straight:
        d_n, d_tf, d_af, slope = _offsets(par.profile, par.grid, float(l_p))
    h, h_tf, h_af = _k.film_gaps(float(par.clearance), float(q[0]), float(q[1]), s_n, s_tf,
                                 s_af, d_n, d_tf, d_af)
    return _Geometry(x=x, dx=l_p / par.grid.n_axial, h=h, h_tf=h_tf, h_af=h_af,
                     shape_n=s_n, shape_tf=s_tf, shape_af=s_af, slope=slope, lever=h)


def geometry_reference(par, q: np.ndarray, l_p: float) -> _Geometry:
    """Numpy twin of :func:`_geometry`."""
    x, s_n, s_tf, s_af = _shapes(par.grid, par.skirt_length, float(l_p))
    C = par.clearance
    h = C + q[0] * s_n[0] + q[1] * s_n[1]
    h_tf = C + q[0] * s_tf[0] + q[1] * s_tf[1]
    h_af = C + q[0] * s_af[0] + q[1] * s_af[1]
    slope = None
    if par.profile is not None and not par.profile.straight:
        d_n, d_tf, d_af, slope = _offsets(par.profile, par.grid, float(l_p))
        h, h_tf, h_af = h + d_n, h_tf + d_tf, h_af + d_af
    return _Geometry(x=x, dx=l_p / par.grid.n_axial, h=h, h_tf=h_tf, h_af=h_af,
                     shape_n=s_n, shape_tf=s_tf, shape_af=s_af, slope=slope, lever=h)


def _weights(geo: _Geometry) -> np.ndarray:
    """Trapezoid weights along x′ [m]."""
    w = np.full(geo.x.size, geo.dx)
    w[0] = w[-1] = 0.5 * geo.dx
    return w


@lru_cache(maxsize=64)
def cosines(grid: Grid) -> np.ndarray:
    """cos θ of the circumferential nodes [-] (read-only; once per grid)."""
    out = np.cos(grid.theta)
    out.flags.writeable = False
    return out


def _field_integrals(par, geo: _Geometry, fields: np.ndarray):
    """Lateral force, moment (pressure + its shear) and axial shear force of pressure fields.

    Linear in the fields, so the same integrals give the loads of the actual pressure and
    their derivatives from the unit and position fields. Returns arrays over the fields
    [N, N m, N] (compiled: :func:`crankfilm.film._skirt_kernels.field_integrals`; the
    numpy twin :func:`field_integrals_reference`).
    """
    out = _k.field_integrals(np.ascontiguousarray(fields), np.ascontiguousarray(geo.lever),
                             geo.x, float(geo.dx), float(par.com), float(par.radius),
                             float(par.grid.dtheta), cosines(par.grid))
    return out[0], out[1], out[2]


def field_integrals_reference(par, geo: _Geometry, fields: np.ndarray):
    """Numpy twin of :func:`_field_integrals`."""
    R, a_g = par.radius, par.com
    dth = par.grid.dtheta
    cos_n = np.cos(par.grid.theta)
    w = _weights(geo)
    force = -R * dth * ((fields @ w) @ cos_n)
    m_h = -R * dth * ((fields @ (w * (geo.x - a_g))) @ cos_n)
    # τ = μ V_p / h - (h/2) ∂p/∂x′ along +x′ (rough: φ_fp h/2): the pressure part.
    tau_w = (-0.5 * geo.lever[None] * np.gradient(fields, geo.dx, axis=2)) @ w
    fr_p = -R * dth * tau_w.sum(axis=1)
    m_f_p = -R**2 * dth * (tau_w @ cos_n)
    return force, m_h + m_f_p, fr_p


def shear_through_gap(par, geo: _Geometry, p: np.ndarray, theta, v_p: float) -> np.ndarray:
    """Friction and its moment through h itself, per unit (e_t, e_b), shape (2, 2).

    Rows (F_f,X, M_f) [N/m, N]: the Couette shear μ V_p θ/h (rough: times φ_f + φ_fs)
    and the Poiseuille lever h/2 (rough: φ_fp h/2) change with the gap at fixed p.
    ``theta``: the film fraction (n_t, n_x + 1) or 1 [-]. Compiled
    (:func:`crankfilm.film._skirt_kernels.gap_shear`; the numpy twin
    :func:`shear_through_gap_reference`).
    """
    theta = np.broadcast_to(np.asarray(theta, dtype=float), geo.h.shape)
    rg = geo.rough
    dshear, dlever = (geo.h, geo.h) if rg is None else (rg.dshear, rg.dlever)
    return _k.gap_shear(np.ascontiguousarray(p), np.ascontiguousarray(theta), geo.h, dshear,
                        dlever, rg is not None, geo.shape_n, float(geo.dx), float(par.radius),
                        float(par.grid.dtheta), cosines(par.grid), float(par.viscosity),
                        float(v_p))


def shear_through_gap_reference(par, geo: _Geometry, p: np.ndarray, theta, v_p: float
                                ) -> np.ndarray:
    """Numpy twin of :func:`shear_through_gap`.

    Rows (F_f,X, M_f) [N/m, N]: the Couette shear μ V_p θ/h (rough: times φ_f + φ_fs)
    and the Poiseuille lever h/2 (rough: φ_fp h/2) change with the gap at fixed p.
    """
    R, mu = par.radius, par.viscosity
    dth, w = par.grid.dtheta, _weights(geo)
    dpdx = np.gradient(p, geo.dx, axis=1)
    if geo.rough is None:
        dtau = (-mu * v_p * theta / geo.h**2 - 0.5 * dpdx)[None] * geo.shape_n
    else:
        rg = geo.rough
        dtau = (mu * v_p * theta * rg.dshear - 0.5 * dpdx * rg.dlever)[None] * geo.shape_n
    fr = -R * dth * (dtau @ w).sum(axis=1)
    mf = -R**2 * dth * ((dtau @ w) @ np.cos(par.grid.theta))
    return np.array([fr, mf])
