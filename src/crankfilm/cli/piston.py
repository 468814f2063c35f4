"""``crankfilm piston``: the piston alone on its film, on its attracting periodic orbit."""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Annotated

import typer

from crankfilm.cli.compiling import announce_compiling
from crankfilm.cli.display import (
    cycle_progress,
    no_orbit_error,
    print_table,
    stability_rows,
    summary_rows,
)
from crankfilm.cli.heap import frozen_heap
from crankfilm.cli.options import CaseArg, JsonOpt, SetOpt, load_cli_case

#: The summary's table: (label, key, format, unit).
ROWS = (
    ("friction power (cycle mean)", "power_W", ".3f", "W"),
    ("oil leakage past the top, cylinder → crankcase", "leakage_cm3_per_h", ".3f", "cm³/h"),
    ("largest eccentricity ratio |e|/C_p", "max_eccentricity_ratio", ".3f", ""),
    ("smallest film", "min_film_um", ".3f", "µm"),
    ("boundary (asperity) share of the friction power", "contact_power_W", ".3f", "W"),
    ("largest asperity contact force", "max_contact_force_N", ".4g", "N"),
    ("share of the cycle in asperity contact", "contact_fraction", ".3f", ""),
    ("smallest film parameter h/σ", "min_film_parameter", ".3f", ""),
)


def piston(
    case: CaseArg = None,
    sets: SetOpt = None,
    out: Annotated[Path | None, typer.Option(
        "--out", help="Write piston.nc and piston_orbits.png here.")] = None,
    as_json: JsonOpt = False,
) -> None:
    """Piston secondary motion on its oil film (the crankshaft held fixed), on its attracting orbit.

    Prints the cycle-mean friction power and oil leakage (positive from the cylinder
    towards the crankcase), the largest eccentricity ratio and the smallest film. A search
    that finds no attracting orbit within numerics.max_cycles revolutions prints its last
    revolution's numbers marked converged: false, then one error line (exit status 2).
    """
    from crankfilm.results.diagnose import check_summary, explained
    from crankfilm.results.files import prepare_out_dir, write_atomic
    from crankfilm.results.finite import json_text
    from crankfilm.results.summaries import piston_cli_summary, search_summary
    from crankfilm.runs import run_piston

    c = load_cli_case(case, sets)
    if out is not None:
        prepare_out_dir(out)
    n = c.numerics
    announce_compiling("piston")
    t0 = time.perf_counter()
    with frozen_heap(), cycle_progress("piston", n.max_cycles, n.orbit_tolerance,
                                       enabled=not as_json and sys.stderr.isatty()
                                       ) as on_cycle, explained(c):
        run = run_piston(c, progress=on_cycle)
    wall = time.perf_counter() - t0
    summary = piston_cli_summary(run)
    check_summary(summary)
    if out is not None:
        from crankfilm.results.datasets import piston_dataset
        from crankfilm.results.netcdf import save_dataset
        from crankfilm.results.plots import piston_orbits, save_figure

        ds = piston_dataset(run, c)
        save_dataset(ds, out / "piston.nc")
        fig = piston_orbits(ds, title=f"piston orbits, {c.name} (C_p = "
                                      f"{run.params.clearance * 1e6:g} µm), {run.cycles} cycles")
        write_atomic(out / "piston_orbits.png", lambda p: save_figure(fig, p, dpi=120))
    search = search_summary(run, None)
    if as_json:
        typer.echo(json_text(summary))
    else:
        stab = {"piston_max_multiplier": summary["piston_max_multiplier"]}
        print_table(f"piston on {c.name}: {'converged' if run.converged else 'NOT converged'} "
                    f"after {run.cycles} cycles ({wall:.1f} s)",
                    [*summary_rows(summary, ROWS), *stability_rows("piston", stab, search)])
        if out is not None:
            typer.echo(f"wrote {out / 'piston.nc'} and {out / 'piston_orbits.png'}")
    if not run.converged:
        raise no_orbit_error(search, "the numbers are from the last revolution, marked "
                             "converged: false")
