"""The coupled finite run under the mass-conserving (JFO) bearings against Reynolds.

Run: ``python benchmarks/bench_jfo_run.py [--repeat 3]``. Times
:func:`crankfilm.runs.simulate` on the baseline with the bearings under ``reynolds`` and
under ``jfo`` (the skirt under Reynolds in both: under JFO the baseline piston has no
attracting orbit), back to back, and prints the medians, their ratio (the issue's target:
≤ 2), the revolutions and, per bearing, the feed flow against the side flow.
"""

from __future__ import annotations

import argparse
import time

from _record import Record


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    rec = Record("bench_jfo_run", "The coupled run with the bearings under JFO and Reynolds")
    from crankfilm.config import load_case
    from crankfilm.runs import simulate

    conditions = {"reynolds": [], "jfo": ["numerics.cavitation=jfo",
                                          "numerics.piston_cavitation=reynolds"]}
    medians = {}
    for name, sets in conditions.items():
        case = load_case(None, sets)
        simulate(case)  # compile caches
        walls = []
        for _ in range(args.repeat):
            t = time.perf_counter()
            sim = simulate(case)
            walls.append(time.perf_counter() - t)
        s = sim.summary
        medians[name] = rec.add(f"simulate, bearings under {name}", walls, "s",
                                revolutions=s["cycles"], converged=s["converged"])
        print(f"{name:8s}: median {medians[name]:6.2f} s over {args.repeat}, {s['cycles']} "
              f"revolutions ({sim.shaft.revolutions} of the shaft), converged {s['converged']}")
        for b in ("main_bearing", "sub_bearing"):
            d = s[b]
            print(f"    {b}: feed {d['supply_cm3_per_h']:8.3f} cm³/h, leakage "
                  f"{d['leakage_cm3_per_h']:8.3f} cm³/h, cavitated "
                  f"{d['cavitated_fraction']:.3f}, power {d['power_W']:.4f} W")
    print(f"jfo / reynolds: {medians['jfo'] / medians['reynolds']:.2f} (target <= 2)")
    rec.save()


if __name__ == "__main__":
    main()
