"""The skirt profile (barrel, taper, ovality) in the skirt film: the film thickness it
gives, the straight profile as the paper's skirt bit for bit, and the lateral film
stiffness a barrel gives the piston."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from crankfilm import adapters
from crankfilm.config import load_case
from crankfilm.film.journal import Grid
from crankfilm.film.rough import SkirtProfile
from crankfilm.film.skirt import skirt_film
from crankfilm.film.skirt_stiffness import with_stiffness


@pytest.fixture(scope="module")
def par():
    return dataclasses.replace(adapters.piston_params(load_case(None, [])), grid=Grid(18, 10),
                               surface=None, profile=None)


def test_barrel_taper_and_ovality_change_the_film_as_specified(par):
    L, C = par.skirt_length, par.clearance
    prof = SkirtProfile(crown_height=3e-6, crown_position=0.3 * L, taper=-1e-6, ovality=2e-6,
                        skirt_length=L)
    q, v, l_p = np.array([0.3 * C, -0.2 * C]), np.array([1e-4, 0.0]), 0.9 * L
    plain = skirt_film(par, q, v, 1.0, l_p, 1e5)
    shaped = skirt_film(dataclasses.replace(par, profile=prof), q, v, 1.0, l_p, 1e5)
    g0, g1 = plain.geometry, shaped.geometry
    x, th = g0.x, par.grid.theta
    # barrel δ_c ((x - x_c)/0.7 L)² (the crown's far end at 0.7 L), taper δ_t x/L,
    # ovality δ_o (1 - cos 2θ)/2
    want = (3e-6 * ((x - 0.3 * L) / (0.7 * L)) ** 2 - 1e-6 * x / L)[None, :] \
        + 1e-6 * (1.0 - np.cos(2.0 * th))[:, None]
    np.testing.assert_allclose(g1.h - g0.h, want, rtol=0, atol=1e-18)
    np.testing.assert_allclose(g1.h_af - g0.h_af, prof.offset(th, par.grid.s_face * l_p),
                               rtol=0, atol=1e-18)
    np.testing.assert_allclose(g1.h_tf - g0.h_tf, prof.offset(par.grid.theta_face, x),
                               rtol=0, atol=1e-18)
    assert abs(shaped.force - plain.force) > 1e-2 * abs(plain.force)


@pytest.mark.parametrize("cavitation", ["reynolds", "jfo"])
def test_straight_profile_is_the_straight_skirt_bit_for_bit(par, cavitation):
    p = dataclasses.replace(par, cavitation=cavitation)
    C, L = p.clearance, p.skirt_length
    dt = 1e-4 if cavitation == "jfo" else None
    args = (np.array([0.3 * C, -0.2 * C]), np.array([1e-4, -1e-4]), 1.0, 0.9 * L, 1e5)
    a = with_stiffness(p, skirt_film(p, *args, dt=dt), 1.0)
    b = dataclasses.replace(p, profile=SkirtProfile(skirt_length=L))
    b = with_stiffness(b, skirt_film(b, *args, dt=dt), 1.0)
    for name in ("force", "moment", "friction", "q_top", "q_bottom", "max_pressure",
                 "jacobian", "stiffness", "friction_q", "friction_v"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert np.array_equal(a.solution.p, b.solution.p)


@pytest.mark.parametrize("cavitation", ["reynolds", "jfo"])
def test_barrel_gives_the_lateral_mode_a_film_stiffness(par, cavitation):
    # A straight skirt translated laterally (e_t = e_b) keeps h independent of x′: the
    # linear axial pressure drop carries no side force, the lateral mode has no film
    # stiffness. A barrel makes h vary along x′ and gives it a restoring film force.
    p = dataclasses.replace(par, cavitation=cavitation)
    L, C = p.skirt_length, p.clearance
    q, v = np.array([0.4 * C, 0.4 * C]), np.zeros(2)
    dt = 1e-4 if cavitation == "jfo" else None

    def lateral(profile):
        pp = dataclasses.replace(p, profile=profile)
        f = with_stiffness(pp, skirt_film(pp, q, v, 2.0, L, 1e5, dt=dt), 2.0)
        return (f.stiffness @ np.ones(2))[0], abs((f.jacobian @ np.ones(2))[0])

    k_straight, damping = lateral(None)
    k_barrel, _ = lateral(SkirtProfile(crown_height=4e-6, crown_position=0.5 * L,
                                       skirt_length=L))
    scale = damping * p.omega  # the lateral damping force per unit e over a radian
    assert abs(k_straight) < 1e-6 * scale
    assert k_barrel < 0.0 and abs(k_barrel) > 1e-3 * scale
