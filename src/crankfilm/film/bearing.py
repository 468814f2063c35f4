"""One journal-bearing film at one instant, by either model: the entry point of the dynamics."""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from crankfilm.constants import BEARING_MODELS, BearingModel
from crankfilm.errors import InputError
from crankfilm.film import reynolds
from crankfilm.film.feed import Feed, as_feed
from crankfilm.film.journal import (
    Grid,
    JournalBearing,
    JournalState,
    journal_build,
    journal_problem,
)
from crankfilm.film.journal_jfo import ContentHistory
from crankfilm.film.leakage import edge_outflows, edge_sources, jfo_edge_sources
from crankfilm.film.loads import BearingLoads, bearing_loads
from crankfilm.film.reynolds import FilmSolution
from crankfilm.film.short_bearing import solve_short


@dataclass(frozen=True)
class BearingFilm:
    """Solved film: pressure fields, film thickness and loads.

    ``history`` is the content history a JFO step was solved with (None: steady form, or
    not JFO); the position derivative of the film needs it.

    A finite film solved directly also keeps what its solve built: the journal ``state``
    and ``feed`` it was solved at, its ``problem``, and under Reynolds or Gümbel
    cavitation the Patir–Cheng face ``factors`` (rough surfaces) and the final ``factor``
    of the film matrix, under jfo its ``terms`` (the factorised split is the solution's
    own, :attr:`~crankfilm.film.jfo.JFOSolution.split`). The position derivative
    (:func:`position_jacobian`, :func:`content_sensitivity`) and the flows
    (:func:`film_flows`) of that same state then reuse them: no second build, no second
    factorisation.
    """

    solution: FilmSolution
    h: np.ndarray
    loads: BearingLoads
    history: ContentHistory | None = None
    state: JournalState | None = field(default=None, repr=False, compare=False)
    feed: Feed | None = field(default=None, repr=False, compare=False)
    problem: reynolds.FilmProblem | None = field(default=None, repr=False, compare=False)
    factors: object = field(default=None, repr=False, compare=False)
    factor: reynolds.FilmFactor | None = field(default=None, repr=False, compare=False)
    terms: object = field(default=None, repr=False, compare=False)

    def built_at(self, state: JournalState, feed) -> bool:
        """Whether this film kept the build (and factor) of ``state`` under ``feed``."""
        return self.kept_build and self.state == state and self.feed == as_feed(feed)

    @property
    def kept_build(self) -> bool:
        """Whether the film kept its solve's build: its derivatives belong at ``state``."""
        return self.factor is not None or self.terms is not None


def solve_bearing(
    bearing: JournalBearing,
    grid: Grid,
    state: JournalState,
    omega: float,
    viscosity: float,
    model: BearingModel = "finite",
    cavitation: reynolds.Cavitation = "reynolds",
    feed="none",
    method: reynolds.Method = "direct",
    warm: FilmSolution | None = None,
    where: str = "bearing",
    sor_tol: float = 1e-9,
    history: ContentHistory | None = None,
) -> BearingFilm:
    """Pressure, loads and damping of a journal bearing.

    Parameters
    ----------
    bearing, grid, state
        Geometry [m], grid and journal state [m, rad, m/s, rad/s].
    omega : float
        Journal speed [rad/s].
    viscosity : float
        μ [Pa s].
    model : {"finite", "short"}
        2-D Reynolds equation, or the short-bearing approximation on the same grid.
    cavitation : {"reynolds", "gumbel", "jfo"}
        ``"jfo"``: mass-conserving (:mod:`crankfilm.film.jfo`), finite model; the steady form
        (the squeeze term carries the film fraction; no history) unless ``history`` is
        given.
    feed : {"none", "hmax"} or crankfilm.film.feed.Feed
        ``"hmax"``: p = 0 along the line of maximum film; a Feed also gives an axial
        groove and a supply pressure (finite model only; the short model has no
        circumferential flow for a feed to act on).
    method : {"direct", "sor"}
        Finite model only.
    warm
        Previous solution to start from.
    where
        Label for error messages (bearing name and crank angle).
    sor_tol
        Convergence tolerance of the SOR reference (relative change per sweep).
    history
        JFO only: the film content an implicit step starts from
        (:class:`~crankfilm.film.journal.ContentHistory`); the film is then solved as that
        step's film.
    """
    if model not in BEARING_MODELS:
        raise InputError("model", model, f"must be one of {', '.join(BEARING_MODELS)}")
    if not viscosity > 0.0:
        raise InputError("viscosity", viscosity, "must be positive")
    if cavitation == "jfo":
        if model != "finite" or method != "direct":
            raise InputError("cavitation", cavitation, "needs the finite model, direct method")
        from crankfilm.film.jfo import solve_jfo

        if history is None and as_feed(feed).empty:
            # Steady and unfed, the film only loses oil at its edges: its content is not
            # determined (it drains towards an empty film).
            raise InputError("feed", "none", "a steady mass-conserving (jfo) film needs an "
                             "oil feed: hmax or groove")
        problem, h = journal_problem(bearing, grid, state, omega, viscosity, feed)
        if warm is None:  # the Reynolds split is the natural start
            warm = reynolds.solve(replace(problem, f=problem.f[:1]), "reynolds", where=where)
        terms = _jfo_terms(bearing, grid, state, omega, viscosity, problem.p_held, history)
        sol = solve_jfo(problem, terms, warm, where=where)
        loads = bearing_loads(sol, h, bearing, grid, state, omega, viscosity)
        return BearingFilm(sol, h, loads, history, state, as_feed(feed), problem, terms=terms)
    elif model == "finite" and method == "direct":
        problem, h, ff = journal_build(bearing, grid, state, omega, viscosity, feed)
        sol, fac = reynolds.solve_factored(problem, cavitation, warm, where=where)
        loads = bearing_loads(sol, h, bearing, grid, state, omega, viscosity)
        return BearingFilm(sol, h, loads, None, state, as_feed(feed), problem, ff, fac)
    elif model == "finite":
        problem, h = journal_problem(bearing, grid, state, omega, viscosity, feed)
        sol = reynolds.solve(problem, cavitation, method, warm, where=where, sor_tol=sor_tol)
    else:
        sol, h = solve_short(bearing, grid, state, omega, viscosity, cavitation)
    return BearingFilm(sol, h, bearing_loads(sol, h, bearing, grid, state, omega, viscosity),
                       history if cavitation == "jfo" else None)


def _jfo_terms(bearing, grid, state, omega, viscosity, p_supply, history):
    """JFO terms of the film: the steady form, or a time step's with its content history."""
    from crankfilm.film.journal_jfo import journal_jfo_history_terms, journal_jfo_terms

    if history is None:
        return journal_jfo_terms(bearing, grid, state, omega, viscosity, p_supply)
    return journal_jfo_history_terms(bearing, grid, state, omega, viscosity, history, p_supply)


def _jfo_build(bearing, grid, state, omega, viscosity, film: BearingFilm, feed):
    """(problem, terms, split) of a JFO film at ``state``: its solve's own where it was
    solved there, else built afresh (split None: to be factorised)."""
    if film.terms is not None and film.built_at(state, feed):
        return film.problem, film.terms, getattr(film.solution, "split", None)
    problem, _ = journal_problem(bearing, grid, state, omega, viscosity, feed)
    terms = _jfo_terms(bearing, grid, state, omega, viscosity, problem.p_held, film.history)
    return problem, terms, None


def position_jacobian(bearing: JournalBearing, grid: Grid, state: JournalState, omega: float,
                      viscosity: float, film: BearingFilm, model: BearingModel = "finite",
                      cavitation: reynolds.Cavitation = "reynolds",
                      feed: str = "none") -> np.ndarray:
    """∂(F_X, F_Y, M_X, M_Y)/∂(x, y, alpha, beta) of a solved film, exact on its cavitation set.

    The finite model differentiates the discrete problem (one more back-substitution per
    coordinate, :func:`crankfilm.film.reynolds.position_derivative`); the short model by
    forward mode through its compiled film (exact to rounding). The feed line and the
    cavitation set stay where ``film`` has them.

    Parameters
    ----------
    bearing, grid, state, omega, viscosity, model, cavitation, feed
        As given to :func:`solve_bearing` for ``film``.
    film
        The solved film.

    Returns
    -------
    ndarray, shape (4, 4)
        Columns per (x, y, alpha, beta) [N/m, N/m, N/rad, N/rad; N m/m, ..., N m/rad];
        minus the stiffness matrix. On a rough surface the asperity contact's
        (``film.loads.contact_stiffness``) is included: the loads the dynamics use are
        the film's and the contact's together.
    """
    from crankfilm.film.journal import journal_position_fields
    from crankfilm.film.loads import pressure_resultants

    if model == "finite" and cavitation == "jfo":
        from crankfilm.film import jfo
        from crankfilm.film.journal_jfo import (
            couette_position_fields,
            steady_squeeze_position_fields,
        )

        problem, terms, lu = _jfo_build(bearing, grid, state, omega, viscosity, film, feed)
        dgt, dga, _ = journal_position_fields(bearing, grid, state, omega, viscosity)
        dc = couette_position_fields(bearing, grid, omega, viscosity, state=state)
        # A step's squeeze s = 12μ(∂h/∂t(v) + ĥ/γΔt) does not depend on the position; the
        # steady form's does on a rough surface (through dh_T/dh).
        ds = (steady_squeeze_position_fields(bearing, grid, state, viscosity)
              if film.history is None else None)
        dp = jfo.position_derivative(problem, terms, film.solution, dgt, dga, dc, ds, lu=lu)
    elif (model == "finite" and film.factor is not None and film.built_at(state, feed)
          and film.factor.cavitation == cavitation):
        # The solve's own build and factor: one back-substitution per coordinate.
        dgt, dga, df = journal_position_fields(bearing, grid, state, omega, viscosity,
                                               factors=film.factors)
        dp = reynolds.factor_derivative(film.factor, dgt, dga, df)
    elif model == "finite":
        problem, _ = journal_problem(bearing, grid, state, omega, viscosity, feed)
        dgt, dga, df = journal_position_fields(bearing, grid, state, omega, viscosity)
        dp = reynolds.position_derivative(problem, film.solution, dgt, dga, df, cavitation)
    else:  # the short model's resultants are not nodal sums (crankfilm.film.short_loads)
        from crankfilm.film.short_bearing import short_position_jacobian

        return with_contact(short_position_jacobian(bearing, grid, state, omega, viscosity,
                                                    film.solution), film)
    return with_contact(pressure_resultants(dp, bearing, grid).T, film)


def with_contact(stiffness: np.ndarray, film: BearingFilm) -> np.ndarray:
    """A film's position Jacobian plus its asperity contact's (rough surfaces; else as is)."""
    kc = film.loads.contact_stiffness
    return stiffness if kc is None else stiffness + kc


def film_flows(bearing: JournalBearing, grid: Grid, state: JournalState, omega: float,
               viscosity: float, film: BearingFilm, model: BearingModel = "finite",
               feed="none") -> tuple[float, float]:
    """Feed flow and side leakage of a solved film [m³/s], from one build of its problem.

    *Feed flow*: the oil entering through the feed. The feed nodes are held at the
    supply pressure; what their control volumes pass on to the film is the residual of
    their equation, ``(f - sum_faces g (p_nb - p)) / 12μ`` times the cell area (Couette,
    pressure and squeeze flows together); a JFO film gives it from its own balance. With
    no feed it is 0.

    *Leakage*: the oil leaving through both edges, outward positive: the pressure flow
    through the axial faces next to the edges plus the edge half-cells' balance
    (:mod:`crankfilm.film.leakage`). The discrete balance conserves it: a steady JFO
    film leaks its feed to rounding, and over a step feed = leakage + the change of the
    film's content, the edge half cells' included. It is second order in the grid
    (0.13 % from the fine-grid limit at 72x24 on the baseline main bearing at
    ε = 0.58, where the face flow alone is 4.7 % short). ``BearingLoads.leakage`` keeps
    the one-sided edge gradient, a diagnostic of the same limit.

    The short model has no circumferential flow to feed: it takes in whatever leaks, so
    both are its closed-form side leakage.
    """
    if model != "finite":
        return float(film.loads.leakage), float(film.loads.leakage)
    if film.problem is not None and film.built_at(state, feed):
        problem = film.problem
    else:
        problem, _ = journal_problem(bearing, grid, state, omega, viscosity, feed)
    sol = film.solution
    p = sol.p
    k = bearing.radius * grid.dtheta * bearing.length / grid.n_axial / (12.0 * viscosity)
    if getattr(sol, "supply", None) is not None:  # JFO: its own balance
        terms = _jfo_build(bearing, grid, state, omega, viscosity, film, feed)[1]
        supply = sol.supply.sum()
        sources = jfo_edge_sources(terms, sol.theta)
    else:
        sources = edge_sources(problem, sol.cavitated)
        supply = _held_residual(problem, p) if problem.held.any() else 0.0
    out_lo, out_hi = edge_outflows(problem, p, sources, k)
    return float(supply * k), out_lo + out_hi


def _held_residual(problem: reynolds.FilmProblem, p: np.ndarray) -> float:
    """What the held (feed) nodes pass on to the film, problem units (summed)."""
    gt, ga = problem.gt, problem.ga
    flux = (gt * (np.roll(p, -1, axis=0) - p)
            + np.roll(gt, 1, axis=0) * (np.roll(p, 1, axis=0) - p))[:, 1:-1]
    flux += ga[:, 1:] * (p[:, 2:] - p[:, 1:-1]) + ga[:, :-1] * (p[:, :-2] - p[:, 1:-1])
    return float((problem.f[0][:, 1:-1] - flux)[problem.held].sum())


def supply_flow(bearing: JournalBearing, grid: Grid, state: JournalState, omega: float,
                viscosity: float, film: BearingFilm, model: BearingModel = "finite",
                feed="none") -> float:
    """Oil flow entering the film through the feed [m³/s] (:func:`film_flows`)."""
    return film_flows(bearing, grid, state, omega, viscosity, film, model, feed)[0]


def side_outflow(bearing: JournalBearing, grid: Grid, state: JournalState, omega: float,
                 viscosity: float, film: BearingFilm, feed="none",
                 model: BearingModel = "finite") -> float:
    """Side leakage through both edges [m³/s], outward positive: conserved by the
    discrete balance and second order (:func:`film_flows`)."""
    return film_flows(bearing, grid, state, omega, viscosity, film, model, feed)[1]


def cavitated_fraction(film: BearingFilm) -> float:
    """Share of the film area that is cavitated [-] (interior cells; the edges run full)."""
    cav = film.solution.cavitated
    return float(cav.sum() / (cav.shape[0] * (cav.shape[1] + 1)))


@dataclass(frozen=True, eq=False)
class ContentSensitivity:
    """How a JFO step's film responds to its position and to its content history.

    Attributes
    ----------
    stiffness : ndarray, shape (4, 4)
        ∂(F_X, F_Y, M_X, M_Y)/∂(x, y, alpha, beta) at fixed history, as
        :func:`position_jacobian` gives it.
    theta_position : ndarray, shape (4, n_theta, n_axial + 1)
        ∂θ per unit of (x, y, alpha, beta), on the split.
    theta_velocity : ndarray, shape (4, n_theta, n_axial + 1)
        ∂θ per unit of (dx, dy, dalpha, dbeta), on the split.
    bearing, grid, problem, terms, solution
        The film's geometry, grid, problem, JFO terms and solution.
    split : crankfilm.film.jfo_split.SplitSolver
        The factorised balance on the solution's split, shared by every response.
    """

    stiffness: np.ndarray
    theta_position: np.ndarray
    theta_velocity: np.ndarray
    bearing: JournalBearing
    grid: Grid
    problem: object
    terms: object
    solution: FilmSolution
    split: object

    def response(self, rhs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Loads (4, m) and θ (m, n_theta, n_axial + 1) per change of the balance's
        right-hand side ``rhs`` (m, n_theta, n_axial + 1), on the film's split
        (:func:`crankfilm.film.jfo.content_response`)."""
        from crankfilm.film import jfo
        from crankfilm.film.loads import pressure_resultants

        dp, dth = jfo.content_response(self.problem, self.terms, self.solution, rhs,
                                       self.split)
        return pressure_resultants(dp, self.bearing, self.grid).T, dth


def content_sensitivity(bearing: JournalBearing, grid: Grid, state: JournalState,
                        omega: float, viscosity: float, film: BearingFilm,
                        feed="none") -> ContentSensitivity:
    """The :class:`ContentSensitivity` of a JFO step's film ``film`` (solved with a history)."""
    from crankfilm.film import jfo
    from crankfilm.film.journal import journal_position_fields
    from crankfilm.film.journal_jfo import couette_position_fields
    from crankfilm.film.loads import pressure_resultants

    problem, terms, split = _jfo_build(bearing, grid, state, omega, viscosity, film, feed)
    dgt, dga, _ = journal_position_fields(bearing, grid, state, omega, viscosity)
    dc = couette_position_fields(bearing, grid, omega, viscosity, state=state)
    # One factor for both solves: the film solve's own where it was solved at ``state``.
    if split is None:
        split = jfo.split_solver(problem, terms, film.solution)
    dp, dth = jfo.position_derivative(problem, terms, film.solution, dgt, dga, dc,
                                      with_theta=True, lu=split)
    return ContentSensitivity(with_contact(pressure_resultants(dp, bearing, grid).T, film), dth,
                              film.solution.dtheta, bearing, grid, problem, terms,
                              film.solution, split)
