"""The film solvers against the speed goals of issue 12; prints medians [ms].

Run: ``python benchmarks/bench_film_goals.py [--repeat 200]``

* ``reynolds`` steady solve, cold, default grid (the whole ``solve_bearing``: problem,
  solve with the four damping fields, loads) — goal ≤ 1 ms;
* the same at 2x the grid in each direction — goal ≤ 6x the default;
* equilibrium under 800 N (``steady.equilibrium``, the baseline main bearing) — goal ≤ 4 ms;
* ``jfo`` steady solve, cold, default grid (if available) — goal ≤ 3x ``reynolds``.

The machine may be shared: quote medians of many repeats.
"""

from __future__ import annotations

import argparse

import numpy as np
from _record import Record
from bench_bearing import samples_ms  # a sibling script: the same timing rule

from crankfilm.film import steady
from crankfilm.film.bearing import solve_bearing
from crankfilm.film.journal import Grid, JournalBearing, JournalState


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=200)
    n = ap.parse_args().repeat
    b = JournalBearing(8e-3, 19.5e-3, 11e-6)
    omega, mu = 3570 * 2 * np.pi / 60, 5e-3
    st = JournalState(x=0.6 * b.clearance * np.cos(-0.8), y=0.6 * b.clearance * np.sin(-0.8),
                      dx=0.01, dy=-0.02)
    g1, g2 = Grid(), Grid(144, 48)
    rows = []
    rec = Record("bench_film_goals", "Film solves against the speed goals")

    def median_ms(fn, repeat, what, goal):
        return rec.add(what, samples_ms(fn, repeat), "ms", goal=goal)

    for feed in ("none", "hmax"):
        t1 = median_ms(lambda f=feed: solve_bearing(b, g1, st, omega, mu, "finite", "reynolds",
                                                     f), n,
                       f"reynolds cold 72x24, feed {feed}", "<= 1 ms")
        t2 = median_ms(lambda f=feed: solve_bearing(b, g2, st, omega, mu, "finite", "reynolds",
                                                     f), max(5, n // 10),
                       f"reynolds cold 144x48, feed {feed}", "<= 6x the 72x24 solve")
        rows.append((f"reynolds cold 72x24, feed {feed}", t1, "<= 1 ms"))
        rows.append((f"reynolds cold 144x48, feed {feed} (ratio {t2 / t1:.1f}x)", t2, "<= 6x"))
    te = median_ms(lambda: steady.equilibrium(b, omega, mu, 800.0), max(5, n // 4),
                   "equilibrium under 800 N, 72x24", "<= 4 ms")
    rows.append(("equilibrium under 800 N, 72x24", te, "<= 4 ms"))
    try:
        from crankfilm.constants import STEADY_CAVITATION_MODELS
    except ImportError:  # a version without JFO (the baseline)
        STEADY_CAVITATION_MODELS = ()

    if "jfo" in STEADY_CAVITATION_MODELS:
        for feed in ("hmax",):
            tr = median_ms(lambda f=feed: solve_bearing(b, g1, st, omega, mu, "finite",
                                                         "reynolds", f), n,
                           f"reynolds cold 72x24, feed {feed} (beside jfo)", "")
            tj = median_ms(lambda f=feed: solve_bearing(b, g1, st, omega, mu, "finite", "jfo",
                                                         f), n,
                           f"jfo cold 72x24, feed {feed}", "<= 3x reynolds")
            rows.append((f"jfo cold 72x24, feed {feed} (ratio {tj / tr:.2f}x reynolds)", tj,
                         "<= 3x"))
    print(f"median of {n} runs (fewer for the slow ones) [ms]")
    for name, t, goal in rows:
        print(f"  {name:55s} {t:8.3f}   goal {goal}")
    rec.save()


if __name__ == "__main__":
    main()
