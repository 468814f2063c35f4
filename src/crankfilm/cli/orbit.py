"""``crankfilm orbit``: journal orbit of one dynamically loaded bearing under a load table."""

from __future__ import annotations

from typing import Annotated

import typer

from crankfilm.cli.compiling import announce_compiling
from crankfilm.cli.display import print_table, summary_rows
from crankfilm.cli.options import (
    GRID,
    BearingModel,
    Cavitation,
    ClearanceOpt,
    DynamicFeed,
    GridOpt,
    JsonOpt,
    LengthOpt,
    RadiusOpt,
    SpeedOpt,
    ViscosityOpt,
    check_grid,
    journal_quantities,
)
from crankfilm.constants import COLLAPSE_FRACTION, STEPS_PER_CYCLE
from crankfilm.errors import InputError

_REQUIRED = ("radius", "length", "clearance", "viscosity", "speed")
_EXAMPLES = {"radius": "8mm", "length": "19.5mm", "clearance": "11um",
             "viscosity": '"5 mPa*s"', "speed": "3570rpm"}
#: Ranges of --steps and --max-cycles.
STEPS_RANGE, CYCLES_RANGE = (36, 100_000), (2, 1000)

#: The orbit's table: (label, key of the summary, format, unit).
ROWS = (
    ("minimum film thickness", "min_film_um", ".3f", "µm"),
    ("  at crank angle", "min_film_crank_angle_deg", ".1f", "deg"),
    ("peak pressure", "max_pressure_MPa", ".3f", "MPa"),
    ("cycle-mean friction power", "power_W", ".3f", "W"),
    ("largest eccentricity ratio", "max_eccentricity_ratio", ".4f", ""),
)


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
    model: Annotated[BearingModel, typer.Option(help="Film model.")] = BearingModel.finite,
    cavitation: Annotated[Cavitation, typer.Option(
        help="Cavitation condition.")] = Cavitation.reynolds,
    feed: Annotated[DynamicFeed | None, typer.Option(
        help="none | hmax: oil fed at 0 Pa along the line of maximum film (default: hmax "
             "under jfo, none otherwise; a groove needs a case file and crankfilm run)",
        show_default=False)] = None,
    grid: GridOpt = GRID,
    steps: Annotated[int, typer.Option(min=STEPS_RANGE[0], max=STEPS_RANGE[1],
                                       help="Time steps per revolution.")] = STEPS_PER_CYCLE,
    mass: Annotated[str | None, typer.Option(
        help="Journal mass, e.g. 0.5kg (default: massless, the film balances the load).",
    )] = None,
    max_cycles: Annotated[int, typer.Option(
        min=CYCLES_RANGE[0], max=CYCLES_RANGE[1],
        help="Most revolutions to reach the periodic orbit.")] = 30,
    tolerance: Annotated[float, typer.Option(
        help="Periodicity: largest orbit change between revolutions, fraction of clearance, "
             "in (0, 1).")] = 1e-3,
    as_json: JsonOpt = False,
) -> None:
    """Periodic orbit of an aligned journal bearing under a dynamic load.

    Marches revolutions from the concentric position until the orbit repeats, then
    prints the minimum film thickness and where it occurs, the peak pressure, the
    cycle-mean friction power and the largest eccentricity ratio.
    """
    from crankfilm.config.tables import read_load_table
    from crankfilm.dynamics.orbit import LoadTable
    from crankfilm.film.journal import JournalBearing

    fd = _feed(model.value, cavitation.value, feed.value if feed is not None else None)
    g = check_grid(grid, 3.0 * steps * max_cycles)  # ~3 film solves a step
    if not 0.0 < tolerance < 1.0:  # an open range: typer's min/max are closed
        raise InputError("--tolerance", f"{tolerance:g}", "must be a number in (0, 1)")
    given = dict(zip(_REQUIRED, (radius, length, clearance, viscosity, speed), strict=True))
    for k in _REQUIRED:
        if given[k] is None:
            raise InputError(f"--{k}", "missing", f"required, with a unit, e.g. --{k} "
                             f"{_EXAMPLES[k]}")
    si = journal_quantities(given)
    m = _mass(mass)
    table = LoadTable(*read_load_table(loads))
    jb = JournalBearing(si["radius"], si["length"], si["clearance"])
    res = _solve(jb, si, table, model.value, cavitation.value, fd, g, steps, m,
                 tolerance, max_cycles)
    out = res.summary()
    if as_json:
        from crankfilm.results.finite import json_text

        typer.echo(json_text(out))
        return
    run = res.periodic
    from crankfilm.units import M3S_TO_CM3H

    print_table(f"Periodic journal orbit ({model.value} model, {cavitation.value} cavitation, "
                f"{'massless' if m == 0.0 else f'{m:g} kg'} journal)", [
        *summary_rows(out, ROWS),
        ("cycle-mean side leakage", f"{res.leakage.mean() * M3S_TO_CM3H:.2f}", "cm³/h"),
        ("revolutions to periodic", f"{run.cycles}", f"(change {run.change:.1e} C)"),
        ("Newton iterations per step", f"{res.iterations.mean():.2f}", f"{steps} steps/rev"),
    ])


def _feed(model: str, cavitation: str, feed: str | None) -> str:
    """The --feed: none by default, hmax under jfo (orbit takes no groove; a case does)."""
    if cavitation == "jfo" and model != "finite":
        raise InputError("--cavitation", cavitation, "needs --model finite")
    if feed is None:
        return "hmax" if cavitation == "jfo" else "none"
    if feed == "groove":
        raise InputError("--feed", feed, "orbit takes none or hmax; a groove needs its angle "
                         "and width: give them in a case file (main_bearing.feed = "
                         "\"groove\") and use crankfilm run")
    if cavitation == "jfo" and feed == "none":
        raise InputError("--feed", feed, "a mass-conserving film (--cavitation jfo) needs an "
                         "oil feed: hmax")
    return feed


def _mass(text: str | None) -> float:
    """The --mass [kg] (0: massless)."""
    if text is None:
        return 0.0
    import numpy as np

    from crankfilm.config.quantity import parse_quantity

    m = parse_quantity(text, "kg", "--mass")
    if not np.isfinite(m) or m < 0.0:
        raise InputError("--mass", text, "must be zero or positive")
    if m > 1000.0:
        raise InputError("--mass", text, "must be in [0, 1000] kg (physical range)")
    return m


def _solve(jb, si, table, model, cavitation, feed, g, steps, mass, tol, max_cycles):
    """The periodic orbit; a collapse or no periodic orbit as one clear error."""
    import numpy as np

    from crankfilm.dynamics.journal import FilmCollapseError
    from crankfilm.dynamics.orbit import solve_orbit
    from crankfilm.errors import SolverError
    from crankfilm.film.bearing import solve_bearing
    from crankfilm.film.journal import JournalState

    announce_compiling()
    try:
        res = solve_orbit(jb, si["speed"], si["viscosity"], table, model, cavitation, feed, g,
                          steps=steps, mass=mass, tol=tol, max_cycles=max_cycles,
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
            f"--max-cycles = {max_cycles}: the orbit is not periodic yet (last change "
            f"{run.change:.3g} of the clearance, tolerance {tol:g}); raise --max-cycles or "
            "--tolerance")
    return res
