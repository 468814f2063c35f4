"""What ``crankfilm run`` spends on its outputs after the simulation: the dataset, the netCDF
file and the three figures.

Run: ``python benchmarks/bench_run_outputs.py [--repeat 3] [--set numerics.steps_per_cycle=720]``.
Each repeat is a fresh process that runs one coupled simulation of the baseline (finite
bearings) and then times, as ``crankfilm run`` does them:

- ``run_dataset``: first of the process (xarray's import and its duck-array probes, which
  import dask.array, included), read as the wall time of ``simulate`` minus the run's own
  ``wall_time_s`` (which ends before the dataset is built; wall time only), then again;
- ``save_dataset`` of ``result.nc`` and each figure built and written at dpi 120 as the
  command writes it: first of the process (netCDF4's and matplotlib's imports and font
  set-up included), then again; each figure again also written by ``Figure.savefig``, the
  reference whose image :func:`crankfilm.results.plots.save_figure` writes from one draw.
  Each part after the first ones starts from a collected heap (``gc.collect()``), so
  that no part is charged with collecting another's garbage.

Printed and stored: the median over the repeats of each first time, and the median of the
later ones (``--repeat`` of them in each process, all pooled), as wall time and as the
process's CPU time (which a busy machine disturbs less). Nothing is kept on disk but the
record (files go to a temporary directory).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys

from _record import Record

FIGURES = ("piston_orbits.png", "bearing_orbits.png", "loads.png")
PARTS = ("run_dataset", "save_dataset", *FIGURES)

CHILD = r"""
import gc, json, sys, tempfile, time
from pathlib import Path

from crankfilm.config import load_case
from crankfilm.results.datasets import run_dataset
from crankfilm.runs import simulate


def clock():
    return time.perf_counter(), time.process_time()


def since(t):
    now = clock()
    return [now[0] - t[0], now[1] - t[1]]


repeat, sets = int(sys.argv[1]), sys.argv[2:]
case = load_case(None, sets)
t = clock()
sim = simulate(case, "finite")
cold = {"run_dataset": [since(t)[0] - sim.summary["wall_time_s"], None]}
PARTS = ("run_dataset", "save_dataset", "piston_orbits.png", "bearing_orbits.png",
         "loads.png")
warm = {k: [] for k in PARTS}
warm.update({f"{k} (savefig)": [] for k in PARTS[2:]})


def outputs(out, times, savefig=False, collect=False):
    # what crankfilm run does after its simulation (cli/run.py); savefig: the figures
    # written by Figure.savefig instead, the reference save_figure is checked against;
    # collect: each part from a collected heap (the earlier parts' garbage not charged)
    from crankfilm.results.files import write_atomic
    from crankfilm.results.netcdf import save_dataset
    from crankfilm.results.plots import bearing_orbits, piston_orbits, run_loads, save_figure

    ds = sim.dataset
    if collect:
        gc.collect()
    t = clock()
    save_dataset(ds, out / "result.nc")
    times["save_dataset"] = since(t)
    for name, make in (
        ("piston_orbits.png", lambda: piston_orbits(ds, title="piston orbits, bench")),
        ("bearing_orbits.png", lambda: bearing_orbits({"finite": ds},
                                                      title="crankshaft orbits, bench")),
        ("loads.png", lambda: run_loads(ds, title="bench")),
    ):
        if collect:
            gc.collect()
        t = clock()
        fig = make()
        if savefig:
            write_atomic(out / name, lambda p: fig.savefig(p, dpi=120))
        else:
            write_atomic(out / name, lambda p: save_figure(fig, p, dpi=120))
        times[name] = since(t)


with tempfile.TemporaryDirectory() as tmp:
    outputs(Path(tmp), cold)
    for i in range(repeat):
        gc.collect()
        t = clock()
        run_dataset(case, "finite", sim.piston, sim.shaft, sim.summary)
        warm["run_dataset"].append(since(t))
        for savefig in (False, True) if i % 2 == 0 else (True, False):  # either first
            times = {}
            outputs(Path(tmp), times, savefig=savefig, collect=True)
            for k, v in times.items():
                if not savefig:
                    warm[k].append(v)
                elif k in PARTS[2:]:
                    warm[f"{k} (savefig)"].append(v)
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
          f"{runs[0]['run_s']:.1f} s, not counted); median of {args.repeat}, wall (CPU) [s]:")
    for i, kind in enumerate(("wall", "CPU")):
        for part in PARTS:
            first = [r["cold"][part][i] for r in runs]
            if None not in first:
                rec.add(f"{part}, first of the process (imports included), {kind}", first, "s")
            rec.add(f"{part}, again in the same process, {kind}",
                    [x[i] for r in runs for x in r["warm"][part]], "s")
        if i == 0:  # the first dataset has a wall time only
            rec.add(f"all outputs, first of the process (what crankfilm run pays), {kind}",
                    [sum(v[i] for v in r["cold"].values()) for r in runs], "s")
        rec.add(f"all outputs, again in the same process, {kind}",
                [sum(r["warm"][k][j][i] for k in PARTS)
                 for r in runs for j in range(args.repeat)], "s")
        for part in FIGURES:
            rec.add(f"{part} (savefig), again in the same process, {kind}",
                    [x[i] for r in runs for x in r["warm"][f"{part} (savefig)"]], "s")
    rows = {row["what"]: row["median"] for row in rec.rows}
    for part in (*PARTS, "all outputs", *(f"{f} (savefig)" for f in FIGURES)):
        cells = []
        for when in ("first of the process", "again in the same process"):
            wall = next((v for k, v in rows.items() if k.startswith(f"{part}, {when}")
                         and k.endswith("wall")), None)
            cpu = next((v for k, v in rows.items() if k.startswith(f"{part}, {when}")
                        and k.endswith("CPU")), None)
            cells.append("      -         " if wall is None else f"{wall:6.3f} ({cpu:6.3f})"
                         if cpu is not None else f"{wall:6.3f} (  -   )")
        print(f"  {part:30s} first {cells[0]}   again {cells[1]}")
    rec.save()


if __name__ == "__main__":
    main()
