"""The timings behind the size limits of :mod:`crankfilm.config.limits`, measured against them.

Run: ``python benchmarks/size_limits.py``. Times one piston step (a short piston run on
three grids) and one finite-bearing film solve (three grids), and prints each beside the
estimate :mod:`crankfilm.config.limits` uses. The estimates only need to be right within a few
times: they decide what is refused as taking longer than a day.
"""

from __future__ import annotations

import time

from crankfilm.config import limits, load_case
from crankfilm.film.bearing import solve_bearing
from crankfilm.film.journal import Grid, JournalBearing, JournalState
from crankfilm.runs import run_piston


def piston_step(grid: str, steps: int = 90, cycles: int = 2) -> float:
    """Measured seconds per piston step on ``grid`` (second run: numba compiled)."""
    case = load_case(None, [f"numerics.piston_grid={grid}", f"numerics.steps_per_cycle={steps}",
                            f"numerics.max_cycles={cycles}"])
    run_piston(case)
    t0 = time.perf_counter()
    run = run_piston(case)
    return (time.perf_counter() - t0) / (run.cycles * steps)


def film_solve(grid: tuple[int, int], repeat: int = 5) -> float:
    """Measured seconds per finite-bearing solve on ``grid``."""
    jb = JournalBearing(8e-3, 19.5e-3, 11e-6)
    g = Grid(*grid)
    st = JournalState(x=0.5 * 11e-6)
    solve_bearing(jb, g, st, 374.0, 5e-3, "finite", "reynolds", "none")
    t0 = time.perf_counter()
    for _ in range(repeat):
        solve_bearing(jb, g, st, 374.0, 5e-3, "finite", "reynolds", "none")
    return (time.perf_counter() - t0) / repeat


def main() -> None:
    print("| what | grid | measured [ms] | estimate [ms] |\n|---|---|---|---|")
    for grid in ("24x10", "36x20", "72x40"):
        a, b = (int(x) for x in grid.split("x"))
        est = limits._piston_step_seconds((a, b))
        print(f"| piston step | {grid} | {piston_step(grid) * 1e3:.3g} | {est * 1e3:.3g} |")
    for grid in ((72, 24), (144, 48), (288, 96)):
        est = limits._solve_seconds(grid)
        print(f"| film solve | {grid[0]}x{grid[1]} | {film_solve(grid) * 1e3:.3g} | "
              f"{est * 1e3:.3g} |")
    base = limits.run_estimate((36, 20), (72, 24), 360, 30)
    print(f"\nbaseline run, worst case (30 cycles of 360 steps): {base.seconds:.0f} s, "
          f"{base.memory / 1e6:.3g} MB; limit {limits.MAX_SECONDS:.0f} s")


if __name__ == "__main__":
    main()
