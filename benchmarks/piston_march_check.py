"""The shooting solver's piston orbit against the end of a long plain march.

Run: ``python benchmarks/piston_march_check.py [--set section.field=value ...]
[--max-cycles 4000]``. Marches the piston from concentric at rest, one revolution after
another, until the orbit changes by less than 1e-6 C_p between revolutions, then prints
the largest difference from :func:`crankfilm.runs.run_piston`'s orbit at equal crank
angle, the power and leakage of both, and the march's late decay ratio per revolution
against the largest Floquet multiplier. At the default numerics this takes about 1100
revolutions (the test suite runs the same check on a coarse grid).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from crankfilm import adapters
from crankfilm.config import load_case
from crankfilm.dynamics.piston_orbit import plain_march
from crankfilm.runs import run_piston


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--set", dest="sets", action="append", default=[])
    ap.add_argument("--max-cycles", type=int, default=4000)
    args = ap.parse_args()
    case = load_case(None, args.sets)
    t0 = time.perf_counter()
    run = run_piston(case)
    t_shoot = time.perf_counter() - t0
    par = adapters.piston_params(case)
    inputs = adapters.cycle_inputs(case, case.numerics.steps_per_cycle)
    t0 = time.perf_counter()
    orbit, out, changes, c = plain_march(par, inputs, args.max_cycles)
    t_march = time.perf_counter() - t0
    shot = np.stack([run.outputs["e_top"], run.outputs["e_bottom"]], -1) / par.clearance
    late = np.array(changes[-40:])
    ratio = float(np.exp(np.polyfit(np.arange(late.size), np.log(late), 1)[0]))
    print(f"shooting: {run.cycles} revolutions, {t_shoot:.1f} s, |λ|max {run.max_multiplier:.4f}")
    print(f"  {run.message}")
    print(f"march: {c} revolutions, {t_march:.0f} s, last change {changes[-1]:.2e} C_p, "
          f"late decay ratio {ratio:.4f} per revolution")
    print(f"largest orbit difference: {np.abs(shot - orbit).max():.2e} C_p")
    print(f"power: shooting {run.power:.4f} W, march {np.mean(out['power']):.4f} W")
    print(f"leakage: shooting {run.leakage * 3.6e9:.4f} cm³/h, "
          f"march {np.mean(out['q_top']) * 3.6e9:.4f} cm³/h")


if __name__ == "__main__":
    main()
