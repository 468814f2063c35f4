"""``crankfilm bearing``: the steady journal-bearing calculator."""

from __future__ import annotations

import json
from typing import Annotated

import typer

from crankfilm.cli import app
from crankfilm.errors import InputError

# Journal options shared by the bearing and orbit commands (text with units).
RadiusOpt = Annotated[str | None, typer.Option(help="Journal radius, e.g. 8mm.")]
LengthOpt = Annotated[str | None, typer.Option(help="Bearing length, e.g. 19.5mm.")]
ClearanceOpt = Annotated[str | None, typer.Option(help="Radial clearance, e.g. 11um.")]
ViscosityOpt = Annotated[str | None, typer.Option(help='Oil viscosity, e.g. "5 mPa*s".')]
SpeedOpt = Annotated[str | None, typer.Option(help="Shaft speed, e.g. 3570rpm.")]

_DIMENSIONAL = ("radius", "length", "clearance", "viscosity", "speed", "load")
#: The case field whose unit and physical range each option shares.
_FIELDS = {"radius": ("main_bearing", "radius"), "length": ("main_bearing", "length"),
           "clearance": ("main_bearing", "clearance"), "viscosity": ("oil", "viscosity"),
           "speed": ("operating", "speed")}
#: Range of --load [N] (the film's capacity is checked against it separately).
LOAD_RANGE = (1e-3, 1e7)
#: Range of --l-over-d: below 0.05 the film is a slit no grid resolves; Raimondi & Boyd's
#: table and the solvers' checks end at 4.
L_OVER_D_RANGE = (0.05, 4.0)
#: Smallest --eccentricity: below it the film carries no load the solvers resolve.
EPS_MIN = 1e-3


def journal_quantities(given: dict[str, str]) -> dict[str, float]:
    """Parse journal options given as text with units into SI, by the case files' rules.

    Keys among ``radius, length, clearance, viscosity, speed, load``. Each value passes
    the strict quantity grammar and the physical range of its case field
    (``main_bearing.radius``, ``oil.viscosity``, ...); the clearance obeys the same
    clearance-to-radius limit as the case files.
    """
    from crankfilm.config.case import clearance_problem, field_check
    from crankfilm.config.quantity import parse_quantity, quantity_range

    si = {}
    for k, text in given.items():
        if k == "load":
            unit, check = "N", quantity_range(*LOAD_RANGE, "N", "N")
        else:
            unit, check = field_check(*_FIELDS[k])
        si[k] = parse_quantity(text, unit, f"--{k}")
        if (why := check(si[k])) is not None:
            raise InputError(f"--{k}", text, why)
    if "clearance" in si and "radius" in si and (
            why := clearance_problem(si["clearance"], si["radius"])):
        raise InputError("--clearance", given["clearance"], why)
    return si


def check_grid(grid: str, solves: float):
    """The ``--grid`` text as a :class:`crankfilm.film.journal.Grid`, within the size limits."""
    import re

    from crankfilm.config import limits
    from crankfilm.film.journal import Grid

    if re.fullmatch(r"[0-9]{1,9}[xX][0-9]{1,9}", str(grid).strip()) is None:
        raise InputError("--grid", grid, "must read NTHETAxNAXIAL, e.g. 72x24")
    g = Grid.parse(grid, "--grid")
    p = limits.size_problem("--grid", grid, limits.bearing_estimate(
        (g.n_theta, g.n_axial), solves))
    if p is not None:
        raise p
    return g


def _ranged(name: str, value: float, lo: float, hi: float) -> float:
    import math

    if not math.isfinite(value) or not lo <= value <= hi:
        raise InputError(f"--{name}", value, f"must be in [{lo:g}, {hi:g}]")
    return value


def _choice(name: str, value: str, allowed: tuple[str, ...]) -> str:
    if value not in allowed:
        raise InputError(f"--{name}", value, f"must be one of {', '.join(allowed)}")
    return value


@app.command()
def bearing(
    l_over_d: Annotated[float | None,
                        typer.Option(help="Length-to-diameter ratio L/D [-].")] = None,
    eccentricity: Annotated[float | None, typer.Option(help="Eccentricity ratio e/C [-].")] = None,
    radius: RadiusOpt = None,
    length: LengthOpt = None,
    clearance: ClearanceOpt = None,
    viscosity: ViscosityOpt = None,
    speed: SpeedOpt = None,
    load: Annotated[str | None, typer.Option(help="Steady load, e.g. 800N.")] = None,
    model: Annotated[str, typer.Option(help="finite | short")] = "finite",
    cavitation: Annotated[str, typer.Option(
        help="reynolds | gumbel | jfo (mass-conserving, finite model)")] = "reynolds",
    feed: Annotated[str, typer.Option(
        help="hmax: oil fed on the line of maximum film (Raimondi & Boyd) | groove: an axial "
             "groove fixed in the bearing (dimensional mode) | none",
    )] = "hmax",
    groove_angle: Annotated[str, typer.Option(
        help="Groove centre, from the load line in the direction of rotation, e.g. 90deg.",
    )] = "90deg",
    groove_width: Annotated[str, typer.Option(help="Groove width, e.g. 20deg.")] = "0deg",
    supply_pressure: Annotated[str, typer.Option(
        help="Oil supply pressure above the crankcase, e.g. 0.1MPa.")] = "0Pa",
    grid: Annotated[str, typer.Option(help="Grid NTHETAxNAXIAL.")] = "72x24",
    speed_range: Annotated[str | None, typer.Option(
        help="Dimensional mode: speeds START:STOP:COUNT (e.g. 1000rpm:6000rpm:11) at which "
             "to tabulate the dynamic coefficients (needs --table).")] = None,
    table: Annotated[str | None, typer.Option(
        help="Write the coefficients over --speed-range to this CSV (columns named as ROSS's "
             "BearingElement keywords, SI, frequency in rad/s).")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
) -> None:
    """Steady, aligned journal bearing.

    Dimensionless mode (--l-over-d and --eccentricity) prints the Raimondi–Boyd
    quantities; dimensional mode (--radius --length --clearance --viscosity --speed
    --load) finds the equilibrium under the load and prints its film numbers.
    """

    from crankfilm.constants import BEARING_MODELS, FEEDS, STEADY_CAVITATION_MODELS

    _choice("model", model, BEARING_MODELS)
    _choice("cavitation", cavitation, STEADY_CAVITATION_MODELS)
    if cavitation == "jfo" and model != "finite":
        raise InputError("--cavitation", cavitation, "needs --model finite")
    _choice("feed", feed, FEEDS)
    g = check_grid(grid, 200)  # ~40 Newton steps of 3 solves, and the capacity
    fd = _feed(feed, groove_angle, groove_width, supply_pressure)
    dims = {k: v for k, v in zip(_DIMENSIONAL, (radius, length, clearance, viscosity, speed,
                                                 load), strict=True) if v is not None}
    if l_over_d is not None or eccentricity is not None:
        if dims:
            raise InputError(f"--{next(iter(dims))}", dims[next(iter(dims))],
                             "dimensional options cannot be mixed with --l-over-d/--eccentricity")
        if l_over_d is None or eccentricity is None:
            missing = "--l-over-d" if l_over_d is None else "--eccentricity"
            raise InputError(missing, "missing", "dimensionless mode needs both --l-over-d "
                             "and --eccentricity")
        if fd.kind == "groove":
            raise InputError("--feed", feed, "a groove needs the dimensional mode (its angle "
                             "is measured from the load)")
        if speed_range is not None or table is not None:
            raise InputError("--table" if table is not None else "--speed-range",
                             table or speed_range, "needs the dimensional mode")
        _dimensionless_mode(l_over_d, eccentricity, model, cavitation, fd, g, as_json)
        return
    if not dims:
        raise InputError("--l-over-d", "missing", "give --l-over-d and --eccentricity, or "
                         "--radius --length --clearance --viscosity --speed --load")
    missing = [k for k in _DIMENSIONAL if k not in dims]
    if missing:
        raise InputError(f"--{missing[0]}", "missing",
                         "dimensional mode needs " + " ".join(f"--{k}" for k in _DIMENSIONAL))
    if (speed_range is None) != (table is None):
        raise InputError("--table" if table is None else "--speed-range", "missing",
                         "--speed-range and --table go together")
    _dimensional_mode(journal_quantities(dims), model, cavitation, fd, g, speed_range, table,
                      as_json)


def _dimensionless_mode(l_over_d, eccentricity, model, cavitation, fd, g, as_json) -> None:
    from crankfilm.film import steady
    _ranged("l-over-d", l_over_d, *L_OVER_D_RANGE)
    steady.check_eccentricity(eccentricity)  # (0, EPS_MAX], and finite
    _ranged("eccentricity", eccentricity, EPS_MIN, steady.EPS_MAX)
    from crankfilm.film.coefficients import dimensionless_coefficients

    out = steady.dimensionless(l_over_d, eccentricity, model, cavitation, fd, g)
    out.update(dimensionless_coefficients(l_over_d, eccentricity, model, cavitation, fd, g))
    if as_json:
        typer.echo(json.dumps(out))
        return
    _table("Raimondi–Boyd quantities", [
        ("model", out["model"], ""), ("L/D", f"{out['l_over_d']:g}", ""),
        ("eccentricity ratio ε", f"{out['eccentricity']:g}", ""),
        ("Sommerfeld number S", f"{out['sommerfeld']:.4g}", ""),
        ("attitude angle", f"{out['attitude_deg']:.2f}", "deg"),
        ("friction variable (R/C) f", f"{out['friction_variable']:.4g}", ""),
        ("flow variable Q/(RCNL)", f"{out['flow_variable']:.4g}", ""),
        ("side-flow ratio Qs/Q", f"{out['side_flow_ratio']:.4f}", ""),
        ("P/p_max", f"{out['p_over_pmax']:.4f}", ""),
        ("h_min/C", f"{out['min_film_ratio']:.4f}", ""),
        *[(f"{k} (x along the load)", f"{out[k]:.4g}", "") for k in out if k[:2] in
          ("K_", "B_")],
    ])


def _dimensional_mode(si, model, cavitation, fd, g, speed_range, table, as_json) -> None:
    from crankfilm.film import steady
    from crankfilm.film.bearing import cavitated_fraction, supply_flow
    from crankfilm.film.coefficients import PAIRS, film_coefficients, speed_table, write_ross_table
    from crankfilm.film.journal import JournalBearing
    from crankfilm.film.loads import M3S_TO_CM3H

    jb = JournalBearing(si["radius"], si["length"], si["clearance"])
    eq = steady.equilibrium(jb, si["speed"], si["viscosity"], si["load"], model, cavitation,
                            fd, g)
    ld = eq.film.loads
    st = eq.film_frame_state(jb.clearance)
    co = film_coefficients(jb, g, st, si["speed"], si["viscosity"], eq.film, model, cavitation,
                           fd)
    supply = supply_flow(jb, g, st, si["speed"], si["viscosity"], eq.film, model, fd)
    out = {
        "eccentricity": eq.eccentricity,
        "attitude_deg": eq.attitude_deg,
        "min_film_um": ld.min_film * 1e6,
        "max_pressure_MPa": ld.max_pressure * 1e-6,
        "power_W": ld.power,
        "leakage_cm3_per_h": ld.leakage * M3S_TO_CM3H,
        "supply_cm3_per_h": supply * M3S_TO_CM3H,
        "cavitated_fraction": cavitated_fraction(eq.film),
        "stiffness_N_per_m": co.stiffness.tolist(),
        "damping_Ns_per_m": co.damping.tolist(),
    }
    if table is not None:
        write_ross_table(table, speed_table(jb, si["viscosity"], si["load"],
                                            _speed_range(speed_range), model, cavitation, fd,
                                            g))
    if as_json:
        typer.echo(json.dumps(out))
        return
    _table(f"Equilibrium under {si['load']:g} N ({model} model)", [
        ("eccentricity ratio ε", f"{out['eccentricity']:.4f}", ""),
        ("attitude angle", f"{out['attitude_deg']:.2f}", "deg"),
        ("minimum film", f"{out['min_film_um']:.3f}", "µm"),
        ("peak pressure", f"{out['max_pressure_MPa']:.3f}", "MPa"),
        ("friction power", f"{out['power_W']:.3f}", "W"),
        ("side leakage", f"{out['leakage_cm3_per_h']:.2f}", "cm³/h"),
        ("flow through the feed", f"{out['supply_cm3_per_h']:.2f}", "cm³/h"),
        ("cavitated share of the film", f"{out['cavitated_fraction']:.4f}", ""),
        *[(f"k_{p} (x along the load)", f"{co.stiffness.flat[i]:.4g}", "N/m")
          for i, p in enumerate(PAIRS)],
        *[(f"c_{p}", f"{co.damping.flat[i]:.4g}", "N s/m") for i, p in enumerate(PAIRS)],
    ])


def _feed(kind: str, angle: str, width: str, pressure: str):
    """The feed of the options; a groove's angle is turned from the load (along -Y) to θ."""
    import numpy as np

    from crankfilm.config.quantity import parse_quantity
    from crankfilm.film.feed import Feed

    a = parse_quantity(angle, "rad", "--groove-angle")
    w = parse_quantity(width, "rad", "--groove-width")
    p = parse_quantity(pressure, "Pa", "--supply-pressure")
    for opt, v, text in (("--groove-width", w, width), ("--supply-pressure", p, pressure)):
        if not np.isfinite(v) or v < 0.0:
            raise InputError(opt, text, "must be >= 0")
    # Physical ranges, as for the case fields (issue 11).
    for opt, v, text, hi, shown in (("--groove-angle", abs(a), angle, 2 * np.pi, "360 deg"),
                                    ("--groove-width", w, width, 2 * np.pi, "360 deg"),
                                    ("--supply-pressure", p, pressure, 50e6, "50 MPa")):
        if v > hi:
            raise InputError(opt, text, f"must be at most {shown} (physical range)")
    if kind == "none" and p > 0.0:
        raise InputError("--supply-pressure", pressure, "needs --feed hmax or groove")
    return Feed(kind, 1.5 * np.pi + a, w, p)


def _speed_range(text: str):
    """Speeds [rad/s] from ``START:STOP:COUNT``."""
    import numpy as np

    from crankfilm.config.quantity import parse_quantity

    parts = str(text).split(":")
    if len(parts) != 3 or not parts[2].strip().isdigit() or int(parts[2]) < 1:
        raise InputError("--speed-range", text, "must read START:STOP:COUNT, "
                         "e.g. 1000rpm:6000rpm:11")
    if len(parts[2].strip()) > 4 or int(parts[2]) > 1000:
        raise InputError("--speed-range", text, "COUNT must be at most 1000")
    lo, hi = (parse_quantity(v, "rad/s", "--speed-range") for v in parts[:2])
    if not (np.isfinite(lo) and np.isfinite(hi)) or lo <= 0.0 or hi < lo:
        raise InputError("--speed-range", text, "needs 0 < START <= STOP")
    from crankfilm.config.case import field_check

    check = field_check("operating", "speed")[1]  # the case files' speed range
    if (why := check(lo) or check(hi)) is not None:
        raise InputError("--speed-range", text, why)
    return np.linspace(lo, hi, int(parts[2]))


def _table(title: str, rows: list[tuple[str, str, str]]) -> None:
    from rich.console import Console
    from rich.table import Table

    t = Table(title=title)
    t.add_column("quantity")
    t.add_column("value", justify="right")
    t.add_column("unit")
    for r in rows:
        t.add_row(*r)
    Console().print(t)
