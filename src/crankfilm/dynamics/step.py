"""The implicit step of a body on journal films: predictor, Newton, collapse guard.

See :mod:`crankfilm.dynamics.journal` for the equations, the Newton matrix and the
convergence and collapse rules. :func:`step` is the loop; each part is a small function:

* :func:`_predict`: the BDF2 (or Euler) history ŷ and the predicted velocity;
* :class:`_CollapseGuard`: keeps trial positions clear of the collapse threshold;
* :func:`_film_residual`: one film solve per bearing, the residual and Newton matrix;
* :func:`_newton_direction`: the Newton correction and its size in bearing-edge units.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crankfilm.constants import MIN_FILM_PARAMETER
from crankfilm.dynamics.film_content import FilmCarry, content_history, film_solution, theta_of
from crankfilm.dynamics.journal import (
    BodyState,
    FilmBody,
    FilmCollapseError,
    StepResult,
    Support,
    bdf_coefficients,
    crank_angle_deg,
)
from crankfilm.errors import FilmCollapse, InputError, SolverError
from crankfilm.film.bearing import BearingFilm, solve_bearing
from crankfilm.film.journal import JournalState, min_film_thickness
from crankfilm.film.reynolds import FilmSolution
from crankfilm.film.rough.surface import is_rough

__all__ = ["step"]

#: Consecutive Newton steps that must be cut short at the collapse threshold before the
#: step counts as a film collapse (each cut halves the remaining gap to the threshold).
_MAX_CUTS = 8


def min_film(sup: Support, q: np.ndarray) -> float:
    """Smallest film thickness of support ``sup`` at body position ``q`` [m]."""
    return min_film_thickness(sup.bearing, JournalState(*(sup.kinematics @ q)))


@dataclass(frozen=True)
class _Prediction:
    gdt: float  # γ Δt
    q_hat: np.ndarray
    v_hat: np.ndarray
    v_try: np.ndarray


def _predict(scheme: str, state: BodyState, dt: float) -> _Prediction:
    gamma, a, b, r = bdf_coefficients(scheme, state, dt)
    q, v = state.q, state.v
    if b:
        q_hat = a * q - b * state.q_prev
        v_hat = a * v - b * state.v_prev
        v_try = v + r * (v - state.v_prev)  # linear extrapolation as the predictor
    else:
        q_hat, v_hat = q, v
        v_try = v.copy()
    return _Prediction(gamma * dt, q_hat, v_hat, v_try)


class _CollapseGuard:
    """Positions ``q̂ + γΔt v`` of trial velocities against each film's threshold."""

    def __init__(self, body: FilmBody, pred: _Prediction, deg: float) -> None:
        self.sups = body.supports
        self.pred = pred
        self.deg = deg
        frac = body.options.collapse_fraction
        # Rough surfaces carry the load on their asperities: their nominal gap may close,
        # down to MIN_FILM_PARAMETER roughness heights.
        self.rough = [is_rough(s.bearing.surface) for s in self.sups]
        self.thresholds = [MIN_FILM_PARAMETER * s.bearing.surface.sigma if r
                           else frac * s.bearing.clearance
                           for s, r in zip(self.sups, self.rough, strict=True)]
        self.cuts = 0

    def hit(self, vel: np.ndarray) -> tuple[int, float] | None:
        """(bearing index, h_min) of the first film at or below its threshold, or None."""
        qq = self.pred.q_hat + self.pred.gdt * vel
        for k, s in enumerate(self.sups):
            h = min_film(s, qq)
            if h <= self.thresholds[k]:
                return k, h
        return None

    def error(self, hit: tuple[int, float]) -> SolverError:
        k, h = hit
        s = self.sups[k]
        if self.rough[k]:
            return FilmCollapse(
                f"{s.name}: the surfaces are pressed through each other at crank angle "
                f"{self.deg:.1f} deg: h_min = {h * 1e6:.3g} um, h/σ = "
                f"{h / s.bearing.surface.sigma:.3g} (limit {MIN_FILM_PARAMETER:g}: the "
                "asperities cannot carry the load)")
        return FilmCollapseError(s.name, self.deg, max(h, 0.0), self.thresholds[k],
                                 s.bearing.clearance)

    def start(self, q: np.ndarray) -> np.ndarray:
        """The first trial velocity: the predictor's, or if that collapses a film, the one
        that leaves the body at ``q``; raises if even that collapses (a collapsed start)."""
        if self.hit(self.pred.v_try) is None:
            return self.pred.v_try
        v_stay = (q - self.pred.q_hat) / self.pred.gdt
        if (hit := self.hit(v_stay)) is not None:
            raise self.error(hit)
        return v_stay

    def _margin(self, vel: np.ndarray) -> float:
        # Smallest film clearance above the threshold, as a fraction of the clearance.
        qq = self.pred.q_hat + self.pred.gdt * vel
        return min((min_film(s, qq) - self.thresholds[k]) / s.bearing.clearance
                   for k, s in enumerate(self.sups))

    def limit(self, vel: np.ndarray, dv: np.ndarray) -> np.ndarray:
        """``dv``, or ``dv`` shortened to keep half the margin if it would collapse a film.

        Raises :class:`FilmCollapseError` after ``_MAX_CUTS`` consecutive cuts: Newton
        keeps aiming past the threshold from ever closer, so the solution lies beyond.
        """
        hit = self.hit(vel + dv)
        if hit is None:
            self.cuts = 0
            return dv
        self.cuts += 1
        if self.cuts >= _MAX_CUTS:
            raise self.error(hit)
        # Bisection: the film thickness is concave along a straight line of positions.
        target = 0.5 * self._margin(vel)
        lo, hi = 0.0, 1.0
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if self._margin(vel + mid * dv) > target else (lo, mid)
        return lo * dv


def _film_residual(body: FilmBody, q_cur: np.ndarray, v_cur: np.ndarray, base: np.ndarray,
                   rhs0: np.ndarray, lin: np.ndarray, warm: list, labels: list[str],
                   histories: list, feeds: list, gdt: float):
    """Solve every film at (q_cur, v_cur): residual, Newton matrix, films, loads, J_local.

    The loads are the film's plus, on rough surfaces, the asperity contact's, whose
    exact stiffness enters the Newton matrix (γΔt K_c: the position moves by γΔt dv)."""
    opt = body.options
    res = base @ v_cur - rhs0
    jac = base.copy()
    films, local_lin = [], []
    loads = np.empty((len(body.supports), 4))
    for k, s in enumerate(body.supports):
        T = s.kinematics
        xl, vl = T @ q_cur, T @ v_cur
        st = JournalState(xl[0], xl[1], xl[2], xl[3], vl[0], vl[1], vl[2], vl[3])
        bf = solve_bearing(s.bearing, opt.grid, st, body.omega, opt.viscosity, opt.model,
                           opt.cavitation, feeds[k], warm=warm[k], where=labels[k],
                           history=histories[k])
        warm[k] = bf.solution
        loads[k, :2] = bf.loads.force
        loads[k, 2:] = bf.loads.moment
        jl = bf.loads.jacobian @ lin
        if bf.loads.contact is not None:  # asperities: their load and exact stiffness
            loads[k] += bf.loads.contact
            jl = jl + gdt * bf.loads.contact_stiffness
        films.append(bf)
        local_lin.append(jl)
        res -= T.T @ loads[k]
        jac -= T.T @ jl @ T
    return res, jac, films, loads, local_lin


def _newton_direction(sups: tuple[Support, ...], matrix: np.ndarray, res: np.ndarray,
                      gdt: float) -> tuple[np.ndarray, float]:
    """Newton correction of the velocity and its size (largest bearing-edge move / C)."""
    try:
        dv = np.linalg.solve(matrix, -res)
        # Without bearings the equations are linear and one solve is exact.
        return dv, max((float(np.max(np.abs(s.edges @ dv))) for s in sups), default=0.0) * gdt
    except np.linalg.LinAlgError:
        # Only a massless body whose films carry no pressure (concentric, at rest) gets
        # here: no damping to take a Newton step with. Nudge the journals along the
        # unbalanced load by 1e-3 of the clearance, where the films have pressure.
        if not np.any(res):
            return np.zeros_like(res), 0.0
        size = max((float(np.max(np.abs(s.edges @ res))) for s in sups), default=1.0) * gdt
        return -1e-3 * res / size, np.inf


#: Newton iterations of a step before a correction that fails to halve is damped.
_UNDAMPED = 8


def _damped(step_v: np.ndarray, history: list[float], it: int) -> np.ndarray:
    """``step_v``, halved once Newton has run ``_UNDAMPED`` iterations and the correction
    stopped halving: a cavitation split (or JFO split) that flips between two iterates
    makes the film force non-smooth there, and full steps then cycle between the sides."""
    if it >= _UNDAMPED and history[-1] > 0.5 * history[-2]:
        return 0.5 * step_v
    return step_v


def _broyden(extra: np.ndarray, metric: np.ndarray, sv: np.ndarray, dr: np.ndarray,
             jac: np.ndarray) -> None:
    """Secant update (in place) of the Newton matrix's correction, metric-weighted."""
    ws = metric * sv
    den = float(sv @ ws)
    if den > 0.0:
        extra += np.outer(dr - (jac + extra) @ sv, ws) / den


class NewtonStall(SolverError):
    """The step's Newton iteration used up its iterations without converging."""


def step(body: FilmBody, state: BodyState, dt: float, q_ext: np.ndarray,
         warm: tuple[FilmSolution | None, ...] | None = None,
         ) -> tuple[BodyState, StepResult, tuple[FilmSolution, ...]]:
    """Advance the body by one implicit step.

    Parameters
    ----------
    body
        The body, its bearings and options.
    state
        State at the start of the step.
    dt : float
        Step length [s].
    q_ext : ndarray, shape (n,)
        Generalised external load at the end of the step [N, N m].
    warm
        Each bearing's previous film solution (None for a cold start); under JFO its
        :class:`~crankfilm.dynamics.film_content.FilmCarry` (film fraction included).

    Returns
    -------
    state : BodyState
        State at ``state.t + dt``.
    result : StepResult
    warm : tuple of FilmSolution or FilmCarry
        The films' last solutions (under JFO with their film fraction), to start the
        next step from.

    Raises
    ------
    FilmCollapseError
        If a film thins to the collapse threshold.
    SolverError
        If Newton does not converge in ``options.max_newton`` iterations.
    """
    opt, sups = body.options, body.supports
    if not np.isfinite(dt) or dt <= 0.0:
        raise InputError("dt", dt, "must be a positive time step [s]")
    t_next = state.t + dt
    deg = crank_angle_deg(body.omega, t_next)
    pred = _predict(opt.scheme, state, dt)
    gdt = pred.gdt
    m_gdt = body.mass / gdt
    base = m_gdt + body.gyro
    rhs0 = q_ext + m_gdt @ pred.v_hat
    # Local Newton factor of each film: J (I + γΔt W), J from the solve.
    lin = np.eye(4) + gdt * body.rotating if opt.stiffness == "rotating" else np.eye(4)
    carries = list(warm) if warm is not None else [None] * len(sups)
    warm = [film_solution(c) for c in carries]
    histories = _histories(body, state, dt, carries)
    feeds = [s.step_feed(opt, state.q, body.omega * t_next) for s in sups]
    guard = _CollapseGuard(body, pred, deg)
    v_cur = guard.start(state.q)
    history: list[float] = []
    # Secant (Broyden) correction of the Newton matrix for the film stiffness that the
    # analytic part leaves out, in the metric of bearing-edge displacements.
    extra = np.zeros_like(base)
    v_last = r_last = None
    labels = [f"{s.name} at crank angle {deg:.1f} deg" for s in sups]
    films: list[BearingFilm] = []
    for it in range(1, opt.max_newton + 1):  # noqa: B007 (it is reported)
        res, jac, films, loads, local_lin = _film_residual(
            body, pred.q_hat + gdt * v_cur, v_cur, base, rhs0, lin, warm, labels, histories, feeds,
            gdt)
        if v_last is not None:
            _broyden(extra, body.metric, v_cur - v_last, res - r_last, jac)
        v_last, r_last = v_cur, res
        dv, measure = _newton_direction(sups, jac + extra, res, gdt)
        history.append(measure)
        step_v = guard.limit(v_cur, dv)
        if measure <= opt.newton_tol and step_v is dv:
            v_new = v_cur + dv
            for k, s in enumerate(sups):
                loads[k] += local_lin[k] @ (s.kinematics @ dv)
            break
        v_cur = v_cur + _damped(step_v, history, it)
    else:
        raise NewtonStall(
            f"{', '.join(s.name for s in sups)}: Newton iteration of the step to crank angle "
            f"{deg:.1f} deg did not converge in {opt.max_newton} iterations (last correction "
            f"{measure:.3g} of the clearance, tolerance {opt.newton_tol:g}; residual "
            f"{float(np.max(np.abs(res))):.3g} N or N m)")
    q_new = pred.q_hat + gdt * v_new
    h_min = np.array([min_film(s, q_new) for s in sups])
    new_state = BodyState(t_next, q_new, v_new, state.q, state.v, dt)
    if opt.cavitation == "jfo":
        warm = [FilmCarry(f.solution, f.solution.theta, theta_of(c, f.h.shape)[0])
                for f, c in zip(films, carries, strict=True)]
    result = StepResult(tuple(films), loads, h_min, it, tuple(history), tuple(feeds),
                        _contact_loads(sups, films, gdt * (v_new - v_cur)))
    return new_state, result, tuple(warm)


def _contact_loads(sups, films, dq: np.ndarray) -> np.ndarray | None:
    """Each film's asperity load (n_supports, 4), corrected like the step's loads to the
    accepted position (``dq`` = its move since the last solve); None if all are smooth."""
    if all(f.loads.contact is None for f in films):
        return None
    out = np.zeros((len(films), 4))
    for k, (s, f) in enumerate(zip(sups, films, strict=True)):
        if f.loads.contact is not None:
            out[k] = f.loads.contact + f.loads.contact_stiffness @ (s.kinematics @ dq)
    return out


def _histories(body: FilmBody, state: BodyState, dt: float, carries: list) -> list:
    """Each film's content history for the step (JFO), or None for every film."""
    opt = body.options
    if opt.cavitation != "jfo":
        return [None] * len(body.supports)
    gamma, a, b, _ = bdf_coefficients(opt.scheme, state, dt)
    return [content_history(s, opt.grid, c, state.q, state.q_prev, (gamma, a, b), dt)
            for s, c in zip(body.supports, carries, strict=True)]
