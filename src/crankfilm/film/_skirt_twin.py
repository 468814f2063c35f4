"""Numpy twins of the skirt film's compiled kernels (:mod:`crankfilm.film._skirt_kernels`).

Today's array code, kept as the reference the tests compare the kernels with (to 1e-12
relative): the rough-film coefficients and Reynolds problem, the edge flows, the film's
and the asperities' loads.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from crankfilm.film import skirt_jfo
from crankfilm.film.jfo import JFOTerms
from crankfilm.film.leakage import sliding_edge_flows
from crankfilm.film.reynolds import FilmSolution
from crankfilm.film.rough.asperity import asperity_fields
from crankfilm.film.rough.flow_factors import (
    SHEAR_MIN,
    along_flow_factor,
    mean_gap,
    pressure_flow_factors,
    shear_flow_factor,
)
from crankfilm.film.rough.surface import Roughness
from crankfilm.film.skirt import PistonFilm, PistonParams
from crankfilm.film.skirt_geometry import _Geometry, _weights, field_integrals_reference
from crankfilm.film.skirt_rough import (
    ContactLoads,
    RoughGeometry,
    _node_difference,
    conductances,
    shear_factors,
)


def rough_film_reference(surface: Roughness, geo: _Geometry, width: float, mu: float,
                         v: np.ndarray, v_p: float):
    """Numpy twin of :func:`crankfilm.film.skirt_rough.rough_film`."""
    geo = rough_geometry_reference(surface, geo)
    gt, ga = conductances(geo, width)[:2]
    return geo, gt, ga, reynolds_sources_reference(geo, mu, v, v_p)


def rough_geometry_reference(surface: Roughness, geo: _Geometry) -> _Geometry:
    """``geo`` with its rough-film coefficients and the rough Poiseuille lever φ_fp h
    (numpy twin of :func:`crankfilm.film.skirt_rough.rough_film`'s coefficients)."""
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


def reynolds_sources_reference(geo: _Geometry, mu: float, v: np.ndarray, v_p: float) -> np.ndarray:
    """Source fields (3, n_t, n_x + 1) of the rough Reynolds film: field 0 the actual
    state (Couette on h_T + σφ_s, conservative; squeeze on h_T), 1, 2 per unit ė_k."""
    rg = geo.rough
    f = np.empty((3,) + geo.h.shape)
    f[1:] = 12.0 * mu * rg.dgap_n * geo.shape_n
    f[0] = 6.0 * mu * v_p * _node_difference(rg.gap_a, geo.dx) + v[0] * f[1] + v[1] * f[2]
    return f


def edge_flows_numpy(sol: FilmSolution, geo: _Geometry, v_p: float, width: float,
                     viscosity: float, problem) -> tuple[float, float]:
    """Numpy twin of the compiled edge flows of a Reynolds or Gümbel skirt film
    (:func:`crankfilm.film.skirt_flows.edge_flows`): the conserved, second-order flows of
    :func:`crankfilm.film.leakage.sliding_edge_flows` [m³/s]."""
    if geo.rough is None:
        return sliding_edge_flows(problem, sol.p, sol.cavitated, geo.h[:, [0, -1]], v_p,
                                  width, geo.dx, viscosity)
    return sliding_edge_flows(problem, sol.p, sol.cavitated, geo.rough.edge_gap, v_p, width,
                              geo.dx, viscosity, geo.rough.gap_a)


def edge_flows_reference(geo: _Geometry, p: np.ndarray, mu: float, v_p: float, width: float):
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


def contact_loads_reference(par, geo: _Geometry, v_p: float) -> ContactLoads:
    """Numpy twin of :func:`crankfilm.film.skirt_rough.contact_loads`."""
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


def skirt_loads_reference(par: PistonParams, sol: FilmSolution, geo: _Geometry,
                          fields: np.ndarray, v_p: float, h_min: float,
                          terms: JFOTerms | None = None, problem=None) -> PistonFilm:
    """Numpy twin of :func:`crankfilm.film.skirt._skirt_loads` (the friction without the
    asperities'). The edge flows are :func:`edge_flows_numpy` on the film's ``problem``;
    with no ``problem`` (Reynolds or Gümbel) the twin gives the first-order one-sided edge
    flows instead."""
    R, mu = par.radius, par.viscosity
    dth = par.grid.dtheta
    cos_n = np.cos(par.grid.theta)
    h, x = geo.h, geo.x
    w = _weights(geo)
    force, moment, fr_p = field_integrals_reference(par, geo, fields)
    rg = geo.rough
    couette = mu * v_p / h if rg is None else mu * v_p * rg.shear
    if terms is not None:
        couette = couette * sol.theta
        q_edges = skirt_jfo.face_flows(mu, sol, terms, geo.h_af, geo.dx, v_p, R * dth, rg)
        share = skirt_jfo.cavitated_share(sol, par.grid.n_axial)
    elif problem is not None:
        q_edges = edge_flows_numpy(sol, geo, v_p, R * dth, mu, problem)
        share = sol.cavitated.sum() / (sol.cavitated.shape[0] * par.grid.n_axial)
    else:
        if rg is None:
            flux = v_p * h / 2.0 - h**3 / (12.0 * mu) * np.gradient(sol.p, geo.dx, axis=1)
            q_edges = R * dth * flux.sum(axis=0)
        else:
            q_edges = edge_flows_reference(geo, sol.p, mu, v_p, R * dth)
        share = sol.cavitated.sum() / (sol.cavitated.shape[0] * par.grid.n_axial)
    friction = float(-R * dth * (couette @ w).sum() + fr_p[0])
    moment[0] += float(-R**2 * dth * ((couette @ w) @ cos_n))
    j = int(np.argmin(h.min(axis=0)))
    return PistonFilm(
        solution=sol, force=float(force[0]), moment=float(moment[0]),
        jacobian=np.array([force[1:3], moment[1:3]]), friction=friction,
        friction_v=fr_p[1:3], q_top=float(q_edges[0]), q_bottom=float(q_edges[-1]),
        min_film=h_min, min_film_at=float(x[j]), max_pressure=float(sol.p.max()),
        cavitated_share=float(share),
    )


def position_loads_reference(par: PistonParams, film: PistonFilm,
                             v_p: float) -> tuple[np.ndarray, np.ndarray]:
    """Numpy twin of :func:`crankfilm.film.skirt_stiffness.position_loads`: the
    conductances' and source's position derivatives in numpy
    (:func:`crankfilm.film.skirt_stiffness.position_fields`), the pressure's by scipy's
    sparse LU (:func:`crankfilm.film._deriv_twin.position_derivative_reference`), the load
    integrals and the shear through the gap by their numpy twins."""
    from crankfilm.film._deriv_twin import position_derivative_reference
    from crankfilm.film.skirt_geometry import shear_through_gap_reference
    from crankfilm.film.skirt_stiffness import position_fields

    geo = film.geometry
    dgt, dga, df = position_fields(par, film, v_p)
    dq = position_derivative_reference(film.problem, film.solution, dgt, dga, df, "reynolds")
    force, moment, fr_p = field_integrals_reference(par, geo, dq)
    fr_geo, mf_geo = shear_through_gap_reference(par, geo, film.solution.p, 1.0, v_p)
    return np.array([force, moment + mf_geo]), fr_p + fr_geo
