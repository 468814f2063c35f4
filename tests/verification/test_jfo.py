"""Mass-conserving (JFO) film: Reynolds without rupture, Swift–Stieber, mass balance, slopes."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

from crankfilm.film import jfo, reynolds
from crankfilm.film.bearing import side_outflow, solve_bearing, supply_flow
from crankfilm.film.journal import (
    Grid,
    JournalBearing,
    JournalState,
    journal_position_fields,
    journal_problem,
)
from crankfilm.film.journal_jfo import couette_position_fields, journal_jfo_terms
from crankfilm.film.loads import pressure_resultants
from tests.conftest import MU, OMEGA


def test_jfo_equals_reynolds_without_rupture(main_bearing):
    """Edges pressurised above the film's suction: no node cavitates, both are one linear solve."""
    grid = Grid(48, 16)
    st = JournalState(x=0.2 * main_bearing.clearance, dx=1e-3)
    prob, _ = journal_problem(main_bearing, grid, st, OMEGA, MU)
    lin = reynolds.solve(prob, "gumbel")
    p_edge = np.full(grid.n_theta, 3.0 * np.abs(lin.p).max())
    prob = replace(prob, p_lo=p_edge, p_hi=p_edge)
    rey = reynolds.solve(prob, "reynolds")
    sol = jfo.solve_jfo(prob, journal_jfo_terms(main_bearing, grid, st, OMEGA, MU))
    assert not rey.cavitated.any() and not sol.cavitated.any()
    np.testing.assert_array_equal(sol.theta, 1.0)
    np.testing.assert_allclose(sol.p, rey.p, rtol=0, atol=1e-10 * rey.p.max())
    np.testing.assert_allclose(sol.dp, rey.dp, rtol=0, atol=1e-10 * np.abs(rey.dp).max())


def _swift_stieber(eps):
    """Infinitely long journal fed at h_max (θ = π): rupture angle and h_r/C, and p(θ)/(6μωR²/C²).

    h³ dp/dθ = 6 μ ω R² (h - h_r) from the feed, with p = 0 there and p = dp/dθ = 0 at the
    rupture; the rupture angle makes the pressure return to zero (quadrature of the closed
    integrand, to 1e-12).
    """
    def h(t):
        return 1.0 - eps * np.cos(t)

    def p(t, t_r):
        return quad(lambda u: (h(u) - h(t_r)) / h(u) ** 3, np.pi, t, epsabs=1e-13,
                    epsrel=1e-12)[0]

    t_r = brentq(lambda t: p(t, t), 2 * np.pi + 1e-6, 3 * np.pi - 1e-6, xtol=1e-13)
    return t_r, h(t_r), p


@pytest.mark.parametrize("eps", [0.3, 0.6, 0.8])
def test_long_bearing_fed_at_hmax_gives_swift_stieber_and_rupture_content(eps):
    bearing = JournalBearing(0.01, 0.02, 1e-5)
    grid = Grid(1440, 2)  # one interior row; its axial conductances are cut below
    st = JournalState(x=eps * bearing.clearance)
    prob, h = journal_problem(bearing, grid, st, OMEGA, MU, "hmax")
    prob = replace(prob, ga=np.zeros_like(prob.ga))  # infinitely long: no axial flow
    # a single row does not coarsen: the active set walks its boundary node by node
    start = reynolds.solve(prob, "reynolds", max_iter=1000)
    sol = jfo.solve_jfo(prob, journal_jfo_terms(bearing, grid, st, OMEGA, MU), start)
    t_r, h_r, p_ref = _swift_stieber(eps)
    scale = 6 * MU * OMEGA * bearing.radius**2 / bearing.clearance**2
    th = grid.theta
    # from the feed (θ = π) round to the rupture, unwrapped past 2π
    t_unwrapped = np.where(th >= np.pi, th, th + 2 * np.pi)
    ref = np.array([scale * p_ref(t, t_r) if t < t_r else 0.0 for t in t_unwrapped])
    got = sol.p[:, 1]
    assert np.abs(got - ref).max() <= 0.005 * ref.max()
    cav = sol.cavitated[:, 0]
    assert cav.any()
    content = h[cav, 1] * sol.theta[cav, 1]
    np.testing.assert_allclose(content, h_r * bearing.clearance, rtol=0.005)


def test_jfo_mass_balance_on_every_control_volume_and_over_the_domain(main_bearing):
    grid = Grid()
    st = JournalState(x=0.7 * main_bearing.clearance, y=0.1 * main_bearing.clearance,
                      dx=2e-3, dy=-1e-3)
    prob, _ = journal_problem(main_bearing, grid, st, OMEGA, MU, "hmax")
    terms = journal_jfo_terms(main_bearing, grid, st, OMEGA, MU)
    sol = jfo.solve_jfo(prob, terms, reynolds.solve(prob, "reynolds"))
    res = jfo.residual(prob, terms, sol.p, sol.theta)
    supply = sol.supply.sum()
    assert supply > 0.0
    assert np.abs(res[~prob.held]).max() <= 1e-8 * supply
    # over the domain: what the feed passes on leaves through the two edges (the
    # boundary faces of the finite volumes) and fills the squeezed gap
    p = sol.p
    out = (prob.ga[:, 0] * (p[:, 1] - p[:, 0]) + prob.ga[:, -1] * (p[:, -2] - p[:, -1])).sum()
    squeeze = (terms.squeeze * sol.theta)[:, 1:-1].sum()
    assert abs(supply - out - squeeze) <= 1e-8 * supply
    assert sol.theta.min() >= 0.0 and sol.theta.max() <= 1.0
    assert np.all(sol.p[:, 1:-1][sol.cavitated] == 0.0)


def test_jfo_position_derivative_and_damping_equal_central_differences(main_bearing):
    grid = Grid(48, 16)
    st = JournalState(x=0.6 * main_bearing.clearance, y=-0.2 * main_bearing.clearance)
    base = solve_bearing(main_bearing, grid, st, OMEGA, MU, "finite", "jfo", "hmax")
    prob, _ = journal_problem(main_bearing, grid, st, OMEGA, MU, "hmax")
    dgt, dga, _ = journal_position_fields(main_bearing, grid, st, OMEGA, MU, 2)
    dc = couette_position_fields(main_bearing, grid, OMEGA, MU, 2)
    dp = jfo.position_derivative(prob, journal_jfo_terms(main_bearing, grid, st, OMEGA, MU),
                                 base.solution, dgt, dga, dc)
    J = pressure_resultants(dp, main_bearing, grid)[:, :2].T
    d = 1e-6 * main_bearing.clearance
    for k, name in enumerate(("x", "y", "dx", "dy")):
        f = []
        for sgn in (1, -1):
            s2 = replace(st, **{name: getattr(st, name) + sgn * d})
            f.append(solve_bearing(main_bearing, grid, s2, OMEGA, MU, "finite", "jfo", "hmax",
                                   warm=base.solution).loads.force)
        fd = (f[0] - f[1]) / (2 * d)
        got = J[:, k] if k < 2 else base.loads.jacobian[:2, k - 2]
        assert np.abs(got - fd).max() <= 1e-4 * np.abs(fd).max(), name


def test_jfo_supply_equals_the_conservative_side_leakage_of_a_steady_bearing(main_bearing):
    grid = Grid()
    st = JournalState(x=0.7 * main_bearing.clearance)
    bf = solve_bearing(main_bearing, grid, st, OMEGA, MU, "finite", "jfo", "hmax")
    q = supply_flow(main_bearing, grid, st, OMEGA, MU, bf, "finite", "hmax")
    assert q == pytest.approx(side_outflow(main_bearing, grid, st, OMEGA, MU, bf, "hmax"),
                              rel=1e-10)
    # steady, fed on the line of maximum film: the film is Swift–Stieber's
    rey = solve_bearing(main_bearing, grid, st, OMEGA, MU, "finite", "reynolds", "hmax")
    np.testing.assert_allclose(bf.solution.p, rey.solution.p, rtol=0,
                               atol=1e-10 * rey.solution.p.max())


def _march(bearing, grid, states, dt):
    """Implicit JFO steps along prescribed journal positions; yields each step's pieces."""
    from crankfilm.film.journal import film_thickness, zeta_nodes
    from crankfilm.film.journal_jfo import journal_jfo_step_terms

    z = zeta_nodes(bearing, grid)
    st0 = states[0]
    prob, _ = journal_problem(bearing, grid, st0, OMEGA, MU, "hmax")
    sol = jfo.solve_jfo(prob, journal_jfo_terms(bearing, grid, st0, OMEGA, MU),
                        reynolds.solve(prob, "reynolds"))
    h_old, th_old = film_thickness(bearing, st0, grid.theta, z), sol.theta
    for st in states[1:]:
        prob, h = journal_problem(bearing, grid, st, OMEGA, MU, "hmax")
        terms = journal_jfo_step_terms(bearing, grid, st, OMEGA, MU, h_old, th_old, dt)
        sol = jfo.solve_jfo(prob, terms, sol)
        yield prob, terms, sol, h, h_old, th_old
        h_old, th_old = h, sol.theta


def test_jfo_time_steps_conserve_mass_per_control_volume_and_over_the_domain(main_bearing):
    """A journal squeezed towards the bearing and pulled back: the cavity fills and empties."""
    C = main_bearing.clearance
    grid = Grid(48, 12)
    w = 2 * OMEGA  # fast squeeze: the film content lags
    dt = 2 * np.pi / w / 40
    states = [JournalState(x=C * (0.5 + 0.3 * np.sin(w * k * dt))) for k in range(41)]
    rows = 0
    for prob, terms, sol, h, h_old, th_old in _march(main_bearing, grid, states, dt):
        res = jfo.residual(prob, terms, sol.p, sol.theta)
        supply = sol.supply.sum()
        scale = np.abs(sol.supply).sum() + np.abs(terms.constant).sum() * 1e-3
        assert np.abs(res[~prob.held]).max() <= 1e-8 * scale
        p = sol.p
        out = (prob.ga[:, 0] * (p[:, 1] - p[:, 0]) + prob.ga[:, -1] * (p[:, -2] - p[:, -1])).sum()
        # content change of the film over the step, in the problem's units (12 μ / Δt)
        dcontent = 12 * MU / dt * (h * sol.theta - h_old * th_old)[:, 1:-1].sum()
        assert abs(supply - out - dcontent) <= 1e-8 * scale
        rows += 1
    assert rows == 40


def test_jfo_time_step_jacobian_equals_central_differences(main_bearing):
    """∂F/∂x_new of one implicit step (the step's squeeze included) for the dynamics' Newton."""
    from crankfilm.film.journal import film_thickness, zeta_nodes
    from crankfilm.film.journal_jfo import journal_jfo_step_terms, squeeze_position_fields

    C = main_bearing.clearance
    grid = Grid(48, 12)
    dt = 1e-5
    st0 = JournalState(x=0.5 * C)
    z = zeta_nodes(main_bearing, grid)
    prob0, _ = journal_problem(main_bearing, grid, st0, OMEGA, MU, "hmax")
    s0 = jfo.solve_jfo(prob0, journal_jfo_terms(main_bearing, grid, st0, OMEGA, MU))
    h_old = film_thickness(main_bearing, st0, grid.theta, z)

    def step(st):
        prob, _ = journal_problem(main_bearing, grid, st, OMEGA, MU, "hmax")
        terms = journal_jfo_step_terms(main_bearing, grid, st, OMEGA, MU, h_old, s0.theta, dt)
        return prob, terms, jfo.solve_jfo(prob, terms, s0)

    st = JournalState(x=0.5 * C + 2e-3 * dt, y=-1e-3 * dt)
    prob, terms, sol = step(st)
    dgt, dga, _ = journal_position_fields(main_bearing, grid, st, OMEGA, MU, 2)
    dp = jfo.position_derivative(prob, terms, sol, dgt, dga,
                                 couette_position_fields(main_bearing, grid, OMEGA, MU, 2),
                                 squeeze_position_fields(main_bearing, grid, MU, dt, 2))
    J = pressure_resultants(dp, main_bearing, grid)[:, :2].T
    d = 1e-7 * C
    for k, name in enumerate(("x", "y")):
        f = [pressure_resultants(step(replace(st, **{name: getattr(st, name) + sgn * d}))[2].p,
                                 main_bearing, grid)[:2] for sgn in (1, -1)]
        fd = (f[0] - f[1]) / (2 * d)
        assert np.abs(J[:, k] - fd).max() <= 1e-4 * np.abs(fd).max(), name


def test_split_solver_matches_the_sparse_lu_twin_with_re_formation_inside_the_film(
        main_bearing):
    """The banded factorisation with its low-rank correction solves the same balance as LU."""
    from crankfilm.film.journal import film_thickness, zeta_nodes
    from crankfilm.film.journal_jfo import journal_jfo_step_terms

    C = main_bearing.clearance
    grid = Grid(48, 12)
    st0 = JournalState(x=0.6 * C * np.cos(-0.8), y=0.6 * C * np.sin(-0.8), dx=0.01, dy=-0.02)
    prob0, _ = journal_problem(main_bearing, grid, st0, OMEGA, MU, "hmax")
    terms0 = journal_jfo_terms(main_bearing, grid, st0, OMEGA, MU)
    ref0 = jfo.solve_jfo(prob0, terms0, method="lu")
    st = JournalState(x=0.5 * C)
    h_old = film_thickness(main_bearing, st0, grid.theta, zeta_nodes(main_bearing, grid))
    prob, _ = journal_problem(main_bearing, grid, st, OMEGA, MU, "hmax")
    terms = journal_jfo_step_terms(main_bearing, grid, st, OMEGA, MU, h_old, ref0.theta, 1e-4)
    for pr, tm in ((prob0, terms0), (prob, terms)):
        a = jfo.solve_jfo(pr, tm, ref0, method="lu")
        b = jfo.solve_jfo(pr, tm, ref0, method="split")
        np.testing.assert_allclose(b.p, a.p, rtol=0, atol=1e-10 * a.p.max())
        np.testing.assert_allclose(b.theta, a.theta, rtol=0, atol=1e-10)
        np.testing.assert_allclose(b.dp, a.dp, rtol=0, atol=1e-10 * np.abs(a.dp).max())
    # the step re-forms the film inside the bearing: the low-rank correction is exercised
    from crankfilm.film.jfo_split import SplitSolver

    assert SplitSolver(prob.gt, prob.ga, prob.held, b.cavitated, terms.couette,
                       terms.squeeze).k > 0


@pytest.mark.parametrize("cavitation", ["reynolds", "jfo"])
def test_groove_at_a_supply_pressure_holds_its_nodes_and_balances_the_film(main_bearing,
                                                                            cavitation):
    from crankfilm.film.feed import Feed

    grid = Grid()
    feed = Feed("groove", angle=0.5 * np.pi, width=np.radians(20), pressure=1e5)
    st = JournalState(x=0.3 * main_bearing.clearance, y=-0.6 * main_bearing.clearance)
    bf = solve_bearing(main_bearing, grid, st, OMEGA, MU, "finite", cavitation, feed)
    prob, _ = journal_problem(main_bearing, grid, st, OMEGA, MU, feed)
    assert prob.held.any(axis=1).sum() == 5  # 20° over 5° nodes
    p = bf.solution.p
    np.testing.assert_array_equal(p[:, 1:-1][prob.held], 1e5)
    terms = journal_jfo_terms(main_bearing, grid, st, OMEGA, MU, 1e5)
    theta = getattr(bf.solution, "theta", np.ones_like(p))
    res = jfo.residual(prob, terms, p, theta)
    free = ~(prob.held | bf.solution.cavitated)
    scale = np.abs(prob.f[0]).max()
    assert np.abs(res[free]).max() <= 1e-9 * scale
    if cavitation == "reynolds":  # the multiplier of the cavitated nodes: no suction
        assert res[bf.solution.cavitated].max() <= 1e-9 * scale
    else:  # what the groove passes on leaves through the edges
        out = (prob.ga[:, 0] * (p[:, 1] - p[:, 0]) + prob.ga[:, -1] * (p[:, -2] - p[:, -1])).sum()
        assert bf.solution.supply.sum() == pytest.approx(out, rel=1e-9)


def _starved_slider(n_x, theta_in, method):
    """A converging slider (h_in = 2 h_out) sliding along j, fed with a film fraction theta_in."""
    L, h_in, h_out, U, mu = 0.02, 2e-5, 1e-5, 1.0, 0.01
    n_t = 1  # one column: the film is uniform round (no circumferential flow)
    x = np.linspace(0.0, L, n_x + 1)
    xf = 0.5 * (x[1:] + x[:-1])
    dx = L / n_x

    def h(z):
        return h_out + (h_in - h_out) * (1.0 - z / L)

    ga = np.tile(h(xf) ** 3 / dx**2, (n_t, 1))
    gt = np.zeros((n_t, n_x + 1))  # uniform round: no circumferential flow to conduct
    c = np.zeros((n_t, n_x + 1))
    c[:, :-1] = 6 * mu * U * h(xf) / dx  # face j+1/2, which a node's content leaves by
    f = np.zeros((1, n_t, n_x + 1))
    f[0, :, 1:-1] = c[:, 1:-1] - c[:, :-2]
    zero = np.zeros(n_t)
    prob = reynolds.FilmProblem(gt=gt, ga=ga, f=f, p_lo=zero, p_hi=zero,
                                held=np.zeros((n_t, n_x - 1), bool))
    terms = jfo.JFOTerms(couette=c, squeeze=np.zeros_like(c), constant=np.zeros_like(c),
                         unit=np.zeros((0, n_t, n_x + 1)), direction="+axial",
                         theta_edge=theta_in)
    return prob, terms, jfo.solve_jfo(prob, terms, method=method), x, h, (L, h_in, U, mu)


@pytest.mark.parametrize("theta_in", [0.55, 0.62])
def test_starved_slider_builds_pressure_only_where_its_film_is_full(theta_in):
    """Sliding skirt-like film (Couette along the axis) fed a partial film, below what the
    flooded slider takes (h* = 2 h_in h_out / (h_in + h_out) = 0.667 h_in): the content
    h θ = θ_in h_in holds up to the re-formation point x_f, and from there the slider
    carries just that, U θ_in h_in / 2, so ``h³ p' = 6 μ U (h - θ_in h_in)``; x_f makes
    the pressure return to zero at the outlet (closed integrand, by quadrature)."""
    # the re-formation point falls inside a cell: first order there, hence the fine grid
    prob, terms, sol, x, h, (L, h_in, U, mu) = _starved_slider(4000, theta_in, "split")
    h_star = theta_in * h_in

    def p_of(z, x_f):
        return 6 * mu * U * quad(lambda u: (h(u) - h_star) / h(u) ** 3, x_f, z,
                                 epsabs=1e-6, epsrel=1e-12)[0]

    x_h = L * (1.0 - (h_star - 1e-5) / (h_in - 1e-5))  # where h = h_star
    x_f = brentq(lambda xf: p_of(L, xf), 0.0, x_h - 1e-9, xtol=1e-15)
    ref = np.array([p_of(z, x_f) if z > x_f else 0.0 for z in x])
    got = sol.p[0]
    assert np.abs(got - ref).max() <= 0.005 * ref.max()
    cav = sol.cavitated[0]
    dx = x[1] - x[0]
    assert cav[x[1:-1] < x_f - 2 * dx].all() and not cav[x[1:-1] > x_f + 2 * dx].any()
    # away from the full film (its last node takes the film's pressure backflow)
    inner = cav & np.append(cav[1:], False)
    np.testing.assert_allclose(h(x[1:-1][inner]) * sol.theta[0, 1:-1][inner], h_star,
                               rtol=1e-3)
    # exactly, per cell: the content a cavitated node passes on is what entered the film
    flux = terms.couette[0, 1:-1][inner] * sol.theta[0, 1:-1][inner]
    np.testing.assert_allclose(flux, terms.couette[0, 0] * theta_in, rtol=1e-9)
    # what enters at the inlet edge leaves at the outlet
    out = prob.ga[0, -1] * (sol.p[0, -2] - sol.p[0, -1]) + terms.couette[0, -2]
    assert out == pytest.approx(terms.couette[0, 0] * theta_in, rel=1e-8)


def test_axial_couette_split_solver_matches_the_lu_twin():
    a = _starved_slider(60, 0.8, "lu")[2]
    b = _starved_slider(60, 0.8, "split")[2]
    np.testing.assert_allclose(b.p, a.p, rtol=0, atol=1e-10 * a.p.max())
    np.testing.assert_allclose(b.theta, a.theta, rtol=0, atol=1e-10)


def test_jfo_time_step_without_rupture_equals_reynolds_with_the_step_velocity(main_bearing):
    """Edges pressurised, no node cavitates: a backward-Euler step's content term,
    12 μ (h - h_old)/Δt with θ = 1, is the Reynolds squeeze term of the velocity
    (x - x_old)/Δt (h is linear in the journal position), so both solve one linear film."""
    from crankfilm.film.journal import film_thickness, zeta_nodes
    from crankfilm.film.journal_jfo import journal_jfo_step_terms

    C = main_bearing.clearance
    grid = Grid(48, 16)
    dt = 2e-5
    old = JournalState(x=0.3 * C, y=-0.1 * C)
    v = (0.02, 0.015)  # [m/s]: the step moves the journal by v Δt
    new = JournalState(x=old.x + v[0] * dt, y=old.y + v[1] * dt, dx=v[0], dy=v[1])
    prob, _ = journal_problem(main_bearing, grid, new, OMEGA, MU)
    lin = reynolds.solve(prob, "gumbel")
    p_edge = np.full(grid.n_theta, 3.0 * np.abs(lin.p).max())
    prob = replace(prob, p_lo=p_edge, p_hi=p_edge)
    rey = reynolds.solve(prob, "reynolds")
    z = zeta_nodes(main_bearing, grid)
    h_old = film_thickness(main_bearing, old, grid.theta, z)
    full = np.ones_like(h_old)
    sol = jfo.solve_jfo(prob, journal_jfo_step_terms(main_bearing, grid, new, OMEGA, MU, h_old,
                                                     full, dt))
    assert not rey.cavitated.any() and not sol.cavitated.any()
    np.testing.assert_array_equal(sol.theta, 1.0)
    np.testing.assert_allclose(sol.p, rey.p, rtol=0, atol=1e-10 * rey.p.max())
    # the step's squeeze is a large share of the film: without the motion it differs
    h_new = film_thickness(main_bearing, new, grid.theta, z)
    still = jfo.solve_jfo(prob, journal_jfo_step_terms(main_bearing, grid, new, OMEGA, MU,
                                                       h_new, full, dt))
    assert np.abs(still.p - sol.p).max() > 0.5 * np.abs(sol.p - p_edge[0]).max()


@pytest.mark.parametrize("direction", ["theta", "+axial", "-axial"])
def test_compiled_mass_balance_residual_equals_its_numpy_twin_bit_for_bit(main_bearing, direction):
    # The balance sum g (p_nb - p) - (c θ - c_up θ_up + s θ + s0) on a film with cavitated
    # rows, a partly filled inflow edge and every term non-zero.
    grid = Grid(24, 10)
    st = JournalState(x=0.6 * main_bearing.clearance, dx=1e-3)
    prob, _ = journal_problem(main_bearing, grid, st, OMEGA, MU, "hmax")
    rng = np.random.default_rng(11)
    p = np.abs(rng.normal(size=prob.gt.shape)) * 1e6
    theta = rng.uniform(0.2, 1.0, prob.gt.shape)
    # the inflow edge's content one number, or one per row (a skirt's wall film)
    for edge in (0.4, rng.uniform(0.1, 1.0, grid.n_theta)):
        terms = replace(journal_jfo_terms(main_bearing, grid, st, OMEGA, MU),
                        direction=direction, theta_edge=edge,
                        constant=rng.normal(size=prob.gt.shape) * 1e-12)
        # the same operations in the same order: bit for bit
        np.testing.assert_array_equal(jfo.residual(prob, terms, p, theta),
                                      jfo.residual_reference(prob, terms, p, theta))


def test_compiled_known_flow_equals_its_numpy_twin_bit_for_bit(main_bearing):
    # The flow from the feed line and both pressurised edges into their neighbours.
    grid = Grid(24, 10)
    st = JournalState(x=0.6 * main_bearing.clearance)
    prob, _ = journal_problem(main_bearing, grid, st, OMEGA, MU, "hmax")
    rng = np.random.default_rng(12)
    prob = replace(prob, p_lo=rng.uniform(0, 1e5, grid.n_theta),
                   p_hi=rng.uniform(0, 1e5, grid.n_theta))
    assert prob.held.any()
    for supply in (2e5, rng.uniform(1e5, 3e5, prob.held.shape)):
        np.testing.assert_array_equal(jfo._known_flow(prob, supply),
                                      jfo.known_flow_reference(prob, supply))
