"""Journal bearings on rough surfaces: Patir–Cheng film, Greenwood–Tripp contact, boundary
friction (DESIGN.md §10).

Independent checks: the smooth limit (σ = 0 bit for bit; σ so small that every factor is 1
to rounding), the exact position derivatives against central differences of the loads the
dynamics use (film + contact), and the steady bearing beyond its film's capacity.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from crankfilm.errors import InputError
from crankfilm.film import steady
from crankfilm.film.bearing import position_jacobian, solve_bearing
from crankfilm.film.journal import Grid, JournalBearing, JournalState
from crankfilm.film.rough import Roughness, composite_modulus

E_PRIME = composite_modulus(170e9, 0.28, 110e9, 0.26)  # nodular on grey cast iron
SURFACE = Roughness(0.3e-6, 0.04, 0.001, 1.0, E_PRIME, 0.1)
OMEGA, MU = 2 * np.pi * 50.0, 0.005
SMOOTH = JournalBearing(0.008, 0.0195, 11e-6)


def _rough(sigma: float = 0.3e-6, **kw) -> JournalBearing:
    return replace(SMOOTH, surface=replace(SURFACE, sigma=sigma, **kw))


def _state(C: float, eps: float = 0.9) -> JournalState:
    # tilted and moving: every term of the film and its derivatives is exercised
    return JournalState(x=eps * C * 0.8, y=-eps * C * 0.55, alpha=0.02 * C / 0.0195,
                        beta=-0.03 * C / 0.0195, dx=0.02 * C * OMEGA, dy=-0.01 * C * OMEGA,
                        dalpha=0.01 * C * OMEGA / 0.0195, dbeta=0.0)


@pytest.mark.parametrize(("model", "cavitation"), [("finite", "reynolds"), ("finite", "gumbel"),
                                                   ("short", "reynolds")])
def test_zero_roughness_gives_the_smooth_film_bit_for_bit(model, cavitation):
    grid = Grid(24, 8)
    st = _state(SMOOTH.clearance)
    a = solve_bearing(SMOOTH, grid, st, OMEGA, MU, model, cavitation)
    b = solve_bearing(_rough(0.0), grid, st, OMEGA, MU, model, cavitation)
    for f in ("force", "moment", "jacobian", "friction_torque", "power", "leakage"):
        assert np.array_equal(getattr(a.loads, f), getattr(b.loads, f)), f
    assert b.loads.contact is None and np.isnan(b.loads.min_film_parameter)
    assert np.array_equal(position_jacobian(SMOOTH, grid, st, OMEGA, MU, a, model, cavitation),
                          position_jacobian(_rough(0.0), grid, st, OMEGA, MU, b, model,
                                            cavitation))


@pytest.mark.parametrize("cavitation", ["reynolds", "jfo"])
def test_vanishing_roughness_tends_to_the_smooth_film(cavitation):
    """σ = 1 nm: H > 100 everywhere, every Patir–Cheng factor is 1 to rounding."""
    grid, feed = Grid(24, 8), "hmax"
    st = replace(_state(SMOOTH.clearance), alpha=0.0, beta=0.0)
    a = solve_bearing(SMOOTH, grid, st, OMEGA, MU, "finite", cavitation, feed)
    b = solve_bearing(_rough(1e-9), grid, st, OMEGA, MU, "finite", cavitation, feed)
    assert b.loads.min_film_parameter > 100.0
    for f in ("force", "moment", "jacobian"):
        x, y = getattr(a.loads, f), getattr(b.loads, f)
        assert np.abs(x - y).max() <= 1e-9 * np.abs(x).max(), f
    # φ_f - 1 ≈ 1/H² (Gaussian heights, exact): 1e-6 at H = 1000
    assert b.loads.friction_torque == pytest.approx(a.loads.friction_torque, rel=1e-5)
    assert not np.any(b.loads.contact)


def _total(bf):
    return np.r_[bf.loads.force, bf.loads.moment] + bf.loads.contact


@pytest.mark.parametrize(("model", "cavitation"), [("finite", "reynolds"), ("finite", "jfo"),
                                                   ("short", "reynolds")])
def test_rough_film_and_contact_stiffness_equal_central_differences(model, cavitation):
    """σ = 1 µm at h_min ≈ 1 µm: flow factors, mean gap and asperities all at work."""
    bearing = _rough(1e-6)
    grid, feed = Grid(24, 8), "hmax" if cavitation == "jfo" else "none"
    C = bearing.clearance
    st = _state(C)
    base = solve_bearing(bearing, grid, st, OMEGA, MU, model, cavitation, feed)
    assert np.hypot(*base.loads.contact[:2]) > 10.0  # [N]: the asperities touch
    K = position_jacobian(bearing, grid, st, OMEGA, MU, base, model, cavitation, feed)
    L = bearing.length
    for k, (name, d) in enumerate((("x", 1e-7 * C), ("y", 1e-7 * C), ("alpha", 1e-7 * C / L),
                                   ("beta", 1e-7 * C / L))):
        f = [_total(solve_bearing(bearing, grid, replace(st, **{name: getattr(st, name) + s * d}),
                                  OMEGA, MU, model, cavitation, feed, warm=base.solution))
             for s in (1, -1)]
        fd = (f[0] - f[1]) / (2 * d)
        assert np.abs(K[:, k] - fd).max() <= 1e-5 * np.abs(fd).max(), name
    if model == "short":  # (its tilted damping is the nodal rule's, 3e-4 off even smooth)
        return
    for k, name in enumerate(("dx", "dy", "dalpha", "dbeta")):
        d = 1e-7 * C * OMEGA / (L if "alpha" in name or "beta" in name else 1.0)
        f = [_total(solve_bearing(bearing, grid, replace(st, **{name: getattr(st, name) + s * d}),
                                  OMEGA, MU, model, cavitation, feed, warm=base.solution))
             for s in (1, -1)]
        fd = (f[0] - f[1]) / (2 * d)
        assert np.abs(base.loads.jacobian[:, k] - fd).max() <= 1e-5 * np.abs(fd).max(), name


def _low_speed_bearing(**kw) -> JournalBearing:
    # 20 mm journal, 15 mm long, 10 µm clearance, representative surfaces
    return JournalBearing(0.01, 0.015, 10e-6, replace(SURFACE, **kw))


def test_load_beyond_the_films_capacity_at_low_speed_is_carried_with_contact():
    grid, omega, mu, load = Grid(36, 12), 2 * np.pi * 0.01, 0.01, 150.0  # 0.6 rpm: 17 N at most
    smooth = replace(_low_speed_bearing(), surface=None)
    with pytest.raises(InputError, match="cannot carry"):
        steady.equilibrium(smooth, omega, mu, load, grid=grid)
    eq = steady.equilibrium(_low_speed_bearing(), omega, mu, load, grid=grid)
    total = eq.film.loads.force + eq.film.loads.contact_force  # in the line-of-centres frame
    assert abs(np.hypot(*total) - load) <= 1e-6 * load
    assert eq.contact_load_N > 0.05 * load
    assert eq.hydrodynamic_load_N + eq.contact_load_N >= load  # (vector sum: not parallel)
    assert eq.film.loads.min_film_parameter < 2.0
    assert 0.0 < eq.film.loads.boundary_torque < eq.film.loads.friction_torque


def test_stribeck_curve_falls_to_a_minimum_and_tends_to_the_boundary_coefficient():
    """Over speed: boundary (f → μ_b), mixed (f falls), hydrodynamic (f rises with μN/P).

    Slip speed 10 µm/s: the slowest journal here slides at 0.19 mm/s, which the default
    regularisation (10 mm/s, set for the piston's reversals) would still count as
    near-sticking; a Coulomb limit needs ωR ≫ u_s.
    """
    grid, mu, load = Grid(36, 12), 0.01, 150.0
    bearing = _low_speed_bearing(slip_speed=1e-5)
    speeds = np.geomspace(0.003, 100.0, 12)  # [rev/s]
    f = np.array([steady.equilibrium(bearing, 2 * np.pi * n, mu, load, grid=grid)
                  .friction_coefficient for n in speeds])
    k = int(np.argmin(f))
    assert 2 <= k <= len(f) - 3
    assert np.all(np.diff(f[:k + 1]) < 0.0) and np.all(np.diff(f[k:]) > 0.0)
    assert f[0] == pytest.approx(SURFACE.boundary_friction, rel=0.05)
    assert f[k] < 0.05 * f[0]


def test_compiled_couette_stress_factor_equals_its_numpy_twin():
    from crankfilm.film import journal_contact as jc
    from crankfilm.film._journal_rough_kernels import couette_stress_factor
    from crankfilm.film.rough import flow_factors as ff

    # Every branch: the closed forms (z <= 1, 1 < z < 2), the series, the far series,
    # and both sides of each switch (H = 3, 6, 30).
    edges = [3.0, 6.0, 30.0]
    H = np.concatenate([np.linspace(0.05, 100.0, 3999),
                        [e * (1.0 + d) for e in edges for d in (-1e-9, 0.0, 1e-9)]])
    H = np.ascontiguousarray(H[:4008].reshape(-1, 12))  # a 2-D field, as the films'
    assert {3.0, 6.0, 30.0} <= set(H.ravel())
    got = couette_stress_factor(H, ff._C, ff._EPS, jc._FAR, jc._FAR_TERMS)
    np.testing.assert_allclose(got, jc.couette_stress_factor_reference(H), rtol=1e-12, atol=0)


@pytest.mark.parametrize("gamma", [1.0, 2.0, 6.0])  # tabulated, interpolated, power law
@pytest.mark.parametrize("variance_ratio", [0.0, 0.6])
def test_compiled_face_factors_equal_their_numpy_twin(gamma, variance_ratio):
    from crankfilm.film import journal_rough as jr

    surface = replace(SURFACE, pattern_ratio=gamma, variance_ratio=variance_ratio)
    s = surface.sigma
    # h/σ from -3 (the closest the rough film may close) to beyond 40, with both sides of
    # each switch: the fits' clip (H = 1), Φ_s's branches (H = 5), the exact mean gap (8.3)
    edges = [1.0, 5.0, 8.3]
    H = np.concatenate([np.linspace(-3.0, 45.0, 72 * 24 - 9),
                        [e * (1.0 + d) for e in edges for d in (-1e-9, 0.0, 1e-9)]])
    rng = np.random.default_rng(7)
    h_tf = s * H.reshape(72, 24)  # a journal film's fields, every H on each
    h_af = s * rng.permutation(H)[:72 * 23].reshape(72, 23)
    h = s * rng.permutation(H).reshape(72, 24)
    got = jr.face_factors(surface, h_tf, h_af, h)
    ref = jr.face_factors_reference(surface, h_tf, h_af, h)
    for f in ("gt", "ga", "dgt", "dga", "couette", "dcouette", "slope", "curvature"):
        np.testing.assert_allclose(getattr(got, f), getattr(ref, f), rtol=1e-12, atol=0,
                                   err_msg=f)


@pytest.mark.parametrize("gamma", [1.0, 2.0, 6.0])  # tabulated, interpolated, power law
@pytest.mark.parametrize("variance_ratio", [0.0, 0.6])
def test_compiled_rough_friction_equals_its_numpy_twin(gamma, variance_ratio):
    from crankfilm.film import journal_contact as jc
    from crankfilm.film.loads import _weights

    bearing = _rough(variance_ratio=variance_ratio, pattern_ratio=gamma)
    grid = Grid(72, 24)
    s = bearing.surface.sigma
    rng = np.random.default_rng(11)
    # h/σ from -3 to beyond 40 (both sides of SHEAR_MIN, the fits' clip, H = 30 of φ_f)
    h = s * rng.permutation(np.linspace(-3.0, 45.0, 72 * 25)).reshape(72, 25)
    p = 1e6 * rng.random((72, 25))
    p[:, [0, -1]] = 0.0  # the ambient edges
    fill = np.where(rng.random((72, 25)) < 0.3, rng.random((72, 25)), 1.0)
    wz = _weights(grid, bearing)[1]
    args = (bearing, grid, p, h, fill, OMEGA, MU, wz)
    got, ref = jc.rough_friction(*args), jc.rough_friction_reference(*args)
    np.testing.assert_allclose(got, ref, rtol=1e-12, atol=0)


def test_compiled_rough_sources_equal_their_numpy_twin():
    from crankfilm.film import journal_rough as jr
    from crankfilm.film.journal import node_unit_fields

    bearing, grid = _rough(variance_ratio=0.6), Grid(72, 24)
    s = bearing.surface
    rng = np.random.default_rng(5)
    h = s.sigma * rng.uniform(-3.0, 45.0, (3, 72, 25))
    ff = jr.face_factors_reference(s, h[0], h[1][:, :24], h[2])
    unit = node_unit_fields(bearing, grid)
    v = np.array([0.02, -0.01, 0.5, -0.3]) * bearing.clearance * OMEGA
    args = (ff, unit, v, OMEGA, MU, grid.dtheta)
    np.testing.assert_allclose(jr.rough_sources(*args), jr.rough_sources_reference(*args),
                               rtol=1e-12, atol=0)


@pytest.mark.parametrize("moving", [True, False])
def test_compiled_rough_position_fields_equal_their_numpy_twin(moving):
    from crankfilm.film import journal_rough as jr
    from crankfilm.film.journal import _frame

    bearing, grid = _rough(variance_ratio=0.6), Grid(72, 24)
    s = bearing.surface
    rng = np.random.default_rng(3)
    h = s.sigma * rng.uniform(-3.0, 45.0, (3, 72, 25))
    ff = jr.face_factors_reference(s, h[0], h[1][:, :24], h[2])
    fr = _frame(bearing, grid)
    v = np.array([0.02, -0.01, 0.5, -0.3]) * bearing.clearance * OMEGA * moving
    dz = bearing.length / grid.n_axial
    for n in (4, 2):  # every coordinate, or the translations alone
        args = (ff, fr.unit_tf[:n], fr.unit_af[:n], fr.unit[:n], v, fr.unit, OMEGA, MU,
                1.0 / (bearing.radius * grid.dtheta) ** 2, 1.0 / dz**2, grid.dtheta)
        for a, b in zip(jr.rough_position_fields(*args),
                        jr.rough_position_fields_reference(*args), strict=True):
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=0)


def test_compiled_journal_gaps_equal_their_numpy_twin_bit_for_bit():
    # h = C - (x + ζβ) cos θ - (y - ζα) sin θ on the nodes and both kinds of faces.
    from crankfilm.film.journal import _frame, _h, gap_reference

    bearing, grid = _rough(), Grid(72, 24)
    fr = _frame(bearing, grid)
    C = bearing.clearance
    st = JournalState(0.4 * C, -0.3 * C, 0.2 * C / bearing.length, -0.1 * C / bearing.length)
    for c, s, z in ((fr.c_n, fr.s_n, fr.z), (fr.c_f, fr.s_f, fr.z), (fr.c_n, fr.s_n, fr.zf)):
        got, want = _h(bearing, st, c, s, z), gap_reference(bearing, st, c, s, z)
        assert got.shape == want.shape and np.array_equal(got, want)
