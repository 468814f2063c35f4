"""Periodic solution by marching whole cycles (DESIGN.md §8).

A model supplies ``one_cycle(state) -> (state, orbit)``: it integrates one crank
revolution from ``state`` and returns the state at its end together with the orbit
sampled at fixed crank angles, already divided by the relevant clearances (so that the
tolerance is a fraction of the clearance). Cycles are repeated until the largest change
of the orbit between two cycles, at equal crank angle, falls below ``tol``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from crankfilm.errors import InputError


@dataclass(frozen=True)
class PeriodicRun:
    """Outcome of :func:`march_to_periodic`.

    Attributes
    ----------
    state
        State at the end of the last cycle.
    orbit : ndarray
        Orbit of the last cycle (steps x components), in clearances.
    orbits : list of ndarray
        Orbit of every cycle, first to last (to show the convergence from rest).
    cycles : int
        Cycles integrated.
    converged : bool
        Whether the last two cycles agreed within ``tol``.
    change : float
        Largest change between the last two cycles [clearances] (inf after one cycle).
    extra
        The last cycle's other outputs, as returned by ``one_cycle``.
    extrapolated : tuple of int
        Cycles after which the start state was extrapolated or mixed.
    unstable : bool
        The periodic orbit that acceleration found repels: the cycle-to-cycle change grew
        over the check cycles that followed. ``converged`` still reports the test of
        DESIGN.md §8 (two plain cycles within ``tol``).
    """

    state: Any
    orbit: np.ndarray
    orbits: list
    cycles: int
    converged: bool
    change: float
    extra: Any = None
    extrapolated: tuple = ()
    unstable: bool = False


@dataclass(frozen=True)
class Anderson:
    """Anderson acceleration of the cycle map x → P(x) (one cycle per iterate).

    Marching cycles is a fixed-point iteration of the cycle map; slow modes (a piston
    walking sideways over hundreds of cycles, a whirl transient) make it crawl, and a
    mode that grows makes it fail. Anderson mixing of the last ``depth`` iterates solves
    P(x) - x = 0 by secant information instead, with no extra cycles.

    Attributes
    ----------
    to_vector
        State → vector of scaled coordinates (fractions of the clearance, and velocities
        divided by ω C), so that one norm measures all components.
    from_vector
        (vector, state at the end of the last cycle) → new start state.
    depth
        Iterates kept.
    max_step
        Largest jump beyond the plain next start, in the vector's units.
    start
        Plain cycles before mixing begins (the first cycle from rest has fast transients).
    check_cycles
        Plain cycles run after convergence to see that the orbit attracts.
    """

    to_vector: Callable[[Any], np.ndarray]
    from_vector: Callable[[np.ndarray, Any], Any]
    depth: int = 5
    max_step: float = 0.25
    start: int = 2
    check_cycles: int = 2

    def next_start(self, hist: list[tuple[np.ndarray, np.ndarray]]) -> np.ndarray:
        """Mixed start from ``(x_i, g_i = P(x_i))`` pairs, oldest first."""
        x = np.array([h[0] for h in hist])
        g = np.array([h[1] for h in hist])
        f = g - x
        if len(hist) < 2:
            return g[-1]
        d_f = np.diff(f, axis=0).T
        d_g = np.diff(g, axis=0).T
        gamma, *_ = np.linalg.lstsq(d_f, f[-1], rcond=1e-10)
        step = -d_g @ gamma
        size = float(np.abs(step).max())
        if size > self.max_step:
            step *= self.max_step / size
        return g[-1] + step


def march_to_periodic(one_cycle: Callable[[Any], tuple[Any, np.ndarray, Any]], state0: Any,
                      tol: float = 1e-3, max_cycles: int = 30, min_cycles: int = 2,
                      on_cycle: Callable[[int, float], None] | None = None,
                      extrapolate: Callable[[list], Any] | None = None,
                      extrapolate_every: int = 3,
                      accelerate: Anderson | None = None) -> PeriodicRun:
    """Integrate cycles from ``state0`` until the orbit repeats.

    Parameters
    ----------
    one_cycle
        ``state -> (state, orbit, extra)`` for one revolution.
    state0
        Initial state (concentric, at rest, for the paper's procedure).
    tol : float
        Largest allowed orbit change between cycles [fraction of clearance].
    max_cycles : int
        Give up after this many cycles (the result says ``converged=False``).
    min_cycles : int
        Cycles always run (two are needed for a comparison).
    on_cycle
        Called after each cycle with (cycle number, change), e.g. to drive a progress bar.
    extrapolate
        Optional acceleration of a slowly decaying transient: called with the states at
        the ends of the last ``extrapolate_every`` marched cycles, returns a new start
        state or None. Convergence is still judged only between two plain consecutive
        cycles.
    extrapolate_every : int
        Plain cycles between extrapolations.
    accelerate
        Anderson acceleration (used instead of ``extrapolate``): every cycle whose start
        and end differ by ``tol`` or more is followed by a mixed start; once they agree
        within ``tol`` the cycles run plain, and two plain consecutive cycles decide.
    """
    if not tol > 0.0:
        raise InputError("numerics.orbit_tolerance", tol, "must be positive")
    if max_cycles < 2:
        raise InputError("numerics.max_cycles", max_cycles, "must be at least 2")
    state, prev, orbits = state0, None, []
    # Cycle-end states since the last extrapolation; the first cycle from rest carries the
    # fast transient as well, so it never enters an extrapolation.
    starts: list = []
    jumps: list[int] = []
    change = float("inf")
    extra = None
    hist: list[tuple[np.ndarray, np.ndarray]] = []
    cycle = 0
    while cycle < max_cycles:
        cycle += 1
        x = accelerate.to_vector(state) if accelerate is not None else None
        state, orbit, extra = one_cycle(state)
        orbits.append(orbit)
        change = float("inf") if prev is None else float(np.max(np.abs(orbit - prev)))
        if on_cycle is not None:
            on_cycle(cycle, change)
        if cycle >= min_cycles and change < tol:
            if accelerate is None or not jumps:
                return PeriodicRun(state, orbit, orbits, cycle, True, change, extra,
                                   tuple(jumps))
            # Mixing finds unstable periodic orbits too: march on plainly and flag the orbit
            # if the cycle-to-cycle change grows away from it (it still meets the test).
            changes = [change]
            for _ in range(accelerate.check_cycles):
                if cycle >= max_cycles:
                    break
                cycle += 1
                state, new_orbit, extra = one_cycle(state)
                orbits.append(new_orbit)
                changes.append(float(np.max(np.abs(new_orbit - orbit))))
                orbit = new_orbit
                if on_cycle is not None:
                    on_cycle(cycle, changes[-1])
            growing = len(changes) > 2 and bool(np.all(np.diff(changes) > 0))
            change = changes[-1]
            if change < tol or cycle >= max_cycles:
                return PeriodicRun(state, orbit, orbits, cycle, change < tol, change, extra,
                                   tuple(jumps), unstable=growing)
            hist, prev = [], orbit  # drifted off during the check: mix afresh from here
            continue
        prev = orbit
        if accelerate is not None and cycle >= accelerate.start:
            g = accelerate.to_vector(state)
            res = float(np.abs(g - x).max())
            # A residual that grows past the best one means the secant model went stale.
            if hist and res > 2.0 * min(float(np.abs(b - a).max()) for a, b in hist):
                hist = []
            hist = [*hist, (x, g)][-accelerate.depth:]
            if res >= tol:
                state = accelerate.from_vector(accelerate.next_start(hist), state)
                prev = None
                jumps.append(cycle)
            continue
        starts.append(state)
        if extrapolate is not None and len(starts) >= extrapolate_every:
            new = extrapolate(starts)
            starts = []
            if new is not None:
                state, prev = new, None
                jumps.append(cycle)
    return PeriodicRun(state, orbits[-1], orbits, max_cycles, False, change, extra,
                       tuple(jumps))


def aitken_start(x0: np.ndarray, x1: np.ndarray, x2: np.ndarray,
                 ratio_range: tuple[float, float] = (0.3, 0.995)) -> np.ndarray | None:
    """Aitken Δ² extrapolation of cycle-start states dominated by one slow decaying mode.

    With d1 = x1 - x0, d2 = x2 - x1 and the decay ratio r = (d2·d1)/(d1·d1), the limit is
    x2 + r/(1 - r) d2. Returns None unless r lies in ``ratio_range`` (a slow, monotone
    decay), in which plain marching would take many cycles.
    """
    d1, d2 = x1 - x0, x2 - x1
    den = float(d1 @ d1)
    if den <= 0.0:
        return None
    r = float(d2 @ d1) / den
    # The two steps must point the same way and shrink at the same rate (one mode).
    if not ratio_range[0] < r < ratio_range[1]:
        return None
    if np.linalg.norm(d2 - r * d1) > 0.3 * np.linalg.norm(d2):
        return None
    return x2 + r / (1.0 - r) * d2
