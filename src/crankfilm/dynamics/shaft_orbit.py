"""The crankshaft's periodic orbit under a prescribed pin force, and its stability.

The shaft is marched by BDF2 (:mod:`crankfilm.dynamics.journal`), whose state after a
step is the position and velocity together with the previous step's (the history the
scheme needs). The cycle map acts on all of it: ``x = (q, v, q_prev, v_prev)``, scaled so
that one unit is one clearance of bearing-edge motion (velocities also divided by ω).
Its monodromy matrix is the product of the steps' tangents, each exact for the films'
cavitation sets: with ``ŷ = a y_n - b y_{n-1}``,

    J dv' = K (a dq - b dq_prev) + (M/(γΔt)) (a dv - b dv_prev),   dq' = dq̂ + γΔt dv',

``J = M/(γΔt) + G - Σ Tᵀ(D + γΔt K_f) T`` and ``K = Σ Tᵀ K_f T`` from each film's damping
D (unit-velocity fields) and stiffness K_f (:func:`crankfilm.film.bearing.position_jacobian`).

The run starts from the quasi-static position at φ = 0 (the films at rest carrying the
load of that instant), not from the concentric position at rest
(:mod:`crankfilm.dynamics.shaft_start`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from crankfilm.dynamics import crankshaft as cs
from crankfilm.dynamics.content_march import (
    CarriedContent,
    ContentDrift,
    DriftWatch,
    content_round,
    shoot_after_march,
)
from crankfilm.dynamics.film_content import moved_content
from crankfilm.dynamics.journal import BodyState
from crankfilm.dynamics.shaft_start import prolonged_content, quasi_static_start, refine_start
from crankfilm.dynamics.shooting import (
    CycleEval,
    ShootingResult,
    attracting_orbit,
    coarse_step_tolerance,
    coarse_tolerance,
)
from crankfilm.errors import InputError
from crankfilm.film.journal import Grid

#: Step tolerance of a coarse level under every cavitation model (the films' ``newton_tol``,
#: the last Newton correction's bearing-edge move over the clearance). Its orbit is only
#: the start of Newton on the case's numerics, solved to 3 % of the clearances
#: (:data:`~crankfilm.dynamics.shooting.COARSE_TOLERANCE`); the step's Newton contracts
#: by 0.01-0.04 per iteration, so its accepted position is within about 4e-5 of the
#: clearance of the step's solution. Under jfo too: there the case's step tolerance took
#: 3.2 Newton iterations per step on the baseline's 18x6 level, this one takes a third
#: less time over the same revolutions, and the results reached on the case's numerics
#: moved by 1.2e-4 relative at most (the sub bearing's eccentricity ratio of 0.153:
#: 1.9e-5 of its clearance, within the orbit tolerance).
COARSE_STEP_TOLERANCE = 1e-3


def state_scale(body) -> np.ndarray:
    """Scale of ``(q, v, q_prev, v_prev)``: units per unit of the shooting vector."""
    c = 1.0 / np.sqrt(body.metric)  # one clearance of bearing-edge motion
    return np.concatenate([c, c * body.omega, c, c * body.omega])


def to_vector(body, st: BodyState) -> np.ndarray:
    """Shooting vector of a shaft state (history from a backward-Euler start if none)."""
    qp = st.q_prev if st.q_prev is not None else st.q
    vp = st.v_prev if st.v_prev is not None else st.v
    return np.concatenate([st.q, st.v, qp, vp]) / state_scale(body)


def from_vector(body, x: np.ndarray, dt: float) -> BodyState:
    """Shaft state at t = 0 of a shooting vector, with its BDF2 history."""
    y = x * state_scale(body)
    n = body.n
    return BodyState(0.0, y[:n], y[n:2 * n], y[2 * n:3 * n], y[3 * n:], dt)


def shaft_cycle_map(params, pins: np.ndarray, cycle_fn, warm0: tuple | None = None,
                    carry: list | None = None):
    """``(x, tangent) -> CycleEval`` of the shaft under the pin forces ``pins`` (n, 2).

    ``cycle_fn(carry, tangent)`` integrates one revolution (see
    :func:`crankfilm.dynamics.crankshaft.shaft_cycle`) and returns ``((state, warm), orbit, cycle,
    monodromy)``. ``warm0`` is what the first revolution's films start from (None: cold,
    under jfo full films); each later one starts from where the last one ended, kept in
    ``carry`` (a one-element list, for a caller to read or replace; a new one if None).
    """
    body = params.body
    n = pins.shape[0]
    dt = 2.0 * np.pi / (params.omega * n)
    warm: list = carry if carry is not None else [None]
    warm[0] = warm0
    sc = state_scale(body)

    last: list = [None]  # the last revolution's start

    def cycle(x: np.ndarray, tangent: bool) -> CycleEval:
        # The carried content follows the start's move (the last revolution's tangent).
        moved = warm[0] if last[0] is None else moved_content(warm[0], (x - last[0]) * sc)
        (state, warm[0]), orbit, cyc, mono = cycle_fn((from_vector(body, x, dt), moved),
                                                      tangent)
        last[0] = np.array(x, dtype=float)
        if mono is not None:
            mono = (mono * sc[None, :]) / sc[:, None]
        end = to_vector(body, dataclasses.replace(state, t=0.0))
        return CycleEval(np.asarray(x, dtype=float), end, orbit, mono, cyc)

    return cycle, dt


def periodic_shaft(params, pins: np.ndarray, cycle_fn, tol: float = 1e-4,
                   max_total: int = 30, progress=None,
                   start: np.ndarray | None = None,
                   warm: tuple | None = None) -> tuple[ShootingResult, list]:
    """Attracting periodic orbit of the shaft from its quasi-static start.

    ``start``, a shooting vector (e.g. the orbit on a coarser level), replaces the
    quasi-static start; ``warm``, what the films of the first revolution start from
    (under jfo, e.g. the film content of that coarser orbit,
    :func:`~crankfilm.dynamics.shaft_start.prolonged_content`).

    Returns
    -------
    result : ShootingResult
    revolutions : list of CycleEval
        Every revolution integrated, in order.
    """
    carried: list = [None]
    cycle, dt = shaft_cycle_map(params, pins, cycle_fn, warm, carried)
    revs: list[CycleEval] = []

    def logged(x, tangent):
        ev = cycle(x, tangent)
        revs.append(ev)
        return ev

    if start is None:
        qs = quasi_static_start(params, pins[-1])
        x0 = to_vector(params.body, dataclasses.replace(qs, q_prev=qs.q, v_prev=qs.v))
    else:
        x0 = np.asarray(start, dtype=float)
    content = CarriedContent(carried) if params.films.cavitation == "jfo" else None
    if content is not None and warm is not None and max_total > 1:
        # Content prolonged from a coarser orbit is far from this grid's at the cavities'
        # fronts (0.42 on the baseline), and Newton converges only as fast as the
        # carried content settles: one revolution without the tangent settles it first
        # (to 1.4e-3), and Newton then converges as without jfo (2 revolutions, not 3
        # and one more for θ).
        x0 = logged(x0, False).end
        if progress is not None:
            progress(1, revs[-1].residual)
        progress = _shifted(progress, 1)
        max_total -= 1
    result = _settled(logged, x0, tol, max_total, progress, content)
    return result, revs


def _shifted(progress, done: int):
    """``progress`` with its revolutions counted after ``done`` earlier ones."""
    if progress is None:
        return None
    return lambda k, r: progress(done + k, r)


def _settled(cycle, x0, tol, budget, progress, content, rounds: int = 3) -> ShootingResult:
    """Newton shooting, repeated from its root until the carried film fraction is periodic.

    θ at the start is not in the shooting vector: each revolution starts from the θ the
    previous one ended with. Its part of the cycle map contracts (the content runs into
    the full film, where θ = 1), so from the root a revolution or two more bring it to
    its periodic value; the root is accepted when θ changes by less than ``tol`` over
    the revolution (each revolution after the root without the tangent while it stays on
    the orbit: :func:`~crankfilm.dynamics.content_march.content_round`). Within a
    revolution the tangent carries θ (:mod:`crankfilm.dynamics.film_content`), and Newton
    moves the carried θ with the start
    (:func:`~crankfilm.dynamics.film_content.moved_content`). Where θ settles so slowly
    that Newton stalls on its drift, the rest of the budget marches, accelerated
    (:func:`~crankfilm.dynamics.content_march.shoot_after_march`).
    """
    jfo = content is not None
    if jfo:
        watch = DriftWatch(cycle)
        try:
            result = attracting_orbit(watch, x0, tol=tol, on_cycle=progress, max_step=1.0,
                                      max_total=budget)
        except ContentDrift as drift:
            result = watch.stopped(drift)
        if not result.converged and watch.best is not None:
            result = shoot_after_march(cycle, content, watch.best.end, result, tol,
                                       budget - result.cycles, progress)
    else:
        result = attracting_orbit(cycle, x0, tol=tol, on_cycle=progress, max_step=1.0,
                                  max_total=budget)
    for k in range(rounds):
        if not (jfo and result.converged):
            return result
        change = result.orbit.cycle.extra.theta_change
        if change <= tol:
            return result
        budget -= result.cycles
        if k == rounds - 1 or budget < 2:
            return dataclasses.replace(result, converged=False, message=(
                f"{result.message}; but the film fraction still changes by {change:.3g} "
                "over the revolution"))
        result = content_round(cycle, result, tol, budget, progress)
    return result


@dataclass(frozen=True, eq=False)
class CrankshaftRun:
    """Periodic orbit of the crankshaft under a prescribed pin force.

    Attributes
    ----------
    params : CrankshaftParams
    result : ShootingResult
        How the orbit was found, its Floquet multipliers and monodromy matrix (over
        ``(q, v, q_prev, v_prev)`` scaled per :func:`crankfilm.dynamics.shaft_orbit.state_scale`).
    cycle : ShaftCycle
        Outputs over the orbit (or over the last revolution if none was found).
    revolutions : int
        Revolutions integrated.
    """

    params: cs.CrankshaftParams
    result: ShootingResult
    cycle: cs.ShaftCycle
    revolutions: int

    @property
    def cycles(self) -> int:
        """Revolutions integrated."""
        return self.revolutions

    @property
    def converged(self) -> bool:
        """Whether an attracting periodic orbit was found."""
        return self.result.converged

    @property
    def multipliers(self) -> np.ndarray:
        """Floquet multipliers of the orbit, largest magnitude first; of a search that gave
        up, those of its last Newton matrix (NaN if it had none)."""
        lam = self.result.multipliers
        return lam if lam is not None else np.full(16, np.nan)

    @property
    def max_multiplier(self) -> float:
        """Largest multiplier magnitude (below 1: the orbit attracts; NaN without one)."""
        return float(np.abs(self.multipliers[0]))

    @property
    def contact_power(self) -> np.ndarray:
        """Cycle-mean boundary friction power of each bearing [W] (part of the power)."""
        return self.cycle.contact_power

    @property
    def max_contact_force(self) -> np.ndarray:
        """Largest asperity force on each journal [N]."""
        return self.cycle.max_contact_force

    @property
    def contact_fraction(self) -> np.ndarray:
        """Share of the revolution with ``|F_c| > 0.01 (|F_h| + |F_c|)``, per bearing [-]."""
        return self.cycle.contact_fraction

    @property
    def min_film_parameter(self) -> tuple[float | None, ...]:
        """Smallest h/σ of each bearing over the orbit [-]; None for a smooth one."""
        return self.cycle.min_film_parameters

    @property
    def monodromy(self) -> np.ndarray:
        """Monodromy matrix of the orbit; of a search that gave up, its last Newton
        matrix's (NaN if it had none)."""
        mono = self.result.monodromy
        return mono if mono is not None else np.full((16, 16), np.nan)


def run_crankshaft(params: cs.CrankshaftParams,
                   pin_force: Callable[[np.ndarray], np.ndarray] | np.ndarray | None = None,
                   steps: int = 360, tol: float = 1e-4, max_cycles: int = 30,
                   on_cycle: Callable[[int, float], None] | None = None,
                   coarsen: bool = True) -> CrankshaftRun:
    """The shaft alone on its attracting periodic orbit under a prescribed pin force.

    Parameters
    ----------
    params
        Shaft, bearings and options.
    pin_force
        Crank-pin force on the shaft, ``phi [rad] (N,) -> (N, 2) [N]`` or an array of
        shape (steps, 2) at the ends of the steps; None for no pin load.
    steps : int
        Time steps per revolution.
    tol : float
        Distance to the periodic orbit at which Newton stops [clearances of bearing-edge
        motion; velocities divided by ω].
    max_cycles : int
        Revolutions allowed.
    on_cycle
        Called with (revolution, residual) after every revolution.
    coarsen
        Find the orbit first on half the grid and half the steps (when both allow it),
        and start Newton from there.

    Returns
    -------
    CrankshaftRun
    """
    if isinstance(steps, bool) or not isinstance(steps, int | np.integer) or steps < 36:
        raise InputError("steps", steps, "must be a whole number of at least 36 per revolution")
    n = int(steps)
    phi = 2.0 * np.pi * np.arange(1, n + 1) / n  # end of each step
    if pin_force is None:
        pins = np.zeros((n, 2))
    elif callable(pin_force):
        pins = np.asarray(pin_force(phi), dtype=float)
    else:
        pins = np.asarray(pin_force, dtype=float)
    if pins.shape != (n, 2) or not np.all(np.isfinite(pins)):
        raise InputError("pin_force", f"array of shape {pins.shape}",
                         f"must be finite (S_x, S_y) [N] of shape ({n}, 2)")

    def cycle_fn(carry, tangent):
        return cs.shaft_cycle(params, pins, carry, tangent)

    start, warm, note = None, None, ""
    g = params.films.grid
    if coarsen and n % 2 == 0 and n // 2 >= 90 and g.n_theta >= 24 and g.n_axial >= 8:
        grid = Grid(2 * ((g.n_theta + 2) // 4), g.n_axial // 2)
        step_tol = coarse_step_tolerance(params.films.newton_tol, COARSE_STEP_TOLERANCE)
        coarse_par = dataclasses.replace(params, films=dataclasses.replace(
            params.films, grid=grid, newton_tol=step_tol))
        # Under jfo too (the content settled first and moved with Newton's steps, Newton
        # converges as without jfo: 1.0e-2 -> 2.3e-4 on the baseline's 36x12 level; the
        # finer level starts a discretisation error, 6e-3, from the coarse orbit anyway).
        coarse = run_crankshaft(coarse_par, pins[1::2], n // 2, coarse_tolerance(tol),
                                max_cycles)
        if coarse.converged:
            start = refine_start(coarse.result.orbit.refined, params.body.n)
            warm = prolonged_content(coarse.cycle, g)
            note = (f"; started from the attracting orbit on {grid.n_theta}x{grid.n_axial}, "
                    f"{n // 2} steps ({coarse.cycles} revolution"
                    f"{'s' * (coarse.cycles != 1)} there)")
    result, revs = periodic_shaft(params, pins, cycle_fn, tol=tol, max_total=max_cycles,
                                  progress=on_cycle, start=start, warm=warm)
    result = dataclasses.replace(result, message=result.message + note)
    ev = result.orbit.cycle if result.orbit is not None else revs[-1]
    return CrankshaftRun(params, result, ev.extra, len(revs))
