"""``crankfilm orbit``: journal orbit of one dynamically loaded bearing under a load table."""

from __future__ import annotations

import json
from typing import Annotated

import typer

from crankfilm.cli import app
from crankfilm.cli.bearing import (
    ClearanceOpt,
    LengthOpt,
    RadiusOpt,
    SpeedOpt,
    ViscosityOpt,
    check_grid,
    journal_quantities,
)
from crankfilm.constants import COLLAPSE_FRACTION
from crankfilm.errors import InputError

_REQUIRED = ("radius", "length", "clearance", "viscosity", "speed")
_EXAMPLES = {"radius": "8mm", "length": "19.5mm", "clearance": "11um",
             "viscosity": '"5 mPa*s"', "speed": "3570rpm"}
#: h_min / C that counts as film collapse (as the case files' default).


def _choice(name: str, value: str, allowed: tuple[str, ...]) -> str:
    if value not in allowed:
        raise InputError(f"--{name}", value, f"must be one of {', '.join(allowed)}")
    return value


def _whole(name: str, text: str, lo: int, hi: int) -> int:
    try:
        n = int(str(text).strip())
    except ValueError:
        n = None
    if n is None or not lo <= n <= hi:
        raise InputError(f"--{name}", text, f"must be a whole number in [{lo}, {hi}]")
    return n


def _positive_float(name: str, text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        v = float("nan")
    if not 0.0 < v < 1.0:
        raise InputError(f"--{name}", text, "must be a number in (0, 1)")
    return v


@app.command()
def orbit(
    loads: Annotated[str, typer.Argument(
        help="CSV load table with columns crank_angle_deg, F_x_N, F_y_N (the load on the "
             "journal over one revolution, interpolated periodically).",
        show_default=False)],
    radius: RadiusOpt = None,
    length: LengthOpt = None,
    clearance: ClearanceOpt = None,
    viscosity: ViscosityOpt = None,
    speed: SpeedOpt = None,
    model: Annotated[str, typer.Option(help="finite | short")] = "finite",
    cavitation: Annotated[str, typer.Option(help="reynolds | gumbel")] = "reynolds",
    feed: Annotated[str, typer.Option(
        help="none | hmax: oil fed at 0 Pa along the line of maximum film")] = "none",
    grid: Annotated[str, typer.Option(help="Grid NTHETAxNAXIAL.")] = "72x24",
    steps: Annotated[str, typer.Option(help="Time steps per revolution.")] = "360",
    mass: Annotated[str | None, typer.Option(
        help="Journal mass, e.g. 0.5kg (default: massless, the film balances the load).",
    )] = None,
    max_cycles: Annotated[str, typer.Option(help="Most revolutions to reach the periodic "
                                                 "orbit.")] = "30",
    tolerance: Annotated[str, typer.Option(help="Periodicity: largest orbit change between "
                                                "revolutions, fraction of clearance.")] = "1e-3",
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
) -> None:
    """Periodic orbit of an aligned journal bearing under a dynamic load.

    Marches revolutions from the concentric position until the orbit repeats, then
    prints the minimum film thickness and where it occurs, the peak pressure, the
    cycle-mean friction power and the largest eccentricity ratio.
    """
    import numpy as np

    from crankfilm.config.quantity import parse_quantity
    from crankfilm.constants import BEARING_MODELS, CAVITATION_MODELS
    from crankfilm.dynamics.journal import FilmCollapseError
    from crankfilm.dynamics.orbit import read_load_table, solve_orbit
    from crankfilm.errors import SolverError
    from crankfilm.film.bearing import solve_bearing
    from crankfilm.film.journal import JournalBearing, JournalState
    from crankfilm.film.loads import M3S_TO_CM3H

    _choice("model", model, BEARING_MODELS)
    _choice("cavitation", cavitation, CAVITATION_MODELS)
    _choice("feed", feed, ("none", "hmax"))
    n_steps = _whole("steps", steps, 36, 100_000)
    n_cycles = _whole("max-cycles", max_cycles, 2, 1000)
    g = check_grid(grid, 3.0 * n_steps * n_cycles)  # ~3 film solves a step
    tol = _positive_float("tolerance", tolerance)
    given = dict(zip(_REQUIRED, (radius, length, clearance, viscosity, speed), strict=True))
    for k in _REQUIRED:
        if given[k] is None:
            raise InputError(f"--{k}", "missing", f"required, with a unit, e.g. --{k} "
                             f"{_EXAMPLES[k]}")
    si = journal_quantities(given)
    m = 0.0
    if mass is not None:
        m = parse_quantity(mass, "kg", "--mass")
        if not np.isfinite(m) or m < 0.0:
            raise InputError("--mass", mass, "must be zero or positive")
        if m > 1000.0:
            raise InputError("--mass", mass, "must be in [0, 1000] kg (physical range)")
    table = read_load_table(loads)
    jb = JournalBearing(si["radius"], si["length"], si["clearance"])
    try:
        res = solve_orbit(jb, si["speed"], si["viscosity"], table, model, cavitation, feed, g,
                          steps=n_steps, mass=m, tol=tol, max_cycles=n_cycles,
                          collapse_fraction=COLLAPSE_FRACTION)
    except FilmCollapseError as exc:
        # The load is too large for this film: say so against the load columns, with the
        # steady load that thins the film to the collapse threshold as the scale.
        eps = 1.0 - COLLAPSE_FRACTION
        st = JournalState(x=eps * jb.clearance)
        cap = float(np.hypot(*solve_bearing(jb, g, st, si["speed"], si["viscosity"], model,
                                            cavitation, feed).loads.force))
        peak = float(np.hypot(table.force[:, 0], table.force[:, 1]).max())
        raise InputError(
            "F_x_N, F_y_N", f"peak |F| = {peak:.4g} N",
            f"the film cannot carry it: it collapses at crank angle {exc.crank_angle_deg:.1f} "
            f"deg (h_min = {exc.h_min * 1e6:.3g} um <= {COLLAPSE_FRACTION:g} C); as a steady "
            f"load this bearing carries at most about {cap:.4g} N") from None
    run = res.periodic
    if not run.converged:
        raise SolverError(
            f"--max-cycles = {n_cycles}: the orbit is not periodic yet (last change "
            f"{run.change:.3g} of the clearance, tolerance {tol:g}); raise --max-cycles or "
            "--tolerance")
    out = res.summary()
    if as_json:
        typer.echo(json.dumps(out))
        return
    from rich.console import Console
    from rich.table import Table

    t = Table(title=f"Periodic journal orbit ({model} model, {cavitation} cavitation, "
                    f"{'massless' if m == 0.0 else f'{m:g} kg'} journal)")
    t.add_column("quantity")
    t.add_column("value", justify="right")
    t.add_column("unit")
    for row in (
        ("minimum film thickness", f"{out['min_film_um']:.3f}", "µm"),
        ("  at crank angle", f"{out['min_film_crank_angle_deg']:.1f}", "deg"),
        ("peak pressure", f"{out['max_pressure_MPa']:.3f}", "MPa"),
        ("cycle-mean friction power", f"{out['power_W']:.3f}", "W"),
        ("largest eccentricity ratio", f"{out['max_eccentricity_ratio']:.4f}", ""),
        ("cycle-mean side leakage", f"{res.leakage.mean() * M3S_TO_CM3H:.2f}", "cm³/h"),
        ("revolutions to periodic", f"{run.cycles}", f"(change {run.change:.1e} C)"),
        ("Newton iterations per step", f"{res.iterations.mean():.2f}", f"{n_steps} steps/rev"),
    ):
        t.add_row(*row)
    Console().print(t)
