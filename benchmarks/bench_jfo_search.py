"""The shaft's orbit search under JFO bearings, level by level: revolutions and CPU time.

Run: ``python benchmarks/bench_jfo_search.py [--repeat 2]``. Finds the baseline piston's
orbit (the skirt under Reynolds, as ``bench_jfo_run.py``), then runs the shaft's search
(``shaft_orbit.run_crankshaft``) with the bearings under jfo ``--repeat`` times after one
that loads the kernels, and records every revolution it integrates: its level (grid and
steps), whether it carried the tangent, its CPU seconds and the film content's change
over it (``θ change``: the content is carried from one revolution to the next, not a
shooting variable). The rows are the medians per level and kind of revolution; the
counts are what a change to the search can be read from without the machine's scatter.
"""

from __future__ import annotations

import argparse
import collections
import statistics
import time

import numpy as np
from _record import Record


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=2)
    args = ap.parse_args()
    from crankfilm import adapters, runs
    from crankfilm.config import load_case
    from crankfilm.dynamics import crankshaft as cs
    from crankfilm.dynamics import shaft_orbit as so

    rec = Record("bench_jfo_search", "The shaft's orbit search under JFO, level by level")
    case = load_case(None, ["numerics.cavitation=jfo", "numerics.piston_cavitation=reynolds"])
    piston = runs.run_piston(case)
    pins = np.stack([piston.outputs["S_x"], piston.outputs["S_y"]], axis=-1)
    shaft = adapters.shaft_params(case, model="finite")
    n = case.numerics
    revs: list[tuple] = []
    cycle = cs.shaft_cycle

    def timed(params, pins_, carry, tangent=False):
        t = time.process_time()
        out = cycle(params, pins_, carry, tangent)
        g = params.body.options.grid
        revs.append((f"{g.n_theta}x{g.n_axial}/{pins_.shape[0]}", tangent,
                     time.process_time() - t, out[2].theta_change))
        return out

    cs.shaft_cycle = timed
    try:
        totals, runs_ = [], []
        for k in range(args.repeat + 1):
            revs.clear()
            t = time.process_time()
            run = so.run_crankshaft(shaft, pins, steps=n.steps_per_cycle,
                                    tol=n.orbit_tolerance, max_cycles=n.max_cycles)
            if k:
                totals.append(time.process_time() - t)
                runs_.append(list(revs))
    finally:
        cs.shaft_cycle = cycle
    assert run.converged, run.result.message
    rec.add("shaft search under jfo", totals, "CPU s", revolutions=len(runs_[-1]),
            multiplier=float(abs(run.result.multipliers[0])))
    groups: dict = {(level, tangent): [] for level, tangent, *_ in runs_[-1]}
    for revolutions in runs_:
        per: dict = collections.defaultdict(list)
        for level, tangent, cpu, _ in revolutions:
            per[(level, tangent)].append(cpu)
        for key, cpus in per.items():
            groups.setdefault(key, []).append((len(cpus), statistics.median(cpus)))
    print(f"shaft search under jfo: median {statistics.median(totals):.2f} CPU s over "
          f"{args.repeat}, |λ| {abs(run.result.multipliers[0]):.5f}")
    for (level, tangent), got in groups.items():
        count = got[-1][0]
        kind = "with tangent" if tangent else "plain"
        med = rec.add(f"{level}, {kind}: CPU s per revolution", [c for _, c in got], "CPU s",
                      revolutions=count)
        print(f"  {level:14s} {kind:13s} {count} revolution(s), median {med:.2f} CPU s each")
    print("  θ change per revolution: " + ", ".join(f"{lv} {'T' if t else 'P'} {ch:.2g}"
                                                  for lv, t, _, ch in runs_[-1]))
    rec.save()


if __name__ == "__main__":
    main()
