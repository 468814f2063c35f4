"""Per-call time of the skirt film at a mid-stroke state of a real ``crankfilm piston`` run.

Run: ``python benchmarks/bench_skirt_film.py [--states FILE] [--repeat 200]``. The first run
records, from the baseline's periodic run, the call of :func:`crankfilm.film.skirt.skirt_film`
with the fastest piston (mid-stroke) on each grid (the coarse level and the case's grid) and
pickles it to ``FILE``; later runs (e.g. on another commit) time the same calls, so that
before/after numbers share their states. Prints the CPU time per call (median of ``--repeat``
batches of ten) of :func:`skirt_film`, of :func:`with_stiffness` on its film and of the
film's Reynolds solve alone (the floor the rest of the call adds to).
"""

from __future__ import annotations

import argparse
import os
import pickle
import statistics
import time


def record(path: str) -> None:
    """Run the baseline piston and keep the fastest-piston skirt_film call per grid."""
    from crankfilm.config import load_case
    from crankfilm.dynamics import piston_newton
    from crankfilm.runs import run_piston

    best: dict = {}
    inner = piston_newton.skirt_film

    def spy(par, q, v, v_p, l_p, p_top, warm=None, where="piston", **kw):
        key = (par.grid.n_theta, par.grid.n_axial)
        if key not in best or abs(v_p) > abs(best[key][3]):
            best[key] = (par, q.copy(), v.copy(), v_p, l_p, p_top, warm, where, kw)
        return inner(par, q, v, v_p, l_p, p_top, warm, where, **kw)

    piston_newton.skirt_film = spy
    try:
        run_piston(load_case(None, []))
    finally:
        piston_newton.skirt_film = inner
    with open(path, "wb") as f:
        pickle.dump(best, f)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--states", default="skirt_film_states.pkl")
    ap.add_argument("--repeat", type=int, default=30)
    args = ap.parse_args()
    if not os.path.exists(args.states):
        record(args.states)
    from crankfilm.film import reynolds
    from crankfilm.film.skirt import skirt_film
    from crankfilm.film.skirt_stiffness import with_stiffness

    with open(args.states, "rb") as f:
        best = pickle.load(f)
    for key, (par, q, v, v_p, l_p, p_top, warm, where, kw) in sorted(best.items()):
        film = skirt_film(par, q, v, v_p, l_p, p_top, warm, where, **kw)
        with_stiffness(par, film, v_p)
        times, stiff, solve = [], [], []
        for _ in range(args.repeat):  # CPU time of batches of 10: the machine is shared
            t = time.process_time()
            for _ in range(10):
                film = skirt_film(par, q, v, v_p, l_p, p_top, warm, where, **kw)
            times.append((time.process_time() - t) / 10)
            t = time.process_time()
            for _ in range(10):
                with_stiffness(par, film, v_p)
            stiff.append((time.process_time() - t) / 10)
            if par.cavitation != "jfo":  # the film's Reynolds solve alone, the floor
                t = time.process_time()
                for _ in range(10):
                    reynolds.solve(film.problem, par.cavitation, warm=warm, where=where)
                solve.append((time.process_time() - t) / 10)
        print(f"grid {key[0]}x{key[1]} ({par.cavitation}, V_p = {v_p:.2f} m/s): skirt_film "
              f"{statistics.median(times) * 1e6:.0f} us, with_stiffness "
              f"{statistics.median(stiff) * 1e6:.0f} us, its Reynolds solve alone "
              f"{statistics.median(solve or [float('nan')]) * 1e6:.0f} us (CPU time, median "
              f"of {args.repeat} batches of 10); force {film.force:.9e} N")


if __name__ == "__main__":
    main()
