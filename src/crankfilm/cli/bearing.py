"""``crankfilm bearing``: the steady journal-bearing calculator."""

from __future__ import annotations

from typing import Annotated

import typer

from crankfilm.cli.compiling import announce_compiling
from crankfilm.cli.display import print_table, summary_rows
from crankfilm.cli.grooves import grooves_feed
from crankfilm.cli.options import (
    GRID,
    BearingModel,
    ClearanceOpt,
    Feed,
    GridOpt,
    JsonOpt,
    LengthOpt,
    RadiusOpt,
    SpeedOpt,
    SteadyCavitation,
    ViscosityOpt,
    check_grid,
    journal_quantities,
)
from crankfilm.errors import InputError

_DIMENSIONAL = ("radius", "length", "clearance", "viscosity", "speed", "load")
#: Range of --l-over-d: below 0.05 the film is a slit no grid resolves; Raimondi & Boyd's
#: table and the solvers' checks end at 4.
L_OVER_D_RANGE = (0.05, 4.0)
#: Smallest --eccentricity: below it the film carries no load the solvers resolve (the
#: largest is the steady solver's, checked by :func:`crankfilm.film.steady.check_eccentricity`).
EPS_MIN = 1e-3

#: The dimensionless mode's table: (label, key, format, unit).
DIMENSIONLESS_ROWS = (
    ("model", "model", "", ""), ("L/D", "l_over_d", "g", ""),
    ("eccentricity ratio ε", "eccentricity", "g", ""),
    ("Sommerfeld number S", "sommerfeld", ".4g", ""),
    ("attitude angle", "attitude_deg", ".2f", "deg"),
    ("friction variable (R/C) f", "friction_variable", ".4g", ""),
    ("flow variable Q/(RCNL)", "flow_variable", ".4g", ""),
    ("side-flow ratio Qs/Q", "side_flow_ratio", ".4f", ""),
    ("P/p_max", "p_over_pmax", ".4f", ""), ("h_min/C", "min_film_ratio", ".4f", ""),
)
#: The dimensional mode's table.
DIMENSIONAL_ROWS = (
    ("eccentricity ratio ε", "eccentricity", ".4f", ""),
    ("attitude angle", "attitude_deg", ".2f", "deg"),
    ("minimum film", "min_film_um", ".3f", "µm"),
    ("peak pressure", "max_pressure_MPa", ".3f", "MPa"),
    ("friction power", "power_W", ".3f", "W"),
    ("side leakage", "leakage_cm3_per_h", ".2f", "cm³/h"),
    ("flow through the feed", "supply_cm3_per_h", ".2f", "cm³/h"),
    ("cavitated share of the film", "cavitated_fraction", ".4f", ""),
    ("friction coefficient f", "friction_coefficient", ".4g", ""),
    ("load on the film", "hydrodynamic_load_N", ".4g", "N"),
    ("load on the asperities", "contact_load_N", ".4g", "N"),
)
#: The contact rows the dimensional table adds on rough surfaces.
CONTACT_ROWS = (
    ("boundary friction power", "boundary_power_W", ".4g", "W"),
    ("smallest film parameter h/σ", "min_film_parameter", ".3f", ""),
)
#: Representative surfaces, the case file's default journal and bushing: composite E′ of
#: nodular cast iron (170 GPa, ν 0.28) on grey cast iron (110 GPa, ν 0.26).
_MODULI = (170e9, 0.28, 110e9, 0.26)


def bearing(
    l_over_d: Annotated[float | None, typer.Option(
        min=L_OVER_D_RANGE[0], max=L_OVER_D_RANGE[1],
        help="Length-to-diameter ratio L/D [-].")] = None,
    eccentricity: Annotated[float | None, typer.Option(
        min=EPS_MIN, help="Eccentricity ratio e/C [-].")] = None,
    radius: RadiusOpt = None,
    length: LengthOpt = None,
    clearance: ClearanceOpt = None,
    viscosity: ViscosityOpt = None,
    speed: SpeedOpt = None,
    load: Annotated[str | None, typer.Option(help="Steady load, e.g. 800N.")] = None,
    model: Annotated[BearingModel, typer.Option(help="Film model.")] = BearingModel.finite,
    cavitation: Annotated[SteadyCavitation, typer.Option(
        help="Cavitation condition (jfo: mass-conserving, finite model).")
    ] = SteadyCavitation.reynolds,
    feed: Annotated[Feed | None, typer.Option(
        help="hmax (the default without --groove): oil fed on the line of maximum film "
             "(Raimondi & Boyd) | groove: one axial groove at --groove-angle (dimensional "
             "mode) | none",
        show_default=False,
    )] = None,
    groove: Annotated[list[str] | None, typer.Option(
        metavar="ANGLE:WIDTH[:PRESSURE]",
        help="An axial groove fixed in the bearing; repeat it for more (dimensional mode, "
             "instead of --feed). ANGLE: its centre from the load line in the direction of "
             "rotation, in [-360deg, 360deg]; WIDTH in [0deg, 360deg); PRESSURE: its supply "
             "above the crankcase, 0 to 50MPa (default --supply-pressure). E.g. --groove "
             "90deg:20deg --groove -90deg:20deg:0.1MPa.",
        show_default=False,
    )] = None,
    groove_angle: Annotated[str | None, typer.Option(
        help="With --feed groove: the groove's centre, from the load line in the direction "
             "of rotation, e.g. 90deg (default 90deg).", show_default=False,
    )] = None,
    groove_width: Annotated[str | None, typer.Option(
        help="With --feed groove: its width, e.g. 20deg (default 0deg).",
        show_default=False)] = None,
    supply_pressure: Annotated[str, typer.Option(
        help="Oil supply pressure above the crankcase, e.g. 0.1MPa (each --groove's unless "
             "it gives its own).")] = "0Pa",
    grid: GridOpt = GRID,
    speed_range: Annotated[str | None, typer.Option(
        help="Dimensional mode: speeds START:STOP:COUNT (e.g. 1000rpm:6000rpm:11) at which "
             "to tabulate the dynamic coefficients (needs --table).")] = None,
    table: Annotated[str | None, typer.Option(
        help="Write the coefficients over --speed-range to this CSV (columns named as ROSS's "
             "BearingElement keywords, SI, frequency in rad/s).")] = None,
    roughness: Annotated[str, typer.Option(
        help="Composite r.m.s. roughness of journal and bushing, e.g. 0.3um (0: smooth; "
             "dimensional mode).")] = "0um",
    asperity_density_radius: Annotated[float, typer.Option(
        help="σβη: asperity density x summit radius x roughness [-].")] = 0.04,
    asperity_ratio: Annotated[float, typer.Option(help="σ/β [-].")] = 0.001,
    pattern_ratio: Annotated[float, typer.Option(
        help="Peklenik number γ along the sliding (1: isotropic) [-].")] = 1.0,
    composite_modulus: Annotated[str | None, typer.Option(
        help="Composite modulus E′, e.g. 100GPa (default: nodular on grey cast iron, "
             "72.3 GPa).")] = None,
    boundary_friction: Annotated[float, typer.Option(
        help="Boundary friction coefficient μ_b of the asperities [-].")] = 0.1,
    as_json: JsonOpt = False,
) -> None:
    """Steady, aligned journal bearing.

    Dimensionless mode (--l-over-d and --eccentricity) prints the Raimondi–Boyd
    quantities; dimensional mode (--radius --length --clearance --viscosity --speed
    --load) finds the equilibrium under the load and prints its film numbers. With
    --roughness > 0 (dimensional mode) the surfaces are rough: the asperities carry what
    the film cannot (Greenwood–Tripp), with boundary friction, and the film has the
    Patir–Cheng flow factors. In dimensional mode --groove (repeatable) puts axial
    grooves in the bearing, e.g. --groove 90deg:20deg --groove -90deg:20deg: two 20°
    grooves at the horizontal split under a downward load.
    """
    model, cavitation = model.value, cavitation.value
    feed = None if feed is None else feed.value
    if cavitation == "jfo" and model != "finite":
        raise InputError("--cavitation", cavitation, "needs --model finite")
    g = check_grid(grid, 200)  # ~40 Newton steps of 3 solves, and the capacity
    if groove:
        fd = grooves_feed(groove, feed, groove_angle, groove_width,
                          _supply_pressure(supply_pressure))
    else:
        fd = _feed(feed or "hmax", groove_angle or "90deg", groove_width or "0deg",
                   supply_pressure)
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
        if groove:
            raise InputError("--groove", groove[0], "needs the dimensional mode (its angle "
                             "is measured from the load)")
        if fd.kind == "groove":
            raise InputError("--feed", feed, "a groove needs the dimensional mode (its angle "
                             "is measured from the load)")
        if _parse_roughness(roughness) > 0.0:
            raise InputError("--roughness", roughness, "needs the dimensional mode (the "
                             "Raimondi–Boyd numbers are those of smooth surfaces)")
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
    surface = _surface(roughness, asperity_density_radius, asperity_ratio, pattern_ratio,
                       composite_modulus, boundary_friction)
    _dimensional_mode(journal_quantities(dims), model, cavitation, fd, g, speed_range, table,
                      as_json, surface)


def _dimensionless_mode(l_over_d, eccentricity, model, cavitation, fd, g, as_json) -> None:
    from crankfilm.film import steady
    from crankfilm.film.coefficients import dimensionless_coefficients

    steady.check_eccentricity(eccentricity)  # (0, EPS_MAX], and finite
    announce_compiling()
    out = steady.dimensionless(l_over_d, eccentricity, model, cavitation, fd, g)
    out.update(dimensionless_coefficients(l_over_d, eccentricity, model, cavitation, fd, g))
    if as_json:
        from crankfilm.results.finite import json_text

        typer.echo(json_text(out))
        return
    print_table("Raimondi–Boyd quantities", [
        *summary_rows(out, DIMENSIONLESS_ROWS),
        *[(f"{k} (x along the load)", f"{out[k]:.4g}", "") for k in out if k[:2] in
          ("K_", "B_")],
    ])


def _dimensional_mode(si, model, cavitation, fd, g, speed_range, table, as_json,
                      surface=None) -> None:
    from crankfilm.film import steady
    from crankfilm.film.bearing import cavitated_fraction, film_flows
    from crankfilm.film.coefficients import PAIRS, film_coefficients, speed_table, write_ross_table
    from crankfilm.film.journal import JournalBearing
    from crankfilm.units import to_cm3_per_h, to_mpa, to_um

    jb = JournalBearing(si["radius"], si["length"], si["clearance"], surface)
    speeds = _speed_range(speed_range) if table is not None else None  # before any work
    announce_compiling()
    eq = steady.equilibrium(jb, si["speed"], si["viscosity"], si["load"], model, cavitation,
                            fd, g)
    ld = eq.film.loads
    st = eq.film_frame_state(jb.clearance)
    co = film_coefficients(jb, g, st, si["speed"], si["viscosity"], eq.film, model, cavitation,
                           fd)
    # the film's one leakage: conserved by its balance, second order (film_flows)
    supply, leakage = film_flows(jb, g, st, si["speed"], si["viscosity"], eq.film, model, fd)
    out = {
        "eccentricity": eq.eccentricity,
        "attitude_deg": eq.attitude_deg,
        "min_film_um": to_um(ld.min_film),
        "max_pressure_MPa": to_mpa(ld.max_pressure),
        "power_W": ld.power,
        "leakage_cm3_per_h": to_cm3_per_h(leakage),
        "supply_cm3_per_h": to_cm3_per_h(supply),
        "cavitated_fraction": cavitated_fraction(eq.film),
        "stiffness_N_per_m": co.stiffness.tolist(),
        "damping_Ns_per_m": co.damping.tolist(),
        "friction_coefficient": eq.friction_coefficient,
        "contact_load_N": eq.contact_load_N,
        "hydrodynamic_load_N": eq.hydrodynamic_load_N,
    }
    if surface is not None:
        out["boundary_power_W"] = ld.boundary_power
        out["min_film_parameter"] = ld.min_film_parameter
    if table is not None:
        write_ross_table(table, speed_table(jb, si["viscosity"], si["load"], speeds, model,
                                            cavitation, fd, g))
    if as_json:
        from crankfilm.results.finite import json_text

        typer.echo(json_text(out))
        return
    print_table(f"Equilibrium under {si['load']:g} N ({model} model)", [
        *summary_rows(out, DIMENSIONAL_ROWS),
        *(summary_rows(out, CONTACT_ROWS) if surface is not None else []),
        *[(f"k_{p} (x along the load)", f"{co.stiffness.flat[i]:.4g}", "N/m")
          for i, p in enumerate(PAIRS)],
        *[(f"c_{p}", f"{co.damping.flat[i]:.4g}", "N s/m") for i, p in enumerate(PAIRS)],
    ])


def _parse_roughness(text: str) -> float:
    """σ [m] of ``--roughness`` (0: smooth), at most 10 µm (physical range)."""
    import numpy as np

    from crankfilm.config.quantity import parse_quantity

    sigma = parse_quantity(text, "m", "--roughness")
    if not np.isfinite(sigma) or sigma < 0.0:
        raise InputError("--roughness", text, "must be >= 0 (0: smooth surfaces)")
    if sigma > 10e-6:
        raise InputError("--roughness", text, "must be at most 10 um (physical range)")
    return float(sigma)


def _surface(roughness, density_radius, ratio, pattern, modulus, mu_b):
    """The :class:`~crankfilm.film.rough.Roughness` of the options, or None (smooth)."""
    import numpy as np

    from crankfilm.config.quantity import parse_quantity
    from crankfilm.film.rough import Roughness
    from crankfilm.film.rough import composite_modulus as e_prime

    sigma = _parse_roughness(roughness)
    if sigma == 0.0:
        return None
    e = e_prime(*_MODULI) if modulus is None else parse_quantity(modulus, "Pa",
                                                                  "--composite-modulus")
    if modulus is not None and not (np.isfinite(e) and 1e9 <= e <= 1e12):
        raise InputError("--composite-modulus", modulus, "must be in [1 GPa, 1000 GPa] "
                         "(physical range)")
    names = {"asperity_density_radius": "--asperity-density-radius",
             "asperity_ratio": "--asperity-ratio", "pattern_ratio": "--pattern-ratio",
             "composite_modulus": "--composite-modulus",
             "boundary_friction": "--boundary-friction"}
    try:
        return Roughness(sigma, float(density_radius), float(ratio), float(pattern), float(e),
                         float(mu_b))
    except InputError as exc:  # the option's name, not the field's
        raise InputError(names.get(exc.field, exc.field), exc.value, exc.why) from None


def _supply_pressure(text: str) -> float:
    """``--supply-pressure`` [Pa], gauge, in its physical range [0, 50 MPa]."""
    import numpy as np

    from crankfilm.config.quantity import parse_quantity

    p = parse_quantity(text, "Pa", "--supply-pressure")
    if not np.isfinite(p) or p < 0.0:
        raise InputError("--supply-pressure", text, "must be >= 0")
    if p > 50e6:
        raise InputError("--supply-pressure", text, "must be at most 50 MPa (physical range)")
    return float(p)


def _feed(kind: str, angle: str, width: str, pressure: str):
    """The feed of the options; a groove's angle is turned from the load (along -Y) to θ."""
    import numpy as np

    from crankfilm.config.quantity import parse_quantity
    from crankfilm.film.feed import Feed

    a = parse_quantity(angle, "rad", "--groove-angle")
    w = parse_quantity(width, "rad", "--groove-width")
    if not np.isfinite(w) or w < 0.0:
        raise InputError("--groove-width", width, "must be >= 0")
    # Physical ranges, as for the case fields (issue 11).
    for opt, v, text in (("--groove-angle", abs(a), angle), ("--groove-width", w, width)):
        if v > 2 * np.pi:
            raise InputError(opt, text, "must be at most 360 deg (physical range)")
    p = _supply_pressure(pressure)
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
    from crankfilm.config import field_check

    check = field_check("operating", "speed")[1]  # the case files' speed range
    if (why := check(lo) or check(hi)) is not None:
        raise InputError("--speed-range", text, why)
    return np.linspace(lo, hi, int(parts[2]))
