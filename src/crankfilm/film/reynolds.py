"""The finite (2-D) Reynolds solver, shared by the journal bearings and the piston skirt.

The discrete problem on a grid periodic in the circumferential direction and bounded
axially (edge pressures prescribed) is, at every free interior node,

    sum over the four faces of g (p_neighbour - p) = f,

a finite-volume form of ``div(h^3 grad p) = 6 mu U dh/dx + 12 mu dh/dt`` scaled by the
cell area. The caller (``crankfilm.film.journal`` for bearings, the piston model for the skirt)
supplies the face conductances ``g`` and one or more source fields ``f``: field 0 is
the film at its actual state, the others the responses to unit velocities, which are
solved on field 0's final cavitation set with the same factorisation (Theory, "Journal films").

Cavitation (Theory, "Cavitation and feed"): ``"reynolds"`` solves the linear
complementarity problem ``p >= 0, A p - b >= 0, p (A p - b) = 0`` exactly by a primal-dual
active-set method on a banded Cholesky factorisation (:mod:`crankfilm.film._band`);
``"gumbel"`` solves without constraint and clips ``p < 0`` to 0. Pressures are gauge,
cavitation at 0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crankfilm.constants import CAVITATION_MODELS
from crankfilm.errors import InputError, SolverError
from crankfilm.film import _kernels
from crankfilm.film.problem import METHODS, Cavitation, FilmProblem, FilmSolution, Method


@dataclass(frozen=True, eq=False)
class FilmFactor:
    """The final factorisation of a direct solve, kept for more right-hand sides.

    Attributes
    ----------
    a : ndarray, shape (n_free, band + 1)
        Banded Cholesky factor of the film matrix on the solution's free nodes
        (:mod:`crankfilm.film._band` storage).
    pos : ndarray of int, shape (n_t, n_a - 1)
        Number of each interior node in the factor (-1: held or cavitated).
    band : int
        Half-bandwidth of ``a``.
    p_lin : ndarray, shape (n_t, n_a + 1)
        The linear solution on that set [Pa] (Reynolds: the solution; Gümbel: the
        unclipped one the derivatives need).
    cavitation : {"reynolds", "gumbel"}
    border : tuple or None
        The final set's border against ``a`` when the active set ran on one
        factorisation (:mod:`crankfilm.film._border_kernels`); None: ``a`` is the set's.
    """

    a: np.ndarray
    pos: np.ndarray
    band: int
    p_lin: np.ndarray
    cavitation: str
    border: tuple | None = None


def solve_factored(problem: FilmProblem, cavitation: Cavitation = "reynolds",
                   warm: FilmSolution | None = None, *, max_iter: int = 60,
                   where: str = "film") -> tuple[FilmSolution, FilmFactor]:
    """:func:`solve` (``direct``), and the factorisation its last active-set iteration made.

    The solution of :func:`solve` to rounding; the :class:`FilmFactor` then gives the
    position derivative (:func:`factor_derivative`) for one back-substitution per
    parameter instead of a factorisation of its own. Under Reynolds cavitation the active
    set runs on its first set's factorisation, each later set by a bordered solve
    (:mod:`crankfilm.film._border_kernels`): one factorisation per film where
    :func:`solve` makes one per active-set iteration. Arguments as for :func:`solve`.
    """
    check_options(cavitation)
    out, it, cav = _direct(problem, cavitation, warm, max_iter, where, factor="border")
    a, pos, band, *border = it[1]
    p_lin = out[0].copy()
    sol = _finish(problem, cavitation, out, it[0], cav)
    return sol, FilmFactor(a, pos, int(band), sol.p if cavitation == "reynolds" else p_lin,
                           cavitation, tuple(border) if border else None)


def factor_derivative(factor: FilmFactor, dgt: np.ndarray, dga: np.ndarray,
                      df: np.ndarray) -> np.ndarray:
    """:func:`position_derivative` of a solution from its kept factorisation.

    Parameters
    ----------
    factor
        From :func:`solve_factored` of the problem the fields below differentiate.
    dgt, dga, df
        As for :func:`position_derivative`.

    Returns
    -------
    ndarray, shape (n_q, n_t, n_a + 1)
        ∂p/∂q_k [Pa per unit of q_k].
    """
    from crankfilm.film._border_kernels import border_derivative
    from crankfilm.film._deriv_kernels import derivative_from_factor

    fields = (np.ascontiguousarray(dgt), np.ascontiguousarray(dga), np.ascontiguousarray(df),
              factor.p_lin)
    if factor.border is not None:
        dp = border_derivative(factor.a, factor.band, factor.pos, *factor.border, *fields)
    else:
        dp = derivative_from_factor(factor.a, factor.pos, factor.band, *fields)
    if factor.cavitation == "gumbel":
        dp *= gumbel_weight(factor.p_lin)
    return dp


def solve_with_position_derivative(
    problem: FilmProblem, dgt: np.ndarray, dga: np.ndarray, df: np.ndarray,
    cavitation: Cavitation = "reynolds", warm: FilmSolution | None = None, *,
    max_iter: int = 60, where: str = "film",
) -> tuple[FilmSolution, np.ndarray]:
    """:func:`solve` (``direct``) and :func:`position_derivative` with one factorisation.

    The derivative fields reuse the active set's final factorisation: each parameter
    costs one more back-substitution. Arguments as for those two functions.

    Returns
    -------
    solution : FilmSolution
    dp : ndarray, shape (n_q, n_t, n_a + 1)
    """
    sol, factor = solve_factored(problem, cavitation, warm, max_iter=max_iter, where=where)
    return sol, factor_derivative(factor, dgt, dga, df)


def check_options(cavitation: str, method: str = "direct") -> None:
    """Raise :class:`InputError` for an unknown cavitation model or method."""
    if cavitation not in CAVITATION_MODELS:
        raise InputError("cavitation", cavitation, f"must be one of {', '.join(CAVITATION_MODELS)}")
    if method not in METHODS:
        raise InputError("method", method, f"must be one of {', '.join(METHODS)}")


def solve(
    problem: FilmProblem,
    cavitation: Cavitation = "reynolds",
    method: Method = "direct",
    warm: FilmSolution | None = None,
    *,
    max_iter: int = 60,
    sor_omega: float = 1.9,
    sor_tol: float = 1e-9,
    sor_max_sweeps: int = 200_000,
    where: str = "film",
) -> FilmSolution:
    """Solve a film problem.

    Parameters
    ----------
    problem
        The discrete problem.
    cavitation
        ``"reynolds"`` (exact complementarity) or ``"gumbel"`` (half-Sommerfeld).
    method
        ``"direct"`` (active set on a banded Cholesky factorisation) or ``"sor"``
        (projected SOR, the paper's method; slow, for cross-checks only).
    warm
        A previous solution on the same grid: its cavitation set (``direct``) or its
        pressure (``sor``) is the starting point.
    where
        Text naming the film and the instant, used in error messages.

    Returns
    -------
    FilmSolution

    Raises
    ------
    SolverError
        If the active set does not settle or the matrix is not positive definite.
    """
    check_options(cavitation, method)
    if method == "sor":
        sol = _solve_sor(_fold_held(problem) if problem.supplied else problem,
                         cavitation == "reynolds", warm, sor_omega, sor_tol, sor_max_sweeps,
                         where)
        sol.p[:, 1:-1][problem.held] = problem.held_pressures()
        return sol
    out, it, cav = _direct(problem, cavitation, warm, max_iter, where)
    return _finish(problem, cavitation, out, it, cav)


def _fold_held(problem: FilmProblem) -> FilmProblem:
    """Held nodes at a supply pressure: their known flow into the neighbours moves to the
    neighbours' sources (``f - g p_s``), so the kernels can hold them at 0."""
    from dataclasses import replace

    ps = np.where(problem.held, problem.p_held, 0.0)
    pk = np.zeros(problem.f.shape[1:])
    pk[:, 1:-1] = ps
    gt, ga = problem.gt, problem.ga
    known = gt * np.roll(pk, -1, axis=0) + np.roll(gt, 1, axis=0) * np.roll(pk, 1, axis=0)
    known[:, 1:-1] += ga[:, 1:] * pk[:, 2:] + ga[:, :-1] * pk[:, :-2]
    f = problem.f.copy()
    f[0] -= known
    return replace(problem, f=f, p_held=0.0)


def _direct(problem, cavitation, warm, max_iter, where, factor=False):
    """Active set (Reynolds) or one linear solve (Gümbel, unclipped); optionally the factor
    (``factor="border"``: the bordered active set's, under Reynolds cavitation)."""
    if problem.supplied:
        out, it, cav = _direct(_fold_held(problem), cavitation, warm, max_iter, where, factor)
        out[0, :, 1:-1][problem.held] = problem.held_pressures()
        return out, it, cav
    n_f, n_t, n_nodes = problem.f.shape
    shape_int = (n_t, n_nodes - 2)
    if cavitation == "reynolds":
        if warm is not None and warm.cavitated.shape == shape_int:
            cav = warm.cavitated.copy()
        else:
            # Cold start: the set of the same film on coarser grids (crankfilm.film.multilevel),
            # or, where the grid does not halve, where the film generates suction.
            from crankfilm.film.multilevel import coarse_start

            cav = coarse_start(problem.gt, problem.ga, problem.f[0], problem.p_lo,
                               problem.p_hi, problem.held, max_iter)
            if cav is None:
                cav = problem.f[0, :, 1:-1] > 0.0
        cav &= ~problem.held
        if factor == "border" and cav.shape[1] < _kernels.WIDE_BAND:
            from crankfilm.film._border_kernels import MAX_RANK, active_set_border

            res = active_set_border(problem.gt, problem.ga, problem.f, problem.p_lo,
                                    problem.p_hi, problem.held, cav, max_iter,
                                    MAX_RANK)[:-1]
        else:
            res = _kernels.solve_set(problem.gt, problem.ga, problem.f, problem.p_lo,
                                     problem.p_hi, problem.held, cav, True, max_iter)
    else:
        cav = np.zeros(shape_int, dtype=bool)
        res = _kernels.solve_set(problem.gt, problem.ga, problem.f, problem.p_lo,
                                 problem.p_hi, problem.held, cav, False, 1)
    out, it, status = res[:3]
    if status != _kernels.OK:
        raise SolverError(
            f"{where}: Reynolds solver did not converge (cavitation set still changing after "
            f"{it} active-set iterations, or the film matrix lost positive definiteness)"
        )
    return out, ((it, res[3:]) if factor else it), cav


def _finish(problem, cavitation, out, it, cav) -> FilmSolution:
    if cavitation == "gumbel":
        # Half-Sommerfeld: p = max(p_lin, 0) of the unconstrained linear solution, so every
        # field comes from one factorisation and the unit fields are weighted to p > 0.
        positive = out[0] > 0.0
        out[1:] *= gumbel_weight(out[0])
        out[0] = np.where(positive, out[0], 0.0)
        cav = ~positive[:, 1:-1]
    return FilmSolution(p=out[0], dp=out[1:], cavitated=cav & ~problem.held, iterations=int(it))


def position_derivative(problem: FilmProblem, solution: FilmSolution, dgt: np.ndarray,
                        dga: np.ndarray, df: np.ndarray,
                        cavitation: Cavitation = "reynolds") -> np.ndarray:
    """Derivative of the film pressure with respect to parameters q (e.g. position coordinates).

    Exact derivative of the discrete solution on its cavitation set: the set is held
    fixed (its boundary moves, but the pressure and its flux vanish there, so to first
    order the film force does not see it), which makes ``dp/dq`` the solution of the same
    film matrix with the right-hand side ``df/dq - sum_faces (dg/dq)(p_nb - p)``. One
    factorisation, one back-substitution per parameter. Edge pressures are taken as
    independent of q.

    Parameters
    ----------
    problem
        The problem that ``solution`` solves.
    solution
        Its solution by :func:`solve` (either method) with the same ``cavitation``.
    dgt : ndarray, shape (n_q, n_t, n_a + 1)
        ∂gt/∂q_k [conductance units per unit of q_k].
    dga : ndarray, shape (n_q, n_t, n_a)
        ∂ga/∂q_k.
    df : ndarray, shape (n_q, n_t, n_a + 1)
        ∂f_0/∂q_k, the derivative of the source of field 0 (the actual state).
    cavitation
        ``"reynolds"``: derivative on the solution's cavitation set; ``"gumbel"``: of the
        unconstrained solution, masked to ``p > 0`` like the pressure itself.

    Returns
    -------
    ndarray, shape (n_q, n_t, n_a + 1)
        ∂p/∂q_k [Pa per unit of q_k], zero on held, cavitated and edge nodes.

    Raises
    ------
    SolverError
        If the film matrix on the set is not positive definite.
    """
    from crankfilm.film._deriv_kernels import derivative_fields

    check_options(cavitation)
    if cavitation == "reynolds":
        fixed = problem.held | solution.cavitated
    else:
        fixed = problem.held.copy()
    p = np.array(solution.p, dtype=float)
    dp, status = derivative_fields(problem.gt, problem.ga, problem.f[0], problem.p_lo,
                                   problem.p_hi, fixed, p, np.ascontiguousarray(dgt),
                                   np.ascontiguousarray(dga), np.ascontiguousarray(df),
                                   cavitation == "gumbel")
    if status != _kernels.OK:
        raise SolverError("film position derivative: the film matrix is not positive definite")
    if cavitation == "gumbel":
        dp *= gumbel_weight(p)
    return dp


def gumbel_weight(p_lin: np.ndarray) -> np.ndarray:
    """Weight of a node in the derivatives of a clipped (Gümbel) pressure ``max(p_lin, 0)``.

    1 where ``p_lin > 0``, 0 where it is negative, and 1/2 at a node that lies on the
    boundary itself (``|p_lin|`` at rounding level, as on a symmetry line): there the
    clipped pressure has a kink, and the mean of its one-sided derivatives is what a
    central difference sees.
    """
    tol = 1e-10 * np.abs(p_lin).max()
    return np.where(p_lin > tol, 1.0, np.where(p_lin >= -tol, 0.5, 0.0))


def _solve_sor(problem, complementarity, warm, omega, tol, max_sweeps, where) -> FilmSolution:
    n_f, n_t, n_nodes = problem.f.shape
    p = (warm.p.copy() if warm is not None and warm.p.shape == (n_t, n_nodes)
         else np.zeros((n_t, n_nodes)))
    sweeps, status = _kernels.sor_film(problem.gt, problem.ga, problem.f[0], problem.p_lo,
                                       problem.p_hi, problem.held, complementarity, omega, tol,
                                       max_sweeps, p)
    if status != _kernels.OK:
        raise SolverError(f"{where}: SOR did not converge in {sweeps} sweeps")
    if not complementarity:
        p = np.maximum(p, 0.0)
    cav = (p[:, 1:-1] <= 0.0) & ~problem.held
    dp = np.zeros((n_f - 1, n_t, n_nodes))
    # Unit fields: on the cavitation set (Reynolds), or unconstrained then masked (Gümbel).
    held_k = problem.held | cav if complementarity else problem.held
    for k in range(1, n_f):
        pk = np.zeros((n_t, n_nodes))
        zero = np.zeros(n_t)
        _, st = _kernels.sor_film(problem.gt, problem.ga, problem.f[k], zero, zero, held_k,
                                  False, omega, tol, max_sweeps, pk)
        if st != _kernels.OK:
            raise SolverError(f"{where}: SOR did not converge for unit field {k}")
        dp[k - 1] = pk if complementarity else pk * (p > 0.0)
    return FilmSolution(p=p, dp=dp, cavitated=cav, iterations=int(sweeps))

