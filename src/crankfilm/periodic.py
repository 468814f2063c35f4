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
    """

    state: Any
    orbit: np.ndarray
    orbits: list
    cycles: int
    converged: bool
    change: float
    extra: Any = None


def march_to_periodic(one_cycle: Callable[[Any], tuple[Any, np.ndarray, Any]], state0: Any,
                      tol: float = 1e-3, max_cycles: int = 30, min_cycles: int = 2,
                      on_cycle: Callable[[int, float], None] | None = None) -> PeriodicRun:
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
    """
    if not tol > 0.0:
        raise InputError("numerics.orbit_tolerance", tol, "must be positive")
    if max_cycles < 2:
        raise InputError("numerics.max_cycles", max_cycles, "must be at least 2")
    state, prev, orbits = state0, None, []
    change = float("inf")
    extra = None
    for cycle in range(1, max_cycles + 1):
        state, orbit, extra = one_cycle(state)
        orbits.append(orbit)
        if prev is not None:
            change = float(np.max(np.abs(orbit - prev)))
        if on_cycle is not None:
            on_cycle(cycle, change)
        if cycle >= min_cycles and change < tol:
            return PeriodicRun(state, orbit, orbits, cycle, True, change, extra)
        prev = orbit
    return PeriodicRun(state, orbits[-1], orbits, max_cycles, False, change, extra)
