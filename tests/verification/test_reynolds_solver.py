"""Finite Reynolds solver: discretisation order, complementarity, damping fields, kernels."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from crankfilm import validation
from crankfilm.film import _kernels, _reynolds_twin, reynolds
from crankfilm.film.bearing import solve_bearing
from crankfilm.film.journal import Grid, JournalBearing, JournalState, journal_problem
from tests.conftest import MU, OMEGA

TILTED = JournalState(x=4e-6, y=-3e-6, alpha=2e-4, beta=-1.5e-4, dx=2e-3, dy=-1e-3,
                      dalpha=0.05, dbeta=0.08)


def _unconstrained_force(bearing, grid, state):
    prob, _ = journal_problem(bearing, grid, state, OMEGA, MU)
    cav = np.zeros(prob.held.shape, bool)
    out, _, status = _kernels.solve_film(prob.gt, prob.ga, prob.f[:1], prob.p_lo, prob.p_hi,
                                         prob.held, cav, False, 1)
    assert status == _kernels.OK
    from crankfilm.film.loads import pressure_resultants

    return pressure_resultants(out[0], bearing, grid)


def test_finite_solver_converges_at_second_order(main_bearing):
    state = JournalState(x=0.5 * main_bearing.clearance, dy=1e-3)
    f = [_unconstrained_force(main_bearing, Grid(24 * k, 6 * k), state)[1] for k in (1, 2, 4)]
    order = np.log2((f[1] - f[0]) / (f[2] - f[1]))
    assert 1.8 < order < 2.3


def test_reynolds_solution_satisfies_complementarity(main_bearing):
    grid = Grid(72, 24)
    prob, _ = journal_problem(main_bearing, grid, TILTED, OMEGA, MU)
    sol = reynolds.solve(prob, "reynolds")
    A, b = _reynolds_twin.assemble_sparse(prob, prob.held)
    lam = A @ sol.p[:, 1:-1].ravel() - b[:, 0]
    p = sol.p[:, 1:-1].ravel()
    scale = np.abs(b[:, 0]).max()
    assert p.min() >= 0.0
    assert sol.cavitated.any() and (~sol.cavitated).any()
    # multiplier non-negative where p = 0, zero where p > 0
    assert lam[sol.cavitated.ravel()].min() >= -1e-9 * scale
    assert np.abs(lam[~sol.cavitated.ravel()]).max() <= 1e-9 * scale


@pytest.mark.parametrize("cavitation", ["reynolds", "gumbel"])
def test_compiled_solver_matches_numpy_twin(main_bearing, cavitation):
    grid = Grid(36, 12)
    prob, _ = journal_problem(main_bearing, grid, TILTED, OMEGA, MU)
    fast = reynolds.solve(prob, cavitation)
    ref = _reynolds_twin.solve_reference(prob, cavitation)
    scale = np.abs(ref.p).max()
    np.testing.assert_allclose(fast.p, ref.p, atol=1e-10 * scale)
    for k in range(4):
        np.testing.assert_allclose(fast.dp[k], ref.dp[k], atol=1e-9 * np.abs(ref.dp[k]).max())


def test_sor_reference_agrees_with_direct_solver(main_bearing):
    grid = Grid(36, 12)
    prob, _ = journal_problem(main_bearing, grid, TILTED, OMEGA, MU)
    direct = reynolds.solve(prob, "reynolds")
    sor = reynolds.solve(prob, "reynolds", "sor", sor_tol=1e-12)
    np.testing.assert_allclose(sor.p, direct.p, atol=1e-7 * direct.p.max())


@pytest.mark.parametrize("model", ["finite", "short"])
@pytest.mark.parametrize("cavitation", ["reynolds", "gumbel"])
def test_damping_fields_match_finite_difference_of_squeeze_response(main_bearing, model,
                                                                      cavitation):
    grid = Grid(48, 16)
    base = solve_bearing(main_bearing, grid, TILTED, OMEGA, MU, model, cavitation)
    names = ("dx", "dy", "dalpha", "dbeta")
    steps = (1e-6, 1e-6, 1e-5, 1e-5)
    for k, (name, d) in enumerate(zip(names, steps, strict=True)):
        fields = {n: getattr(TILTED, n) for n in ("x", "y", "alpha", "beta", *names)}
        fields[name] += d
        plus = solve_bearing(main_bearing, grid, JournalState(**fields), OMEGA, MU, model,
                             cavitation, warm=base.solution)
        fields[name] -= 2 * d
        minus = solve_bearing(main_bearing, grid, JournalState(**fields), OMEGA, MU, model,
                              cavitation, warm=base.solution)
        fd = np.concatenate([plus.loads.force - minus.loads.force,
                             plus.loads.moment - minus.loads.moment]) / (2 * d)
        col = base.loads.jacobian[:, k]
        np.testing.assert_allclose(col, fd, rtol=2e-3, atol=2e-3 * np.abs(col).max())


def test_squeeze_damping_is_dissipative(main_bearing):
    """The damping matrix -J has a positive-definite symmetric part: a squeezed film resists."""
    bf = solve_bearing(main_bearing, Grid(), TILTED, OMEGA, MU)
    D = -bf.loads.jacobian
    scale = np.diag([1.0, 1.0, main_bearing.length, main_bearing.length])
    Ds = scale @ D @ scale
    assert np.linalg.eigvalsh(0.5 * (Ds + Ds.T)).min() > 0.0


@pytest.mark.parametrize("model", ["finite", "short"])
def test_tilted_journal_moment_follows_the_more_eccentric_end(main_bearing, model):
    """Theory, "Loads, friction and leakage": a force at height ζ adds M_X = -ζ F_Y, M_Y = ζ F_X.

    With the journal offset along +X and tilted by β > 0 the upper end (ζ > 0) runs closer
    to the wall, carries most of the load, and so M_Y has the sign of F_X (pushing back,
    < 0) and grows with β; the mirror tilt gives the mirror moment.
    """
    grid = Grid()
    C = main_bearing.clearance
    res = {}
    for beta in (-0.2, 0.0, 0.2, 0.4):
        b = beta * C / main_bearing.length
        s = JournalState(x=0.4 * C, beta=b)
        res[beta] = solve_bearing(main_bearing, grid, s, OMEGA, MU, model).loads
    assert res[0.2].force[0] < 0.0
    assert abs(res[0.0].moment[1]) < 1e-9 * abs(res[0.2].moment[1])
    assert res[0.2].moment[1] < 0.0 < res[-0.2].moment[1]
    assert res[0.4].moment[1] < res[0.2].moment[1]
    np.testing.assert_allclose(res[-0.2].moment[1], -res[0.2].moment[1], rtol=1e-9)
    # α > 0 moves the upper end towards -Y: the wall pushes it back (+Y), so M_X = -ζ F_Y < 0
    s = JournalState(y=-0.4 * C, alpha=0.2 * C / main_bearing.length)
    ld = solve_bearing(main_bearing, grid, s, OMEGA, MU, model).loads
    assert ld.moment[0] < 0.0


def test_petroff_friction_at_vanishing_eccentricity(validation_rows):
    # torque and power within 1e-4 of Petroff's: the rows of the validation page
    rows = validation.petroff_friction()
    validation_rows("petroff", rows)
    assert [c.quantity for c in rows] == ["friction torque", "friction power"]
    assert {(c.tolerance, c.kind) for c in rows} == {(1e-4, "rel")}
    for c in rows:
        assert c.holds, c


def test_side_leakage_converges_with_the_grid(main_bearing):
    state = JournalState(x=0.3 * main_bearing.clearance, y=-0.5 * main_bearing.clearance)
    q = [solve_bearing(main_bearing, Grid(36 * k, 12 * k), state, OMEGA, MU).loads.leakage
         for k in (1, 2, 4)]
    assert q[2] > 0.0
    assert abs(q[1] / q[2] - 1) < 0.01
    assert abs(q[0] - q[2]) > abs(q[1] - q[2])


@settings(max_examples=25, deadline=None)
@given(
    ex=st.floats(-0.8, 0.8), ey=st.floats(-0.8, 0.8),
    vx=st.floats(-5e-3, 5e-3), vy=st.floats(-5e-3, 5e-3),
)
def test_reynolds_pressure_is_nonnegative_and_film_force_is_finite(ex, ey, vx, vy):
    main_bearing = JournalBearing(radius=8e-3, length=19.5e-3, clearance=11e-6)
    C = main_bearing.clearance
    if np.hypot(ex, ey) > 0.85:
        ex, ey = 0.5 * ex, 0.5 * ey
    s = JournalState(x=ex * C, y=ey * C, dx=vx, dy=vy)
    bf = solve_bearing(main_bearing, Grid(36, 12), s, OMEGA, MU)
    assert bf.solution.p.min() >= 0.0
    assert np.all(np.isfinite(bf.loads.force)) and np.all(np.isfinite(bf.loads.jacobian))
    # a pure squeeze film (no spin) only dissipates: its force never does positive work
    sq = solve_bearing(main_bearing, Grid(36, 12), s, 0.0, MU)
    assert np.dot(sq.loads.force, [vx, vy]) <= 1e-12 * (1 + np.abs(sq.loads.force).sum())


@pytest.mark.parametrize("feed", ["none", "hmax"])
def test_coarse_grid_start_settles_the_active_set_in_a_few_iterations(main_bearing, feed):
    """The cold start from the coarser grids changes the speed, not the answer."""
    grid = Grid(72, 24)
    prob, _ = journal_problem(main_bearing, grid, TILTED, OMEGA, MU, feed)
    sol = reynolds.solve(prob, "reynolds")
    cav = prob.f[0, :, 1:-1] > 0.0
    cav &= ~prob.held
    out, it_sign, status = _kernels.solve_film(prob.gt, prob.ga, prob.f, prob.p_lo, prob.p_hi,
                                               prob.held, cav, True, 60)
    assert status == _kernels.OK
    np.testing.assert_allclose(sol.p, out[0], rtol=0, atol=1e-11 * np.abs(out[0]).max())
    np.testing.assert_allclose(sol.dp, out[1:], rtol=0, atol=1e-11 * np.abs(out[1:]).max())
    assert sol.iterations <= 4 < it_sign


def test_equilibrium_newton_jacobian_equals_central_differences(main_bearing):
    from crankfilm.film.steady import _force_and_jacobian

    xy = np.array([3e-6, -6e-6])
    args = (main_bearing, Grid(), OMEGA, MU, "finite", "reynolds", "hmax", None)
    _, jac, _ = _force_and_jacobian(args[0], args[1], xy, *args[2:])
    d = 1e-6 * main_bearing.clearance
    fd = np.column_stack([
        (_force_and_jacobian(args[0], args[1], xy + e, *args[2:])[0]
         - _force_and_jacobian(args[0], args[1], xy - e, *args[2:])[0]) / (2 * d)
        for e in (np.array([d, 0.0]), np.array([0.0, d]))])
    assert np.abs(jac - fd).max() <= 1e-6 * np.abs(fd).max()
