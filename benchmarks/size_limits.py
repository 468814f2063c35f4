"""The timings behind the size limits of :mod:`crankfilm.config.limits`, measured against them.

Run: ``python benchmarks/size_limits.py [--culprits-only]``. Times one piston step (a short
piston run on three grids) and one finite-bearing film solve (three grids), and prints each
beside the estimate :mod:`crankfilm.config.limits` uses. The estimates only need to be right
within a few times: they decide what is refused as taking longer than a day.

Then, for runs too large (each of the four numerics fields alone, and combinations), the
estimate and the field a case names (:func:`crankfilm.config.limits.run_culprit`: the one
whose cost term grew most over the baseline run's); ``--culprits-only`` prints that table
alone (no solver runs).
"""

from __future__ import annotations

import argparse
import time

from crankfilm.config import limits, load_case
from crankfilm.errors import CaseError
from crankfilm.film.bearing import solve_bearing
from crankfilm.film.journal import Grid, JournalBearing, JournalState
from crankfilm.runs import run_piston

#: Runs too large: overrides, and the field that makes each too large.
TOO_LARGE = [
    (("numerics.piston_grid=100000x4",), "numerics.piston_grid"),
    (("numerics.bearing_grid=400x100",), "numerics.bearing_grid"),
    (("numerics.steps_per_cycle=200000",), "numerics.steps_per_cycle"),
    (("numerics.max_cycles=100000",), "numerics.max_cycles"),
    (("numerics.piston_grid=400x80", "numerics.steps_per_cycle=2000"), "numerics.piston_grid"),
    (("numerics.bearing_grid=300x80", "numerics.max_cycles=200"), "numerics.bearing_grid"),
    (("numerics.steps_per_cycle=20000", "numerics.max_cycles=300"),
     "numerics.steps_per_cycle"),
    (("numerics.steps_per_cycle=2000", "numerics.max_cycles=3000"), "numerics.max_cycles"),
    (("numerics.steps_per_cycle=1000000000",), "numerics.steps_per_cycle"),
    (("numerics.max_cycles=100000000",), "numerics.max_cycles"),
]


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


def culprits() -> int:
    """Print the field each too-large run names; the number named wrongly."""
    print("| overrides | estimate | field named | expected |\n|---|---|---|---|")
    wrong = 0
    for overrides, expected in TOO_LARGE:
        try:
            load_case(None, list(overrides))
            named, why = "(accepted)", ""
        except CaseError as exc:
            p = next(p for p in exc.problems if "too large" in p.why)
            named, why = p.field, p.why.split(":")[1].split(",")[0].strip()
        wrong += named != expected
        mark = "" if named == expected else " **wrong**"
        print(f"| {', '.join(overrides)} | {why} | {named}{mark} | {expected} |")
    print(f"\n{len(TOO_LARGE) - wrong} of {len(TOO_LARGE)} too-large runs name the field "
          "that makes them too large")
    return wrong


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--culprits-only", action="store_true",
                    help="only the table of the fields too-large runs name (no timings)")
    if ap.parse_args().culprits_only:
        raise SystemExit(1 if culprits() else 0)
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
          f"{base.memory / 1e6:.3g} MB; limit {limits.MAX_SECONDS:.0f} s\n")
    culprits()


if __name__ == "__main__":
    main()
