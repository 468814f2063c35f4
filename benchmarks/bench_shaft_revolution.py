"""Cost of one finite crankshaft revolution on the baseline, per step.

Run: ``python benchmarks/bench_shaft_revolution.py [--repeat 5] [--cavitation reynolds]
[--smooth] [--steps 360] [--grid 72x24]``. Marches the baseline shaft (its own surfaces:
rough by default) under the pin force without piston friction from its quasi-static start
for one revolution (compile caches, settle), then times revolutions from where that one
ended, with and without the tangent (median wall and CPU time: the CPU time of this
process is the steadier on a shared machine), and counts per step what the
arithmetic is made of (cProfile call counts of one revolution with tangent): the film
factorisations (active-set iterations, derivative factorisations) and the film-problem
builds.
"""

from __future__ import annotations

import argparse
import contextlib
import cProfile
import dataclasses
import pstats
import statistics
import time

import numpy as np

from crankfilm import adapters
from crankfilm.config import load_case
from crankfilm.dynamics import crankshaft as cs
from crankfilm.dynamics import shaft_orbit as so
from crankfilm.film.journal import Grid

#: Functions whose calls per step the benchmark reports (module path suffix, name).
COUNTED = (("film/journal.py", "journal_problem"), ("film/_kernels.py", "active_set"),
           ("film/_kernels.py", "active_set_wide"), ("film/_band.py", "lapack_cholesky"),
           ("film/_deriv_kernels.py", "derivative_fields"),
           ("film/_deriv_kernels.py", "derivative_from_factor"),
           ("film/journal.py", "journal_position_fields"),
           ("film/journal_rough.py", "face_factors"), ("film/bearing.py", "solve_bearing"))


def setup(steps: int, grid: Grid | None, cavitation: str | None, smooth: bool):
    """Shaft parameters, pin forces and the state after one revolution from rest."""
    case = load_case(None, [f"numerics.steps_per_cycle={steps}"])
    par = adapters.shaft_params(case, model="finite", grid=grid, cavitation=cavitation)
    if smooth:
        par = dataclasses.replace(par, bearings=tuple(
            dataclasses.replace(b, bearing=dataclasses.replace(b.bearing, surface=None))
            for b in par.bearings))
    pins = adapters.pin_force(case)(2 * np.pi * np.arange(1, steps + 1) / steps)
    qs = so.quasi_static_start(par, pins[-1])
    start = dataclasses.replace(qs, q_prev=qs.q, v_prev=qs.v)
    carry = cs.shaft_cycle(par, pins, (start, None))[0]
    return par, pins, carry


@contextlib.contextmanager
def _counting_factorisations():
    """Count the film factorisations: each iteration of the plain active set makes one,
    the bordered active set says how many it made, and each ``derivative_fields`` makes
    its own."""
    from crankfilm.film import _deriv_kernels, _kernels

    try:
        from crankfilm.film import _border_kernels
    except ImportError:  # a tree from before the bordered active set
        _border_kernels = None
    count = [0]
    solve_set, fields = _kernels.solve_set, _deriv_kernels.derivative_fields
    border = getattr(_border_kernels, "active_set_border", None)

    def counted_set(*args):
        out = solve_set(*args)
        count[0] += int(out[1])
        return out

    def counted_border(*args):
        out = border(*args)
        count[0] += int(out[-1])
        return out

    def counted_fields(*args):
        count[0] += 1
        return fields(*args)

    _kernels.solve_set, _deriv_kernels.derivative_fields = counted_set, counted_fields
    if border is not None:
        _border_kernels.active_set_border = counted_border
    try:
        yield count
    finally:
        _kernels.solve_set, _deriv_kernels.derivative_fields = solve_set, fields
        if border is not None:
            _border_kernels.active_set_border = border


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--steps", type=int, default=360)
    ap.add_argument("--grid", default=None)
    ap.add_argument("--cavitation", default=None)
    ap.add_argument("--smooth", action="store_true")
    a = ap.parse_args()
    grid = Grid.parse(a.grid) if a.grid else None
    par, pins, carry = setup(a.steps, grid, a.cavitation, a.smooth)
    g = par.films.grid
    print(f"shaft revolution: {g.n_theta}x{g.n_axial}, {a.steps} steps, "
          f"{par.films.cavitation}, {'smooth' if a.smooth else 'case surfaces'}")
    for tangent in (False, True):
        walls, cpus = [], []
        for _ in range(a.repeat):
            t, c = time.perf_counter(), time.process_time()
            cs.shaft_cycle(par, pins, carry, tangent)
            walls.append(time.perf_counter() - t)
            cpus.append(time.process_time() - c)
        print(f"  tangent {tangent!s:5s}: wall median {statistics.median(walls):.3f} s, CPU "
              f"median {statistics.median(cpus):.3f} s (min {min(cpus):.3f}) over {a.repeat}")
    prof = cProfile.Profile()
    with _counting_factorisations() as count:
        out = prof.runcall(cs.shaft_cycle, par, pins, carry, True)
    it = out[2].iterations
    print(f"  Newton iterations per step: mean {np.mean(it):.2f}")
    print(f"  factorisations           {count[0] / a.steps:6.2f} per step (active-set "
          "iterations and derivative factorisations)")
    st = pstats.Stats(prof).stats
    for (path, _, name), (_cc, nc, *_rest) in sorted(st.items()):
        for suffix, want in COUNTED:
            if name == want and path.endswith(suffix):
                print(f"  {want:24s} {nc / a.steps:6.2f} per step")


if __name__ == "__main__":
    main()
