"""Per-call cost of the rough journal film's compiled kernels against their numpy twins.

Run: ``python benchmarks/bench_journal_rough.py [--grid 72x24] [--repeat 15]``. On one
rough journal (σ = 0.3 µm, the representative surfaces, γ = 1; variance ratio 0 and 0.6)
at ε = 0.9 and moving (h/σ ≥ 4.4), times ``face_factors``, ``rough_sources``,
``rough_position_fields`` (:mod:`crankfilm.film.journal_rough`) and ``rough_friction``
(:mod:`crankfilm.film.journal_contact`), each beside its ``*_reference`` twin: median over
``--repeat`` of the best of 50 calls per repeat [µs].
"""

from __future__ import annotations

import argparse
import statistics
import timeit

import numpy as np

from crankfilm.film import journal_contact as jc
from crankfilm.film import journal_rough as jr
from crankfilm.film.bearing import solve_bearing
from crankfilm.film.journal import Grid, JournalBearing, JournalState, _frame, _h
from crankfilm.film.loads import _weights
from crankfilm.film.rough import Roughness, composite_modulus

OMEGA, MU = 2 * np.pi * 50.0, 0.005


def _median_us(f, args: tuple, repeat: int) -> float:
    f(*args)  # compile caches
    return statistics.median(min(timeit.repeat(lambda: f(*args), number=50, repeat=1)) / 50
                             for _ in range(repeat)) * 1e6


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--grid", default="72x24")
    ap.add_argument("--repeat", type=int, default=15)
    a = ap.parse_args()
    grid = Grid(*(int(n) for n in a.grid.split("x")))
    e_prime = composite_modulus(170e9, 0.28, 110e9, 0.26)
    for vr in (0.0, 0.6):
        s = Roughness(0.3e-6, 0.04, 0.001, 1.0, e_prime, 0.1, variance_ratio=vr)
        b = JournalBearing(0.008, 0.0195, 11e-6, s)
        C = b.clearance
        st = JournalState(x=0.72 * C, y=-0.495 * C, alpha=0.0, beta=0.0, dx=0.02 * C * OMEGA,
                          dy=-0.01 * C * OMEGA, dalpha=0.0, dbeta=0.0)
        fr = _frame(b, grid)
        h = _h(b, st, fr.c_n, fr.s_n, fr.z)
        h_tf, h_af = _h(b, st, fr.c_f, fr.s_f, fr.z), _h(b, st, fr.c_n, fr.s_n, fr.zf)
        ff = jr.face_factors(s, h_tf, h_af, h)
        dz = b.length / grid.n_axial
        pos = (ff, fr.unit_tf, fr.unit_af, fr.unit, st.velocities(), fr.unit, OMEGA, MU,
               1.0 / (b.radius * grid.dtheta) ** 2, 1.0 / dz**2, grid.dtheta)
        src = (ff, fr.unit, st.velocities(), OMEGA, MU, grid.dtheta)
        p = solve_bearing(b, grid, st, OMEGA, MU, "finite", "reynolds").solution.p
        fric = (b, grid, p, h, np.ones_like(h), OMEGA, MU, _weights(grid, b)[1])
        print(f"variance ratio {vr}, grid {a.grid}, h/σ ≥ {h.min() / s.sigma:.1f}: "
              "compiled / numpy twin [µs]")
        for name, mod, args in (("face_factors", jr, (s, h_tf, h_af, h)),
                                ("rough_sources", jr, src),
                                ("rough_position_fields", jr, pos),
                                ("rough_friction", jc, fric)):
            fast = _median_us(getattr(mod, name), args, a.repeat)
            ref = _median_us(getattr(mod, name + "_reference"), args, a.repeat)
            print(f"  {name:22s} {fast:8.0f} {ref:8.0f}")


if __name__ == "__main__":
    main()
