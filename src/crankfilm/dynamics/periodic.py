"""Periodic solution by marching whole cycles (Theory, "Periodic orbit and stability").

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
        Cycles after which the start state was extrapolated.
    """

    state: Any
    orbit: np.ndarray
    orbits: list
    cycles: int
    converged: bool
    change: float
    extra: Any = None
    extrapolated: tuple = ()


def march_to_periodic(one_cycle: Callable[[Any], tuple[Any, np.ndarray, Any]], state0: Any,
                      tol: float = 1e-3, max_cycles: int = 30, min_cycles: int = 2,
                      on_cycle: Callable[[int, float], None] | None = None,
                      extrapolate: Callable[[list], Any] | None = None,
                      extrapolate_every: int = 3) -> PeriodicRun:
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

    Notes
    -----
    Marching finds the orbit the system settles on, but a slow mode (a multiplier near
    1) makes it crawl; :mod:`crankfilm.dynamics.shooting` finds attracting orbits by Newton.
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
    cycle = 0
    while cycle < max_cycles:
        cycle += 1
        state, orbit, extra = one_cycle(state)
        orbits.append(orbit)
        change = float("inf") if prev is None else float(np.max(np.abs(orbit - prev)))
        if on_cycle is not None:
            on_cycle(cycle, change)
        if cycle >= min_cycles and change < tol:
            return PeriodicRun(state, orbit, orbits, cycle, True, change, extra, tuple(jumps))
        prev = orbit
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
