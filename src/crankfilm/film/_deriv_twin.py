"""Pure-numpy twin of the film's position derivative (scipy sparse), for the tests."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crankfilm.film._reynolds_twin import assemble_sparse
from crankfilm.film.problem import Cavitation, FilmProblem, FilmSolution
from crankfilm.film.reynolds import gumbel_weight


def position_derivative_reference(problem: FilmProblem, solution: FilmSolution, dgt: np.ndarray,
                                  dga: np.ndarray, df: np.ndarray,
                                  cavitation: Cavitation = "reynolds") -> np.ndarray:
    """Same answer as :func:`position_derivative`, by scipy sparse LU (the kernel's twin)."""
    import scipy.sparse.linalg as sla

    n_t, n_nodes = solution.p.shape
    fixed = problem.held | solution.cavitated if cavitation == "reynolds" else problem.held
    A, b = assemble_sparse(problem, fixed)
    if cavitation == "reynolds":
        p = solution.p
    else:
        p = np.zeros((n_t, n_nodes))
        p[:, 0], p[:, -1] = problem.p_lo, problem.p_hi
        p[:, 1:-1] = sla.spsolve(A.tocsc(), b[:, 0]).reshape(n_t, -1)
    dp = np.zeros((df.shape[0], n_t, n_nodes))
    for k in range(df.shape[0]):
        q = _FluxProblem(dgt[k], dga[k])
        rhs = (q.flux(p) - df[k][:, 1:-1]).ravel()
        rhs[fixed.ravel()] = 0.0
        dp[k, :, 1:-1] = sla.spsolve(A.tocsc(), rhs).reshape(n_t, -1)
    if cavitation == "gumbel":
        dp *= gumbel_weight(p)
    return dp


@dataclass(frozen=True)
class _FluxProblem:
    """Net face flux ``sum_faces g (p_nb - p)`` at the interior nodes, in numpy."""

    gt: np.ndarray
    ga: np.ndarray

    def flux(self, p: np.ndarray) -> np.ndarray:
        east = self.gt * (np.roll(p, -1, axis=0) - p)
        west = np.roll(self.gt, 1, axis=0) * (np.roll(p, 1, axis=0) - p)
        north = self.ga * (p[:, 1:] - p[:, :-1])
        return (east + west)[:, 1:-1] + north[:, 1:] - north[:, :-1]
