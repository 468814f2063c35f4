"""How fast the film content of a shaft fed through turning journal holes settles (JFO).

Marches the baseline crankshaft under a constant crank-pin load, each bearing fed only by
one round hole in the journal (3 mm, mid-length, crankcase pressure), and prints per
revolution the largest change of the mechanical state (relative) and of the film
fraction θ. Their ratio from one revolution to the next is the contraction of the slow
part of the cycle map that Newton shooting (which carries θ rather than solving for it)
has to wait for.

Usage: ``python benchmarks/journal_hole_content.py [REVOLUTIONS] [SUPPLY_PA]``
"""

from __future__ import annotations

import dataclasses
import sys

import numpy as np

from crankfilm import adapters, config
from crankfilm.dynamics import crankshaft as cs
from crankfilm.dynamics import shaft_orbit as so
from crankfilm.film.feed import FeedSet, JournalHole

STEPS = 90


def main(revolutions: int = 14, supply: float = 0.0) -> None:
    case = config.load_case(None, [f"numerics.steps_per_cycle={STEPS}",
                                   "numerics.bearing_grid=36x12"])
    sp = adapters.shaft_params(case, cavitation="jfo")
    unb = tuple(dataclasses.replace(u, mass_radius=0.0) for u in sp.unbalances)
    holes = FeedSet((JournalHole(0.0, 0.0, 3e-3, 3e-3, supply),))
    sp = dataclasses.replace(sp, unbalances=unb, bearings=tuple(
        dataclasses.replace(b, feed=holes) for b in sp.bearings))
    pins = np.tile([[-300.0, 100.0]], (STEPS, 1))
    body = sp.body
    carry = (so.quasi_static_start(sp, pins[-1]), None)
    last = None
    print("revolution  state change  theta change")
    for rev in range(revolutions):
        (st, warm), *_ = cs.shaft_cycle(sp, pins, carry)
        x = so.to_vector(body, dataclasses.replace(st, t=0.0))
        th = np.concatenate([w.theta.ravel() for w in warm])
        if last is not None:
            print(f"{rev:10d}  {np.abs(x - last[0]).max() / np.abs(x).max():12.3g}  "
                  f"{np.abs(th - last[1]).max():12.3g}")
        last = (x, th)
        carry = (dataclasses.replace(st, t=0.0), warm)


if __name__ == "__main__":
    args = sys.argv[1:]
    main(int(args[0]) if args else 14, float(args[1]) if len(args) > 1 else 0.0)
