"""What ``crankfilm run`` spends on its outputs after the simulation: the dataset, the netCDF
file and the three figures.

Run: ``python benchmarks/bench_run_outputs.py [--repeat 3] [--set numerics.steps_per_cycle=720]``.
Each repeat is a fresh process that runs one coupled simulation of the baseline (finite
bearings) and then times, as ``crankfilm run`` does them:

- ``run_dataset`` (cold: the first dataset of the process, xarray's import and its
  duck-array probes included; read as the wall of ``simulate`` minus the run's own
  ``wall_time_s``, which ends before the dataset is built), then warm;
- ``save_dataset`` of ``result.nc`` and each figure built and saved at dpi 120, cold (the
  first of the process: netCDF4's and matplotlib's imports and font set-up included),
  then warm.

Printed and stored: the median over the repeats of each cold time, and the median of the
warm times (``--repeat`` of them in each process, all pooled). Nothing is kept on disk
but the record (files go to a temporary directory).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys

from _record import Record

PARTS = ("run_dataset", "save_dataset", "piston_orbits.png", "bearing_orbits.png",
         "loads.png")

CHILD = r"""
import json, sys, tempfile, time
from pathlib import Path

from crankfilm.config import load_case
from crankfilm.results.datasets import run_dataset
from crankfilm.runs import simulate

repeat, sets = int(sys.argv[1]), sys.argv[2:]
case = load_case(None, sets)
t = time.perf_counter()
sim = simulate(case, "finite")
cold = {"run_dataset": time.perf_counter() - t - sim.summary["wall_time_s"]}
warm = {k: [] for k in ("run_dataset", "save_dataset", "piston_orbits.png",
                        "bearing_orbits.png", "loads.png")}


def outputs(out, times):
    from crankfilm.results.files import write_atomic
    from crankfilm.results.netcdf import save_dataset
    from crankfilm.results.plots import bearing_orbits, piston_orbits, run_loads, save_figure

    ds = sim.dataset
    t = time.perf_counter()
    save_dataset(ds, out / "result.nc")
    times["save_dataset"] = time.perf_counter() - t
    for name, make in (
        ("piston_orbits.png", lambda: piston_orbits(ds, title="piston orbits, bench")),
        ("bearing_orbits.png", lambda: bearing_orbits({"finite": ds},
                                                      title="crankshaft orbits, bench")),
        ("loads.png", lambda: run_loads(ds, title="bench")),
    ):
        t = time.perf_counter()
        fig = make()
        write_atomic(out / name, lambda p: save_figure(fig, p, dpi=120))
        times[name] = time.perf_counter() - t


with tempfile.TemporaryDirectory() as tmp:
    outputs(Path(tmp), cold)
    for _ in range(repeat):
        t = time.perf_counter()
        run_dataset(case, "finite", sim.piston, sim.shaft, sim.summary)
        warm["run_dataset"].append(time.perf_counter() - t)
        times = {}
        outputs(Path(tmp), times)
        for k, v in times.items():
            warm[k].append(v)
print(json.dumps({"cold": cold, "warm": warm, "steps": case.numerics.steps_per_cycle,
                  "run_s": sim.summary["wall_time_s"]}))
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--set", dest="sets", action="append", default=[],
                    help="a case override, e.g. numerics.steps_per_cycle=720")
    args = ap.parse_args()
    rec = Record("bench_run_outputs", "crankfilm run's outputs after the simulation: "
                 "result.nc and the three figures")
    runs = []
    for _ in range(args.repeat):
        out = subprocess.run([sys.executable, "-c", CHILD, str(args.repeat), *args.sets],
                             capture_output=True, text=True, check=True).stdout
        runs.append(json.loads(out.strip().splitlines()[-1]))
    print(f"baseline, finite bearings, {runs[0]['steps']} steps/cycle (simulation "
          f"{runs[0]['run_s']:.1f} s, not counted); median of {args.repeat}:")
    cold_total = [sum(r["cold"].values()) for r in runs]
    warm_total = [sum(r["warm"][k][i] for k in PARTS)
                  for r in runs for i in range(args.repeat)]
    for part in PARTS:
        c = rec.add(f"{part}, first of the process (imports included)",
                    [r["cold"][part] for r in runs], "s")
        w = rec.add(f"{part}, again in the same process",
                    [x for r in runs for x in r["warm"][part]], "s")
        print(f"  {part:20s} first {c:6.3f} s   again {w:6.3f} s")
    c = rec.add("all outputs, first of the process (what crankfilm run pays)", cold_total, "s")
    w = rec.add("all outputs, again in the same process", warm_total, "s")
    print(f"  {'all outputs':20s} first {c:6.3f} s   again {w:6.3f} s")
    rec.save()


if __name__ == "__main__":
    main()
