"""Short-bearing model against Ocvirk's closed forms, and the finite model's short limit."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from crankfilm import validation
from crankfilm.film.journal import Grid
from crankfilm.film.steady import dimensionless


@pytest.mark.parametrize("eps", [0.1, 0.3, 0.5, 0.7])
@pytest.mark.parametrize("l_over_d", [0.25, 0.5, 1.0])
def test_short_bearing_matches_ocvirk(l_over_d, eps, validation_rows):
    # S, tan(attitude) and Q_s/Q within 0.5 %: the rows of the validation page.
    rows = validation.ocvirk_short_bearing(l_over_d, eps)
    validation_rows("ocvirk", rows)
    assert len(rows) == 3 and {(c.tolerance, c.kind) for c in rows} == {(0.005, "rel")}
    for c in rows:
        assert c.holds, c


def test_short_bearing_matches_ocvirk_at_high_eccentricity_on_a_fine_grid(validation_rows):
    # At ε = 0.9 the pressure peak is narrow; the θ quadrature needs more nodes.
    ld, eps, grid = validation.OCVIRK_FINE
    assert (ld, eps, grid) == (0.5, 0.9, (288, 24))
    rows = validation.ocvirk_short_bearing(ld, eps, grid, "reynolds",
                                           ("sommerfeld", "side_flow_ratio"))
    validation_rows("ocvirk", rows)
    assert len(rows) == 2 and {(c.tolerance, c.kind) for c in rows} == {(0.005, "rel")}
    for c in rows:
        assert c.holds, c


@pytest.mark.parametrize("eps", [0.1, 0.3, 0.5, 0.7, 0.9])
@pytest.mark.parametrize("l_over_d", [0.25, 1.0])
def test_short_bearing_loads_on_the_default_grid_match_ocvirk_to_a_tenth_of_a_percent(
        l_over_d, eps):
    """Exact column integrals and boundary-following θ panels: S and the attitude to
    rounding, the side-flow ratio (nodal flows) within 0.1 %, even at ε = 0.9."""
    from crankfilm.film.steady import ocvirk

    got = dimensionless(l_over_d, eps, "short", "gumbel", "none")
    ref = ocvirk(l_over_d, eps)
    assert got["sommerfeld"] == pytest.approx(ref["sommerfeld"], rel=1e-9)
    assert got["attitude_deg"] == pytest.approx(ref["attitude_deg"], rel=1e-9)
    assert got["side_flow_ratio"] == pytest.approx(ref["side_flow_ratio"], rel=1e-3)


def test_short_bearing_resultants_equal_adaptive_quadrature_between_the_film_boundaries():
    """Force, moment and damping of an aligned, squeezing journal against scipy's adaptive
    quadrature in θ, split at the film boundaries found by root bracketing, of a 3-point
    Gauss ζ rule (exact for the polynomial ζ profiles). The damping fields do not vanish
    where the film ends, so the nodal rule is only first order there."""
    from scipy.integrate import quad
    from scipy.optimize import brentq

    from crankfilm.film.journal import JournalBearing, JournalState, film_thickness
    from crankfilm.film.short_bearing import solve_short, source_fields

    b = JournalBearing(8e-3, 19.5e-3, 11e-6)
    st = JournalState(x=5e-6, y=-4e-6, dx=2e-3, dy=-1e-3)
    om, mu, L, R = 373.0, 5e-3, b.length, b.radius
    got = solve_short(b, Grid(), st, om, mu)[0].resultants
    xg, wg = np.polynomial.legendre.leggauss(3)
    z, wz = 0.5 * L * xg, 0.5 * L * wg

    def column(th, k, moment):
        f = source_fields(b, np.array([th]), np.array([0.0, 1.0]), st, om, mu)[:, 0]
        if f[0, 0] >= 0.0:  # no tilt: the whole column is full or empty
            return 0.0
        h3 = film_thickness(b, st, np.array([th]), np.zeros(1))[0, 0] ** 3
        p = (z**2 - L**2 / 4) * (f[k, 0] + (f[k, 1] - f[k, 0]) * z / 3) / (2 * h3)
        return float(((z if moment else 1.0) * p) @ wz)

    def a0(th):
        return source_fields(b, np.array([th]), np.zeros(1), st, om, mu)[0, 0, 0]

    grid = np.linspace(0, 2 * np.pi, 73)
    roots = [brentq(a0, lo, hi, xtol=1e-14) for lo, hi in zip(grid[:-1], grid[1:], strict=True)
             if a0(lo) * a0(hi) < 0]
    assert len(roots) == 2
    lo, hi = roots if a0(0.5 * sum(roots)) < 0 else (roots[1], roots[0] + 2 * np.pi)

    def integral(k, moment, f):  # over the arc where the film is full (zero elsewhere)
        return quad(lambda t: column(t, k, moment) * f(t), lo, hi, epsabs=1e-9, epsrel=1e-12)[0]

    for k in range(5):
        ref = R * np.array([-integral(k, False, np.cos), -integral(k, False, np.sin),
                            integral(k, True, np.sin), -integral(k, True, np.cos)])
        np.testing.assert_allclose(got[k], ref, rtol=0, atol=1e-8 * np.abs(ref).max())


def test_reynolds_and_gumbel_coincide_for_aligned_short_bearing():
    a = dimensionless(0.5, 0.6, "short", "reynolds", "none")
    b = dimensionless(0.5, 0.6, "short", "gumbel", "none")
    assert a["sommerfeld"] == pytest.approx(b["sommerfeld"], rel=1e-12)


@pytest.mark.parametrize("eps", [0.3, 0.6])
def test_finite_bearing_tends_to_short_bearing_as_l_over_d_vanishes(eps, validation_rows):
    ratios = validation.finite_to_short_ratios(eps)  # load ratio finite / short, L/D 1/2..1/8
    c = validation.finite_to_short_limit(eps, ratios)
    validation_rows("short_limit", [c])
    assert c.tolerance == 0.03 and c.holds, c
    # and the gap closes monotonically as the bearing gets shorter
    assert abs(ratios[0] - 1) > abs(ratios[1] - 1) > abs(ratios[2] - 1)


def test_tilted_short_bearing_tends_to_the_aligned_closed_form():
    """A vanishing tilt must give the aligned closed form (quadrature vs closed form)."""
    from crankfilm.film.bearing import solve_bearing
    from crankfilm.film.journal import JournalBearing, JournalState

    b = JournalBearing(8e-3, 19.5e-3, 11e-6)
    aligned = JournalState(x=5e-6, y=-2e-6, dx=1e-3)
    tilted = JournalState(x=5e-6, y=-2e-6, dx=1e-3, beta=1e-12)
    fa = solve_bearing(b, Grid(), aligned, 373.0, 5e-3, "short").loads
    ft = solve_bearing(b, Grid(), tilted, 373.0, 5e-3, "short").loads
    np.testing.assert_allclose(ft.force, fa.force, rtol=1e-6)
    np.testing.assert_allclose(ft.jacobian[:2, :2], fa.jacobian[:2, :2], rtol=1e-6)


_B = (8e-3, 19.5e-3, 11e-6)
_TWIN_STATES = {
    "tilted": dict(x=4e-6, y=-3e-6, alpha=2e-4, beta=-1.5e-4, dx=2e-3, dy=-1e-3, dalpha=0.05,
                   dbeta=0.08),
    "tilted, eccentric": dict(x=6e-6, y=4e-6, alpha=1e-4, beta=-2e-4, dx=1e-3, dy=2e-3,
                              dalpha=0.1, dbeta=0.05),
    "aligned": dict(x=4e-6, y=-3e-6, dx=1e-3, dy=2e-3, dalpha=0.1, dbeta=0.05),
    "aligned, steady": dict(x=5e-6, y=-2e-6),
}
_TWIN_GRIDS = [(48, 16), (72, 24), (36, 13)]  # 13: the trapezoidal axial rule


def _twin_case(name, grid):
    from crankfilm.film.journal import JournalBearing, JournalState

    return JournalBearing(*_B), Grid(*grid), JournalState(**_TWIN_STATES[name])


def _close(got, ref, rtol=1e-12):
    """``got`` equals ``ref`` to ``rtol`` of the largest ``|ref|``."""
    np.testing.assert_allclose(got, ref, rtol=0, atol=rtol * np.abs(ref).max())


def _columns(b, g, st, n_f=5, position=True):
    """The compiled tilted columns (pressure, derivative of field 0) of ``st``."""
    from crankfilm.film import _short_kernels as sk
    from crankfilm.film import short_bearing as sb

    cos, sin, z, _ = sb._frame(b, g)
    h_lo, h_slope, f_lo, f_slope, d = sk._column_data(
        b.clearance, b.length, sb.state_vector(st), 373.0, 5e-3, cos, sin, z[0], z[-1], n_f,
        position)
    return sk.tilted_columns(h_lo, h_slope, f_lo, f_slope, d[0], d[1], d[2], d[3], z,
                             sb._GL_X, sb._GL_W)


@pytest.mark.parametrize("grid", _TWIN_GRIDS)
@pytest.mark.parametrize("name", ["tilted", "tilted, eccentric"])
def test_compiled_tilted_columns_match_numpy_twin(name, grid):
    from crankfilm.film import _short_twin as tw
    from crankfilm.film.journal import zeta_nodes

    b, g, st = _twin_case(name, grid)
    _, p_np = tw.tilted_fields(b, g, st, 373.0, 5e-3, zeta_nodes(b, g))
    _close(_columns(b, g, st, position=False)[0], p_np)


@pytest.mark.parametrize("grid", _TWIN_GRIDS)
@pytest.mark.parametrize("name", list(_TWIN_STATES))
def test_compiled_column_derivative_equals_its_complex_step_twin(name, grid):
    """Forward mode through the column quadrature = complex step through its numpy form."""
    from crankfilm.film import _short_twin as tw
    from crankfilm.film.reynolds import gumbel_weight

    b, g, st = _twin_case(name, grid)
    p, dp = _columns(b, g, st, n_f=1)
    _close(dp * gumbel_weight(p[0]), tw.position_derivative(b, g, st, 373.0, 5e-3))


@pytest.mark.parametrize("grid", _TWIN_GRIDS)
@pytest.mark.parametrize("name", list(_TWIN_STATES))
def test_compiled_short_film_equals_its_numpy_twin(name, grid):
    """Pressure, unit fields, cavitated set, film and resultants of the one compiled pass."""
    from crankfilm.film._short_twin import short_film_reference
    from crankfilm.film.short_bearing import solve_short

    b, g, st = _twin_case(name, grid)
    sol, h = solve_short(b, g, st, 373.0, 5e-3)
    p0, dp, cav, h_ref, res = short_film_reference(b, g, st, 373.0, 5e-3)
    _close(sol.p, p0)
    _close(sol.dp, dp)
    _close(h, h_ref)
    np.testing.assert_array_equal(sol.cavitated, cav)
    for k in range(5):  # each field's force and moment on its own scale
        _close(sol.resultants[k, :2], res[k, :2])
        _close(sol.resultants[k, 2:], res[k, 2:])


@pytest.mark.parametrize("grid", _TWIN_GRIDS)
@pytest.mark.parametrize("name", list(_TWIN_STATES))
def test_compiled_short_position_jacobian_equals_its_complex_step_twin(name, grid):
    from crankfilm.film._short_twin import short_position_jacobian_reference
    from crankfilm.film.short_bearing import short_position_jacobian

    b, g, st = _twin_case(name, grid)
    got = short_position_jacobian(b, g, st, 373.0, 5e-3)
    ref = short_position_jacobian_reference(b, g, st, 373.0, 5e-3)
    # In the units of the state: per C of (x, y), per C/L of the tilt; moments per L.
    scale = np.array([1.0, 1.0, 1.0 / b.length, 1.0 / b.length])[:, None] * np.array(
        [b.clearance, b.clearance, b.clearance / b.length, b.clearance / b.length])
    _close(got * scale, ref * scale)


@pytest.mark.parametrize("name", ["aligned", "tilted"])
def test_compiled_exact_sums_and_their_derivative_equal_their_numpy_twin(name):
    """Boundary-following θ panels and exact ζ integrals (five fields), and ∂/∂(x, y) of
    the film's at fixed limits against a complex step through the numpy form."""
    from crankfilm.film import _short_twin as tw
    from crankfilm.film._short_sums_kernels import exact_sums, harmonics
    from crankfilm.film.short_bearing import _GL_W, _GL_X, state_vector

    b, g, st = _twin_case(name, (72, 24))
    a_h, b_h, h_h, da, dh = harmonics(b.clearance, state_vector(st), 373.0, 5e-3)
    got, dgot = exact_sums(a_h, b_h, h_h, da, dh, b.length, b.radius, g.dtheta, _GL_X, _GL_W,
                           True)
    _close(got, tw.exact_resultants(b, st, 373.0, 5e-3, g.dtheta))
    step = 1e-30 * b.clearance
    for k, name in enumerate(("x", "y")):
        cst = replace(st, **{name: getattr(st, name) + 1j * step})
        _close(dgot[:, k], tw.exact_resultants(b, cst, 373.0, 5e-3, g.dtheta)[0].imag / step)


def test_compiled_aligned_nodal_sums_equal_the_nodal_rule_on_the_aligned_film():
    """The tilted journal's correction subtracts the aligned film's nodal sums: the same as
    solving the aligned film on the nodes and integrating it by the loads' rule; and
    their (x, y) derivative, the nodal rule on the complex step through the columns."""
    from crankfilm.film import _short_twin as tw
    from crankfilm.film._short_sums_kernels import harmonics, nodal_sums
    from crankfilm.film.journal import JournalBearing, JournalState
    from crankfilm.film.loads import _weights, pressure_resultants
    from crankfilm.film.short_bearing import solve_short, state_vector
    from crankfilm.film.short_loads import aligned_nodal_resultants

    b = JournalBearing(8e-3, 19.5e-3, 11e-6)
    st = JournalState(x=5e-6, y=-4e-6, dx=2e-3, dy=-1e-3, dalpha=0.05, dbeta=0.08)
    g = Grid(48, 16)
    sol, _ = solve_short(b, g, st, 373.0, 5e-3)
    ref = pressure_resultants(np.concatenate([sol.p[None], sol.dp]), b, g)
    got = aligned_nodal_resultants(b, g, st, 373.0, 5e-3, _weights(g, b)[1])
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-11 * np.abs(ref).max())
    a_h, b_h, h_h, da, dh = harmonics(b.clearance, state_vector(st), 373.0, 5e-3)
    _, dgot = nodal_sums(a_h, b_h, h_h, da, dh, np.cos(g.theta), np.sin(g.theta),
                         (g.s - 0.5) * b.length, _weights(g, b)[1], g.dtheta, b.length,
                         b.radius, True)
    dref = pressure_resultants(tw.position_derivative(b, g, st, 373.0, 5e-3)[:2], b, g).T
    _close(dgot, dref)
