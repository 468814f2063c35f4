"""Wall time of ``crankfilm piston`` on the baseline at the default grid, and its revolutions.

Run: ``python benchmarks/bench_piston.py [--repeat 3]``. Times the whole command (imports,
case loading, the periodic run, writing nothing) and, separately, the periodic run alone.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    cmd = [sys.executable, "-m", "crankfilm", "piston", "--json"]
    subprocess.run(cmd, check=True, capture_output=True)  # compile caches
    walls, out = [], None
    for _ in range(args.repeat):
        t = time.perf_counter()
        r = subprocess.run(cmd, check=True, capture_output=True, text=True)
        walls.append(time.perf_counter() - t)
        out = json.loads(r.stdout)
    from crankfilm import adapters
    from crankfilm.config import load_case
    from crankfilm.runs import run_piston

    case = load_case(None, [])
    runs = []
    for _ in range(args.repeat):
        t = time.perf_counter()
        run = run_piston(case)
        runs.append(time.perf_counter() - t)
        from crankfilm.dynamics.piston_orbit import coarse_level, periodic_piston

    level = coarse_level(adapters.piston_params(case),
                         adapters.cycle_inputs(case, case.numerics.steps_per_cycle))
    coarse = []
    for _ in range(args.repeat if level else 0):
        t = time.perf_counter()
        periodic_piston(*level, 10 * case.numerics.orbit_tolerance, case.numerics.max_cycles)
        coarse.append(time.perf_counter() - t)
    g = case.numerics.piston_grid
    print(f"crankfilm piston (baseline, grid {g[0]}x{g[1]}, "
          f"{case.numerics.steps_per_cycle} steps/cycle)")
    print(f"  command wall time, median of {args.repeat}: {statistics.median(walls):.2f} s")
    print(f"  periodic run alone, median of {args.repeat}: {statistics.median(runs):.2f} s")
    if coarse:
        cg = level[0].grid
        print(f"    of which the coarse level ({cg.n_theta}x{cg.n_axial}, "
              f"{level[1].phi.size} steps), median: {statistics.median(coarse):.2f} s")
    print(f"  revolutions on the case's numerics: {out['cycles']} (converged: "
          f"{out['converged']}), largest multiplier {out['piston_max_multiplier']:.4f}")
    print(f"  how: {run.message}")


if __name__ == "__main__":
    main()
