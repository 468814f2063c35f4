"""Slider-crank kinematics against independent facts: numerical derivatives of the
exact position, the geometry of the dead centres, and the paper's skirt window."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from crankfilm import adapters
from crankfilm.config import load_case
from crankfilm.mechanism import kinematics as kin

BASE = load_case(None)
R, L, LG, OMEGA = BASE.crank.radius, BASE.rod.length, BASE.rod.com_from_crank_pin, 373.8

geometries = st.tuples(
    st.floats(2e-3, 30e-3),  # r
    st.floats(1.5, 6.0),  # l / r
    st.floats(-0.3, 0.3),  # δ / (l − r)
    st.floats(0.0, 1.0),  # l_g / l
)


def _positions(phi, r, rod, delta, l_g):
    """Pin and rod centre-of-mass positions from geometry alone (no derivatives)."""
    x_p = r * np.cos(phi) + np.sqrt(rod**2 - (r * np.sin(phi) - delta) ** 2)
    cx, cy = r * np.cos(phi), r * np.sin(phi)
    beta = np.arctan2(delta - cy, x_p - cx)
    k = l_g / rod
    return x_p, beta, (1 - k) * cx + k * x_p, (1 - k) * cy + k * delta


def _d1(f, phi, h):
    return (f(phi + h) - f(phi - h)) / (2 * h)


def _d2(f, phi, h):
    return (f(phi + h) - 2 * f(phi) + f(phi - h)) / h**2


@settings(max_examples=40, deadline=None)
@given(geometries)
def test_velocities_and_accelerations_are_derivatives_of_the_position(g):
    r, lr, dr, kg = g
    rod = lr * r
    delta, l_g = dr * (rod - r), kg * rod
    phi = np.linspace(0.0, 2 * np.pi, 73)
    m = kin.slider_crank(phi, r, rod, delta, OMEGA, l_g)
    pos = [lambda p, i=i: _positions(p, r, rod, delta, l_g)[i] for i in range(4)]
    h1, h2 = 1e-5, 1e-3
    scale_v, scale_a = OMEGA * r, OMEGA**2 * r
    x_p, beta, _, _ = _positions(phi, r, rod, delta, l_g)
    np.testing.assert_allclose(m.x_P, x_p, rtol=0, atol=1e-12 * r)
    np.testing.assert_allclose(m.beta, beta, rtol=0, atol=1e-12)
    np.testing.assert_allclose(m.v_P, OMEGA * _d1(pos[0], phi, h1), atol=1e-7 * scale_v)
    np.testing.assert_allclose(m.a_P, OMEGA**2 * _d2(pos[0], phi, h2), atol=1e-5 * scale_a)
    np.testing.assert_allclose(m.beta_dot, OMEGA * _d1(pos[1], phi, h1), atol=1e-7 * OMEGA)
    np.testing.assert_allclose(m.beta_ddot, OMEGA**2 * _d2(pos[1], phi, h2),
                               atol=1e-5 * OMEGA**2)
    np.testing.assert_allclose(m.v_Gx, OMEGA * _d1(pos[2], phi, h1), atol=1e-7 * scale_v)
    np.testing.assert_allclose(m.v_Gy, OMEGA * _d1(pos[3], phi, h1), atol=1e-7 * scale_v)
    np.testing.assert_allclose(m.a_Gx, OMEGA**2 * _d2(pos[2], phi, h2), atol=1e-5 * scale_a)
    np.testing.assert_allclose(m.a_Gy, OMEGA**2 * _d2(pos[3], phi, h2), atol=1e-5 * scale_a)


def test_rod_length_is_preserved_between_the_pins():
    phi = np.linspace(0, 2 * np.pi, 361)
    m = kin.slider_crank(phi, R, L, 2e-3)
    cx, cy = R * np.cos(phi), R * np.sin(phi)
    np.testing.assert_allclose(np.hypot(m.x_P - cx, 2e-3 - cy), L, rtol=1e-13)
    np.testing.assert_allclose(np.cos(m.beta) * L, m.x_P - cx, rtol=1e-12)


@pytest.mark.parametrize("delta", [0.0, 3e-3, -5e-3])
def test_dead_centres_are_the_extremes_of_the_piston_travel(delta):
    phi = np.linspace(0, 2 * np.pi, 200001)
    x, dx, _ = kin.piston_pin(phi, R, L, delta)
    tdc, bdc = kin.tdc_angle(R, L, delta), kin.bdc_angle(R, L, delta)
    assert x.max() == pytest.approx(kin.top_position(R, L, delta), rel=1e-12)
    assert x.max() - x.min() == pytest.approx(kin.stroke(R, L, delta), rel=1e-8)
    # The velocity vanishes at both dead centres.
    for angle in (tdc, bdc):
        assert abs(kin.piston_pin(angle, R, L, delta)[1]) < 1e-15
    assert phi[np.argmax(x)] == pytest.approx(tdc % (2 * np.pi), abs=1e-4)
    assert phi[np.argmin(x)] == pytest.approx(bdc, abs=1e-4)
    assert kin.stroke_position(phi, R, L, delta).min() >= -1e-15


def test_stroke_without_offset_is_twice_the_crank_radius():
    assert kin.stroke(R, L) == pytest.approx(2 * R, rel=1e-14)
    s = kin.stroke_position(np.array([0.0, np.pi / 2, np.pi]), R, L)
    # s(90°) = r + l − sqrt(l² − r²): the piston is past mid-stroke at quarter turn.
    np.testing.assert_allclose(s, [0.0, R + L - np.sqrt(L**2 - R**2), 2 * R], atol=1e-15)


def test_baseline_skirt_leaves_the_bore_where_the_paper_says():
    phi_out, phi_in = np.degrees(kin.skirt_exit_angles(*adapters.skirt(BASE)))
    assert phi_out == pytest.approx(79.86, abs=0.2)
    assert phi_in == pytest.approx(280.15, abs=0.2)
    deg = np.arange(0.0, 360.0, 0.25)
    lp = kin.engaged_length(np.radians(deg), *adapters.skirt(BASE))
    out = deg[lp < BASE.piston.skirt_length - 1e-12]
    assert out.min() == pytest.approx(phi_out, abs=0.25)
    assert out.max() == pytest.approx(phi_in, abs=0.25)
    # At BDC only L_c − stroke of the skirt is wetted.
    assert kin.engaged_length(np.pi, *adapters.skirt(BASE)) == pytest.approx(
        BASE.piston.bore_length - 2 * BASE.crank.radius, rel=1e-12)


def test_skirt_that_fits_the_bore_never_leaves_it():
    from dataclasses import replace

    long_bore = replace(BASE, piston=replace(BASE.piston, bore_length=40e-3))
    assert kin.skirt_exit_angles(*adapters.skirt(long_bore)) is None
    assert np.all(kin.engaged_length(np.linspace(0, 6.3, 100), *adapters.skirt(long_bore)) == 20e-3)
