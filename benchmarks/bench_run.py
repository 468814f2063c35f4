"""Wall time and cycles of the coupled run on the baseline, per bearing model.

Run: ``python benchmarks/bench_run.py [--repeat 1] [--profile]``. ``--profile`` prints
where the time of the finite run goes (cProfile, top functions by own time).
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import statistics
import time


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--profile", action="store_true")
    args = ap.parse_args()
    from crankfilm.case import load_case
    from crankfilm.simulation import simulate

    case = load_case(None, [])
    simulate(load_case(None, ["numerics.steps_per_cycle=36", "numerics.max_cycles=2"]))
    b = case.numerics.bearing_grid
    p = case.numerics.piston_grid
    print(f"crankfilm run, baseline: bearing grid {b[0]}x{b[1]}, piston grid {p[0]}x{p[1]}, "
          f"{case.numerics.steps_per_cycle} steps/cycle")
    for model in ("finite", "short"):
        walls = []
        for _ in range(args.repeat):
            t = time.perf_counter()
            sim = simulate(case, model)
            walls.append(time.perf_counter() - t)
        s = sim.summary
        print(f"  {model:6s}: median wall {statistics.median(walls):6.1f} s over {args.repeat}, "
              f"{s['cycles']} cycles ({statistics.median(walls) / s['cycles']:.2f} s/cycle), "
              f"converged {s['converged']}")
    if args.profile:
        prof = cProfile.Profile()
        prof.runcall(simulate, case, "finite")
        pstats.Stats(prof).sort_stats("tottime").print_stats(12)


if __name__ == "__main__":
    main()
