"""The banded Cholesky and solves of the film solvers: the compiled loop against LAPACK.

Run: ``python benchmarks/bench_band.py [--repeat 15]``. On the film matrix of a main-bearing
journal film (the solver's own cavitation set and ring numbering) on grids whose bands
span the films' (the piston's 36x20 has a band of 38, the shaft's 72x24 one of 46), times
the factorisation by :func:`crankfilm.film._band.cholesky_band_loop` and by LAPACK
``dpbtrf`` (:func:`~crankfilm.film._band.lapack_cholesky`), and the compiled solves for
1, 2 and 4 right-hand sides; medians of ``--repeat`` interleaved samples [µs]. The crossover
is where ``LAPACK_BAND`` belongs. Stores ``results/bench_band.json``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from _record import Record

GRIDS = [(36, 12), (36, 20), (72, 24), (72, 33), (96, 49), (96, 65), (72, 97), (72, 129)]


def _matrix(n_theta: int, n_axial: int):
    from crankfilm.film import _kernels, reynolds
    from crankfilm.film.journal import Grid, JournalBearing, JournalState, journal_problem

    bearing = JournalBearing(radius=8e-3, length=19.5e-3, clearance=11e-6)  # the main one
    st = JournalState(x=6e-6, y=-4e-6, dx=1e-2, dy=-2e-2)
    prob, _ = journal_problem(bearing, Grid(n_theta, n_axial), st, 3570 * np.pi / 30, 5e-3,
                              "hmax")
    sol = reynolds.solve(prob)
    fixed = prob.held | sol.cavitated
    pos, count, band = _kernels._number_free(~fixed, _kernels._ring_order(fixed.all(axis=1)))
    return _kernels._assemble(prob.gt, prob.ga, pos, count, band), band


def main(repeat: int) -> None:
    from crankfilm.film import _band

    rec = Record("bench_band", "Banded Cholesky and solves: compiled loop and LAPACK")
    print(f"{'grid':>8s} {'n':>6s} {'band':>5s} {'loop':>8s} {'LAPACK':>8s} "
          f"{'solve 1':>8s} {'solve 2':>8s} {'solve 4':>8s}  [µs, median of {repeat}]")
    rng = np.random.default_rng(0)
    for n_theta, n_axial in GRIDS:
        a, band = _matrix(n_theta, n_axial)
        factor = a.copy()
        _band.cholesky_band_loop(factor, band)
        _band.lapack_cholesky(a.copy(), band)
        rhs = {k: rng.standard_normal((k, a.shape[0])) for k in (1, 2, 4)}
        samples: dict[str, list[float]] = {"loop": [], "lapack": [], 1: [], 2: [], 4: []}
        for _ in range(repeat):
            for name, fn in (("loop", _band.cholesky_band_loop),
                             ("lapack", _band.lapack_cholesky)):
                x = a.copy()
                t = time.perf_counter()
                fn(x, band)
                samples[name].append(1e6 * (time.perf_counter() - t))
            for k, b in rhs.items():
                x = b.copy()
                t = time.perf_counter()
                _band.solve_band(factor, band, x)
                samples[k].append(1e6 * (time.perf_counter() - t))
        grid = f"{n_theta}x{n_axial}"
        med = {k: rec.add(f"{grid} band {band}: {k if isinstance(k, str) else f'solve {k}'}",
                          v, "us", n=int(a.shape[0]), band=int(band))
               for k, v in samples.items()}
        print(f"{grid:>8s} {a.shape[0]:6d} {band:5d} {med['loop']:8.1f} {med['lapack']:8.1f} "
              f"{med[1]:8.1f} {med[2]:8.1f} {med[4]:8.1f}", flush=True)
    rec.save()


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=15)
    main(ap.parse_args().repeat)
