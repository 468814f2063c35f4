"""Time ``crankfilm orbit`` (its library call) for a representative load table; print medians.

Run: ``python benchmarks/bench_orbit.py [--grid 72x24] [--steps 360] [--repeat 3]``

The load table is the baseline compressor's radial load on its crankshaft over one
revolution: the crank-pin force S(φ) of the mechanism (no piston friction) plus the
centrifugal forces of the crank and the balancer, carried here by the main bearing alone
(8 mm radius, 19.5 mm long, 11 µm clearance, 5 mPa s, 3570 rpm). Each run marches from
the concentric position to the periodic orbit (tolerance 1e-3 of the clearance), exactly as
the command does; table reading and printing are left out (milliseconds).
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from crankfilm import adapters
from crankfilm.config import load_case
from crankfilm.dynamics.orbit import LoadTable, solve_orbit
from crankfilm.film.journal import Grid, JournalBearing


def representative_table() -> LoadTable:
    """Pin force + eccentric-mass forces of the baseline case, one row per degree [N]."""
    case = load_case()
    deg = np.arange(360.0)
    phi = np.radians(deg)
    par = adapters.shaft_params(case)
    load = adapters.pin_force(case)(phi) + np.array([par.unbalance_load(p)[:2] for p in phi])
    return LoadTable(deg, load)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--grid", default="72x24")
    ap.add_argument("--steps", type=int, default=360)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    grid = Grid.parse(args.grid)
    table = representative_table()
    bearing = JournalBearing(8e-3, 19.5e-3, 11e-6)
    omega, mu = 3570 * np.pi / 30, 5e-3
    peak = np.hypot(*table.force.T).max()
    print(f"load: baseline pin + unbalance forces, peak {peak:.0f} N; grid {args.grid}, "
          f"{args.steps} steps/rev, median of {args.repeat} runs")
    print(f"{'model':8s} {'time [s]':>9s} {'cycles':>7s} {'iter/step':>10s} {'ms/step':>8s} "
          f"{'h_min [um]':>11s} {'power [W]':>10s}")
    for model in ("finite", "short"):
        solve_orbit(bearing, omega, mu, table, model, grid=grid, steps=36)  # compile, warm up
        times, res = [], None
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            res = solve_orbit(bearing, omega, mu, table, model, grid=grid, steps=args.steps)
            times.append(time.perf_counter() - t0)
        med = statistics.median(times)
        cyc = res.periodic.cycles
        s = res.summary()
        print(f"{model:8s} {med:9.3f} {cyc:7d} {res.iterations.mean():10.2f} "
              f"{1e3 * med / (cyc * args.steps):8.3f} {s['min_film_um']:11.3f} "
              f"{s['power_W']:10.3f}")


if __name__ == "__main__":
    main()
