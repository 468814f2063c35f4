"""Cost of the rough skirt (asperity contact, flow and shear factors) against the smooth one.

Run: ``python benchmarks/bench_piston_contact.py [--repeat 5] [--grid 36x20] [--steps 360]``.
Times one revolution with tangent (what each Newton-shooting iteration costs) from the
same start on the baseline under the Reynolds film: smooth (``surface=None``), with
``sigma = 0`` (contact off: must equal smooth), and with the representative roughness
(σ = 0.3 µm, E′ of two cast-iron surfaces) from a start where the asperities carry load
over part of the cycle. Prints the medians.
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics
import time

import numpy as np

from crankfilm import adapters
from crankfilm.config import load_case
from crankfilm.dynamics.piston import piston_cycle, piston_from_vector
from crankfilm.film.journal import Grid
from crankfilm.film.rough import Roughness, composite_modulus


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--grid", default="36x20")
    ap.add_argument("--steps", type=int, default=360)
    args = ap.parse_args()
    case = load_case(None, [])
    grid = Grid(*(int(n) for n in args.grid.split("x")))
    base = dataclasses.replace(adapters.piston_params(case), grid=grid)
    inputs = adapters.cycle_inputs(case, args.steps)
    rough = Roughness(sigma=0.3e-6, modulus=composite_modulus(110e9, 0.26, 110e9, 0.26))
    x0 = np.array([0.9, 0.6, 0.0, 0.0])  # top near the thrust side: contact near TDC
    cases = {"smooth": None, "sigma = 0": Roughness(sigma=0.0), "rough": rough}
    times = {name: [] for name in cases}
    shares = {}
    for _ in range(args.repeat + 1):  # the first round compiles and fills the caches
        for name, surface in cases.items():
            par = dataclasses.replace(base, surface=surface)
            t = time.perf_counter()
            out = piston_cycle(par, inputs, piston_from_vector(par, x0), tangent=True)[2]
            times[name].append(time.perf_counter() - t)
            fc, fh = np.abs(out["contact_force"]), np.abs(out["force"])
            shares[name] = float(np.mean(fc > 0.01 * (fh + fc)))
    smooth = statistics.median(times["smooth"][1:])
    print(f"one revolution with tangent, baseline (reynolds), grid {args.grid}, "
          f"{args.steps} steps, median of {args.repeat}")
    for name in cases:
        med = statistics.median(times[name][1:])
        print(f"  {name:10s} {med:7.3f} s  ({med / smooth:.2f}x smooth; contact share "
              f"{shares[name]:.2f})")


if __name__ == "__main__":
    main()
