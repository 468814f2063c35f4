"""Cost of the short-bearing film on the baseline shaft: one film solve, one position
Jacobian, one revolution (medians of wall times).

Run: ``python benchmarks/bench_short_film.py [--repeat 5] [--profile]``. The baseline
case's shaft with short bearings under the case's prescribed pin force
(:func:`crankfilm.adapters.pin_force`), from its quasi-static start:

* ``solve_short``: the short film alone (pressure, unit fields, resultants), per call, at
  the main and sub bearing's states of the second revolution's steps (tilted journals);
* ``solve_bearing``: the same with the loads (friction, leakage and, on the case's rough
  surfaces, the asperity contact and the rough-film friction);
* ``position_jacobian``: per call, at the same states;
* ``revolution``: one revolution with its monodromy matrix (``tangent=True``), as the
  shaft's orbit search integrates it. ``--profile`` prints where its time goes.

Times are CPU times of this process (``time.process_time``): the machine is shared, and
wall times move with the others' load.
"""

from __future__ import annotations

import argparse
import cProfile
import dataclasses
import pstats
import time

import numpy as np
from _record import Record

from crankfilm import adapters
from crankfilm.config import load_case
from crankfilm.dynamics import crankshaft as cs
from crankfilm.dynamics import shaft_orbit as so
from crankfilm.dynamics.shaft_tangent import local_state
from crankfilm.film.bearing import position_jacobian, solve_bearing
from crankfilm.film.short_bearing import solve_short


def _samples_us(fn, calls, repeat: int) -> list[float]:
    """The mean time per call [µs] of each of ``repeat`` passes."""
    for c in calls:
        fn(*c)  # compile / warm caches
    ts = []
    for _ in range(repeat):
        t = time.process_time()
        for c in calls:
            fn(*c)
        ts.append(1e6 * (time.process_time() - t) / len(calls))
    return ts


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--profile", action="store_true")
    a = ap.parse_args()
    rec = Record("bench_short_film", "The short-bearing film on the baseline shaft (CPU time)")
    case = load_case(None, [])
    n = case.numerics.steps_per_cycle
    par = adapters.shaft_params(case, model="short")
    pins = adapters.pin_force(case)(2.0 * np.pi * np.arange(1, n + 1) / n)
    dt = 2.0 * np.pi / (par.omega * n)
    qs = so.quasi_static_start(par, pins[-1])
    carry = (dataclasses.replace(qs, q_prev=qs.q, v_prev=qs.v), None)
    carry = cs.shaft_cycle(par, pins, carry)[0]  # one revolution towards the orbit
    body, opt = par.body, par.body.options
    g = opt.grid
    print(f"short film, baseline shaft: grid {g.n_theta}x{g.n_axial}, {n} steps/revolution, "
          f"surfaces {'rough' if par.bearings[0].bearing.surface else 'smooth'}")
    # The states the films see over a revolution (both bearings), and their films.
    state, warm = carry
    solves, jacs = [], []
    for i in range(n):
        q_ext = par.pin_load(pins[i]) + par.unbalance_load(par.omega * (state.t + dt))
        state, res, warm = cs._step(body, state, dt, q_ext, warm)
        for sup, film in zip(body.supports, res.films, strict=True):
            st = local_state(sup, state.q, state.v)
            solves.append((sup.bearing, g, st, body.omega, opt.viscosity, "short",
                           opt.cavitation))
            jacs.append((sup.bearing, g, st, body.omega, opt.viscosity, film, "short",
                         opt.cavitation))
    t_short = rec.add("solve_short, per call", _samples_us(
        solve_short, [c[:5] for c in solves], a.repeat), "µs")
    t_solve = rec.add("solve_bearing(model='short'), per call",
                      _samples_us(solve_bearing, solves, a.repeat), "µs")
    t_jac = rec.add("position_jacobian(model='short'), per call",
                    _samples_us(position_jacobian, jacs, a.repeat), "µs")
    print(f"  solve_short:                      {t_short:8.1f} µs per call "
          f"({len(solves)} states)")
    print(f"  solve_bearing(model='short'):     {t_solve:8.1f} µs per call")
    print(f"  position_jacobian(model='short'): {t_jac:8.1f} µs per call")
    walls = []
    for _ in range(a.repeat):
        t = time.process_time()
        cs.shaft_cycle(par, pins, carry, tangent=True)
        walls.append(time.process_time() - t)
    t_rev = rec.add("one revolution with its tangent", walls, "s")
    print(f"  one revolution with its tangent:  {t_rev:8.3f} s "
          f"(median of {a.repeat})")
    rec.save()
    if a.profile:
        prof = cProfile.Profile()
        prof.runcall(cs.shaft_cycle, par, pins, carry, True)
        pstats.Stats(prof).sort_stats("tottime").print_stats(20)


if __name__ == "__main__":
    main()
