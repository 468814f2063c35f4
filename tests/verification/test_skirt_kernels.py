"""The skirt film's compiled kernels equal their numpy twins to 1e-12 relative: the rough
coefficients and Reynolds problem (flow factors, mean gap, shear factors, asperity
pressure, conductances, sources), the load integrals, the edge flows and the contact loads,
over film parameters from below the shear floor (H < 0.05) to beyond the shear table
(H > 40), at tabulated and interpolated Peklenik numbers, with and without shear flow."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from crankfilm import adapters
from crankfilm.config import load_case
from crankfilm.film import _skirt_twin as twin
from crankfilm.film import skirt_rough
from crankfilm.film.journal import Grid
from crankfilm.film.rough import Roughness, SkirtProfile
from crankfilm.film.rough.flow_factors import pressure_flow_factors, shear_flow_factor
from crankfilm.film.skirt import skirt_film
from crankfilm.film.skirt_geometry import (
    _field_integrals,
    _geometry,
    field_integrals_reference,
    geometry_reference,
    shear_through_gap,
    shear_through_gap_reference,
)
from crankfilm.film.skirt_stiffness import position_loads

RTOL = 1e-12

SURFACES = [
    Roughness(sigma=0.3e-6),
    Roughness(sigma=0.1e-6, pattern_ratio=0.5, variance_ratio=0.4),  # between rows, φ_s
    Roughness(sigma=0.3e-6, pattern_ratio=6.0, variance_ratio=-0.7),  # power-law rows
    Roughness(sigma=0.05e-6, pattern_ratio=2.0, variance_ratio=1.0),  # H up to 160
]


def _close(kernel, reference):
    """|kernel - reference| within RTOL of the reference's largest magnitude."""
    kernel, reference = np.asarray(kernel, float), np.asarray(reference, float)
    assert kernel.shape == reference.shape
    scale = max(np.abs(reference).max(initial=0.0), 1e-300)
    assert np.abs(kernel - reference).max(initial=0.0) <= RTOL * scale


@pytest.fixture(scope="module")
def piston():
    par = adapters.piston_params(load_case(None, []))
    return dataclasses.replace(par, grid=Grid(18, 10))


def _positions(par):
    C = par.clearance
    return [np.array([0.3 * C, -0.2 * C]), np.array([0.998 * C, -0.9 * C]),
            np.array([-0.5 * C, 0.99 * C])]


@pytest.mark.parametrize("surface", SURFACES)
@pytest.mark.parametrize("profiled", [False, True])
def test_rough_coefficients_and_problem_equal_the_numpy_twin(piston, surface, profiled):
    par = piston
    if profiled:
        profile = SkirtProfile(crown_height=2e-6, crown_position=0.01, taper=1e-6,
                               ovality=0.5e-6, skirt_length=par.skirt_length)
        par = dataclasses.replace(par, profile=profile)
    width, mu, v, v_p = par.radius * par.grid.dtheta, par.viscosity, np.array([0.02, -0.01]), 3.1
    seen = []
    for q in _positions(par):
        geo = _geometry(par, q, 0.9 * par.skirt_length)
        gk, gtk, gak, fk = skirt_rough.rough_film(surface, geo, width, mu, v, v_p)
        with np.errstate(over="ignore", invalid="ignore"):  # the fits far beyond H = 5
            gr, gtr, gar, fr = twin.rough_film_reference(surface, geo, width, mu, v, v_p)
            edge_fs = shear_flow_factor(geo.h[:, [0, -1]] / surface.sigma,
                                        surface.pattern_ratio)[0]
        for f in dataclasses.fields(skirt_rough.RoughGeometry):
            ref = getattr(gr.rough, f.name)
            if isinstance(ref, np.ndarray):
                _close(getattr(gk.rough, f.name), ref)
        _close(gk.lever, gr.lever)
        _close(gtk, gtr)
        _close(gak, gar)
        _close(fk, fr)
        # The edge nodes' φ_x and Couette gap, as the edge flows take them.
        H = geo.h[:, [0, -1]] / surface.sigma
        phi = pressure_flow_factors(H, surface.pattern_ratio)[0]
        _close(gk.rough.edge_phi, phi)
        _close(gk.rough.edge_cond, phi * gr.rough.gap_n[:, [0, -1]] ** 3)
        gap = gr.rough.gap_n[:, [0, -1]] + surface.sigma * surface.variance_ratio * edge_fs
        _close(gk.rough.edge_gap, gap)
        seen.append(geo.h / surface.sigma)
    H = np.concatenate([a.ravel() for a in seen])
    assert H.max() > 8.3 and (profiled or H.min() < 1.0)  # both sides of the fits' ends


def test_film_parameters_cover_shear_floor_and_beyond_table(piston):
    """The positions above reach H < 0.05 (the shear floor) and H > 40 (exact factors)."""
    H = [(_geometry(piston, q, piston.skirt_length).h / s.sigma)
         for q in _positions(piston) for s in SURFACES]
    assert min(a.min() for a in H) < 0.05
    assert max(a.max() for a in H) > 40.0


def test_field_integrals_equal_the_numpy_twin(piston):
    rng = np.random.default_rng(3)
    geo = _geometry(piston, _positions(piston)[0], 0.8 * piston.skirt_length)
    fields = rng.normal(size=(5,) + geo.h.shape) * 1e6
    for k, r in zip(_field_integrals(piston, geo, fields),
                    field_integrals_reference(piston, geo, fields), strict=True):
        _close(k, r)


@pytest.mark.parametrize("cavitation", ["reynolds", "gumbel", "jfo"])
@pytest.mark.parametrize("rough", [False, True])
def test_film_loads_and_edge_flows_equal_the_numpy_twin(piston, cavitation, rough):
    par = dataclasses.replace(piston, cavitation=cavitation,
                              surface=piston.surface if rough else None)
    C = par.clearance
    q, v = np.array([0.9 * C, -0.85 * C]), np.array([0.05, -0.04])
    for v_p, dt in ((3.4, 1e-4), (-2.1, None)):
        film = skirt_film(par, q, v, v_p, 0.95 * par.skirt_length, 2e5, dt=dt)
        fields = np.concatenate([film.solution.p[None], film.solution.dp])
        ref = twin.skirt_loads_reference(par, film.solution, film.geometry, fields, v_p,
                                         film.min_film, film.terms, film.problem)
        friction = film.friction - film.boundary_friction
        for name in ("force", "moment", "jacobian", "friction_v", "q_top", "q_bottom",
                     "max_pressure", "min_film_at", "cavitated_share"):
            _close(getattr(film, name), getattr(ref, name))
        _close(friction, ref.friction)
        if rough:
            ck = film.contact
            cr = twin.contact_loads_reference(par, film.geometry, v_p)
            for name in ("force", "moment", "friction", "stiffness", "friction_q",
                         "min_parameter"):
                _close(getattr(ck, name), getattr(cr, name))
            assert abs(ck.force) > 0.0


@pytest.mark.parametrize("rough", [False, True])
def test_shear_through_the_gap_equals_the_numpy_twin(piston, rough):
    rng = np.random.default_rng(5)
    geo = _geometry(piston, _positions(piston)[1], 0.9 * piston.skirt_length)
    if rough:
        geo = skirt_rough.rough_film(piston.surface, geo, piston.radius * piston.grid.dtheta,
                                     piston.viscosity, np.zeros(2), 2.0)[0]
    p = rng.normal(size=geo.h.shape) * 1e6
    theta = rng.uniform(0.2, 1.0, size=geo.h.shape)
    for th in (1.0, theta):
        _close(shear_through_gap(piston, geo, p, th, -2.7),
               shear_through_gap_reference(piston, geo, p, th, -2.7))


@pytest.mark.parametrize("profiled", [False, True])
def test_film_gaps_are_the_numpy_twins_bit_for_bit(piston, profiled):
    par = piston
    if profiled:
        profile = SkirtProfile(crown_height=2e-6, crown_position=0.01, taper=1e-6,
                               ovality=0.5e-6, skirt_length=par.skirt_length)
        par = dataclasses.replace(par, profile=profile)
    for q in _positions(par):
        k, r = _geometry(par, q, 0.7 * par.skirt_length), geometry_reference(par, q,
                                                                            0.7 * par.skirt_length)
        for name in ("h", "h_tf", "h_af", "lever"):
            assert np.array_equal(getattr(k, name), getattr(r, name))
        assert (k.slope is None) == (not profiled)


@pytest.mark.parametrize("rough", [False, True])
@pytest.mark.parametrize("profiled", [False, True])
def test_compiled_film_stiffness_equals_the_numpy_twin(piston, rough, profiled):
    """The compiled position derivative of the loads (conductances, source, the bordered
    factor's back-substitutions, load integrals, shear through the gap) equals its numpy
    twin, also where the active set moved on from the factorised set (a warm start from
    another position: re-filled and newly cavitated nodes on the border)."""
    par = dataclasses.replace(piston, surface=piston.surface if rough else None)
    if profiled:
        par = dataclasses.replace(par, profile=SkirtProfile(
            crown_height=2e-6, crown_position=0.01, taper=1e-6, ovality=0.5e-6,
            skirt_length=par.skirt_length))
    C, L = par.clearance, par.skirt_length
    v = np.array([0.04, -0.03])
    bordered = 0
    for q, q_warm, v_p in ((np.array([0.6 * C, -0.5 * C]), None, 3.1),
                           (np.array([0.9 * C, -0.7 * C]), np.array([0.5 * C, -0.2 * C]), -2.4),
                           (np.array([-0.4 * C, 0.8 * C]), np.array([-0.6 * C, 0.5 * C]), 1.7)):
        warm = None if q_warm is None else skirt_film(par, q_warm, v, v_p, 0.9 * L, 2e5).solution
        film = skirt_film(par, q, v, v_p, 0.9 * L, 2e5, warm)
        assert film.factor.border is not None
        bordered += film.factor.border[0].shape[0] > 0
        stiffness, friction_q = position_loads(par, film, v_p)
        ref_k, ref_f = twin.position_loads_reference(par, film, v_p)
        _close(stiffness, ref_k)
        _close(friction_q, ref_f)
    assert bordered  # a set that moved on from its factor was among them
