"""Cost of rough journal bearings on the baseline shaft: smooth, rough without contact,
rough with contact (medians of wall times).

Run: ``python benchmarks/bench_rough_shaft.py [--repeat 3] [--grid 36x12] [--steps 90]
[--cavitation reynolds]``. Finds the shaft's attracting orbit (``run_crankshaft``, no
coarse-level start) under the baseline pin force, three ways:

* ``smooth``: ``surface=None`` (today's path, every rough term skipped);
* ``rough, no contact``: the representative surfaces (σ = 0.3 µm: h/σ ≥ 16 on the
  baseline, the asperities never touch) — flow and friction factors evaluated;
* ``rough, contact``: σ = 2 µm, where the main journal touches on part of the
  revolution (at 1.5 mPa s, where the contact carries more, the smooth shaft collapses:
  there is no smooth run to compare with).

Target (issue 18): contact on ≤ 1.5x the smooth run; contact off (smooth) unchanged.
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics
import time

import numpy as np

from crankfilm import adapters
from crankfilm.config import load_case
from crankfilm.dynamics import shaft_orbit as so
from crankfilm.film.journal import Grid
from crankfilm.film.rough import Roughness, composite_modulus

E_PRIME = composite_modulus(170e9, 0.28, 110e9, 0.26)


def shaft(grid: Grid, steps: int, cavitation: str, sigma: float, viscosity=None):
    """The baseline shaft with every bearing on surfaces of roughness ``sigma`` [m]."""
    case = load_case(None, [f"numerics.steps_per_cycle={steps}"])
    par = adapters.shaft_params(case, model="finite", grid=grid, cavitation=cavitation)
    if viscosity is not None:
        par = dataclasses.replace(par, films=dataclasses.replace(par.films, viscosity=viscosity))
    s = Roughness(sigma, 0.04, 0.001, 1.0, E_PRIME, 0.1) if sigma else None
    par = dataclasses.replace(par, bearings=tuple(
        dataclasses.replace(b, bearing=dataclasses.replace(b.bearing, surface=s))
        for b in par.bearings))
    return par, adapters.pin_force(case)(2 * np.pi * np.arange(1, steps + 1) / steps)


def timed(par, pins, steps: int, repeat: int):
    """Median wall time [s] of the orbit, and the run."""
    so.run_crankshaft(par, pins, steps=steps, coarsen=False)  # compile caches
    walls = []
    for _ in range(repeat):
        t = time.perf_counter()
        run = so.run_crankshaft(par, pins, steps=steps, coarsen=False)
        walls.append(time.perf_counter() - t)
    return statistics.median(walls), run


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--grid", default="36x12")
    ap.add_argument("--steps", type=int, default=90)
    ap.add_argument("--cavitation", default="reynolds")
    a = ap.parse_args()
    grid = Grid.parse(a.grid)
    cases = (("smooth", 0.0, None), ("rough, no contact", 0.3e-6, None),
             ("rough, contact", 2e-6, None), ("rough, contact, 1.5 mPa s", 1.5e-6, 1.5e-3))
    for name, sigma, mu in cases:
        par, pins = shaft(grid, a.steps, a.cavitation, sigma, mu)
        wall, run = timed(par, pins, a.steps, a.repeat)
        print(f"{name:28s} {wall:7.2f} s  revolutions {run.cycles:2d}  |λ|max "
              f"{run.max_multiplier:.4f}  h/σ min {run.min_film_parameter}  "
              f"contact share {run.contact_fraction}  boundary power {run.contact_power} W")


if __name__ == "__main__":
    main()
