"""Dynamically loaded journal bearing: steady limit, force balance, time order, Newton, collapse."""

from __future__ import annotations

import numpy as np
import pytest

from crankfilm import validation
from crankfilm.dynamics.journal import (
    BodyState,
    FilmBody,
    FilmCollapseError,
    FilmOptions,
    Support,
)
from crankfilm.dynamics.orbit import _ALIGNED, LoadTable, solve_orbit
from crankfilm.dynamics.step import step
from crankfilm.errors import SolverError
from crankfilm.film.journal import Grid, JournalBearing
from tests.conftest import MU, OMEGA

GRID = Grid(36, 12)
BEARING = JournalBearing(radius=8e-3, length=19.5e-3, clearance=11e-6)


rotating_load = validation.rotating_load  # a rotating part, a second harmonic, a steady part


@pytest.mark.parametrize(("model", "feed", "mass"), [
    ("short", "none", 0.0), ("finite", "none", 0.0), ("finite", "hmax", 0.0),
    ("finite", "none", 0.5),
])
def test_constant_load_orbit_settles_at_the_steady_equilibrium(model, feed, mass,
                                                               validation_rows):
    """Under a steady load the dynamic solution ends where the steady solver is: ε within
    1 %, attitude within 1° (the rows of the validation page)."""
    rows = validation.constant_load_orbit(model, feed, mass)  # raises if it did not settle
    validation_rows("constant_load_orbits", rows)
    assert [(c.tolerance, c.kind) for c in rows] == [(0.01, "rel"), (1.0, "abs")]
    for c in rows:
        assert c.holds, c
    # The journal sits ahead of the load in the direction of rotation (+X side for -Y load).
    res = solve_orbit(BEARING, OMEGA, MU, LoadTable.constant((0.0, -300.0)), model,
                      "reynolds", feed, GRID, steps=180, mass=mass, tol=1e-4)
    assert res.position[-1][0] > 0.0


def test_mean_film_force_balances_the_mean_load_over_a_periodic_cycle(validation_rows):
    """Periodic motion: the cycle mean of m q̈ vanishes, so the film carries the mean load."""
    c = validation.rotating_load_balance()  # raises if the orbit is not periodic
    validation_rows("rotating_load", [c])
    assert (c.reference, c.tolerance, c.kind) == (0.0, 0.01, "abs") and c.holds, c
    # ... while at each instant the journal's inertia takes part of the load.
    res = solve_orbit(BEARING, OMEGA, MU, rotating_load(), "finite", grid=GRID, steps=180,
                      mass=2.0)
    assert np.abs(res.force + res.load).max() > 0.1


def _second_cycle(scheme: str, steps: int) -> np.ndarray:
    res = solve_orbit(BEARING, OMEGA, MU, rotating_load(), "short", grid=GRID, steps=steps,
                      max_cycles=2, scheme=scheme, newton_tol=1e-10)
    assert res.periodic.cycles == 2
    return res.position / BEARING.clearance


@pytest.mark.slow
def test_bdf2_converges_at_second_order_and_beats_backward_euler():
    ref = _second_cycle("bdf2", 720)
    err = {}
    for scheme in ("bdf2", "euler"):
        for n in (90, 180):
            k = 720 // n
            err[scheme, n] = np.abs(_second_cycle(scheme, n) - ref[k - 1::k]).max()
    for scheme, lo, hi in (("bdf2", 1.7, 2.6), ("euler", 0.8, 1.2)):
        order = np.log2(err[scheme, 90] / err[scheme, 180])
        assert lo < order < hi, (scheme, order)
    assert err["bdf2", 180] < 0.1 * err["euler", 180]


def test_newton_converges_on_every_step_with_a_small_contraction():
    """The Newton matrix (exact damping, approximate stiffness) contracts by ≲ ω Δt."""
    opts = FilmOptions(MU, "finite", "reynolds", "none", GRID, newton_tol=1e-11, max_newton=20)
    body = FilmBody(np.zeros((2, 2)), np.zeros((2, 2)), (Support("j", BEARING, _ALIGNED),),
                    OMEGA, opts)
    n = 180
    dt = 2 * np.pi / (OMEGA * n)
    load = rotating_load(4.0)(2 * np.pi * np.arange(1, n + 1) / n)
    state, warm = BodyState.at_rest(2), None
    ratios, iters, eps = [], [], []
    for cycle in range(3):
        state = BodyState(0.0, state.q, state.v, state.q_prev, state.v_prev, state.dt_prev)
        for i in range(n):
            state, res, warm = step(body, state, dt, load[i], warm)
            if cycle == 2:
                c = np.array(res.corrections)
                ratios.extend(c[1:] / c[:-1])
                iters.append(res.iterations)
                eps.append(np.hypot(*state.q) / BEARING.clearance)
    assert max(eps) > 0.85  # a heavily loaded film: the stiffness neglect matters most here
    ratios = np.array(ratios)
    assert np.median(ratios) < 0.05
    assert ratios.max() < 0.5
    assert max(iters) <= 8


def test_a_load_the_film_cannot_carry_raises_film_collapse():
    with pytest.raises(FilmCollapseError) as info:
        solve_orbit(BEARING, OMEGA, MU, rotating_load(50.0), "finite", grid=GRID, steps=90)
    exc = info.value
    msg = str(exc)
    assert msg.startswith("journal bearing: film collapse at crank angle ")
    assert " deg: h_min = " in msg and " um <= " in msg
    assert 0.0 <= exc.crank_angle_deg < 360.0
    assert exc.h_min <= exc.threshold == pytest.approx(0.02 * BEARING.clearance)


def test_newton_failure_names_the_crank_angle_and_the_residual():
    opts = FilmOptions(MU, "finite", grid=GRID, newton_tol=1e-12, max_newton=2)
    body = FilmBody(np.zeros((2, 2)), np.zeros((2, 2)), (Support("j", BEARING, _ALIGNED),),
                    OMEGA, opts)
    dt = 2 * np.pi / (OMEGA * 360)
    with pytest.raises(SolverError) as info:
        step(body, BodyState.at_rest(2), dt, np.array([0.0, -300.0]))
    assert not isinstance(info.value, FilmCollapseError)
    assert str(info.value).startswith("j: Newton iteration of the step to crank angle 1.0 deg "
                                      "did not converge in 2 iterations")
    assert "residual" in str(info.value)
