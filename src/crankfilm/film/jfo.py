"""Mass-conserving cavitation (JFO / Elrod–Adams) as a complementarity problem in p and θ.

Unknowns at every interior node: the pressure p [Pa] and the film fraction θ [-] (the
share of the gap filled with oil), with

    p >= 0,   0 <= θ <= 1,   p (1 - θ) = 0.

Mass balance of the control volume of node (i, j), in the units of the Reynolds
problem (:mod:`crankfilm.film.reynolds`, flows times 12 μ per unit area):

    sum_faces g (p_nb - p) = c_i θ_i - c_{i-1} θ_{i-1} + s_i θ_i + s0_i,

with the Couette flux through face i+1/2 upwinded (``c_i = 6 μ ω h_{i+1/2} / Δθ``
carries the content θ_i of the node upstream), ``s θ + s0`` the squeeze or time-step
term (steady: ``s = 12 μ ∂h/∂t``, ``s0 = 0``; a step of an implicit time march:
``s = 12 μ h / Δt``, ``s0 = -12 μ (h θ)_old / Δt``). With θ = 1 everywhere it is the
Reynolds problem's equation, source ``f = c_i - c_{i-1} + s``.

Solution: a primal-dual active set on the complementarity function ``min(p, 1 - θ)``
(semi-smooth Newton). Each node is either full (unknown p, θ = 1) or cavitated
(unknown θ, p = 0); on a given split the balance is linear in the unknowns and is
solved by sparse LU (the matrix is not symmetric: the Couette flux is upwinded). Full
nodes with p < 0 cavitate, cavitated nodes with θ > 1 fill, until the split settles.
No bulk modulus, no penalty. Feed nodes (``held``) are at the supply pressure and full;
the edges at their pressures and full.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from crankfilm.errors import SolverError
from crankfilm.film._jfo_lu import _damping_fields, _fields, _split_fields, _system
from crankfilm.film.jfo_split import SplitSolver, upstream
from crankfilm.film.problem import FilmProblem, FilmSolution


@dataclass(frozen=True)
class JFOTerms:
    """The mass-balance terms beyond the Reynolds problem's conductances.

    Attributes
    ----------
    couette : ndarray, shape (n_t, n_a + 1)
        ``c_i``: Couette coefficient of the face between i and i+1 (flow carried
        downstream per unit content of node i).
    squeeze : ndarray, shape (n_t, n_a + 1)
        ``s``: coefficient of θ in the squeeze or time-step term.
    constant : ndarray, shape (n_t, n_a + 1)
        ``s0``: the part without θ (zero in a steady solve).
    unit : ndarray, shape (n_v, n_t, n_a + 1)
        ∂s/∂v per unit of each velocity (12 μ ∂h/∂t per unit velocity); the damping
        fields solve with these.
    p_supply : float
        Pressure at the feed nodes [Pa].
    direction : {"theta", "+axial", "-axial"}
        Where the Couette flow runs: round the film (``i`` increasing, a journal; then
        ``couette`` is the coefficient of face i+1/2), or along ``j`` increasing or
        decreasing (a sliding skirt; ``couette`` of face j+1/2, resp. j-1/2: always the
        face a node's content leaves by).
    theta_edge : float or ndarray, shape (n_t,)
        Film fraction of the oil entering through the upstream edge (axial only): the
        oil layer left on the bore wall over the gap there, 1 = flooded; one per row.
    """

    couette: np.ndarray
    squeeze: np.ndarray
    constant: np.ndarray
    unit: np.ndarray
    p_supply: float = 0.0
    direction: str = "theta"
    theta_edge: float = 1.0


def _edge_theta(terms: JFOTerms, theta: np.ndarray) -> np.ndarray:
    """θ on all nodes (n_t, n_a + 1) with the inflow edge at its content (axial flow)."""
    th = np.array(theta, dtype=float)
    if terms.direction == "+axial":
        th[:, 0] = terms.theta_edge
    elif terms.direction == "-axial":
        th[:, -1] = terms.theta_edge
    return th


@dataclass(frozen=True)
class JFOSolution(FilmSolution):
    """A :class:`~crankfilm.film.reynolds.FilmSolution` with the film fraction and the feed flow.

    Attributes
    ----------
    theta : ndarray, shape (n_t, n_a + 1)
        Film fraction θ [-] (1 on the edges and the feed).
    supply : ndarray, shape (n_t, n_a - 1)
        Mass-balance residual of each feed node: what it passes to the film, in the
        problem's units (multiply by the cell area over 12 μ for m³/s); 0 elsewhere.
    dtheta : ndarray, shape (n_v, n_t, n_a + 1) or None
        θ per unit of each velocity on the same split (zero off the cavitated nodes;
        ``"split"`` method only).
    split : SplitSolver or None
        The factorised balance of the final split (``"split"`` method only): the
        position derivative and the content responses of the same film solve on it,
        with no factorisation of their own.
    """

    theta: np.ndarray = None  # type: ignore[assignment]
    supply: np.ndarray = None  # type: ignore[assignment]
    dtheta: np.ndarray | None = None
    split: SplitSolver | None = field(default=None, repr=False, compare=False)


def residual(problem: FilmProblem, terms: JFOTerms, p: np.ndarray,
             theta: np.ndarray) -> np.ndarray:
    """Mass-balance residual of every interior node (problem units), nodes not held at 0.

    ``sum g (p_nb - p) - (c θ - c_up θ_up + s θ + s0)``: zero at every free node of a
    solution; at a feed node it is minus the flow the feed passes to the film. Compiled
    (:func:`crankfilm.film._jfo_kernels.balance_residual`); the numpy twin is
    :func:`residual_reference`.
    """
    return _balance(problem.gt, problem.ga, p, theta, terms.couette, terms.squeeze,
                    terms.constant, terms)


def _balance(gt, ga, p, theta, couette, squeeze, constant, terms: JFOTerms) -> np.ndarray:
    """:func:`residual` of these conductances and terms (``terms``: the flow direction and
    inflow content)."""
    from crankfilm.film._jfo_kernels import DIRECTIONS, balance_residual

    c = np.ascontiguousarray
    return balance_residual(c(gt, dtype=float), c(ga, dtype=float), c(p, dtype=float),
                            c(theta, dtype=float), c(couette, dtype=float),
                            c(squeeze, dtype=float), c(constant, dtype=float),
                            DIRECTIONS[terms.direction],
                            np.ascontiguousarray(np.broadcast_to(np.asarray(
                                terms.theta_edge, dtype=float), p.shape[:1])))


def residual_reference(problem: FilmProblem, terms: JFOTerms, p: np.ndarray,
                       theta: np.ndarray) -> np.ndarray:
    """Numpy twin of :func:`residual`."""
    gt, ga = problem.gt, problem.ga
    flux = (gt * (np.roll(p, -1, axis=0) - p)
            + np.roll(gt, 1, axis=0) * (np.roll(p, 1, axis=0) - p))[:, 1:-1]
    flux += ga[:, 1:] * (p[:, 2:] - p[:, 1:-1]) + ga[:, :-1] * (p[:, :-2] - p[:, 1:-1])
    c = terms.couette
    th = _edge_theta(terms, theta)
    content = c * th - upstream(c * th, terms.direction) + terms.squeeze * th + terms.constant
    return flux - content[:, 1:-1]


def _known_flow(problem: FilmProblem, p_supply: float) -> np.ndarray:
    """Pressure flow into every interior node from the nodes of known pressure (feed, edges).
    Compiled (:func:`crankfilm.film._jfo_kernels.known_flow`; numpy twin
    :func:`known_flow_reference`)."""
    from crankfilm.film._jfo_kernels import known_flow

    c = np.ascontiguousarray
    pk = np.where(problem.held, p_supply, 0.0)
    return known_flow(c(problem.gt, dtype=float), c(problem.ga, dtype=float), pk,
                      c(problem.p_lo, dtype=float), c(problem.p_hi, dtype=float))


def known_flow_reference(problem: FilmProblem, p_supply: float) -> np.ndarray:
    """Numpy twin of :func:`_known_flow`."""
    gt, ga = problem.gt, problem.ga
    n_j = gt.shape[1] - 2
    jj = np.arange(1, n_j + 1)
    pk = np.where(problem.held, p_supply, 0.0)
    out = gt[:, jj] * np.roll(pk, -1, axis=0) + np.roll(gt, 1, axis=0)[:, jj] * np.roll(pk, 1,
                                                                                        axis=0)
    out[:, :-1] += ga[:, jj[:-1]] * pk[:, 1:]
    out[:, 1:] += ga[:, jj[1:] - 1] * pk[:, :-1]
    out[:, 0] += ga[:, 0] * problem.p_lo
    out[:, -1] += ga[:, -1] * problem.p_hi
    return out


def _split_rhs(problem: FilmProblem, terms: JFOTerms, cav: np.ndarray,
               known: np.ndarray | None = None):
    """Right-hand sides of the full and the cavitated rows (:mod:`crankfilm.film.jfo_split`);
    ``known``: :func:`_known_flow`, if already computed (it does not depend on the split)."""
    jj = np.arange(1, problem.gt.shape[1] - 1)
    known = _known_flow(problem, terms.p_supply) if known is None else known
    th_up = upstream(np.ones(cav.shape), terms.direction, terms.theta_edge)
    inflow = np.where(upstream(cav, terms.direction, False), 0.0,
                      upstream(terms.couette, terms.direction)[:, jj] * th_up)
    base = known + inflow - terms.constant[:, jj]
    return base - (terms.couette + terms.squeeze)[:, jj], base


#: Iterations of the cheap split guess at most before the exact ones.
_GUESSES = 4


def solve_jfo(problem: FilmProblem, terms: JFOTerms, warm: FilmSolution | None = None,
              max_iter: int = 80, where: str = "film", method: str = "split") -> JFOSolution:
    """Solve the mass-conserving film (steady, or one implicit time step).

    Parameters
    ----------
    problem
        The Reynolds problem of the film (its conductances, edges and feed nodes; its
        sources are not used: ``terms`` carries them split by θ).
    terms
        Couette, squeeze and time-step terms, and the supply pressure.
    warm
        A previous solution on the grid (its cavitated nodes start the split), e.g. the
        Reynolds solution or the previous time step.
    where
        Label for error messages.
    method
        ``"split"``: each split on the Reynolds solver's banded factorisation with a
        low-rank correction (:mod:`crankfilm.film.jfo_split`); ``"lu"``: the whole balance by
        sparse LU (slower; the tests' twin).

    Returns
    -------
    JFOSolution
        ``p``, ``theta``, the damping fields ``dp`` (per unit of each velocity in
        ``terms.unit``, on the final split), ``cavitated`` (θ < 1), the feed flow.

    Raises
    ------
    SolverError
        If the split does not settle in ``max_iter`` iterations.
    """
    import scipy.sparse.linalg as sla

    n_t, n_nodes = problem.gt.shape
    shape = (n_t, n_nodes - 2)
    held = problem.held
    if warm is not None and warm.cavitated.shape == shape:
        cav = warm.cavitated & ~held
    else:
        cav = (terms.couette - upstream(terms.couette, terms.direction)
               + terms.squeeze)[:, 1:-1] > 0
        cav &= ~held
    g_max = max(problem.gt.max(), problem.ga.max(), 1e-300)
    p_ref = max(float(np.abs(problem.f[0]).max() / g_max), 1e-300)  # a pressure scale
    # The split moves first with the cheap guess of SplitSolver.solve(exact=False), from
    # a JFO warm start too (a step's split moves by a few nodes: the guess finds them
    # without the low-rank correction that each exact split costs); once the guess
    # settles, exact solves on the same factorisation decide (the answer is exact).
    exact = method != "split"
    known = _known_flow(problem, terms.p_supply) if method == "split" else None
    lu = None
    for it in range(1, max_iter + 1):  # noqa: B007 (it is reported)
        if method == "split":
            if lu is None:
                lu = SplitSolver(problem.gt, problem.ga, held, cav, terms.couette,
                                 terms.squeeze, terms.direction)
            r_full, r_cav = _split_rhs(problem, terms, cav, known)
            try:
                x_p, x_t = lu.solve(r_full[None], r_cav[None], exact)
            except ZeroDivisionError:  # the march round a row cavitated all the way
                raise SolverError(
                    f"{where}: JFO film content undetermined: an axial row is cavitated all "
                    "round with nothing feeding or squeezing it (no feed, steady?)") from None
            p, th = _split_fields(problem, x_p[0], x_t[0], cav, terms.p_supply)
        else:
            A, b, keep = _system(problem, terms, cav)
            lu = sla.splu(A)
            p, th = _fields(problem, lu.solve(b), keep, cav, terms.p_supply)
        pin, tin = p[:, 1:-1], th[:, 1:-1]
        to_cav = ~cav & ~held & (pin < -1e-12 * p_ref)
        to_full = cav & (tin > 1.0 + 1e-12)
        if not (to_cav.any() or to_full.any()):
            if exact:
                break
            exact = True  # the guess has settled: check it exactly, same factorisation
            continue
        cav = (cav | to_cav) & ~to_full
        lu = None
        exact = exact or it >= _GUESSES  # a guess that keeps moving: go exact
    else:
        raise SolverError(f"{where}: JFO cavitation split still changing after {max_iter} "
                          "iterations")
    p[:, 1:-1] = np.maximum(pin, 0.0)
    th[:, 1:-1] = np.clip(tin, 0.0, 1.0)
    th = _edge_theta(terms, th)
    dth = None
    if method == "split":
        unit = terms.unit[:, :, 1:-1]
        dp, dth = _on_split(lu, p.shape, -unit, -unit * th[None, :, 1:-1])
    else:
        dp = _damping_fields(problem, terms, cav, lu, keep, th)
    supply = np.where(held, -residual(problem, terms, p, th), 0.0)
    return JFOSolution(p=p, dp=dp, cavitated=cav, iterations=it, theta=th, supply=supply,
                       dtheta=dth, split=lu if method == "split" else None)


def _on_split(lu: SplitSolver, shape, r_full: np.ndarray, r_cav: np.ndarray):
    """(p, θ) responses on a factorised split to right-hand sides (m, n_t, n_a - 1), as
    fields (m, n_t, n_a + 1): p on the full nodes, θ on the cavitated ones, 0 elsewhere."""
    x_p, x_t = lu.solve(np.ascontiguousarray(r_full), np.ascontiguousarray(r_cav))
    m = r_full.shape[0]
    dp = np.zeros((m,) + tuple(shape))
    dth = np.zeros_like(dp)
    dp[:, :, 1:-1] = np.where(lu.full, x_p, 0.0)
    dth[:, :, 1:-1] = np.where(lu.cav, x_t, 0.0)
    return dp, dth


def split_solver(problem: FilmProblem, terms: JFOTerms, solution: JFOSolution) -> SplitSolver:
    """The factorised balance on ``solution``'s split, for any number of right-hand sides."""
    return SplitSolver(problem.gt, problem.ga, problem.held, solution.cavitated, terms.couette,
                       terms.squeeze, terms.direction)


def content_response(problem: FilmProblem, terms: JFOTerms, solution: JFOSolution,
                     rhs: np.ndarray, lu: SplitSolver | None = None
                     ) -> tuple[np.ndarray, np.ndarray]:
    """Pressure and film-fraction responses of a solution's split to changes of the
    balance's right-hand side (the time-step history ``-s0`` and ``s``).

    Parameters
    ----------
    rhs : ndarray, shape (m, n_t, n_a + 1)
        Change of the right-hand side of every node's balance ``... = -s0 - s θ`` (the
        problem's units); only the interior nodes count.

    Returns
    -------
    dp, dtheta : ndarray, shape (m, n_t, n_a + 1)
        On the fixed split (p on the full nodes, θ on the cavitated ones, 0 elsewhere).

    ``lu``: the split's :func:`split_solver`, if already built.
    """
    lu = lu or split_solver(problem, terms, solution)
    r = rhs[:, :, 1:-1]
    return _on_split(lu, solution.p.shape, r, r)


def position_derivative(problem: FilmProblem, terms: JFOTerms, solution: JFOSolution,
                        dgt: np.ndarray, dga: np.ndarray, dcouette: np.ndarray,
                        dsqueeze: np.ndarray | None = None, with_theta: bool = False,
                        method: str = "split", lu: SplitSolver | None = None):
    """∂p/∂q of a JFO solution on its split (full/cavitated held fixed), per parameter.

    The balance on a fixed split, ``A(q) x = b(q)``, is linear in the coefficients
    (conductances, Couette, squeeze), so ``A dx = -(A' x - b')`` with ``A', b'`` the same
    assembly from the coefficient derivatives. ``dgt``, ``dga``, ``dcouette`` have a
    leading axis per parameter (shapes as in
    :func:`crankfilm.film.journal.journal_position_fields`). ``dsqueeze``: ∂s/∂q, needed in a
    time step (``s = 12 μ h/Δt``, :func:`crankfilm.film.journal.squeeze_position_fields`); in a
    steady solve s does not depend on the position (None). Returns shape
    (n_q, n_t, n_a + 1), zero off the full nodes: with ``dsqueeze`` this is the Jacobian
    an implicit step's Newton needs (the step's velocity is (x - x_old)/Δt).
    ``with_theta``: return ``(dp, dθ)``, dθ zero off the cavitated nodes. ``method``:
    ``"split"`` solves on the split's banded factor (the right-hand sides ``-(A' x - b')``
    are the balance residuals of the derivative coefficients at the solution); ``"lu"``
    assembles A', b' and solves by sparse LU (the tests' twin). ``lu``: the split's
    :func:`split_solver`, if already built (``"split"`` only).
    """
    from dataclasses import replace

    import scipy.sparse.linalg as sla

    zero = np.zeros_like(terms.couette)

    def dterms(k):
        ds = zero if dsqueeze is None else dsqueeze[k]
        return JFOTerms(couette=dcouette[k], squeeze=ds, constant=zero, unit=terms.unit[:0],
                        p_supply=terms.p_supply, direction=terms.direction,
                        theta_edge=terms.theta_edge)

    if method == "split":
        lu = lu or split_solver(problem, terms, solution)
        rd = np.stack([_balance(dgt[k], dga[k], solution.p, solution.theta, dcouette[k],
                                zero if dsqueeze is None else dsqueeze[k], zero, terms)
                       for k in range(dgt.shape[0])])
        dp, dth = _on_split(lu, solution.p.shape, rd, rd)
        return (dp, dth) if with_theta else dp
    cav = solution.cavitated
    A, b, keep = _system(problem, terms, cav)
    lu = sla.splu(A)
    n_t, n_nodes = problem.gt.shape
    x = np.zeros(n_t * (n_nodes - 2))
    x[~(cav | problem.held).ravel()] = solution.p[:, 1:-1][~(cav | problem.held)]
    x[cav.ravel()] = solution.theta[:, 1:-1][cav]
    x = x[keep]
    out = np.zeros((dgt.shape[0], n_t, n_nodes))
    out_th = np.zeros_like(out)
    for k in range(dgt.shape[0]):
        dprob = replace(problem, gt=dgt[k], ga=dga[k])
        Ad, bd, _ = _system(dprob, dterms(k), cav)
        dx = np.zeros(n_t * (n_nodes - 2))
        dx[keep] = lu.solve(-(Ad @ x - bd))
        out[k, :, 1:-1] = np.where(cav | problem.held, 0.0, dx.reshape(n_t, -1))
        out_th[k, :, 1:-1] = np.where(cav, dx.reshape(n_t, -1), 0.0)
    return (out, out_th) if with_theta else out
