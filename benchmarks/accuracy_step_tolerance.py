"""How far the shaft's cycle-mean outputs are from their step-converged values.

Run: ``python benchmarks/accuracy_step_tolerance.py [--models finite short]
[--tolerances 1e-5 1e-6 1e-7]``.

Each shaft step stops Newton when its last correction moves every bearing edge by less
than ``newton_tol`` of the clearance (1e-5 by default) and corrects the film loads to
the accepted velocity by their linearisation; the step's power, leakage and peak
pressure are those of its last film solve. A step accepted at its first film solve
reports them at a velocity up to ``newton_tol`` clearances per ``γΔt`` away from the
accepted one, which moves the squeeze part of the flow. This script finds the
baseline shaft's orbit (under the baseline piston's pin force) at each step tolerance
and prints each bearing's cycle-mean friction power and oil leakage relative to the
tightest tolerance's, with the share of steps accepted at their first film solve. The
orbit tolerance (1e-4) is the bar the results are held to.
"""

from __future__ import annotations

import argparse

import numpy as np


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--models", nargs="*", default=["finite", "short"])
    ap.add_argument("--tolerances", nargs="*", type=float, default=[1e-5, 1e-6, 1e-7])
    args = ap.parse_args()
    from crankfilm import adapters, runs
    from crankfilm.config import load_case
    from crankfilm.dynamics import shaft_orbit as so
    from crankfilm.units import to_cm3_per_h

    case = load_case()
    n = case.numerics
    piston = runs.run_piston(case)
    pins = np.stack([piston.outputs["S_x"], piston.outputs["S_y"]], axis=-1)
    tols = sorted(args.tolerances, reverse=True)
    for model in args.models:
        rows = []
        for tol in tols:
            par = adapters.shaft_params(case, model=model, newton_tol=tol)
            run = so.run_crankshaft(par, pins, steps=n.steps_per_cycle, tol=n.orbit_tolerance,
                                    max_cycles=n.max_cycles)
            assert run.converged, run.result.message
            c = run.cycle
            rows.append((tol, c.power.mean(axis=0), c.leakage.mean(axis=0),
                         float(np.mean(c.iterations == 1)), float(c.iterations.mean())))
        _, p_ref, q_ref, *_ = rows[-1]
        print(f"{model} bearings: relative to newton_tol = {tols[-1]:g}")
        print(f"  {'newton_tol':>10s} {'first-solve':>11s} {'solves':>6s}  "
              "power main, sub          leakage main, sub")
        for tol, p, q, first, mean in rows:
            dp, dq = p / p_ref - 1.0, q / q_ref - 1.0
            print(f"  {tol:10.0e} {100 * first:10.1f}% {mean:6.3f}  "
                  f"{dp[0]:+.2e} {dp[1]:+.2e}     {dq[0]:+.2e} {dq[1]:+.2e}")
        print(f"  leakage at {tols[-1]:g} [cm3/h]: "
              + ", ".join(f"{to_cm3_per_h(v):.4f}" for v in q_ref))


if __name__ == "__main__":
    main()
