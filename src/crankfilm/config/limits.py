"""Size limits: memory and time a run would need, estimated before anything is allocated.

A grid, a step count or a sweep that cannot fit is refused with the estimate and the
limit, before any work. ``--allow-large`` (:func:`set_allow_large`) lifts the limits for
the sizes that are merely slow or large; the estimates stay rough (a factor of a few) and
are calibrated on one core of the development machine:

- one sparse film solve of N = n_theta (n_axial + 1) nodes takes about
  3 ms (N / 1800)^2.3 (measured: 3 ms at 72x24, 60 ms at 144x48, 1.7 s at 288x96); a
  piston step about 2.2 ms (N / 756)^1.8 (0.65 ms at 24x10, 26 ms at 72x40);
- a factorisation holds about 8 (40 + 4 min(n_theta, n_axial + 1)) bytes a node;
- a cycle keeps about 30 numbers a step, and the history 6 a step of every cycle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from crankfilm.constants import BEARING_GRID, PISTON_GRID, STEPS_PER_CYCLE
from crankfilm.errors import InputError

__all__ = ["MAX_SECONDS", "MAX_SWEEP_CASES", "Estimate", "allow_large", "available_memory",
           "bearing_estimate", "film_memory", "run_culprit", "run_estimate", "set_allow_large",
           "size_problem", "sweep_size_problem"]

#: Longest estimated run accepted without ``--allow-large`` [s] (one day).
MAX_SECONDS = 24 * 3600.0
#: Most cases in one sweep without ``--allow-large``: validating a case takes ~6 ms, so
#: 5000 cases are checked in about half a minute.
MAX_SWEEP_CASES = 5000
#: Most cases in one sweep at all (each resolved case is held in memory, ~10 kB).
HARD_SWEEP_CASES = 100_000
#: Fraction of the free memory one run may plan to use.
MEMORY_FRACTION = 0.5
#: Most cycles of the baseline case: with its grids and steps, the run the culprit of an
#: estimate is measured against (:func:`run_culprit`).
BASELINE_CYCLES = 30

_ALLOW_LARGE = [False]


def set_allow_large(flag: bool) -> None:
    """Lift (True) or restore (False) the size limits for this process (``--allow-large``)."""
    _ALLOW_LARGE[0] = bool(flag)


def allow_large() -> bool:
    """Whether ``--allow-large`` is in effect."""
    return _ALLOW_LARGE[0]


def available_memory() -> float:
    """Memory free for a run now [bytes]."""
    try:
        import psutil

        return float(psutil.virtual_memory().available)
    except (ImportError, OSError):  # pragma: no cover - psutil ships with distributed
        import os

        return float(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))


@dataclass(frozen=True)
class Estimate:
    """What a run would need: ``memory`` [bytes] and ``seconds`` [s] (rough)."""

    memory: float
    seconds: float


def _nodes(grid: tuple[int, int]) -> float:
    return float(grid[0]) * (float(grid[1]) + 1.0)


def film_memory(grid: tuple[int, int]) -> float:
    """Memory of one film's fields and sparse factorisation [bytes]."""
    return 8.0 * _nodes(grid) * (40.0 + 4.0 * min(grid[0], grid[1] + 1))


def _solve_seconds(grid: tuple[int, int]) -> float:
    return 3e-3 * (_nodes(grid) / 1800.0) ** 2.3


def _piston_step_seconds(grid: tuple[int, int]) -> float:
    return 2.2e-3 * (_nodes(grid) / 756.0) ** 1.8


def run_estimate(piston_grid: tuple[int, int], bearing_grid: tuple[int, int] | None,
                 steps: int, cycles: int) -> Estimate:
    """Worst case (every cycle run) of a piston or coupled run.

    Parameters
    ----------
    piston_grid, bearing_grid
        Nodes (circumferential, axial); ``bearing_grid`` None for the piston alone.
    steps, cycles
        Steps per cycle and the most cycles.
    """
    memory = film_memory(piston_grid) + steps * (30.0 + 6.0 * cycles) * 8.0
    per_step = _piston_step_seconds(piston_grid)
    if bearing_grid is not None:
        memory += 2.0 * film_memory(bearing_grid)
        per_step += 2 * 3 * _solve_seconds(bearing_grid)  # two films, ~3 Newton solves each
    return Estimate(memory, per_step * float(steps) * float(cycles))


def run_culprit(piston_grid: tuple[int, int], bearing_grid: tuple[int, int] | None,
                steps: int, cycles: int) -> str:
    """The numerics field whose cost term dominates :func:`run_estimate`: the one to name
    when the run is too large.

    The time is (piston step + bearing solves) x steps x cycles: each factor is measured
    against the baseline run's (:data:`~crankfilm.constants.PISTON_GRID`,
    :data:`~crankfilm.constants.BEARING_GRID`, :data:`~crankfilm.constants.STEPS_PER_CYCLE`,
    :data:`BASELINE_CYCLES`), and the factor that grew most is blamed; a step's factor is
    the grid whose term is the larger. Where the memory is what is over, the largest of
    the memory terms is blamed (a grid's films, or the history of steps x cycles).

    Returns
    -------
    str
        ``"piston_grid"``, ``"bearing_grid"``, ``"steps_per_cycle"`` or ``"max_cycles"``.
    """
    est = run_estimate(piston_grid, bearing_grid, steps, cycles)
    base = run_estimate(PISTON_GRID, BEARING_GRID, STEPS_PER_CYCLE, BASELINE_CYCLES)
    piston = (film_memory(piston_grid), _piston_step_seconds(piston_grid))
    bearing = (0.0, 0.0) if bearing_grid is None else (
        2.0 * film_memory(bearing_grid), 2 * 3 * _solve_seconds(bearing_grid))
    # steps x cycles: the factor that grew more over the baseline's is the culprit.
    history = "steps_per_cycle" if steps / STEPS_PER_CYCLE >= cycles / BASELINE_CYCLES \
        else "max_cycles"
    if size_problem("", "", Estimate(est.memory, 0.0)) is not None:  # the memory is over
        terms = {"piston_grid": piston[0], "bearing_grid": bearing[0],
                 history: est.memory - piston[0] - bearing[0]}
        return max(terms, key=terms.__getitem__)
    grid = "piston_grid" if piston[1] >= bearing[1] else "bearing_grid"
    per_step = base.seconds / (STEPS_PER_CYCLE * BASELINE_CYCLES)
    growth = {grid: (piston[1] + bearing[1]) / per_step,
              "steps_per_cycle": steps / STEPS_PER_CYCLE, "max_cycles": cycles / BASELINE_CYCLES}
    return max(growth, key=growth.__getitem__)


def bearing_estimate(grid: tuple[int, int], solves: float) -> Estimate:
    """A journal calculation of ``solves`` film solves on ``grid``."""
    return Estimate(film_memory(grid), solves * _solve_seconds(grid))


def _bytes(n: float) -> str:
    for unit, size in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6)):
        if n >= size:
            return f"{n / size:.3g} {unit}"
    return f"{n / 1e3:.3g} kB"


def _duration(s: float) -> str:
    if s >= 86400 * 365:
        return f"{s / (86400 * 365):.3g} years"
    if s >= 2 * 86400:
        return f"{s / 86400:.3g} days"
    if s >= 3600:
        return f"{s / 3600:.3g} h"
    return f"{s:.3g} s"


def size_problem(field: str, value: object, est: Estimate) -> InputError | None:
    """An :class:`InputError` naming ``field`` if ``est`` exceeds the limits, else None.

    Memory beyond what is free is refused even with ``--allow-large`` (the run could only
    end in a MemoryError); time beyond :data:`MAX_SECONDS` is refused unless it is given.
    """
    free = available_memory()
    if not math.isfinite(est.memory) or est.memory > free:
        return InputError(field, value, f"too large: needs about {_bytes(est.memory)} of "
                          f"memory, {_bytes(free)} is free")
    if allow_large():
        return None
    if est.memory > MEMORY_FRACTION * free:
        return InputError(field, value, f"too large: needs about {_bytes(est.memory)} of "
                          f"memory, the limit is {_bytes(MEMORY_FRACTION * free)} (half the "
                          "free memory); --allow-large lifts it")
    if not math.isfinite(est.seconds) or est.seconds > MAX_SECONDS:
        return InputError(field, value, f"too large: would take up to about "
                          f"{_duration(est.seconds)}, the limit is {_duration(MAX_SECONDS)}; "
                          "--allow-large lifts it")
    return None


def sweep_size_problem(n_cases: int) -> InputError | None:
    """An :class:`InputError` if a sweep of ``n_cases`` is over :data:`MAX_SWEEP_CASES`."""
    if n_cases > HARD_SWEEP_CASES:  # the resolved cases alone would not fit in memory
        return InputError("vary", f"{n_cases} cases", f"too many cases: at most "
                          f"{HARD_SWEEP_CASES} even with --allow-large; split the sweep")
    if n_cases <= MAX_SWEEP_CASES or allow_large():
        return None
    minutes = n_cases * 6e-3 / 60.0
    return InputError("vary", f"{n_cases} cases", f"too many cases: at most "
                      f"{MAX_SWEEP_CASES} without --allow-large (validating them alone would "
                      f"take about {minutes:.3g} min)")
