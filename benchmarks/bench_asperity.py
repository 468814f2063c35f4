"""The Greenwood–Tripp integrals as the films evaluate them: quadrature against table.

Run: ``python benchmarks/bench_asperity.py [--repeat 15]``.

1. F_{3/2}, F_2, F_{5/2} of 100 000 film parameters spread over -3 ≤ H < 12 (where the
   films evaluate them; above 12 they are 0): the 40-point Gauss–Legendre quadrature
   (``gt_integrals_flat``, the definition) and the cubic Hermite table of ln F_n
   (``gt_fields_flat``, what the films use), ns per film parameter, with the largest
   relative difference of the two.
2. The rough skirt film's coefficient kernel (``_skirt_kernels.rough_film``) on the
   baseline's 36x20 grid at a tilted skirt whose film parameter falls below 12 on part
   of the skirt, as the films call it and with no asperity integral evaluated anywhere
   (``h_zero`` below every node: the kernel's floor), µs per call; the difference is
   what the integrals cost in it.

Medians of ``--repeat`` (CPU time of one process; the machine's load scatters them).
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import numpy as np
from _record import Record


def _median_time(fn, repeat: int, scale: float) -> list[float]:
    fn()
    out = []
    for _ in range(repeat):
        t = time.process_time()
        fn()
        out.append(scale * (time.process_time() - t))
    return out


def main(repeat: int) -> None:
    from crankfilm import adapters
    from crankfilm.config import load_case
    from crankfilm.film import skirt_rough
    from crankfilm.film.journal import Grid
    from crankfilm.film.rough import _asperity_kernels as k
    from crankfilm.film.skirt_geometry import _geometry

    rec = Record("bench_asperity", "Greenwood–Tripp integrals: quadrature and table")
    H = np.random.default_rng(0).uniform(-3.0, 12.0, 100_000)
    exact = k.gt_integrals_flat(H, k.GL_X, k.GL_W, k.H_ZERO, k.SPAN)
    fast = k.gt_fields_flat(H, k.GT_TABLE, k.GL_X, k.GL_W, k.H_ZERO, k.SPAN)
    diff = float(np.max(np.abs(fast / exact - 1.0)))
    per = 1e9 / H.size
    for name, fn in (("quadrature", lambda: k.gt_integrals_flat(H, k.GL_X, k.GL_W, k.H_ZERO,
                                                                 k.SPAN)),
                     ("table", lambda: k.gt_fields_flat(H, k.GT_TABLE, k.GL_X, k.GL_W,
                                                        k.H_ZERO, k.SPAN))):
        med = rec.add(f"F_n of one film parameter: {name}", _median_time(fn, repeat, per),
                      "ns", largest_relative_difference=float(f"{diff:.2g}"))
        print(f"F_n per film parameter, {name:10s} {med:8.1f} ns", flush=True)
    print(f"largest relative difference table/quadrature {diff:.2g}")

    par = adapters.piston_params(load_case(None, []))
    par = dataclasses.replace(par, grid=Grid(36, 20))
    C = par.clearance
    geo = _geometry(par, np.array([0.7 * C, -0.6 * C]), 0.9 * par.skirt_length)
    share = float(np.mean(geo.h / par.surface.sigma < k.H_ZERO))
    width, mu, v = par.radius * par.grid.dtheta, par.viscosity, np.array([0.01, -0.02])
    consts = skirt_rough._constants(par.surface)
    no_contact = (*consts[:-1], -np.inf)  # h_zero, the last constant: no node below it

    def kernel(c):
        def run():
            for _ in range(10):
                skirt_rough._k.rough_film(geo.h, geo.h_tf, geo.h_af, geo.shape_n,
                                          float(par.surface.sigma), *c, float(width),
                                          float(geo.dx), float(mu), float(v[0]), float(v[1]),
                                          3.0)
        return run

    for name, c in (("as the films call it", consts), ("no asperity integrals", no_contact)):
        med = rec.add(f"rough skirt coefficients, 36x20: {name}",
                      _median_time(kernel(c), repeat, 1e6 / 10), "us",
                      share_below_12=round(share, 3))
        print(f"rough skirt coefficient kernel, 36x20, {name:22s} {med:8.1f} µs "
              f"({share:.0%} of the nodes below H = 12)", flush=True)
    rec.save()


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=15)
    main(ap.parse_args().repeat)
