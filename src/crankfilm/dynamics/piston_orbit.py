"""The piston's attracting periodic orbit: its cycle map for Newton shooting, and the run.

The cycle map acts on the scaled state ``x = ((e_t, e_b)/C_p, (ė_t, ė_b)/(ω C_p))`` at
φ = 0; each revolution with tangent also gives the monodromy matrix (see
:func:`crankfilm.dynamics.piston.step_tangent`). The search runs on coarser levels first
(:func:`coarse_levels`), then Newton on the case's numerics starts from their orbit.

Under jfo cavitation the film content θ is carried from revolution to revolution but is
not part of the shooting vector (thousands of unknowns); :func:`content_periodic` makes
it periodic after Newton has converged on the mechanical state.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from crankfilm.dynamics.piston import (
    STEP_TOLERANCE,
    CycleInputs,
    PistonParams,
    PistonRun,
    PistonState,
    piston_cycle,
    piston_from_vector,
    piston_vector,
)
from crankfilm.dynamics.shooting import (
    CycleEval,
    ShootingResult,
    attracting_orbit,
    coarse_step_tolerance,
    coarse_tolerance,
)
from crankfilm.film.journal import Grid

#: Revolution budget of a coarse level, per revolution allowed on the case's numerics.
COARSE_BUDGET = 2

#: Newton iterations per orbit under jfo (the carried content slows the first ones).
JFO_NEWTON_ITERATIONS = 20

#: Step tolerance of a coarse level under reynolds and gumbel (:func:`step_piston`'s
#: ``newton_tol``, relative to the loads). Its orbit is only the start of Newton on the
#: case's numerics and is solved to 3 % of the clearance
#: (:data:`~crankfilm.dynamics.shooting.COARSE_TOLERANCE`). A step then accepts its Newton
#: correction unsolved once its residual is within ``ACCEPT`` (100) times this, 1e-2 of
#: the loads, which leaves about 1e-3 after the correction: most coarse steps end after
#: one film solve instead of two. On the baseline the coarse orbit handed on moves by
#: 1.7e-3 of the clearance (against its tolerance of 3e-2), the case's orbit by less than
#: 1e-6 relative in its results. Under jfo a coarse orbit is solved to ten times the
#: case's tolerance and its steps keep the case's own.
COARSE_STEP_TOLERANCE = 1e-4


def piston_cycle_map(par: PistonParams, inputs: CycleInputs,
                     newton_tol: float = STEP_TOLERANCE):
    """The piston's cycle map ``(x, tangent) -> CycleEval`` for the shooting solver.

    ``newton_tol`` is each step's Newton tolerance (:func:`~crankfilm.dynamics.piston.step_piston`).

    The last film solution is kept between calls to start each revolution's active set,
    and the last revolution with tangent predicts each step's velocity for the next one:
    ``v_k(x) ≈ v_k(x_0) + (Φ_k (x - x_0))_v``, exact to first order, so Newton within the
    steps mostly stops at its first check.
    """
    warm: list = [None]
    last: dict = {}
    unit = par.clearance * np.r_[1.0, 1.0, par.omega, par.omega]  # SI per vector unit

    def cycle(x: np.ndarray, tangent: bool) -> CycleEval:
        x = np.asarray(x, dtype=float)
        guess = None
        if last:
            guess = last["v"] + (last["tangents"][:, 2:] @ ((x - last["x"]) * unit))
        (state, warm[0]), orbit, out = piston_cycle(par, inputs, piston_from_vector(par, x),
                                                    warm[0], tangent, guess, newton_tol)
        tangents = out.pop("tangents", None)
        if tangents is not None:
            last.update(x=x, tangents=tangents,
                        v=np.stack([out["e_t_dot"], out["e_b_dot"]], axis=-1))
        return CycleEval(x, piston_vector(par, state), orbit, out.pop("monodromy", None), out)

    return cycle


def coarse_level(par: PistonParams, inputs: CycleInputs
                 ) -> tuple[PistonParams, CycleInputs] | None:
    """The same piston on half the grid and half the steps, or None when that is too coarse.

    The coarse orbit is only a start for Newton on the case's own numerics, which then
    needs two or three revolutions instead of a dozen.
    """
    g, n = par.grid, inputs.phi.size
    if n % 2 or n // 2 < 90 or g.n_theta < 24 or g.n_axial < 12:
        return None
    grid = Grid(2 * ((g.n_theta + 2) // 4), g.n_axial // 2)
    return dataclasses.replace(par, grid=grid), _half_steps(inputs)


def _half_steps(inputs: CycleInputs) -> CycleInputs:
    # Steps end at φ = 2π k/n: every other one is the half-step grid.
    return CycleInputs(*(getattr(inputs, f.name)[1::2] for f in dataclasses.fields(inputs)))


def coarse_levels(par: PistonParams, inputs: CycleInputs
                  ) -> list[tuple[PistonParams, CycleInputs]]:
    """The levels solved before the case's numerics, coarsest first.

    The search runs on :func:`coarse_level` (of that level again while the grid and the
    steps allow), then Newton on each finer level. The search's orbit differs from the
    case's mostly by the grid (on the baseline 1.1e-2 of the clearance, against 1.2e-3
    for the steps), far enough that Newton on the case's numerics needs three
    revolutions. Under reynolds and gumbel a level on the case's grid with half its steps
    comes last: one revolution there, at half the cost of one on the case's numerics,
    brings the start within the step error, and the case's numerics need two. (Under jfo
    that level is left out: with it the baseline's search found no orbit.)
    """
    chain = []
    level = coarse_level(par, inputs)
    while level is not None:  # halved as long as the grid and the steps allow
        chain.insert(0, level)
        level = coarse_level(*level)
    if chain and par.cavitation != "jfo":
        chain.append((par, chain[-1][1]))
    return chain


def periodic_piston(par: PistonParams, inputs: CycleInputs, tol: float = 1e-4,
                    max_total: int = 30, progress=None, coarsen: bool = True,
                    newton_tol: float = STEP_TOLERANCE) -> tuple[ShootingResult, list]:
    """Attracting periodic orbit of the piston from the paper's start.

    One plain revolution from concentric at rest takes out the fast transient; its end
    is the start of Newton shooting, and the side a repelling orbit is left on. With
    ``coarsen``, that search runs on the :func:`coarse_levels` first, each level's steps to
    :data:`COARSE_STEP_TOLERANCE` and Newton on each finer one starting from the orbit
    of the level below. ``newton_tol`` is each step's Newton tolerance.

    Returns
    -------
    result : ShootingResult
        Its ``message`` says how the orbit was found (and on which levels).
    revolutions : list of CycleEval
        Every revolution integrated on the case's numerics, in order.
    """
    levels = coarse_levels(par, inputs) if coarsen else []
    # A coarse revolution costs at most half of one on the case's numerics (and is not
    # counted in its revolutions): each coarse level may take COARSE_BUDGET times as many.
    return _on_levels(par, inputs, levels, tol, max_total, COARSE_BUDGET * max_total,
                      progress, newton_tol)


def _on_levels(par, inputs, levels, tol, max_total, coarse_total, progress, newton_tol):
    """:func:`periodic_piston` on ``(par, inputs)``, first on ``levels`` (coarsest first),
    each within ``coarse_total`` revolutions."""
    cycle = piston_cycle_map(par, inputs, newton_tol)
    revs: list[CycleEval] = []

    def logged(x, tangent):
        ev = cycle(x, tangent)
        revs.append(ev)
        return ev

    def on_cycle(n, res):
        if progress is not None:
            progress(len(revs), res)

    jfo = par.cavitation == "jfo"
    coarse = None
    if levels:
        step_tol = coarse_step_tolerance(newton_tol, COARSE_STEP_TOLERANCE, lagging=jfo)
        coarse = _on_levels(*levels[-1], levels[:-1], coarse_tolerance(tol, lagging=jfo),
                            coarse_total, coarse_total, None, step_tol)[0]
    # Under jfo the film content is carried, not shot: Newton on the mechanical state
    # converges linearly at first (the content lags a revolution), so it gets more
    # iterations per orbit.
    newton = {"max_iter": JFO_NEWTON_ITERATIONS if jfo else 12}
    if coarse is not None and coarse.converged:
        result = attracting_orbit(logged, coarse.orbit.refined, tol=tol, max_total=max_total,
                                  on_cycle=on_cycle, **newton)
        g, revs_there = levels[-1][0].grid, coarse.cycles
        note = (f"; started from the attracting orbit on {g.n_theta}x{g.n_axial}, "
                f"{levels[-1][1].phi.size} steps ({revs_there} revolution"
                f"{'s' * (revs_there != 1)} there: {coarse.message})")
        result = dataclasses.replace(result, message=result.message + note)
    else:
        first = logged(piston_vector(par, PistonState.at_rest()), False)
        on_cycle(1, first.residual)
        result = attracting_orbit(logged, first.end, tol=tol, max_total=max_total - 1,
                                  on_cycle=on_cycle, **newton)
    if par.cavitation == "jfo":
        result = content_periodic(logged, result, tol, max_total - len(revs), on_cycle)
    return result, revs


def theta_change(ev: CycleEval) -> float:
    """``max |θ_end - θ_start|`` over the film of a jfo revolution [-]."""
    return float(np.abs(ev.extra["theta"][-1] - ev.extra["theta_start"]).max())


def content_periodic(cycle, result: ShootingResult, tol: float, budget: int, on_cycle=None,
                     restarts: int = 3) -> ShootingResult:
    """Make the film content of a converged jfo orbit periodic too.

    θ is not in the shooting vector: it is carried from each revolution to the next, so
    Newton converges on the mechanical state with the content of the revolutions before.
    The content's part of the cycle map contracts (it is carried off by the wall and
    reset wherever the film runs full), so running Newton again from the root with the
    content carried on converges both. Stops when ``max |θ_end - θ_start|`` of the
    orbit's revolution is within ``tol``, after ``restarts`` restarts at most.
    """
    if not result.converged:
        return result
    change = theta_change(result.orbit.cycle)
    done = 0
    while result.converged and change > tol and done < restarts and budget > 0:
        again = attracting_orbit(cycle, result.orbit.state, tol=tol, max_total=budget,
                                 on_cycle=on_cycle, max_iter=JFO_NEWTON_ITERATIONS)
        done += 1
        budget -= again.cycles
        result = dataclasses.replace(again, message=result.message,
                                     cycles=result.cycles + again.cycles,
                                     repelling=result.repelling + again.repelling)
        change = theta_change(result.orbit.cycle) if result.converged else float("nan")
    periodic = result.converged and change <= tol
    note = (f"; film content periodic to max |dtheta| = {change:.2g} after {done} Newton "
            f"restart(s) from the root with the content carried on" if periodic else
            f"; film content not periodic (max |dtheta| = {change:.2g} after {done} "
            "restart(s))")
    return dataclasses.replace(result, converged=periodic, message=result.message + note)


def piston_run(par: PistonParams, inputs: CycleInputs, result: ShootingResult,
               revs: list) -> PistonRun:
    """:class:`PistonRun` of a shooting result (the orbit, or the last revolution).

    Its multipliers and monodromy matrix are the attracting orbit's; of a search that
    gave up, those of its last Newton matrix (NaN if it had none), and ``converged`` says
    which.
    """
    orb = result.orbit
    ev = orb.cycle if orb is not None else revs[-1]
    hist = np.concatenate([r.orbit for r in revs], axis=0)
    lam = result.multipliers
    mult = lam if lam is not None else np.full(4, np.nan)
    mono = result.monodromy if result.monodromy is not None else np.full((4, 4), np.nan)
    return PistonRun(inputs.phi, ev.extra, hist, len(revs), result.converged, result.residual,
                     par, tuple(range(1, len(revs))), mult, mono,
                     tuple(o.max_multiplier for o in result.repelling), result.message)


def plain_march(par: PistonParams, inputs: CycleInputs, max_revolutions: int,
                tol: float = 1e-6) -> tuple[np.ndarray, dict, np.ndarray, int]:
    """March revolutions from concentric at rest until the orbit changes by < ``tol`` C_p.

    The reference the shooting solver is checked against (no acceleration at all).

    Returns
    -------
    orbit : ndarray, shape (steps, 2)
        The last revolution's (e_top, e_bottom) / C_p.
    out : dict
        The last revolution's per-step outputs.
    changes : ndarray
        Largest orbit change from each revolution to the next [C_p].
    revolutions : int
    """
    carry, prev, changes = (PistonState.at_rest(), None), None, []
    orbit = out = None
    for _ in range(max_revolutions):
        carry, orbit, out = piston_cycle(par, inputs, *carry)
        if prev is not None:
            changes.append(float(np.abs(orbit - prev).max()))
            if changes[-1] < tol:
                break
        prev = orbit
    return orbit, out, np.array(changes), len(changes) + 1
