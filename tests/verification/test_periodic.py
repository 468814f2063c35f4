"""The periodic-orbit driver on maps whose fixed points are known exactly."""

from __future__ import annotations

import numpy as np

from crankfilm.dynamics.periodic import march_to_periodic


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


def test_a_run_that_cannot_converge_says_so():
    a = np.array([[0.0, -1.0], [1.0, 0.0]])  # a rotation: never settles
    run = march_to_periodic(_linear_map(a, np.zeros(2)), np.array([1.0, 0.0]), tol=1e-6,
                            max_cycles=12)
    assert not run.converged and run.cycles == 12
