"""Time one steady journal-bearing solve per model and method; print medians.

Run: ``python benchmarks/bench_bearing.py [--grid 72x24] [--repeat 200]``

* cold: a fresh solve with no previous solution;
* warm: the journal moved by 1e-3 C (one time step of a dynamic run) and solved from the
  previous solution (its cavitation set for ``direct``, its pressure for ``sor``);
* the SOR reference (``method="sor"``) runs to the loosest tolerance at which its film
  force and damping matrix agree with the direct solver's to 1e-4 (equal accuracy), and
  the speed-up is quoted against it. Both produce the same outputs: the pressure and the
  four unit-velocity fields that give the damping matrix.

The film problem is built inside the timed region: it is part of every step's cost.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
from _record import Record

from crankfilm.film.bearing import solve_bearing
from crankfilm.film.journal import Grid, JournalBearing, JournalState


def samples_ms(fn, repeat: int) -> list[float]:
    """Wall time of each of ``repeat`` calls [ms], after one that fills the caches."""
    fn()  # compile / warm caches
    ts = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        ts.append(1e3 * (time.perf_counter() - t))
    return ts


def median_ms(fn, repeat: int) -> float:
    return statistics.median(samples_ms(fn, repeat))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--grid", default="72x24")
    ap.add_argument("--repeat", type=int, default=200)
    args = ap.parse_args()
    grid = Grid.parse(args.grid)
    b = JournalBearing(8e-3, 19.5e-3, 11e-6)
    omega, mu = 3570 * 2 * np.pi / 60, 5e-3
    st = JournalState(x=0.6 * b.clearance * np.cos(-0.8), y=0.6 * b.clearance * np.sin(-0.8),
                      dx=0.01, dy=-0.02)
    st2 = JournalState(x=st.x + 1e-3 * b.clearance, y=st.y, dx=st.dx, dy=st.dy)
    rows = []
    rec = Record("bench_bearing", f"One steady bearing solve, grid {args.grid}")
    for model in ("finite", "short"):
        for cav in ("reynolds", "gumbel"):
            ref = solve_bearing(b, grid, st, omega, mu, model, cav)
            meth = "direct" if model == "finite" else "closed form"
            cold = rec.add(f"{model}, {meth}, {cav}, cold", samples_ms(
                lambda m=model, c=cav: solve_bearing(b, grid, st, omega, mu, m, c), args.repeat),
                "ms")
            warm = rec.add(f"{model}, {meth}, {cav}, warm", samples_ms(
                lambda m=model, c=cav, r=ref: solve_bearing(
                    b, grid, st2, omega, mu, m, c, warm=r.solution), args.repeat), "ms")
            rows.append((model, "direct" if model == "finite" else "closed form", cav, cold, warm,
                         ref.solution.iterations))
    # SOR reference: the loosest tolerance at which its force and damping matrix agree
    # with the direct solver's to 1e-4 (equal accuracy for the dynamics, which needs both).
    direct = solve_bearing(b, grid, st, omega, mu, "finite", "reynolds")

    def close(s):
        f_ok = np.abs(s.loads.force - direct.loads.force).max() <= 1e-4 * np.abs(
            direct.loads.force).max()
        j_ok = np.abs(s.loads.jacobian - direct.loads.jacobian).max() <= 1e-4 * np.abs(
            direct.loads.jacobian).max()
        return f_ok and j_ok

    tol = 1e-5
    while True:
        s = solve_bearing(b, grid, st, omega, mu, "finite", "reynolds", method="sor",
                          sor_tol=tol)
        if close(s) or tol < 1e-13:
            break
        tol *= 0.3
    n = max(5, args.repeat // 20)
    sor_c = rec.add(f"finite, sor (tol {tol:.0e}), reynolds, cold", samples_ms(
        lambda: solve_bearing(b, grid, st, omega, mu, "finite", "reynolds", method="sor",
                              sor_tol=tol), n), "ms")
    sor_w = rec.add(f"finite, sor (tol {tol:.0e}), reynolds, warm", samples_ms(
        lambda: solve_bearing(b, grid, st2, omega, mu, "finite", "reynolds", method="sor",
                              sor_tol=tol, warm=s.solution), n), "ms")
    rows.append(("finite", f"sor (tol {tol:.0e})", "reynolds", sor_c, sor_w, s.solution.iterations))
    print(f"grid {grid.n_theta}x{grid.n_axial}, median of {args.repeat} runs [ms]")
    print(f"{'model':8s} {'method':18s} {'cavitation':10s} {'cold':>8s} {'warm':>8s} {'iter':>6s}")
    for r in rows:
        print(f"{r[0]:8s} {r[1]:18s} {r[2]:10s} {r[3]:8.3f} {r[4]:8.3f} {r[5]:6d}")
    d_cold = rows[0][3]
    d_warm = rows[0][4]
    print(f"speed-up of direct over SOR at equal accuracy (force and damping to 1e-4): "
          f"cold {sor_c / d_cold:.0f}x, warm {sor_w / d_warm:.0f}x")
    rec.save()


if __name__ == "__main__":
    main()
