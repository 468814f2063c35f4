"""The figures behind the mass-conserving (JFO) dynamics, printed.

Run: ``python benchmarks/jfo_dynamics_checks.py [--skip-piston]`` (about 3 min; the
piston part at the default numerics takes most of it). Prints:

1. *Content memory* on the test orbit of ``tests/verification/test_shaft_jfo.py`` (the
   baseline's shaft, 36x12, 90 steps, a constant pin load of (-300, 100) N and 30 % of
   its rotating unbalance, fed at h_max): a flooded start on the orbit, max |θ - θ_orbit|
   after one and two revolutions; the main bearing's feed and side flows there under
   JFO and under Reynolds.
2. *The h_max feed line under JFO*: the baseline shaft (36x12, 180 steps, the pin forces
   of the piston's Reynolds orbit on 18x10) marched from its quasi-static start with both
   bearings fed at h_max: per revolution the change over one and over two revolutions and
   the main bearing's leakage; then the orbit search with the baseline's grooves.
3. *The piston under JFO* (default numerics): how the orbit search ends, against Reynolds.
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import numpy as np

from crankfilm import adapters
from crankfilm.config import load_case
from crankfilm.dynamics import crankshaft as cs
from crankfilm.dynamics import shaft_orbit as so
from crankfilm.dynamics.film_content import FilmCarry
from crankfilm.film.feed import Feed
from crankfilm.units import M3S_TO_CM3H


def _with_feeds(sp, feed):
    return dataclasses.replace(sp, bearings=tuple(dataclasses.replace(b, feed=feed)
                                                  for b in sp.bearings))


def content_memory() -> None:
    case = load_case(None, ["numerics.steps_per_cycle=90", "numerics.bearing_grid=36x12"])
    sp = _with_feeds(adapters.shaft_params(case, cavitation="jfo"), Feed("hmax"))
    sp = dataclasses.replace(sp, unbalances=tuple(
        dataclasses.replace(u, mass_radius=0.3 * u.mass_radius) for u in sp.unbalances))
    pins = np.tile([[-300.0, 100.0]], (90, 1))
    run = so.run_crankshaft(sp, pins, steps=90, tol=1e-5, coarsen=False, max_cycles=16)
    dt = 2.0 * np.pi / (sp.omega * 90)
    start = so.from_vector(sp.body, run.result.orbit.state, dt)
    (_, warm), *_ = cs.shaft_cycle(sp, pins, (start, None))
    (_, orbit), *_ = cs.shaft_cycle(sp, pins, (start, warm))
    carry = tuple(FilmCarry(w.solution, np.ones_like(w.theta)) for w in orbit)
    first = max(float(np.abs(f.theta - w.theta).max()) for f, w in zip(carry, orbit,
                                                                        strict=True))
    state, changes = start, []
    for _ in range(2):
        (state, carry), *_ = cs.shaft_cycle(sp, pins, (dataclasses.replace(state, t=0.0),
                                                       carry))
        changes.append(max(float(np.abs(a.theta - b.theta).max())
                           for a, b in zip(carry, orbit, strict=True)))
    print(f"1. content memory: flooded start off by {first:.3f}; after one revolution "
          f"{changes[0]:.2g}, after two {changes[1]:.2g}")
    for name, r in (("jfo", run), ("reynolds", so.run_crankshaft(
            dataclasses.replace(sp, films=dataclasses.replace(sp.films, cavitation="reynolds")),
            pins, steps=90, tol=1e-5, coarsen=False, max_cycles=16))):
        c = r.cycle
        print(f"   on the same orbit under {name}: main bearing feed "
              f"{c.mean_supply[0] * M3S_TO_CM3H:.3f}, leakage "
              f"{c.mean_leakage[0] * M3S_TO_CM3H:.3f} cm³/h")


def hmax_line() -> None:
    case = load_case(None, ["numerics.steps_per_cycle=180", "numerics.bearing_grid=36x12",
                            "numerics.piston_grid=18x10", "numerics.cavitation=jfo",
                            "numerics.piston_cavitation=reynolds"])
    from crankfilm.runs import run_piston

    piston = run_piston(case)
    pins = np.stack([piston.outputs["S_x"], piston.outputs["S_y"]], axis=-1)
    sp = _with_feeds(adapters.shaft_params(case), Feed("hmax"))
    cycle, _ = so.shaft_cycle_map(sp, pins, lambda c, t: cs.shaft_cycle(sp, pins, c, t))
    qs = so.quasi_static_start(sp, pins[-1])
    xs = [so.to_vector(sp.body, dataclasses.replace(qs, q_prev=qs.q, v_prev=qs.v))]
    print("2. h_max line under jfo, plain march (revolution: change over 1 and 2 "
          "revolutions, main leakage cm³/h):")
    for k in range(1, 19):
        ev = cycle(xs[-1], False)
        xs.append(ev.end)
        two = float(np.abs(xs[-1] - xs[-3]).max()) if len(xs) > 2 else float("nan")
        print(f"   {k:2d}: {float(np.abs(xs[-1] - xs[-2]).max()):.4f} {two:.5f} "
              f"{ev.extra.mean_leakage[0] * M3S_TO_CM3H:.1f}")
    grooves = adapters.shaft_params(case)
    t = time.perf_counter()
    run = so.run_crankshaft(grooves, pins, steps=180, tol=1e-4)
    print(f"   with the baseline's grooves: converged {run.converged} in {run.revolutions} "
          f"revolutions ({time.perf_counter() - t:.1f} s), |λ| {run.max_multiplier:.4f}")


def piston_under_jfo() -> None:
    from crankfilm.runs import run_piston

    for cav in ("reynolds", "jfo"):
        t = time.perf_counter()
        run = run_piston(load_case(None, [f"numerics.cavitation={cav}"]))
        wall = time.perf_counter() - t
        of = "orbit" if run.converged else "last revolution"
        print(f"3. piston under {cav}: converged {run.converged} ({wall:.1f} s), power "
              f"{run.power:.3f} W, leakage {run.leakage * M3S_TO_CM3H:.3f} cm³/h (of the "
              f"{of}); {run.message}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--skip-piston", action="store_true")
    args = ap.parse_args()
    content_memory()
    hmax_line()
    if not args.skip_piston:
        piston_under_jfo()


if __name__ == "__main__":
    main()
