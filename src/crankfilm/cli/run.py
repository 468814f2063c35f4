"""``crankfilm run``: the coupled piston–crankshaft simulation, the project's main job."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer

from crankfilm.cli.compiling import announce_compiling
from crankfilm.cli.display import cycle_progress, no_orbit_error, print_table, stability_rows
from crankfilm.cli.heap import frozen_heap
from crankfilm.cli.options import BearingModel, CaseArg, SetOpt, load_cli_case


def run(
    case: CaseArg = None,
    bearing_model: Annotated[BearingModel | None, typer.Option(
        "--bearing-model", help="Film model of both bearings (default: the case's "
        "numerics.bearing_model).", show_default=False)] = None,
    sets: SetOpt = None,
    out: Annotated[Path, typer.Option("--out", help="Output directory.")] = Path("crankfilm-out"),
) -> None:
    """Piston and crankshaft on their oil films, on their attracting periodic orbits.

    Writes OUT/summary.json, OUT/result.nc (every state, load, pressure, power and flow
    over the converged cycle) and the figures piston_orbits.png, bearing_orbits.png and
    loads.png. A search that finds no attracting orbit within numerics.max_cycles
    revolutions still writes them, from its last revolution and marked converged: false,
    then ends with one error line (exit status 2).
    """
    from crankfilm.results.diagnose import check_summary, explained
    from crankfilm.results.files import prepare_out_dir, write_atomic
    from crankfilm.results.finite import write_json
    from crankfilm.results.netcdf import save_dataset
    from crankfilm.results.plots import bearing_orbits, piston_orbits, run_loads, save_figure
    from crankfilm.runs import simulate

    c = load_cli_case(case, sets)
    prepare_out_dir(out)  # before the run, not after it
    n = c.numerics
    model = bearing_model.value if bearing_model is not None else n.bearing_model
    announce_compiling(f"run-{model}")
    with frozen_heap(), cycle_progress(f"{c.name} ({model})", n.max_cycles, n.orbit_tolerance,
                                       enabled=sys.stderr.isatty()) as on_cycle, explained(c):
        sim = simulate(c, model, progress=on_cycle)
    s = sim.summary
    check_summary(s)
    write_json(out / "summary.json", s)
    save_dataset(sim.dataset, out / "result.nc")
    label = f"{c.name}, {model} bearings"
    for name, fig in (
        ("piston_orbits.png", piston_orbits(sim.dataset, title=f"piston orbits, {label}")),
        ("bearing_orbits.png", bearing_orbits({model: sim.dataset},
                                              title=f"crankshaft orbits, {label}")),
        ("loads.png", run_loads(sim.dataset, title=label)),
    ):
        write_atomic(out / name, lambda p, fig=fig: save_figure(fig, p, dpi=120))
    labels = {"power_W": ("friction power", "W"), "leakage_cm3_per_h": ("oil leakage", "cm³/h"),
              "max_eccentricity_ratio": ("largest eccentricity ratio", ""),
              "min_film_um": ("smallest film", "µm"), "max_pressure_MPa": ("peak pressure", "MPa"),
              "supply_cm3_per_h": ("oil in through the feed", "cm³/h"),
              "leakage_edge_gradient_cm3_per_h": ("leakage from the edge gradients "
                                                  "(diagnostic)", "cm³/h"),
              "cavitated_fraction": ("cavitated share of the film", ""),
              "contact_power_W": ("boundary (asperity) friction power", "W"),
              "max_contact_force_N": ("largest asperity contact force", "N"),
              "contact_fraction": ("share of the cycle in asperity contact", ""),
              "min_film_parameter": ("smallest film parameter h/σ", "")}
    # None: not defined for this film (h/σ of smooth surfaces): no row.
    rows = [(f"{sec.replace('_', ' ')}: {labels[k][0]}", f"{v:.4g}", labels[k][1])
            for sec in ("piston", "main_bearing", "sub_bearing") for k, v in s[sec].items()
            if v is not None]
    for part in ("piston", "shaft"):
        rows += stability_rows(part, s["stability"], s["orbit_search"])
    state = "converged" if s["converged"] else "NOT converged"
    print_table(f"{c.name}, {model} bearings: {state} after {s['cycles']} revolutions "
                f"({s['wall_time_s']:.1f} s)", rows)
    typer.echo(f"wrote {out}/summary.json, result.nc, piston_orbits.png, bearing_orbits.png, "
               "loads.png")
    if not s["converged"]:
        raise no_orbit_error(s["orbit_search"], "the files hold the last revolution, "
                             "marked converged: false")
