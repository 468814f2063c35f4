"""Option types the commands share: choices, journal sizes, the case argument and ``--set``.

The choices are enums built from the vocabularies of :mod:`crankfilm.constants` (each
written once there), so typer checks them and ``--help`` lists them. Numbers are typed
``int``/``float`` options with typer's ``min``/``max``. Quantities with units stay text,
parsed by crankfilm's strict quantity grammar (:func:`journal_quantities`), the grammar
and physical ranges of the case files. A value typer refuses becomes one line
``--option = value: why`` (:mod:`crankfilm.cli.usage`).

Kept light: importing this module must not import the solvers (``crankfilm --help``
starts in a tenth of a second).
"""

from __future__ import annotations

from enum import StrEnum
from typing import TYPE_CHECKING, Annotated

import typer

from crankfilm.constants import (
    BEARING_GRID,
    BEARING_MODELS,
    CAVITATION_MODELS,
    DYNAMIC_FEEDS,
    FEEDS,
    STEADY_CAVITATION_MODELS,
)
from crankfilm.errors import InputError

if TYPE_CHECKING:
    from crankfilm.config import Case
    from crankfilm.film.journal import Grid

__all__ = ["BearingModel", "CaseArg", "Cavitation", "DynamicFeed", "Feed", "SetOpt",
           "SteadyCavitation", "check_grid", "journal_quantities", "load_cli_case"]


def _choices(name: str, values: tuple[str, ...]) -> type[StrEnum]:
    """A string enum whose members are ``values`` (what typer offers as choices)."""
    return StrEnum(name, {v: v for v in values})


#: ``--model``, ``--bearing-model``: the journal-film models.
BearingModel = _choices("BearingModel", BEARING_MODELS)
#: ``--cavitation`` of the time-dependent films.
Cavitation = _choices("Cavitation", CAVITATION_MODELS)
#: ``--cavitation`` of the steady films (also the mass-conserving JFO condition).
SteadyCavitation = _choices("SteadyCavitation", STEADY_CAVITATION_MODELS)
#: ``--feed`` of the steady films.
Feed = _choices("Feed", FEEDS)
#: ``--feed`` of the dynamics.
DynamicFeed = _choices("DynamicFeed", DYNAMIC_FEEDS)

# Journal options shared by the bearing and orbit commands (text with units).
RadiusOpt = Annotated[str | None, typer.Option(help="Journal radius, e.g. 8mm.")]
LengthOpt = Annotated[str | None, typer.Option(help="Bearing length, e.g. 19.5mm.")]
ClearanceOpt = Annotated[str | None, typer.Option(help="Radial clearance, e.g. 11um.")]
ViscosityOpt = Annotated[str | None, typer.Option(help='Oil viscosity, e.g. "5 mPa*s".')]
SpeedOpt = Annotated[str | None, typer.Option(help="Shaft speed, e.g. 3570rpm.")]
GridOpt = Annotated[str, typer.Option(help="Grid NTHETAxNAXIAL.")]
#: The default journal --grid.
GRID = "x".join(map(str, BEARING_GRID))
JsonOpt = Annotated[bool, typer.Option("--json", help="Print one JSON object.")]

#: The case field whose unit and physical range each journal option shares.
_FIELDS = {"radius": ("main_bearing", "radius"), "length": ("main_bearing", "length"),
           "clearance": ("main_bearing", "clearance"), "viscosity": ("oil", "viscosity"),
           "speed": ("operating", "speed")}
#: Range of --load [N] (the film's capacity is checked against it separately).
LOAD_RANGE = (1e-3, 1e7)

CaseArg = Annotated[
    str | None,
    typer.Argument(
        help="Case file (TOML). Without it, the built-in baseline compressor.",
        show_default=False,
    ),
]
SetOpt = Annotated[
    list[str] | None,
    typer.Option(
        "--set",
        metavar="SECTION.FIELD=VALUE",
        help='Override one case field, with units: --set "piston.clearance=5 um". '
        "Repeatable; eccentric masses as eccentric_masses.NAME.FIELD.",
        show_default=False,
    ),
]


def load_cli_case(case: str | None, sets: list[str] | None) -> Case:
    """Load and validate the case named on the command line, with its ``--set`` overrides.

    Raises
    ------
    CaseError, InputError
        Turned into a message and a non-zero exit by the command group's guard.
    """
    from crankfilm.config import load_case

    return load_case(case, sets or [])


def journal_quantities(given: dict[str, str]) -> dict[str, float]:
    """Parse journal options given as text with units into SI, by the case files' rules.

    Keys among ``radius, length, clearance, viscosity, speed, load``. Each value passes
    the strict quantity grammar and the physical range of its case field
    (``main_bearing.radius``, ``oil.viscosity``, ...); the clearance obeys the same
    clearance-to-radius limit as the case files.
    """
    from crankfilm.config import clearance_problem, field_check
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


def check_grid(grid: str, solves: float) -> Grid:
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
