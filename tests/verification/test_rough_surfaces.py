"""Rough-surface sub-models against independent references: the Greenwood–Tripp integrals
against adaptive quadrature and their closed forms, the Patir–Cheng factors against their
published fitted forms (transcribed here independently of the package's tables)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate, special

from crankfilm.film.rough import (
    Roughness,
    SkirtProfile,
    asperity_pressure,
    boundary_shear,
    composite_modulus,
    contact_area_ratio,
    mean_gap,
    pressure_flow_factors,
    shear_flow_factor,
    shear_stress_factors,
)
from crankfilm.film.rough import _asperity_kernels as gt_kernels
from crankfilm.film.rough.asperity import (
    gt_fast_reference,
    gt_integral,
    gt_integrals,
    gt_integrals_fast,
    gt_integrals_reference,
)


def _f_quad(n: float, H: float) -> float:
    """F_n(H) by adaptive quadrature of its definition."""
    val, _ = integrate.quad(lambda s: (s - H) ** n * math.exp(-0.5 * s * s), H, np.inf,
                            epsabs=0.0, epsrel=1e-13, limit=200)
    return val / math.sqrt(2.0 * math.pi)


H_RANGE = np.linspace(0.0, 6.0, 61)


@pytest.mark.parametrize("n", [1.5, 2.0, 2.5])
def test_greenwood_tripp_integrals_match_quadrature(n):
    got = gt_integral(n, H_RANGE)
    want = np.array([_f_quad(n, h) for h in H_RANGE])
    assert np.max(np.abs(got / want - 1.0)) < 1e-8


def test_greenwood_tripp_values_quoted_in_the_model():
    # F_{5/2} at H = 0..3 (Greenwood & Tripp; the model's reference values).
    want = [0.616634, 0.0805623, 5.42371e-3, 1.70873e-4]
    assert gt_integral(2.5, np.arange(4.0)) == pytest.approx(want, rel=2e-6)


def test_f2_closed_form():
    H = np.linspace(0.0, 6.0, 25)
    closed = (0.5 * (H * H + 1.0) * special.erfc(H / math.sqrt(2.0))
              - H * np.exp(-0.5 * H * H) / math.sqrt(2.0 * math.pi))
    assert np.allclose(gt_integral(2.0, H), closed, rtol=1e-10, atol=0.0)


def test_compiled_integrals_equal_their_numpy_twin():
    H = np.linspace(-4.0, 13.0, 171)
    assert np.allclose(gt_integrals(H), gt_integrals_reference(H), rtol=1e-13, atol=1e-300)


def _table_points() -> np.ndarray:
    """Film parameters across the table: dense, the knots and the midpoints between them
    (where a Hermite interpolant is furthest from its data), and below its first knot."""
    knots = gt_kernels.GT_LOW + gt_kernels.GT_STEP * np.arange(gt_kernels.GT_TABLE.shape[2])
    mid = knots[:-1] + 0.5 * gt_kernels.GT_STEP
    H = np.r_[np.linspace(-6.0, 11.999, 20001), knots[:-1], mid, -5.3, -7.0]
    return H[H < gt_kernels.H_ZERO]


def test_tabulated_integrals_are_the_quadrature_to_1e_12():
    H = _table_points()
    exact, fast = gt_integrals(H), gt_integrals_fast(H)
    assert np.max(np.abs(fast / exact - 1.0)) < 1e-12
    below = H < gt_kernels.GT_LOW  # beyond the table: the quadrature itself
    assert below.any() and np.array_equal(fast[:, below], exact[:, below])
    assert np.array_equal(gt_integrals_fast(np.array([12.0, 30.0])), np.zeros((3, 2)))


def test_table_slopes_are_minus_n_times_the_order_below():
    # dF_n/dH = -n F_{n-1}: the table's F_{5/2} and F_2 slopes against F_{3/2} and F_1.
    H = np.linspace(-2.0, 8.0, 41)
    d = 1e-5
    f3, f2, f5 = gt_integrals_fast(H)
    dp, dm = gt_integrals_fast(H + d), gt_integrals_fast(H - d)
    assert np.allclose((dp[2] - dm[2]) / (2 * d), -2.5 * f3, rtol=1e-7, atol=0.0)
    # F_1 = φ(H) - H Q(H) in closed form (φ, Q: the normal density and upper tail)
    f1 = np.exp(-0.5 * H * H) / math.sqrt(2.0 * math.pi) - H * 0.5 * special.erfc(
        H / math.sqrt(2.0))
    assert np.allclose((dp[1] - dm[1]) / (2 * d), -2.0 * f1, rtol=1e-7, atol=0.0)
    assert np.all(f2 > 0.0)


def test_compiled_table_equals_its_numpy_twin():
    H = _table_points()
    assert np.allclose(gt_integrals_fast(H), gt_fast_reference(H), rtol=1e-12, atol=1e-300)


def test_power_law_fit_is_not_what_is_computed():
    # The common fit 4.4086e-5 (4 - H)^6.804 is 4x low at H = 3: the exact value is used.
    fit = 4.4086e-5 * (4.0 - 3.0) ** 6.804
    assert gt_integral(2.5, np.array([3.0]))[0] / fit > 3.5


def test_contact_pressure_derivative_is_minus_five_halves_f_three_halves():
    s = Roughness(sigma=0.3e-6)
    h = np.linspace(0.05, 2.0, 40) * 1e-6
    p, dp = asperity_pressure(h, s)
    eps = 1e-6 * s.sigma
    fd = (asperity_pressure(h + eps, s)[0] - asperity_pressure(h - eps, s)[0]) / (2 * eps)
    assert np.allclose(dp, fd, rtol=1e-6)
    assert np.all(p >= 0.0) and np.all(dp <= 0.0)


def test_contact_scale_and_area():
    s = Roughness(sigma=0.3e-6, density_radius=0.05, asperity_ratio=1e-3, modulus=1e11)
    k = 16 * math.sqrt(2) / 15 * math.pi * 0.05**2 * math.sqrt(1e-3)
    assert s.k_prime == pytest.approx(k, rel=1e-14)
    assert asperity_pressure(np.array([0.0]), s)[0][0] == pytest.approx(k * 1e11 * 0.616634,
                                                                          rel=1e-6)
    assert contact_area_ratio(np.array([0.0]), s)[0] == pytest.approx(
        math.pi**2 * 0.05**2 * 0.5, rel=1e-12)


def test_smooth_surfaces_carry_nothing():
    h = np.array([1e-9, 1e-6])
    for s in (None, Roughness(sigma=0.0)):
        p, dp = asperity_pressure(h, s)
        assert not p.any() and not dp.any()
        assert not contact_area_ratio(h, s).any()


def test_boundary_shear_is_coulomb_away_from_zero_sliding():
    s = Roughness(sigma=0.3e-6, boundary_friction=0.12)
    assert boundary_shear(np.array([1e6]), 3.0, s)[0] == pytest.approx(0.12e6, rel=1e-12)
    assert boundary_shear(np.array([1e6]), -3.0, s)[0] == pytest.approx(-0.12e6, rel=1e-12)
    assert boundary_shear(np.array([1e6]), 0.0, s)[0] == 0.0


def test_composite_modulus():
    e = composite_modulus(210e9, 0.3, 110e9, 0.26)
    assert e == pytest.approx(1 / (0.91 / 210e9 + (1 - 0.26**2) / 110e9), rel=1e-14)


# Patir & Cheng (1978, 1979) fitted forms, transcribed from their tables.
PC_PRESSURE = {1 / 9: ("exp", 1.48, 0.42), 1.0: ("exp", 0.90, 0.56), 9.0: ("pow", 0.870, 1.5)}
PC_SHEAR_FLOW = {1 / 9: (2.046, 1.12, 0.78, 0.03, 1.856), 1.0: (1.899, 0.98, 0.92, 0.05, 1.126),
                 9.0: (1.011, 0.54, 1.07, 0.08, 0.295)}
PC_STRESS = {1 / 9: (14.1, 2.45, 2.30, 0.10, 1.51, 0.52), 1.0: (11.1, 2.31, 2.38, 0.11, 1.40, 0.66),
             9.0: (8.7, 2.15, 2.97, 0.18, 0.73, 0.91)}
H_FIT = np.linspace(1.0, 8.0, 36)


def _phi_x(gamma, H):
    kind, c, r = PC_PRESSURE[gamma]
    return 1 - c * np.exp(-r * H) if kind == "exp" else 1 + c * H ** (-r)


@pytest.mark.parametrize("gamma", [1 / 9, 1.0, 9.0])
def test_pressure_flow_factors_match_patir_cheng(gamma):
    px, _, py, _ = pressure_flow_factors(H_FIT, gamma)
    assert np.allclose(px, _phi_x(gamma, H_FIT), rtol=1e-12)
    # φ_y(H, γ) = φ_x(H, 1/γ)
    assert np.allclose(py, _phi_x({1 / 9: 9.0, 1.0: 1.0, 9.0: 1 / 9}[gamma], H_FIT), rtol=1e-12)


@pytest.mark.parametrize("gamma", [1 / 9, 1.0, 9.0])
def test_shear_factors_match_patir_cheng(gamma):
    a1, e1, e2, e3, a2 = PC_SHEAR_FLOW[gamma]
    want = np.where(H_FIT <= 5, a1 * H_FIT**e1 * np.exp(-e2 * H_FIT + e3 * H_FIT**2),
                    a2 * np.exp(-0.25 * H_FIT))
    assert np.allclose(shear_flow_factor(H_FIT, gamma)[0], want, rtol=1e-12)
    a3, e4, e5, e6, d, s = PC_STRESS[gamma]
    _, _, fs, _, fp, _ = shear_stress_factors(H_FIT, gamma)
    want_fs = np.where(H_FIT <= 7, a3 * H_FIT**e4 * np.exp(-e5 * H_FIT + e6 * H_FIT**2), 0.0)
    assert np.allclose(fs, want_fs, rtol=1e-12)
    assert np.allclose(fp, 1 - d * np.exp(-s * H_FIT), rtol=1e-12)


@pytest.mark.parametrize("gamma", [1 / 9, 1.0, 3.0, 6.0, 9.0])
def test_shear_flow_branches_meet_at_five(gamma):
    # A check of the transcription: the two fitted branches of Φ_s meet at H = 5.
    lo = shear_flow_factor(np.array([5.0]), gamma)[0][0]
    hi = shear_flow_factor(np.array([5.0 + 1e-12]), gamma)[0][0]
    assert abs(lo - hi) < 1e-4


def test_factors_tend_to_the_smooth_film():
    H = np.array([400.0])  # the longitudinal patterns' φ tends to 1 as H^-1.5
    for gamma in (1 / 9, 1 / 3, 1.0, 3.0, 9.0):
        px, _, py, _ = pressure_flow_factors(H, gamma)
        assert abs(px[0] - 1) < 1e-3 and abs(py[0] - 1) < 1e-3
        assert shear_flow_factor(H, gamma)[0][0] < 1e-4
        f, _, fs, _, fp, _ = shear_stress_factors(H, gamma)
        assert abs(f[0] - 1) < 2e-3 and fs[0] == 0.0 and abs(fp[0] - 1) < 1e-6
    gap, dgap, _ = mean_gap(H)
    assert gap[0] == pytest.approx(400.0, rel=1e-15) and dgap[0] == pytest.approx(1.0)


def test_couette_stress_factor_is_continuous_and_smooth_at_three():
    f, df, *_ = shear_stress_factors(np.array([3 - 1e-9, 3 + 1e-9]))
    assert f[0] == pytest.approx(7 / 6, rel=1e-7) and f[1] == pytest.approx(7 / 6, rel=1e-7)
    assert df[0] == pytest.approx(df[1], rel=1e-6)


@pytest.mark.parametrize("gamma", [1 / 9, 0.5, 1.0, 4.0, 9.0])
def test_factor_derivatives_match_finite_differences(gamma):
    H = np.linspace(1.1, 9.5, 30)
    H = H[np.abs(H - 5.0) > 0.05]
    H = H[np.abs(H - 7.0) > 0.05]
    e = 1e-6

    def all_factors(x):
        px, dpx, py, dpy = pressure_flow_factors(x, gamma)
        s, ds = shear_flow_factor(x, gamma)
        f, df, fs, dfs, fp, dfp = shear_stress_factors(x, gamma)
        g, dg, _ = mean_gap(x)
        return np.array([px, py, s, f, fs, fp, g]), np.array([dpx, dpy, ds, df, dfs, dfp, dg])

    val, der = all_factors(H)
    fd = (all_factors(H + e)[0] - all_factors(H - e)[0]) / (2 * e)
    assert np.allclose(der, fd, rtol=1e-5, atol=1e-8)


def test_mean_gap_is_the_expected_open_gap():
    # h_T = E[max(h - δ, 0)] for Gaussian heights δ of r.m.s. σ (here σ = 1).
    for H in (0.0, 0.7, 2.0, 4.0):
        want, _ = integrate.quad(lambda d, H=H: (H - d) * math.exp(-0.5 * d * d), -np.inf, H)
        assert mean_gap(np.array([H]))[0][0] == pytest.approx(want / math.sqrt(2 * math.pi),
                                                              rel=1e-10)


def test_skirt_profile_shapes():
    p = SkirtProfile(crown_height=5e-6, crown_position=6e-3, taper=2e-6, ovality=1e-6,
                     skirt_length=20e-3)
    d, dd = p.axial(np.array([6e-3, 20e-3]))
    assert d[0] == pytest.approx(2e-6 * 6 / 20) and d[1] == pytest.approx(5e-6 + 2e-6)
    assert dd[0] == pytest.approx(2e-6 / 20e-3)
    assert p.circumferential(np.array([0.0, np.pi / 2]))[1] == pytest.approx(1e-6)
    assert SkirtProfile(skirt_length=0.02).straight
