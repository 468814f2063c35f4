"""``crankfilm loads``: cylinder pressure and pin forces over one revolution."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from crankfilm.cli.options import CaseArg, SetOpt, load_cli_case

#: Columns of loads.csv, in order.
COLUMNS = ("crank_angle_deg", "p_cyl_Pa", "T_x_N", "T_y_N", "S_x_N", "S_y_N")


def loads(
    case: CaseArg = None,
    out: Annotated[
        Path, typer.Option("--out", help="Output directory (created if needed).",
                           show_default=False)
    ] = ...,
    sets: SetOpt = None,
) -> None:
    """Cylinder pressure and mechanism loads, one row per degree of crank angle.

    Writes OUT/loads.csv and OUT/loads.png (p-V diagram; p and pin forces vs crank angle).
    T is the rod's force on the piston, S the rod's force on the crankshaft; no friction.
    """
    import numpy as np

    from crankfilm import adapters
    from crankfilm.mechanism.loads import crank_torque, mechanism_loads
    from crankfilm.results.files import prepare_out_dir, write_atomic
    from crankfilm.results.plots import loads_figure

    c = load_cli_case(case, sets)
    prepare_out_dir(out)
    deg = np.arange(360.0)
    phi = np.radians(deg)
    pressure = adapters.cylinder_pressure(c)
    p = pressure.p(phi)
    f = mechanism_loads(phi, p, adapters.mechanism(c))
    table = np.column_stack([deg, p, f.T_x, f.T_y, f.S_x, f.S_y]) + 0.0  # no "-0"
    write_atomic(out / "loads.csv", lambda path: np.savetxt(
        path, table, delimiter=",", header=",".join(COLUMNS), comments="", fmt="%.10g"))
    fig = loads_figure(deg, pressure.volume(phi), p,
                       {"T_x": f.T_x, "T_y": f.T_y, "S_x": f.S_x, "S_y": f.S_y},
                       title=f"crankfilm loads: {c.name} ({c.gas.model} gas)")
    write_atomic(out / "loads.png", lambda path: fig.savefig(path, dpi=120))
    # Mean shaft power the mechanism draws, from the crank torque (1-degree trapezoid).
    power = -float(np.mean(crank_torque(phi, f.S_x, f.S_y, c.crank.radius))) * c.operating.speed
    typer.echo(f"wrote {out / 'loads.csv'} ({len(deg)} rows) and {out / 'loads.png'}")
    typer.echo(f"case {c.name}: gas model {c.gas.model}, peak p_cyl {p.max() / 1e6:.4g} MPa, "
               f"peak |S| {np.hypot(f.S_x, f.S_y).max():.4g} N, "
               f"mean shaft power {power:.4g} W (no friction)")
