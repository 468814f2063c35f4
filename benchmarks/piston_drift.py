"""Plain marching of the piston alone, no acceleration: shows the slow lateral drift.

Run: ``python benchmarks/piston_drift.py [--cycles 300] [--set section.field=value ...]``.
Prints every 25 cycles the orbit change between cycles and the start position (e_t, e_b)
as fractions of C_p. Uses a coarse grid (24x10, 180 steps) so 300 cycles take under a minute.
"""

from __future__ import annotations

import argparse

import numpy as np

from crankfilm import adapters
from crankfilm.config import load_case
from crankfilm.dynamics.piston import PistonState, piston_cycle


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--cycles", type=int, default=300)
    ap.add_argument("--set", dest="sets", action="append", default=[])
    args = ap.parse_args()
    case = load_case(None, ["numerics.piston_grid=24x10", "numerics.steps_per_cycle=180",
                            *args.sets])
    par = adapters.piston_params(case)
    inputs = adapters.cycle_inputs(case, case.numerics.steps_per_cycle)
    state, prev = (PistonState.at_rest(), None), None
    for c in range(1, args.cycles + 1):
        state, orbit, out = piston_cycle(par, inputs, *state)
        if prev is not None and c % 25 == 0:
            e = state[0].q / par.clearance
            print(f"cycle {c:4d}: change {np.abs(orbit - prev).max():.2e} C_p, "
                  f"e_t {e[0]:+.3f}, e_b {e[1]:+.3f} C_p, power {np.mean(out['power']):.3f} W")
        prev = orbit


if __name__ == "__main__":
    main()
