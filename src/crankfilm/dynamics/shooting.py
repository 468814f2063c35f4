"""The attracting periodic orbit by Newton shooting on the cycle map (Theory, "Periodic
orbit and stability").

A model supplies ``cycle(x, tangent) -> CycleEval``: one revolution from the start state
``x`` (a vector of scaled coordinates), the state at its end ``P(x)``, and, when
``tangent`` is true, the monodromy matrix ``M = ∂P/∂x`` from the tangent of every
implicit step. A periodic orbit is a root of ``F(x) = P(x) - x``; Newton solves it with
``(M - I)``, so a slow mode (a multiplier near 1, which makes plain marching crawl) costs
no more than a fast one.

The Floquet multipliers are the eigenvalues of M at the root. Newton does not care
whether the orbit it finds attracts, so :func:`attracting_orbit` checks: a root with a
multiplier outside the unit circle repels; the orbit is left along its unstable
eigenvector, on the side that plain marching from the start state drifts to (the sign of
the start's component along that eigenvector), and Newton is run again with the roots
already found *deflated* (Farrell, Birkisson & Funke, SIAM J. Sci. Comput. 37, 2015), so
that it cannot return to them. The first root whose multipliers all lie inside the unit
circle is the answer.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np

from crankfilm.dynamics.shooting_result import CycleEval, Orbit, ShootingResult, floquet
from crankfilm.errors import SolverError

#: Newton tolerance of a coarse level [scaled units]: its orbit is only the start of
#: Newton on the finer one, which begins a discretisation error away from it (1e-3 to
#: 1e-2 on the baseline), so it stops at 3 % of the clearance and hands over its orbit
#: moved by its last correction (:attr:`Orbit.refined`, quadratically closer).
COARSE_TOLERANCE = 0.03


def coarse_tolerance(tol: float, lagging: bool = False) -> float:
    """The Newton tolerance of a coarse level below one solved to ``tol``.

    ``lagging``: a carried film content lags the shooting state and Newton converges
    linearly (the piston under jfo); a coarse orbit there keeps ten times the tolerance
    of the level above. (The shaft under jfo settles its content first and moves it with
    Newton's steps: its Newton converges as without jfo.)
    """
    return 10.0 * tol if lagging else max(tol, COARSE_TOLERANCE)


def coarse_step_tolerance(tol: float, coarse: float, lagging: bool = False) -> float:
    """A coarse level's step tolerance from the case's ``tol`` and the body's ``coarse``
    one: the looser of the two, except where a carried film content lags the shooting
    state (``lagging``: the piston under jfo), whose coarse steps keep the case's own,
    the only one its coarse levels have been checked with."""
    return tol if lagging else max(tol, coarse)


def _deflation(x: np.ndarray, roots: list[np.ndarray]) -> np.ndarray:
    """``∇ log m(x)`` of the deflation ``m = Π (1/|x - r|² + 1)`` over the known roots."""
    g = np.zeros_like(x)
    for r in roots:
        d = x - r
        d2 = float(d @ d)
        g += -2.0 * d / (d2 * (1.0 + d2))
    return g


def _deflation_factor(x: np.ndarray, roots: list[np.ndarray]) -> float:
    """m(x) = Π (1/|x - r|² + 1) over the deflated roots."""
    return float(np.prod([1.0 / float((x - r) @ (x - r)) + 1.0 for r in roots]))


def newton_orbit(cycle: Callable[[np.ndarray, bool], CycleEval], x0: np.ndarray, tol: float,
                 max_iter: int, deflate: list[np.ndarray] | None = None,
                 max_step: float = 0.5, stall: int = 3,
                 anchor: np.ndarray | None = None) -> tuple[Orbit | None, CycleEval]:
    """Newton on P(x) - x from ``x0``, optionally deflating known roots.

    Parameters
    ----------
    cycle
        The model's revolution.
    x0
        Start vector.
    tol
        Convergence: the Newton correction ``(M - I)⁻¹ (P(x) - x)``, the distance to the
        periodic orbit, below this in every component [scaled units].
    max_iter
        Newton iterations allowed (each is one revolution with tangent).
    deflate
        Roots that the iteration must not converge to.
    max_step
        Largest Newton step [scaled units]; longer steps are shortened.
    anchor
        A point whose revolution is known to succeed, for a first trial that fails (a
        film collapses) to be pulled back towards.
    stall
        Give up after this many iterations without a new smallest residual: near a fold
        of the cycle map there may be no periodic orbit for Newton to find.

    Returns
    -------
    orbit : Orbit or None
        None if Newton did not converge.
    best : CycleEval
        The revolution with the smallest residual (the last one when converged).
    """
    deflate = deflate or []
    x = np.asarray(x0, dtype=float)
    best, best_merit, since = None, np.inf, 0
    x_prev, dx = anchor, (None if anchor is None else x - anchor)
    for it in range(1, max_iter + 1):
        ev = _revolution(cycle, x, x_prev, dx)
        x = ev.start
        F = ev.end - ev.start
        J = ev.monodromy - np.eye(x.size)
        try:
            dx = np.linalg.solve(J, -F)
        except np.linalg.LinAlgError:
            dx = np.linalg.lstsq(J, -F, rcond=None)[0]
        # Converged when the Newton correction, the estimate of the distance to the
        # periodic orbit, is within tol (the residual alone would not say it: a slow mode
        # amplifies it by 1/(1 - λ)).
        if float(np.max(np.abs(dx))) < tol or ev.residual < 1e-3 * tol:
            return Orbit(x, ev, floquet(ev.monodromy), it, dx), ev
        # Progress is judged on the deflated residual m(x) |F|, the function whose root
        # Newton seeks: near a deflated point |F| alone may be smaller than at the root.
        merit = ev.residual * _deflation_factor(x, deflate)
        if best is None or merit < best_merit:
            best, best_merit, since = ev, merit, 0
        else:
            since += 1
            if since >= stall:
                break
        if deflate:
            # Deflated Newton: the step of m(x) F(x) is the plain step scaled by
            # 1 / (1 - ∇log m · dx).
            den = 1.0 - float(_deflation(x, deflate) @ dx)
            if abs(den) > 1e-12:
                dx = dx / den
        size = float(np.max(np.abs(dx)))
        if size > max_step:
            dx *= max_step / size
        x_prev, x = x, x + dx
    return None, best


def _revolution(cycle, x, x_prev, dx, max_halvings: int = 6) -> CycleEval:
    """``cycle(x, True)``; a trial start whose revolution fails (a film collapses) is
    pulled back halfway towards the previous iterate, up to ``max_halvings`` times."""
    for attempt in range(max_halvings + 1):
        try:
            return cycle(x, True)
        except SolverError:
            if x_prev is None or attempt == max_halvings:
                raise
            dx = 0.5 * dx
            x = x_prev + dx
    raise AssertionError("unreachable")


def attracting_orbit(cycle: Callable[[np.ndarray, bool], CycleEval], x0: np.ndarray,
                     tol: float = 1e-7, max_iter: int = 12, max_orbits: int = 4,
                     max_total: int = 60,
                     leave: float = 0.1, max_step: float = 0.5, leave_cycles: int = 20,
                     on_cycle: Callable[[int, float], None] | None = None) -> ShootingResult:
    """The attracting periodic orbit reached from ``x0``.

    Parameters
    ----------
    cycle
        ``(x, tangent) -> CycleEval``.
    x0
        Start vector: the state that plain marching would start from (after any fast
        transient), whose component along an unstable direction decides the side.
    tol
        Newton tolerance on the distance to the orbit [scaled units].
    max_total
        Revolutions allowed in all (plain and with tangent).
    max_iter
        Newton iterations per orbit.
    max_orbits
        Repelling orbits to step past before giving up.
    leave
        Distance to step off a repelling orbit along its unstable direction [scaled].
    max_step
        Largest Newton step [scaled units].
    leave_cycles
        Plain revolutions at most from the point stepped off a repelling orbit (they stop
        when the march starts to slow down).
    on_cycle
        Called with (revolutions so far, residual) after every Newton iteration.
    """
    count = [0]

    def tracked(x, tangent):
        if count[0] >= max_total:
            raise _Budget
        count[0] += 1
        ev = cycle(x, tangent)
        if last[0] is None or ev.residual < last[0].residual:
            last[0] = ev
        if ev.monodromy is not None:
            newton[0] = ev.monodromy
        if on_cycle is not None:
            on_cycle(count[0], ev.residual)
        return ev

    last: list[CycleEval | None] = [None]
    newton: list[np.ndarray | None] = [None]
    found: list[Orbit] = []
    try:
        result = _search(tracked, x0, tol, max_iter, max_orbits, leave, max_step,
                         leave_cycles, found, count)
    except _Budget:
        result = ShootingResult(None, tuple(found), count[0], False, message=(
            f"its revolution budget ran out; {len(found)} repelling "
            "orbit(s) found"))
    if result.converged:
        return dataclasses.replace(result, last_monodromy=newton[0])
    # A search that gave up reports its smallest residual over every revolution, and the
    # multipliers of its last Newton matrix (not an orbit's).
    residual = last[0].residual if last[0] is not None else float("inf")
    return dataclasses.replace(result, residual=residual, last_monodromy=newton[0],
                               message=f"{result.message}; smallest residual {residual:.3g}")


def _search(tracked, x0, tol, max_iter, max_orbits, leave, max_step, leave_cycles, found,
            count) -> ShootingResult:
    """The loop of :func:`attracting_orbit`: Newton, then leave what repels or has no root."""
    ghosts: list[np.ndarray] = []
    start = np.asarray(x0, dtype=float)
    best = anchor = None
    for _ in range(max_orbits + 1):
        orb, best = newton_orbit(tracked, start, tol, max_iter,
                                 [o.state for o in found] + ghosts, max_step, anchor=anchor)
        if orb is None:
            if best.monodromy is None:
                break
            # No periodic orbit here, only the ghost of one (a fold of the cycle map: the
            # residual has a minimum but no root). Plain marching passes it slowly along
            # the slowest mode, the way the map pushes; step along and keep Newton away.
            ghosts.append(best.start)
            anchor = best.start
            start = best.start + leave * _slow_direction(best.monodromy, best.end - best.start)
            continue
        if orb.attracts:
            msg = "attracting orbit reached from the start"
            if found:
                lam = ", ".join(f"{o.max_multiplier:.4f}" for o in found)
                msg += (f" after leaving {len(found)} repelling orbit(s) (largest |λ| {lam}) "
                        "on the side plain marching drifts to")
            if ghosts:
                msg += (f"; passed {len(ghosts)} fold(s) of the cycle map with no periodic "
                        "orbit, along the slow drift")
            return ShootingResult(orb, tuple(found), count[0], True, orb.cycle.residual, msg)
        found.append(orb)
        anchor = orb.state
        # Step off along the unstable direction, then let a few plain revolutions carry
        # the state along the unstable manifold before Newton takes over again.
        start = orb.state + leave * _drift_direction(orb, x0)
        # Follow the unstable manifold by plain revolutions while the state speeds up
        # (the residual grows); once it slows down it is heading into an attracting
        # orbit's basin, and Newton takes over. Worth it only if the orbit repels fast
        # enough to carry the state four times as far within the budget; a barely
        # repelling one is left by deflation alone.
        growth = float(np.log(max(orb.max_multiplier, 1.0 + 1e-12)))
        plain = int(np.ceil(np.log(4.0) / growth)) if growth > 0 else leave_cycles + 1
        speed = 0.0
        for _ in range(leave_cycles if plain <= leave_cycles else 0):
            ev = tracked(start, False)
            if ev.residual < speed:
                break
            start, speed = ev.end, ev.residual
    residual = best.residual if best is not None else float("inf")
    if found:
        msg = f"{len(found)} periodic orbit(s) found, all repelling"
    else:
        msg = "Newton on the cycle map did not converge"
    return ShootingResult(None, tuple(found), count[0], False, residual, msg)


class _Budget(Exception):
    """The revolution budget of :func:`attracting_orbit` is spent."""


def _slow_direction(monodromy: np.ndarray, push: np.ndarray) -> np.ndarray:
    """Eigenvector of the multiplier nearest 1, signed along ``push`` (scaled to max 1)."""
    lam, vecs = np.linalg.eig(monodromy)
    i = int(np.argmin(np.abs(lam - 1.0)))
    v = np.real(vecs[:, i])
    lam_l, wl = np.linalg.eig(monodromy.T)
    w = np.real(wl[:, int(np.argmin(np.abs(lam_l - lam[i])))])
    v = v / np.max(np.abs(v))
    side = float(w @ push) * float(w @ v)
    return v if side >= 0.0 else -v


def _drift_direction(orb: Orbit, x0: np.ndarray) -> np.ndarray:
    """Unit unstable eigenvector of ``orb``, signed toward where a march from x0 goes.

    Near the orbit, x_k - x* ≈ Σ λ_i^k (w_i · (x0 - x*)) v_i: the unstable component keeps
    the sign of the start's projection on the left eigenvector w.
    """
    M = orb.cycle.monodromy
    lam, vecs = np.linalg.eig(M)
    i = int(np.argmax(np.abs(lam)))
    v = vecs[:, i]
    if abs(v.imag).max() > 1e-12 * abs(v).max():
        v = v.real if np.linalg.norm(v.real) > np.linalg.norm(v.imag) else v.imag
    v = np.real(v)
    lam_l, wl = np.linalg.eig(M.T)
    w = np.real(wl[:, int(np.argmin(np.abs(lam_l - lam[i])))])
    side = float(w @ (np.asarray(x0) - orb.state))
    if side == 0.0:
        side = 1.0
    v = v / np.max(np.abs(v))
    return np.sign(side) * np.sign(float(w @ v)) * v


def require(result: ShootingResult, part: str) -> Orbit:
    """The attracting orbit of ``result``, or :class:`SolverError` naming ``part``."""
    if result.orbit is None:
        raise SolverError(f"{part}: no attracting periodic orbit: {result.message}")
    return result.orbit
