"""Wall time of ``crankfilm piston`` on the baseline at the default grid, and its revolutions.

Run: ``python benchmarks/bench_piston.py [--repeat 3]``. Times the whole command (imports,
case loading, the periodic run, writing nothing) and, separately, the periodic run alone.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time

from _record import Record


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    rec = Record("bench_piston", "crankfilm piston on the baseline")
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
    t_cmd = rec.add("`crankfilm piston --json`, the command's wall time", walls, "s",
                    revolutions=out["cycles"], converged=out["converged"])
    t_run = rec.add("the periodic run alone (run_piston)", runs, "s")
    print(f"  command wall time, median of {args.repeat}: {t_cmd:.2f} s")
    print(f"  periodic run alone, median of {args.repeat}: {t_run:.2f} s")
    if coarse:
        cg = level[0].grid
        t_c = rec.add(f"of which the coarse level ({cg.n_theta}x{cg.n_axial}, "
                      f"{level[1].phi.size} steps)", coarse, "s")
        print(f"    of which the coarse level ({cg.n_theta}x{cg.n_axial}, "
              f"{level[1].phi.size} steps), median: {t_c:.2f} s")
    print(f"  revolutions on the case's numerics: {out['cycles']} (converged: "
          f"{out['converged']}), largest multiplier {out['piston_max_multiplier']:.4f}")
    print(f"  how: {run.message}")
    rec.save()


if __name__ == "__main__":
    main()
