"""``crankfilm run``: the coupled piston–crankshaft simulation, the project's main job."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated

import typer

from crankfilm.cli.compiling import announce_compiling
from crankfilm.cli.display import cycle_progress, print_table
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
    loads.png.
    """
    from crankfilm.results.diagnose import check_summary, explained
    from crankfilm.results.files import prepare_out_dir, write_atomic
    from crankfilm.results.netcdf import save_dataset
    from crankfilm.results.plots import bearing_orbits, piston_orbits, run_loads
    from crankfilm.runs import simulate

    c = load_cli_case(case, sets)
    prepare_out_dir(out)  # before the run, not after it
    n = c.numerics
    model = bearing_model.value if bearing_model is not None else n.bearing_model
    announce_compiling()
    with cycle_progress(f"{c.name} ({model})", n.max_cycles, n.orbit_tolerance,
                        enabled=sys.stderr.isatty()) as on_cycle, explained(c):
        sim = simulate(c, model, progress=on_cycle)
    s = sim.summary
    check_summary(s)
    write_atomic(out / "summary.json",
                 lambda p: p.write_text(json.dumps(s, indent=2) + "\n", encoding="utf-8"))
    save_dataset(sim.dataset, out / "result.nc")
    label = f"{c.name}, {model} bearings"
    for name, fig in (
        ("piston_orbits.png", piston_orbits(sim.dataset, title=f"piston orbits, {label}")),
        ("bearing_orbits.png", bearing_orbits({model: sim.dataset},
                                              title=f"crankshaft orbits, {label}")),
        ("loads.png", run_loads(sim.dataset, title=label)),
    ):
        write_atomic(out / name, lambda p, fig=fig: fig.savefig(p, dpi=120))
    if not s["converged"]:
        for part, r in (("piston", sim.piston), ("shaft", sim.shaft.result)):
            if not r.converged:
                msg = r.message
                print(f"warning: {part}: no attracting periodic orbit ({msg}); the numbers are "
                      "from the last revolution", file=sys.stderr)
    labels = {"power_W": ("friction power", "W"), "leakage_cm3_per_h": ("oil leakage", "cm³/h"),
              "max_eccentricity_ratio": ("largest eccentricity ratio", ""),
              "min_film_um": ("smallest film", "µm"), "max_pressure_MPa": ("peak pressure", "MPa"),
              "supply_cm3_per_h": ("oil in through the feed", "cm³/h"),
              "side_flow_cm3_per_h": ("oil out at the sides (finite volumes)", "cm³/h"),
              "cavitated_fraction": ("cavitated share of the film", ""),
              "contact_power_W": ("boundary (asperity) friction power", "W"),
              "max_contact_force_N": ("largest asperity contact force", "N"),
              "contact_fraction": ("share of the cycle in asperity contact", ""),
              "min_film_parameter": ("smallest film parameter h/σ", "")}
    # None: not defined for this film (h/σ of smooth surfaces): no row.
    rows = [(f"{sec.replace('_', ' ')}: {labels[k][0]}", f"{v:.4g}", labels[k][1])
            for sec in ("piston", "main_bearing", "sub_bearing") for k, v in s[sec].items()
            if v is not None]
    rows += [(f"{part}: largest Floquet multiplier |λ|", f"{s['stability'][key]:.4f}",
              "< 1: attracts") for part, key in (("piston", "piston_max_multiplier"),
                                                 ("shaft", "shaft_max_multiplier"))]
    state = "converged" if s["converged"] else "NOT converged"
    print_table(f"{c.name}, {model} bearings: {state} after {s['cycles']} revolutions "
                f"({s['wall_time_s']:.1f} s)", rows)
    typer.echo(f"wrote {out}/summary.json, result.nc, piston_orbits.png, bearing_orbits.png, "
               "loads.png")
