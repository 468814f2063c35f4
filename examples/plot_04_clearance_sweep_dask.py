"""
A clearance sweep on a Dask cluster
===================================

``clearance_sweep.toml`` (beside this script) is a sweep file: the main-bearing clearance
at 7, 11 and 13 µm times the oil viscosity at 3 and 5 mPa·s, under both bearing models,
12 coupled runs. ``crankfilm sweep clearance_sweep.toml --scheduler tcp://host:port`` runs
it on a Dask cluster; here the same sweep runs from Python on a
:class:`distributed.LocalCluster` of two worker processes.

To keep the gallery quick, the example trims the file before it runs it: the viscosity
only at 5 mPa·s (6 coupled runs), and coarse numerics added to its ``[set]`` table (a
12 x 8 skirt grid, 36 x 12 bearing grids, 90 steps per revolution; the defaults are
36 x 20, 72 x 24 and 360). The sweep then takes about half a minute on two cores; drop
the two trims for the full, finer sweep.

Each case is stored under ``OUT/cases/<case_id>/`` as it finishes, so a rerun into the
same directory computes only what is missing; ``sweep.csv`` has one row per case and
``sweep.nc`` every case's dataset along a ``case`` dimension.
"""

import tempfile
import tomllib
from pathlib import Path

import matplotlib.pyplot as plt
import pandas as pd
from distributed import Client, LocalCluster

import crankfilm
from crankfilm.runs import run_case
from crankfilm.studies.spec import parse_sweep


def run(out: Path):
    """The sweep file, trimmed and coarsened, on a two-process LocalCluster; returns
    sweep.csv's table."""
    try:
        here = Path(__file__).resolve().parent
    except NameError:  # pasted into an interactive session
        here = Path.cwd()
    raw = tomllib.loads((here / "clearance_sweep.toml").read_text())
    raw["vary"]["oil.viscosity"] = ["5 mPa*s"]
    raw["set"].update({"numerics.piston_grid": "12x8", "numerics.bearing_grid": "36x12",
                       "numerics.steps_per_cycle": 90})
    spec = parse_sweep(raw, base_dir=here, name="clearance_sweep")
    print(f"{len(spec.cases)} cases")
    # no dashboard; the scheduler's small HTTP server on any free port, not on 8787
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None, scheduler_kwargs={"dashboard_address": ":0"}
                      ) as cluster, Client(cluster) as client:
        table = crankfilm.run_sweep(spec, out, run_case, executor=client).table
    failed = table[table["status"] != "ok"]
    if len(failed):  # a failed case is recorded, not raised: say so here
        raise RuntimeError(f"{len(failed)} cases failed:\n{failed.to_string()}")
    return table


# Dask starts its workers as fresh processes that import this file: run only when it is
# the main program.
if __name__ == "__main__":
    table = run(Path(tempfile.mkdtemp(prefix="clearance_sweep_")))
    # The table holds SI values (clearance in m, viscosity in Pa·s): shown in the units of
    # the case file, every row and column.
    shown = pd.DataFrame({
        "model": table["bearing_model"],
        "C₁ [µm]": table["main_bearing.clearance"] * 1e6,
        "μ [mPa·s]": table["oil.viscosity"] * 1e3,
        "power [W]": table["main_bearing.power_W"],
        "leakage [cm³/h]": table["main_bearing.leakage_cm3_per_h"],
        "h_min [µm]": table["main_bearing.min_film_um"],
        "ε_max [-]": table["main_bearing.max_eccentricity_ratio"],
        "p_max [MPa]": table["main_bearing.max_pressure_MPa"],
    }).sort_values(["model", "μ [mPa·s]", "C₁ [µm]"])
    print(shown.to_string(index=False, float_format=lambda v: f"{v:.3g}"))

# %%
# Main-bearing friction power and side leakage against its clearance.
if __name__ == "__main__":
    fig, (ax_p, ax_q) = plt.subplots(1, 2, figsize=(10, 3.8), layout="constrained")
    for (model, mu), rows in table.groupby(["bearing_model", "oil.viscosity"]):
        rows = rows.sort_values("main_bearing.clearance")
        c_um = rows["main_bearing.clearance"] * 1e6
        style = "-o" if model == "finite" else "--s"
        label = f"{model}, μ = {mu * 1e3:g} mPa·s"
        ax_p.plot(c_um, rows["main_bearing.power_W"], style, label=label)
        ax_q.plot(c_um, rows["main_bearing.leakage_cm3_per_h"], style, label=label)
    ax_p.set(xlabel="main-bearing clearance C₁ [µm]", ylabel="friction power [W]",
             title="Friction power")
    ax_q.set(xlabel="main-bearing clearance C₁ [µm]", ylabel="side leakage [cm³/h]",
             title="Side leakage")
    ax_p.legend(fontsize=8)
    fig.suptitle("Main bearing: a clearance sweep on a Dask LocalCluster")
    plt.show()
