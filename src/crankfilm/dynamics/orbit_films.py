"""A bearing film model evaluated along a given shaft orbit, the shaft's motion held fixed.

A run moves the shaft as its own films push it; here the motion is given (the periodic
orbit of a run, possibly under the other bearing model) and only the films are solved
along it. Step by step each support's film is solved at the orbit's journal state and
its outputs made by the same code as a run's (:func:`crankfilm.dynamics.shaft_outputs.outputs`),
so what the evaluator reports (leakage, friction power, ...) is what a run would report
for that film at that motion.

The motion is given as the journal offsets a run records (each bearing's centre and
edges, :attr:`ShaftCycle.eccentricity <crankfilm.dynamics.shaft_outputs.ShaftCycle>`);
the body coordinates follow by least squares through each support's kinematic map, and
the velocities by the run's own time scheme on the periodic orbit: BDF2 gives
``v_{n+1} = (q_{n+1} - a q_n + b q_{n-1}) / (γ Δt)`` exactly for the steps it took (a
step the run split into substeps is the only place this differs from the run's).

Under mass-conserving (JFO) cavitation the film carries its content from step to step:
the films are then marched over the orbit from full films for ``settle`` revolutions
before the recorded one, the content history built as a run builds it
(:func:`crankfilm.dynamics.film_content.content_history`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crankfilm.dynamics.film_content import FilmCarry, content_history, film_solution, theta_of
from crankfilm.dynamics.journal import BodyState, StepResult, bdf_coefficients
from crankfilm.dynamics.recorder import Recorder
from crankfilm.dynamics.shaft_outputs import CYCLE_FIELDS, ShaftCycle, outputs, theta_change
from crankfilm.dynamics.shaft_tangent import local_state
from crankfilm.dynamics.step import min_film
from crankfilm.errors import InputError
from crankfilm.film.bearing import solve_bearing

__all__ = ["OrbitFilms", "body_positions", "films_along", "orbit_velocities"]


@dataclass(frozen=True, eq=False)
class OrbitFilms:
    """The films of one bearing model along a given orbit.

    Attributes
    ----------
    cycle : ShaftCycle
        Per-step outputs along the orbit (``pin_force`` is NaN: the motion is given, not
        driven).
    model : str
        The film model evaluated (``"finite"``, ``"short"``).
    cavitation : str
        Its cavitation condition.
    """

    cycle: ShaftCycle
    model: str
    cavitation: str

    @property
    def mean_leakage(self) -> np.ndarray:
        """Cycle-mean side leakage of each bearing [m³/s], as a run reports it."""
        return self.cycle.mean_leakage

    @property
    def mean_power(self) -> np.ndarray:
        """Cycle-mean friction power of each bearing [W]."""
        return self.cycle.mean_power


def body_positions(params, eccentricity: np.ndarray) -> np.ndarray:
    """Body coordinates ``q`` [m, rad] of recorded journal offsets.

    Parameters
    ----------
    params : crankfilm.dynamics.crankshaft.CrankshaftParams
    eccentricity : ndarray, shape (N, n_b, 3, 2)
        Each bearing's offset / clearance [-] at its centre, lower and upper edge, (x, y),
        as :class:`~crankfilm.dynamics.shaft_outputs.ShaftCycle` records it.

    Returns
    -------
    ndarray, shape (N, n)
    """
    sups = params.body.supports
    ecc = np.asarray(eccentricity, dtype=float)
    if ecc.ndim != 4 or ecc.shape[1:] != (len(sups), 3, 2):
        raise InputError("eccentricity", f"array of shape {ecc.shape}",
                         f"must be (steps, {len(sups)}, 3, 2)")
    rows = np.vstack([np.vstack([s.kinematics[:2] / s.bearing.clearance, s.edges])
                      for s in sups])
    rhs = ecc.reshape(ecc.shape[0], -1).T
    return np.linalg.lstsq(rows, rhs, rcond=None)[0].T


def orbit_velocities(q: np.ndarray, dt: float, scheme: str = "bdf2") -> np.ndarray:
    """Velocities [m/s, rad/s] of a periodic orbit ``q`` (N, n) by the run's time scheme.

    The steps are of length ``dt`` [s], periodic (step 0 follows step N - 1).
    """
    gamma, a, b = _coefficients(q[0], dt, scheme)
    return (q - a * np.roll(q, 1, axis=0) + b * np.roll(q, 2, axis=0)) / (gamma * dt)


def _coefficients(q0: np.ndarray, dt: float, scheme: str) -> tuple[float, float, float]:
    """(γ, a, b) of a step with a history of the same length."""
    gamma, a, b, _ = bdf_coefficients(scheme, BodyState(0.0, q0, q0, q0, q0, dt), dt)
    return gamma, a, b


def films_along(params, q: np.ndarray, settle: int = 2) -> OrbitFilms:
    """The films of ``params`` (its model and cavitation) along the periodic orbit ``q``.

    Parameters
    ----------
    params : crankfilm.dynamics.crankshaft.CrankshaftParams
        Shaft and bearings; ``params.films`` says which film model is solved.
    q : ndarray, shape (N, n)
        Body coordinates at the end of each of the N steps of a revolution [m, rad]
        (:func:`body_positions`), step k ending at crank angle ``2π (k + 1) / N``.
    settle : int
        Under JFO, revolutions marched from full films before the recorded one (the
        content's part of the cycle map contracts fast: a flooded start is within 1e-8
        of the periodic content after two). Ignored otherwise.

    Returns
    -------
    OrbitFilms
    """
    body = params.body
    opt = body.options
    n = q.shape[0]
    dt = 2.0 * np.pi / (params.omega * n)
    v = orbit_velocities(q, dt, opt.scheme)
    jfo = opt.cavitation == "jfo"
    carries: list = [None] * len(body.supports)
    for _ in range(settle if jfo else 0):
        carries = _revolution(params, q, v, dt, carries, None)
    start = carries
    rec = Recorder(n)
    carries = _revolution(params, q, v, dt, carries, rec)
    cyc = rec.arrays
    phi = 2.0 * np.pi * np.arange(1, n + 1) / n
    cycle = ShaftCycle(crank_angle=phi % (2.0 * np.pi), pin_force=np.full((n, 2), np.nan),
                       theta_change=theta_change(start, carries) if jfo else 0.0, **cyc)
    return OrbitFilms(cycle, opt.model, opt.cavitation)


def _revolution(params, q, v, dt, carries, rec: Recorder | None) -> list:
    """One revolution of film solves along (q, v); records each step's outputs in ``rec``.
    Returns what the films carry at its end (the last solutions; under JFO with θ)."""
    body = params.body
    opt = body.options
    sups = body.supports
    n = q.shape[0]
    gamma, a, b = _coefficients(q[0], dt, opt.scheme)
    jfo = opt.cavitation == "jfo"
    for i in range(n):
        # The step from q[i-1] (history q[i-2]) to q[i], periodic.
        q_start, q_hist = q[i - 1], q[i - 2]
        deg = np.degrees(2.0 * np.pi * (i + 1) / n)
        feeds = [s.step_feed(opt, q_start) for s in sups]
        films = []
        for k, s in enumerate(sups):
            hist = (content_history(s, opt.grid, carries[k], q_start, q_hist, (gamma, a, b), dt)
                    if jfo else None)
            films.append(solve_bearing(s.bearing, opt.grid, local_state(s, q[i], v[i]),
                                       body.omega, opt.viscosity, opt.model, opt.cavitation,
                                       feeds[k], warm=film_solution(carries[k]),
                                       where=f"{s.name} at crank angle {deg:.1f} deg",
                                       history=hist))
        carries = ([FilmCarry(f.solution, f.solution.theta, theta_of(c, f.h.shape)[0])
                    for f, c in zip(films, carries, strict=True)] if jfo
                   else [f.solution for f in films])
        if rec is not None:
            out = outputs(params, BodyState((i + 1) * dt, q[i], v[i]),
                          _step_result(sups, q[i], films, feeds), 2.0 * np.pi * (i + 1) / n)
            rec.record(i, {k: getattr(out, k) for k in CYCLE_FIELDS})
            if out.theta is not None:
                rec.record(i, {"theta": out.theta})
    return carries


def _step_result(sups, q_i: np.ndarray, films: list, feeds: list) -> StepResult:
    """The films of a step as a run's step result (loads: film plus asperity contact)."""
    loads = np.array([np.r_[f.loads.force, f.loads.moment] for f in films], dtype=float)
    rough = any(f.loads.contact is not None for f in films)
    contact = (np.array([f.loads.contact if f.loads.contact is not None else np.zeros(4)
                         for f in films], dtype=float) if rough else None)
    if contact is not None:
        loads = loads + contact
    h_min = np.array([min_film(s, q_i) for s in sups])
    return StepResult(tuple(films), loads, h_min, 1, (), tuple(feeds), contact)
