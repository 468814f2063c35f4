"""The periodic-orbit driver on maps whose fixed points are known exactly."""

from __future__ import annotations

import numpy as np

from crankfilm.periodic import Anderson, march_to_periodic


def _linear_map(a: np.ndarray, b: np.ndarray):
    """One 'cycle' x -> A x + b, reported as its own orbit (a fixed point x* = (I - A)^-1 b)."""
    def one(x):
        y = a @ x + b
        return y, y.copy(), None
    return one


def test_plain_marching_converges_to_the_fixed_point_of_a_contraction():
    a = np.array([[0.5, 0.1], [0.0, 0.3]])
    b = np.array([1.0, -2.0])
    run = march_to_periodic(_linear_map(a, b), np.zeros(2), tol=1e-10, max_cycles=200)
    assert run.converged
    np.testing.assert_allclose(run.state, np.linalg.solve(np.eye(2) - a, b), atol=1e-9)


def test_anderson_takes_far_fewer_cycles_on_a_slow_mode():
    a = np.diag([0.97, 0.6, -0.5])  # a slow monotone mode, a fast one, an alternating one
    b = np.array([0.3, 0.2, -0.1])
    exact = np.linalg.solve(np.eye(3) - a, b)
    plain = march_to_periodic(_linear_map(a, b), np.zeros(3), tol=1e-8, max_cycles=2000)
    acc = march_to_periodic(_linear_map(a, b), np.zeros(3), tol=1e-8, max_cycles=2000,
                            accelerate=Anderson(lambda x: x, lambda v, x: v, max_step=100.0))
    assert plain.converged and acc.converged
    assert acc.cycles < plain.cycles / 10
    np.testing.assert_allclose(acc.state, exact, atol=1e-7)
    assert not acc.unstable


def test_anderson_finds_and_flags_a_repelling_periodic_orbit():
    from scipy.optimize import fsolve

    a = np.diag([1.05, 0.5])  # the fixed point repels along the first axis

    def one(x):
        # weakly nonlinear, so the secant model is not exact and a residual remains
        y = a @ x + np.array([0.01, 0.2]) + 0.02 * x**2
        return y, y.copy(), None

    acc = march_to_periodic(one, np.zeros(2), tol=1e-3, max_cycles=60,
                            accelerate=Anderson(lambda x: x, lambda v, x: v, max_step=1.0))
    exact = fsolve(lambda x: one(x)[0] - x, np.array([-0.2, 0.4]))
    assert acc.converged  # the orbit meets the test of two plain cycles within tol ...
    np.testing.assert_allclose(acc.state, exact, atol=1e-2)
    assert acc.unstable  # ... but the change grows away from it, and that is reported
    # plain marching from rest never finds it: it runs away
    plain = march_to_periodic(one, np.zeros(2), tol=1e-3, max_cycles=60)
    assert not plain.converged


def test_a_run_that_cannot_converge_says_so():
    a = np.array([[0.0, -1.0], [1.0, 0.0]])  # a rotation: never settles
    run = march_to_periodic(_linear_map(a, np.zeros(2)), np.array([1.0, 0.0]), tol=1e-6,
                            max_cycles=12)
    assert not run.converged and run.cycles == 12
