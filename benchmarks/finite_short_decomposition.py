"""Finite against short bearing leakage and power at the baseline, split into the film
factor (the two films on the same journal motion) and the orbit factor (one film on the
two orbits), with the cost of the film evaluations.

Run: ``python benchmarks/finite_short_decomposition.py [--set section.field=value ...]``
(two coupled runs, then two film evaluations along the other run's orbit). The tests
assert the film factor of the leakage below 1; this prints every factor.
"""

from __future__ import annotations

import argparse
import time

import pandas as pd

from crankfilm.config import load_case
from crankfilm.runs import simulate
from crankfilm.studies.decomposition import decompose, explain, from_simulation


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--set", dest="sets", action="append", default=[],
                    help="a case override, section.field=value")
    case = load_case(None, ap.parse_args().sets)
    runs = {}
    for model in ("finite", "short"):
        t0 = time.perf_counter()
        runs[model] = from_simulation(case, simulate(case, model))
        print(f"{model} run: {time.perf_counter() - t0:.1f} s")
    dec = decompose(runs["finite"], runs["short"])
    steps = runs["finite"].positions.shape[0]
    print(f"two film evaluations ({steps} steps x 2 bearings each): {dec.seconds:.2f} s")
    cols = ["bearing", "quantity", "L_over_D", "film_on_finite_orbit", "film_on_short_orbit",
            "orbit_of_short_film", "orbit_of_finite_film", "net"]
    with pd.option_context("display.width", 200, "display.float_format", "{:.4g}".format):
        print(pd.DataFrame(dec.rows())[cols].to_string(index=False))
    for q, claim in (("leakage", "lower"), ("power", "higher")):
        print(f"\n{q}: {explain(dec, q, claim, argument=q == 'leakage')}")


if __name__ == "__main__":
    main()
