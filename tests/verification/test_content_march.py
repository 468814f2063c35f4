"""The accelerated march: a slowly contracting carried content settles in few revolutions,
and a shaft fed only through holes in its journal reaches its attracting orbit under JFO."""

from __future__ import annotations

import dataclasses
from types import SimpleNamespace

import numpy as np
import pytest

from crankfilm.dynamics.content_march import CarriedContent, anderson_march
from crankfilm.dynamics.film_content import FilmCarry


def _slow_map(rate: float, n: int = 4, m: int = 6, seed: int = 3):
    """A linear revolution map of a state and a carried content whose slowest mode
    contracts by ``rate``: the content is carried by the map like a film's θ."""
    rng = np.random.default_rng(seed)
    q, _ = np.linalg.qr(rng.standard_normal((n + 2 * m, n + 2 * m)))
    lam = np.linspace(0.1, rate, n + 2 * m)
    a = q @ np.diag(lam) @ q.T
    fixed = rng.uniform(0.3, 0.7, n + 2 * m)
    b = fixed - a @ fixed
    ref = [(FilmCarry(None, np.full((2, 3), 0.5), np.full((2, 3), 0.5)),)]
    content = CarriedContent(ref)

    def cycle(x, tangent):
        z = a @ np.r_[x, content.get()] + b
        content.set(z[n:])
        return SimpleNamespace(end=z[:n])

    return cycle, content, fixed, n


def test_accelerated_march_settles_a_slow_contraction_in_few_revolutions():
    """Contracting by 0.9 per revolution, a plain march needs ~130 revolutions for 1e-6;
    the accelerated one reaches the fixed point within 20."""
    cycle, content, fixed, n = _slow_map(0.9)
    out = anderson_march(cycle, content, np.full(n, 0.5), 1e-6, 20)
    assert out.converged and out.revolutions <= 20
    np.testing.assert_allclose(np.r_[out.state, content.get()], fixed, atol=1e-5)


def test_carried_content_round_trips_and_stays_a_film_fraction():
    ref = [(FilmCarry(None, np.full((2, 3), 0.2), None),
            FilmCarry(None, np.full((2, 2), 0.9), np.full((2, 2), 0.8)))]
    content = CarriedContent(ref)
    v = content.get()
    assert v.size == 2 * 6 + 2 * 4
    content.set(v + 0.5)  # θ is clipped into [0, 1]
    assert all(np.all((c.theta >= 0) & (c.theta <= 1)) for c in ref[0])
    assert np.all(ref[0][0].theta_prev == 0.7)


@pytest.mark.slow
def test_shaft_fed_through_journal_holes_reaches_its_attracting_orbit_under_jfo():
    """Constant pin load, each bearing fed only by a 3 mm hole in the journal: Newton
    stalls on the slowly settling content; the accelerated march settles it, and the
    orbit found attracts with a film content that repeats and feeds what it leaks."""
    from crankfilm import adapters, config
    from crankfilm.dynamics import shaft_orbit as so
    from crankfilm.film.feed import FeedSet, JournalHole

    steps = 90
    case = config.load_case(None, [f"numerics.steps_per_cycle={steps}",
                                   "numerics.bearing_grid=36x12"])
    sp = adapters.shaft_params(case, cavitation="jfo")
    holes = FeedSet((JournalHole(0.0, 0.0, 3e-3, 3e-3),))
    sp = dataclasses.replace(
        sp, unbalances=tuple(dataclasses.replace(u, mass_radius=0.0) for u in sp.unbalances),
        bearings=tuple(dataclasses.replace(b, feed=holes) for b in sp.bearings))
    run = so.run_crankshaft(sp, np.tile([[-300.0, 100.0]], (steps, 1)), steps=steps,
                            tol=1e-4, coarsen=False, max_cycles=30)
    assert run.converged, run.result.message
    assert np.max(np.abs(run.result.orbit.multipliers)) < 1.0
    cyc = run.cycle
    assert cyc.theta_change <= 1e-4
    assert np.all(cyc.mean_cavitated > 0.3)  # a film fed through a hole runs part-empty
    np.testing.assert_allclose(cyc.mean_supply, cyc.mean_leakage, rtol=5e-3)


def _coupled_map(coupling: float, n: int = 3, m: int = 4, seed: int = 5):
    """A linear revolution map of a shooting state x and a carried content c (not shot):
    its monodromy is that of x at fixed content, and c moves x by ``coupling``."""
    from crankfilm.dynamics.shooting_result import CycleEval

    rng = np.random.default_rng(seed)
    q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    a = np.zeros((n + m, n + m))
    a[:n, :n] = q @ np.diag([0.6, 0.4, 0.2]) @ q.T
    a[:n, n:] = coupling * rng.standard_normal((n, m))
    a[n:, :n] = 0.1 * rng.standard_normal((m, n))
    a[n:, n:] = 0.05 * np.eye(m)
    fixed = rng.uniform(0.3, 0.7, n + m)
    b = fixed - a @ fixed
    content = [np.full(m, 0.5)]

    def cycle(x, tangent):
        z = a @ np.r_[x, content[0]] + b
        content[0] = z[n:]
        return CycleEval(np.asarray(x, dtype=float), z[:n], np.zeros((1, n)),
                         a[:n, :n].copy() if tangent else None)

    return cycle, content, fixed[:n], fixed[n:], a[:n, :n]


def test_settling_revolution_on_the_orbit_keeps_its_multipliers_without_the_tangent():
    """A converged orbit whose carried content has still to settle: the next revolution
    from the same start runs without the tangent and, its state within the tolerance,
    keeps the orbit's monodromy and multipliers (the map's own)."""
    from crankfilm.dynamics.content_march import content_round
    from crankfilm.dynamics.shooting import attracting_orbit

    tol = 1e-6
    cycle, content, x_fix, c_fix, m_xx = _coupled_map(1e-5)
    result = attracting_orbit(cycle, np.full(3, 0.5), tol=tol)
    assert result.converged
    settled = content_round(cycle, result, tol, budget=10)
    assert settled.converged and settled.cycles == 1
    assert settled.orbit.cycle.monodromy is result.orbit.cycle.monodromy
    np.testing.assert_allclose(np.sort(np.abs(settled.orbit.multipliers)), [0.2, 0.4, 0.6])
    assert np.max(np.abs(settled.orbit.state - x_fix)) < 10 * tol


def test_settling_revolution_that_moves_the_state_goes_on_with_newton():
    """Where the content's change moves the state by more than the tolerance, the round
    goes on with Newton shooting (revolutions with the tangent) to the orbit."""
    from crankfilm.dynamics.content_march import content_round
    from crankfilm.dynamics.shooting import attracting_orbit

    tol = 1e-6
    cycle, content, x_fix, c_fix, m_xx = _coupled_map(1e-2)
    result = attracting_orbit(cycle, np.full(3, 0.5), tol=tol)
    assert result.converged
    content[0] = content[0] + 0.05  # the carried content far from settled
    settled = content_round(cycle, result, tol, budget=20)
    assert settled.converged and settled.cycles > 1
    assert settled.orbit.cycle.monodromy is not result.orbit.cycle.monodromy
    np.testing.assert_allclose(settled.orbit.state, x_fix, atol=1e-4)
