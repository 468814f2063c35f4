"""Steadily loaded, aligned journal bearing: Raimondi–Boyd numbers and the equilibrium position.

Definitions (Theory, "Loads, friction and leakage"): ε = e/C; attitude angle between the
load line and the line of centres; Sommerfeld number ``S = (R/C)² μ N / P`` with N [rev/s]
and ``P = W/(2RL)``; friction variable ``(R/C) f`` with ``f = (T_f / R) / W``; flow
variable ``Q/(R C N L)`` with Q the circumferential flow entering the film just past the
line of maximum film; side-flow ratio ``Q_s/Q`` with Q_s the side leakage as the film
reports it (conserved and second order, :func:`crankfilm.film.bearing.film_flows`);
``P/p_max``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from crankfilm.errors import InputError, SolverError
from crankfilm.film.bearing import BearingFilm, film_flows, solve_bearing
from crankfilm.film.journal import (
    VELOCITIES,
    Grid,
    JournalBearing,
    JournalState,
    film_thickness,
    zeta_nodes,
)
from crankfilm.film.loads import bearing_loads, circumferential_flow
from crankfilm.film.rough.surface import is_rough

#: Largest eccentricity ratio the steady calculator accepts (the grid resolves the film).
EPS_MAX = 0.995
#: Force residual (share of the load) to which the coarse grid's equilibrium starts the
#: fine one: about the two grids' difference, below which the coarse steps buy nothing.
COARSE_TOL = 3e-2


def ocvirk(l_over_d: float, eps: float) -> dict[str, float]:
    """Short-bearing closed forms (Ocvirk, π film): S, attitude [deg], Q_s/Q."""
    s = (1 - eps**2) ** 2 / (np.pi * eps * np.sqrt(np.pi**2 * (1 - eps**2) + 16 * eps**2))
    return {
        "sommerfeld": s / l_over_d**2,
        "attitude_deg": float(np.degrees(np.arctan2(np.pi * np.sqrt(1 - eps**2), 4 * eps))),
        "side_flow_ratio": 2 * eps / (1 + eps),
    }


def check_eccentricity(eps: float, field: str = "--eccentricity") -> None:
    """Reject an eccentricity ratio outside (0, EPS_MAX]."""
    if not np.isfinite(eps) or eps <= 0.0 or eps > EPS_MAX:
        raise InputError(field, eps, f"must be in (0, {EPS_MAX}] (0 carries no load; 1 is contact)")


def _steady(bearing, grid, eps, angle, omega, viscosity, model, cavitation, feed, warm=None):
    e = eps * bearing.clearance
    st = JournalState(x=e * np.cos(angle), y=e * np.sin(angle))
    return st, solve_bearing(bearing, grid, st, omega, viscosity, model, cavitation, feed,
                             warm=warm, where="steady bearing")


def _feed_face(grid: Grid, angle: float) -> int:
    """Face index just downstream of the line of maximum film thickness."""
    return int(np.rint(((angle + np.pi) % (2 * np.pi)) / grid.dtheta)) % grid.n_theta


def dimensionless(l_over_d: float, eps: float, model: str = "finite",
                  cavitation: str = "reynolds", feed: str = "hmax",
                  grid: Grid | None = None) -> dict[str, float | str]:
    """Raimondi–Boyd quantities of an aligned bearing at eccentricity ratio ``eps``.

    Returns a dict with the keys ``model, l_over_d, eccentricity, sommerfeld,
    attitude_deg, friction_variable, flow_variable, side_flow_ratio, p_over_pmax,
    min_film_ratio``.
    """
    if not np.isfinite(l_over_d) or not 0.0 < l_over_d <= 4.0:
        raise InputError("--l-over-d", l_over_d, "must be in (0, 4]")
    check_eccentricity(eps)
    grid = grid or Grid()
    # The numbers are scale-free; any consistent set of sizes gives them.
    R, C, mu, N = 0.01, 1e-5, 0.01, 50.0
    bearing = JournalBearing(R, 2 * R * l_over_d, C)
    omega = 2 * np.pi * N
    st, bf = _steady(bearing, grid, eps, 0.0, omega, mu, model, cavitation, feed)
    Q_s = film_flows(bearing, grid, st, omega, mu, bf, model, feed)[1]
    return _numbers(bf, bearing, grid, eps, 0.0, omega, mu, model, l_over_d, Q_s)


def _numbers(bf: BearingFilm, bearing, grid, eps, angle, omega, mu, model, l_over_d, Q_s):
    # Q_s [m³/s]: the side leakage (crankfilm.film.bearing.film_flows).
    R, L, C = bearing.radius, bearing.length, bearing.clearance
    N = omega / (2 * np.pi)
    F = bf.loads.force
    W = float(np.hypot(*F))
    P = W / (2 * R * L)
    los = np.array([np.cos(angle), np.sin(angle)])
    att = float(np.degrees(np.arccos(np.clip(np.dot(-F, los) / W, -1, 1))))
    Q = circumferential_flow(bf.solution, bf.h, bearing, grid, omega, mu, _feed_face(grid, angle),
                             pressure_flow=model == "finite")
    return {
        "model": model,
        "l_over_d": float(l_over_d),
        "eccentricity": float(eps),
        "sommerfeld": float((R / C) ** 2 * mu * N / P),
        "attitude_deg": att,
        "friction_variable": float((R / C) * (bf.loads.friction_torque / R) / W),
        "flow_variable": float(Q / (R * C * N * L)),
        "side_flow_ratio": float(Q_s / Q),
        "p_over_pmax": float(P / bf.loads.max_pressure),
        "min_film_ratio": float(bf.loads.min_film / C),
    }


@dataclass(frozen=True)
class Equilibrium:
    """Equilibrium of an aligned journal under a steady load.

    ``state`` is the journal position in the fixed frame (load along -Y); ``film`` was
    solved in the line-of-centres frame (offset along +X), where its fields lie, except
    with a groove (fixed in the bearing), where it lies at ``state``.
    """

    eccentricity: float
    attitude_deg: float
    film: BearingFilm
    state: JournalState
    newton_iterations: int
    film_state: JournalState | None = None
    load: float = float("nan")
    radius: float = float("nan")

    @property
    def friction_coefficient(self) -> float:
        """Friction force / load, f = (T_f/R)/W, the boundary friction included [-]."""
        return float(self.film.loads.friction_torque / self.radius / self.load)

    @property
    def contact_load_N(self) -> float:
        """Load the asperities carry, ``|F_c|`` [N] (0 on smooth surfaces)."""
        return float(np.hypot(*self.film.loads.contact_force))

    @property
    def hydrodynamic_load_N(self) -> float:
        """Load the film carries, ``|F_h|`` [N]."""
        return float(np.hypot(*self.film.loads.force))

    def film_frame_state(self, clearance: float) -> JournalState:
        """The journal state ``film`` was solved at (its fields' frame)."""
        return self.film_state or JournalState(x=self.eccentricity * clearance)

    @property
    def xy_fixed(self) -> np.ndarray:
        """Journal position (x, y) in the fixed frame [m]."""
        return np.array([self.state.x, self.state.y])


def equilibrium(bearing: JournalBearing, omega: float, viscosity: float, load: float,
                model: str = "finite", cavitation: str = "reynolds", feed: str = "hmax",
                grid: Grid | None = None, tol: float = 1e-9) -> Equilibrium:
    """Journal position where the film force balances a steady load ``load`` [N] along -Y.

    Newton's method on the journal position (x, y) with the exact film Jacobian: the
    radial column from the film's position derivative on its cavitation set, the
    tangential one from turning the film (the aligned film and its feed line turn with
    the line of centres). The step is shortened to stay inside ``EPS_MAX`` of the
    clearance.

    On rough surfaces (``bearing.surface``) the asperity contact carries what the film
    cannot: the force balanced is film + contact, the Jacobian includes the contact's,
    and the journal may come closer than ``EPS_MAX`` (to 0.1 σ of the bushing), so a load
    above the film's capacity at low speed is carried with contact.

    Raises
    ------
    InputError
        If the load exceeds what a smooth film carries at ``EPS_MAX`` (checked before
        Newton).
    SolverError
        If Newton does not converge.
    """
    grid = grid or Grid()
    for name, v in (("--speed", omega), ("--viscosity", viscosity), ("--load", load)):
        if not np.isfinite(v) or v <= 0.0:
            raise InputError(name, v, "must be positive")
    from crankfilm.film.feed import as_feed

    if as_feed(feed).turns:
        raise InputError("feed", "journal hole", "a hole in the journal turns with it, so "
                         "its film is never steady: run the shaft (crankfilm run)")
    args = (bearing, omega, viscosity, load, model, cavitation, feed)
    xy, sol, it = _newton(*args, grid, tol)
    eps = float(np.hypot(*xy) / bearing.clearance)
    los = xy / np.hypot(*xy)
    att = float(np.degrees(np.arccos(np.clip(np.dot(np.array([0.0, -1.0]), los), -1, 1))))
    fixed = not as_feed(feed).rotation_invariant  # the film lies where the journal is
    st = JournalState(x=xy[0], y=xy[1]) if fixed else JournalState(x=eps * bearing.clearance)
    if sol.dp.shape[0] == len(VELOCITIES):
        h = film_thickness(bearing, st, grid.theta, zeta_nodes(bearing, grid))
        bf = BearingFilm(sol, h, bearing_loads(sol, h, bearing, grid, st, omega, viscosity))
    else:  # converged sooner than predicted: the damping fields with one warm solve
        bf = solve_bearing(bearing, grid, st, omega, viscosity, model, cavitation, feed,
                           warm=sol, where="steady bearing")
    return Equilibrium(eps, att, bf, JournalState(x=xy[0], y=xy[1]), it, st, load,
                       bearing.radius)


def _newton(bearing, omega, viscosity, load, model, cavitation, feed, grid, tol):
    """Newton iterations; returns the position (fixed frame), the last film, iterations."""
    C = bearing.clearance
    coarse = _coarser(grid) if model == "finite" else None
    if coarse is not None:
        # The same equilibrium on a grid with every other node, to 1e-3 of the load, is a
        # start that leaves the fine grid two or three Newton steps at ~1/8 of the cost.
        from crankfilm.film.multilevel import prolonged_start

        xy, csol, _ = _newton(bearing, omega, viscosity, load, model, cavitation, feed, coarse,
                              COARSE_TOL)
        warm = prolonged_start(csol.p, grid.n_theta, grid.n_axial + 1)
    else:
        xy = _ocvirk_start(bearing, omega, viscosity, load)
        warm = None
    applied = np.array([0.0, -load])
    rough = is_rough(bearing.surface)
    lim = max(EPS_MAX * C, C - 0.1 * bearing.surface.sigma) if rough else EPS_MAX * C
    last = False
    for it in range(1, 41):  # noqa: B007 (it is reported)
        # Quadratic convergence: when the next residual is due below tol, solve for the
        # damping fields on the way (same factorisation).
        force, jac, warm = _force_and_jacobian(bearing, grid, xy, omega, viscosity, model,
                                               cavitation, feed, warm, last)
        r = force + applied
        last = (np.hypot(*r) / load) ** 2 <= 0.1 * tol
        if np.hypot(*r) <= tol * load:
            return xy, warm, it
        try:
            step = -np.linalg.solve(jac, r)
        except np.linalg.LinAlgError:
            raise SolverError(f"steady bearing: the film's stiffness is singular at "
                              f"e/C = {np.hypot(*xy) / C:.3f} (a starved or unfed film?)") from None
        new = xy + step
        while np.hypot(*new) > lim:
            step *= 0.5
            new = xy + step
        if (not rough and it > 1 and np.hypot(*xy) >= 0.999 * lim
                and np.hypot(*new) >= 0.999 * lim):
            _check_capacity(bearing, grid, omega, viscosity, model, cavitation, feed, load)
        xy = new
    if not rough:  # a rough bearing has no capacity limit short of its asperities
        _check_capacity(bearing, grid, omega, viscosity, model, cavitation, feed, load)
    raise SolverError(f"steady bearing: Newton on the journal position did not converge "
                      f"(force residual {np.hypot(*r):.3g} N of {load:g} N)")


def _coarser(grid: Grid) -> Grid | None:
    """The grid with every other node, if it halves and the fine one is worth the detour."""
    if grid.n_theta % 4 or grid.n_axial % 2 or grid.n_theta * grid.n_axial < 1000:
        return None
    return Grid(grid.n_theta // 2, grid.n_axial // 2)


def _check_capacity(bearing, grid, omega, viscosity, model, cavitation, feed, load):
    """Raise InputError if the film cannot carry ``load`` at ``EPS_MAX``."""
    _, cap = _steady(bearing, grid, EPS_MAX, 0.0, omega, viscosity, model, cavitation, feed)
    w_max = float(np.hypot(*cap.loads.force))
    if load >= w_max:
        raise InputError("--load", f"{load:g} N",
                         f"the film cannot carry it: at most {w_max:.4g} N (ε = {EPS_MAX})")


def _ocvirk_start(bearing, omega, viscosity, load):
    """Short-bearing (Ocvirk) position for the load, at its attitude (load along -Y)."""
    C = bearing.clearance
    l_over_d = bearing.length / (2 * bearing.radius)
    s_target = (bearing.radius / C) ** 2 * viscosity * omega / (2 * np.pi) / (
        load / (2 * bearing.radius * bearing.length))
    from scipy.optimize import brentq

    def excess(eps: float) -> float:  # S falls monotonically with ε
        return ocvirk(l_over_d, eps)["sommerfeld"] - s_target

    lo, hi = 1e-4, EPS_MAX
    if excess(hi) >= 0.0:
        eps0 = hi
    elif excess(lo) <= 0.0:
        eps0 = lo
    else:
        eps0 = brentq(excess, lo, hi, xtol=1e-14, rtol=1e-14)
    eps0 = min(eps0, 0.95)
    # The line of centres leads the load by the attitude angle (direction of rotation).
    ang0 = -0.5 * np.pi + np.radians(ocvirk(l_over_d, eps0)["attitude_deg"])
    return eps0 * C * np.array([np.cos(ang0), np.sin(ang0)])


def _force_and_jacobian(bearing, grid, xy, omega, viscosity, model, cavitation, feed, warm,
                        fields=False):
    """Film force at position ``xy`` (fixed frame), its exact 2x2 Jacobian, the solution.

    The aligned bearing is axisymmetric: the film is solved with the line of centres on
    the grid's θ = 0 (so the feed line falls on a node) and its force turned back.
    """
    from crankfilm.film import reynolds
    from crankfilm.film.bearing import position_jacobian
    from crankfilm.film.feed import as_feed
    from crankfilm.film.journal import journal_position_fields, journal_problem
    from crankfilm.film.loads import pressure_resultants

    e = float(np.hypot(*xy))
    # A groove is fixed in the bearing: solve where the journal is, both columns from
    # the position derivative. Otherwise the film turns with the line of centres.
    fixed = not as_feed(feed).rotation_invariant
    ang = 0.0 if fixed else float(np.arctan2(xy[1], xy[0]))
    st = JournalState(x=xy[0], y=xy[1]) if fixed else JournalState(x=e)
    n_q = 2 if fixed else 1
    if model == "finite" and cavitation == "jfo":
        from crankfilm.film import jfo
        from crankfilm.film.journal_jfo import couette_position_fields, journal_jfo_terms

        bf = solve_bearing(bearing, grid, st, omega, viscosity, model, cavitation, feed,
                           warm=warm, where="steady bearing")
        problem, _ = journal_problem(bearing, grid, st, omega, viscosity, feed)
        dgt, dga, _ = journal_position_fields(bearing, grid, st, omega, viscosity, n_q)
        dc = couette_position_fields(bearing, grid, omega, viscosity, n_q, state=st)
        terms = journal_jfo_terms(bearing, grid, st, omega, viscosity, problem.p_held)
        dp = jfo.position_derivative(problem, terms, bf.solution, dgt, dga, dc)
        d_f = pressure_resultants(dp, bearing, grid)[:, :2]
        f_loc, sol = bf.loads.force, bf.solution
        if bf.loads.contact is not None:
            f_loc = f_loc + bf.loads.contact[:2]
            d_f = d_f + bf.loads.contact_stiffness[:2, :n_q].T
    elif model == "finite":
        full, h = journal_problem(bearing, grid, st, omega, viscosity, feed)
        problem = full if fields else replace(full, f=full.f[:1])  # unit fields if asked
        dgt, dga, df = journal_position_fields(bearing, grid, st, omega, viscosity, n_q)
        sol, dp = reynolds.solve_with_position_derivative(
            problem, dgt, dga, df, cavitation, warm, where="steady bearing")
        both = pressure_resultants(np.concatenate([sol.p[None], dp]), bearing, grid)
        f_loc, d_f = both[0, :2], both[1:, :2]
        if is_rough(bearing.surface):
            from crankfilm.film.journal import node_unit_fields
            from crankfilm.film.journal_contact import contact
            from crankfilm.film.loads import _weights

            c = contact(bearing, grid, h, omega, node_unit_fields(bearing, grid),
                        pressure_resultants, _weights(grid, bearing)[1])
            f_loc, d_f = f_loc + c.resultants[:2], d_f + c.stiffness[:2, :n_q].T
    else:
        bf = solve_bearing(bearing, grid, st, omega, viscosity, model, cavitation, feed,
                           where="steady bearing")
        d_f = position_jacobian(bearing, grid, st, omega, viscosity, bf, model,
                                cavitation)[:2, :n_q].T  # (the contact's included)
        f_loc, sol = bf.loads.force, bf.solution
        if bf.loads.contact is not None:
            f_loc = f_loc + bf.loads.contact[:2]
    if fixed:
        return f_loc, d_f.T, sol
    c, s = np.cos(ang), np.sin(ang)
    rot = np.array([[c, -s], [s, c]])
    turn = np.array([-f_loc[1], f_loc[0]]) / e  # dF/d(e dφ): the film turned with the journal
    jac_loc = np.column_stack([d_f[0], turn])
    return rot @ f_loc, rot @ jac_loc @ rot.T, sol
