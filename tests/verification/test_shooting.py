"""Newton shooting on systems whose periodic orbits and Floquet multipliers are known."""

from __future__ import annotations

import numpy as np
import pytest

from crankfilm.dynamics.shooting import CycleEval, attracting_orbit, floquet, newton_orbit


def _rk4_map(rhs, jac, period: float, steps: int = 200):
    """Cycle map of ``x' = rhs(t, x)`` over one period, with its variational equation."""
    h = period / steps

    def f(t, y, n):
        x, phi = y[:n], y[n:].reshape(n, n)
        return np.concatenate([rhs(t, x), (jac(t, x) @ phi).ravel()])

    def cycle(x0, tangent):
        n = x0.size
        y = np.concatenate([x0, np.eye(n).ravel()])
        t = 0.0
        for _ in range(steps):
            k1 = f(t, y, n)
            k2 = f(t + h / 2, y + h / 2 * k1, n)
            k3 = f(t + h / 2, y + h / 2 * k2, n)
            k4 = f(t + h, y + h * k3, n)
            y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            t += h
        x = y[:n]
        return CycleEval(np.asarray(x0, float), x, x[None], y[n:].reshape(n, n) if tangent
                         else None)

    return cycle


def test_forced_damped_oscillator_orbit_and_multipliers_match_closed_form():
    w0, zeta, w = 2.0, 0.1, 1.0  # x'' + 2 ζ ω0 x' + ω0² x = cos ω t
    T = 2 * np.pi / w

    def rhs(t, x):
        return np.array([x[1], np.cos(w * t) - 2 * zeta * w0 * x[1] - w0**2 * x[0]])

    def jac(t, x):
        return np.array([[0.0, 1.0], [-(w0**2), -2 * zeta * w0]])

    res = attracting_orbit(_rk4_map(rhs, jac, T), np.array([1.0, -1.0]), tol=1e-12)
    assert res.converged and not res.repelling
    # x_p = A cos ω t + B sin ω t
    d = (w0**2 - w**2) ** 2 + (2 * zeta * w0 * w) ** 2
    a, b = (w0**2 - w**2) / d, 2 * zeta * w0 * w / d
    np.testing.assert_allclose(res.orbit.state, [a, b * w], atol=1e-6)
    wd = w0 * np.sqrt(1 - zeta**2)
    exact = np.exp((-zeta * w0 + 1j * wd) * T)
    lam = res.orbit.multipliers
    np.testing.assert_allclose(np.sort_complex(lam), np.sort_complex([exact, exact.conj()]),
                               atol=1e-6)
    assert res.orbit.attracts


# Hardening Duffing oscillator x'' + δ x' + x + β x³ = γ cos ω t near resonance: a small
# and a large stable response coexist with a saddle between them.
DELTA, BETA, GAMMA, OMEGA = 0.1, 0.3, 0.3, 1.4


def _duffing():
    def rhs(t, x):
        return np.array([x[1], GAMMA * np.cos(OMEGA * t) - DELTA * x[1] - x[0]
                         - BETA * x[0] ** 3])

    def jac(t, x):
        return np.array([[0.0, 1.0], [-1.0 - 3 * BETA * x[0] ** 2, -DELTA]])

    return _rk4_map(rhs, jac, 2 * np.pi / OMEGA)


def _all_orbits(cycle):
    roots = []
    for x0 in np.array(np.meshgrid(np.linspace(-3, 3, 5), np.linspace(-3, 3, 5))).reshape(2, -1).T:
        orb, _ = newton_orbit(cycle, x0, 1e-11, 30)
        if orb is not None and not any(np.allclose(orb.state, r.state, atol=1e-6)
                                       for r in roots):
            roots.append(orb)
    return roots


@pytest.fixture(scope="module")
def duffing_orbits():
    return _all_orbits(_duffing())


@pytest.mark.slow
def test_duffing_has_two_stable_orbits_and_a_saddle_with_liouville_multipliers(duffing_orbits):
    assert len(duffing_orbits) == 3
    assert sorted(o.attracts for o in duffing_orbits) == [False, True, True]
    T = 2 * np.pi / OMEGA
    for o in duffing_orbits:
        # Liouville: det M = exp(-δ T), for every orbit, stable or not.
        assert abs(np.prod(o.multipliers) - np.exp(-DELTA * T)) < 1e-6
        np.testing.assert_allclose(floquet(o.cycle.monodromy), o.multipliers)


@pytest.mark.slow
@pytest.mark.parametrize("start", [(0.0, 0.0), (1.0, 0.0), (-1.0, 1.0), (2.0, 2.0)])
def test_shooting_returns_the_orbit_plain_marching_reaches_from_the_start(start):
    cycle = _duffing()
    res = attracting_orbit(cycle, np.array(start))
    assert res.converged and res.orbit.attracts
    x = np.array(start)
    for _ in range(300):
        x = cycle(x, False).end
    np.testing.assert_allclose(res.orbit.state, x, atol=1e-6)


@pytest.mark.slow
@pytest.mark.parametrize("side", [1.0, -1.0])
def test_shooting_leaves_the_saddle_for_the_orbit_plain_marching_reaches(duffing_orbits, side):
    """Newton from next to the saddle converges to the saddle; the solver must leave it,
    on the side the march goes, and return the attracting orbit the march ends on (one
    side's unstable manifold runs into the small orbit, the other's into the large one).
    """
    cycle = _duffing()
    saddle = next(o for o in duffing_orbits if not o.attracts)
    lam, vec = np.linalg.eig(saddle.cycle.monodromy)
    v = np.real(vec[:, np.argmax(np.abs(lam))])
    start = saddle.state + side * 1e-3 * v
    res = attracting_orbit(cycle, start, tol=1e-11, max_step=1.0)
    assert res.converged and res.orbit.attracts
    assert len(res.repelling) == 1
    np.testing.assert_allclose(res.repelling[0].state, saddle.state, atol=1e-6)
    x = start
    for _ in range(400):
        x = cycle(x, False).end
    np.testing.assert_allclose(res.orbit.state, x, atol=1e-6)


def test_monodromy_of_the_rk4_map_matches_finite_differences():
    cycle = _duffing()
    x0 = np.array([0.5, -0.2])
    m = cycle(x0, True).monodromy
    fd = np.column_stack([(cycle(x0 + e, False).end - cycle(x0 - e, False).end) / 2e-6
                          for e in 1e-6 * np.eye(2)])
    assert np.abs(m - fd).max() <= 1e-6 * np.abs(m).max()
