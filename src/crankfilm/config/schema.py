"""The case schema: the sections of a case file as frozen SI dataclasses, validated by
pydantic from the raw TOML form (:data:`CASE`).

A section is a frozen standard dataclass of SI floats, ints, texts and tuples, declared
with the field kinds of :mod:`crankfilm.config.fields` (unit, range, default, description
and source of every field: :func:`field_table`). pydantic validates the raw form into it:
units converted with the strict grammar, ranges as ``Field`` constraints, choices as
``Literal``, unknown and missing fields. A dataclass built in code is not validated (sweeps
and tests build cases that break rules on purpose; :func:`crankfilm.config.validate`
lists what they break), so ``dataclasses.replace`` and attribute access work as on any
frozen dataclass; cases hash, compare and pickle by value.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Annotated, Any

from pydantic import ConfigDict, Field, TypeAdapter

from crankfilm.config.feeds import FeedList
from crankfilm.config.fields import (
    choice,
    feed_list,
    format_value,
    grid,
    number,
    path,
    quantity,
    resolve_types,
    section,
    text,
    whole,
)
from crankfilm.constants import (
    BEARING_GRID,
    BEARING_MODELS,
    CAVITATION_MODELS,
    COLLAPSE_FRACTION,
    FEEDS,
    GAS_MODELS,
    PATTERN_RATIO_RANGE,
    PISTON_GRID,
    STEPS_PER_CYCLE,
)

__all__ = ["FEED_CHOICES", "SECTIONS", "Bearing", "Case", "Crank", "Crankshaft",
           "EccentricMass", "Gas", "Numerics", "Oil", "Operating", "Piston", "Rod",
           "case_adapter", "field_check", "field_table", "spec"]


# --------------------------------------------------------------------------------------
# the sections

#: ``feed`` of a bearing: ``auto`` (the groove under jfo, none otherwise) or a feed.
FEED_CHOICES: tuple[str, ...] = ("auto", *FEEDS)

P, R = "paper", "representative"


# --------------------------------------------------------------------------------------
# the fields of a film's rough surfaces (piston and bearings; Theory, "Mixed lubrication").
# Each call makes a new dataclass field. The defaults are representative of a small hermetic
# compressor; the case-file reference ("Rough surfaces and skirt profile") gives their sources.


def _roughness(pair: str) -> Any:
    """σ [m] of the surface pair ``pair``; 0 switches contact and rough flow off."""
    return quantity("m", "um", (0, 5), f"composite r.m.s. roughness σ of {pair}; 0: smooth", R,
                    positive=False, default=0.3e-6)


def _density_radius() -> Any:
    """σβη [-] (Greenwood–Tripp)."""
    return number((1e-3, 0.5), "σβη: asperity density η × summit radius β × σ", R, default=0.04)


def _asperity_ratio() -> Any:
    """σ/β [-] (Greenwood–Tripp)."""
    return number((1e-5, 0.1), "σ/β: roughness over asperity summit radius", R, default=1e-3)


def _pattern_ratio() -> Any:
    """Peklenik γ [-] within the Patir–Cheng tables."""
    return number(PATTERN_RATIO_RANGE, "Peklenik number γ of the roughness; 1: isotropic", R,
                  default=1.0, span="[1/9, 9]")


def _modulus(surface: str, default: float) -> Any:
    """Young's modulus [Pa] of one surface."""
    return quantity("Pa", "GPa", (1, 1000), f"Young's modulus of the {surface}", R,
                    default=default)


def _poisson(surface: str, default: float) -> Any:
    """Poisson ratio [-] of one surface."""
    return number((0.0, 0.5), f"Poisson ratio of the {surface}", R, open_hi=True,
                  default=default)


def _composite_modulus() -> Any:
    """E′ [Pa], optional: None (absent) computes it from the moduli and Poisson ratios."""
    return quantity("Pa", "GPa", (1, 1000), "composite modulus E′ of the contact; default "
                    "from the moduli", R, default=None, unset="from the moduli")


def _boundary_friction() -> Any:
    """μ_b [-] of the asperity contacts."""
    return number((0.0, 1.0), "boundary friction coefficient μ_b of the asperities", R,
                  open_hi=True, default=0.1)


@section
class Operating:
    """Operating point."""

    speed: float = quantity("rad/s", "rpm", (10, 30000), "shaft speed ω", P)
    suction_pressure: float = quantity("Pa", "MPa", (1e-3, 50),
                                       "suction pressure p_s (absolute)", P)
    discharge_pressure: float = quantity("Pa", "MPa", (1e-3, 50),
                                         "discharge pressure p_d (absolute)", P)
    #: Optional: None (or absent from the file) means the suction pressure (a low-side shell).
    case_pressure: float = quantity("Pa", "MPa", (1e-3, 50),
                                    "shell pressure p_case (absolute); default p_s", R,
                                    default=None, unset="suction_pressure")

    def __post_init__(self) -> None:
        if self.case_pressure is None:
            object.__setattr__(self, "case_pressure", self.suction_pressure)


@section
class Gas:
    """Refrigerant and cylinder-pressure model (Theory, "Cylinder pressure")."""

    model: str = choice(GAS_MODELS, "cylinder-pressure model", R)
    refrigerant: str = text("refrigerant, a CoolProp fluid name", R)
    suction_temperature: float = quantity("K", "degC", (-150, 300),
                                          "suction gas temperature T_s (real-gas)", R,
                                          positive=False)
    polytropic_exponent: float = number((1.0, 2.0), "polytropic exponent n (polytropic)", R)
    clearance_volume_ratio: float = number((0.0, 1.0), "clearance volume / swept volume c_v",
                                           R, open_lo=True, open_hi=True)
    table: Path | None = path("measured p-phi CSV (table model): crank_angle_deg, p_cyl_Pa")


@section
class Oil:
    """Lubricant (isoviscous)."""

    viscosity: float = quantity("Pa*s", "mPa*s", (0.01, 1000), "dynamic viscosity μ", P)


@section
class Piston:
    """Ringless piston in its bore (Theory, "Skirt film")."""

    diameter: float = quantity("m", "mm", (1, 500), "piston diameter 2 R_p", R)
    skirt_length: float = quantity("m", "mm", (1, 500), "skirt length L_p", R)
    clearance: float = quantity("m", "um", (0.1, 5000), "radial clearance C_p", P)
    bore_length: float = quantity("m", "mm", (1, 1000),
                                  "bore length L_c, from the piston top at TDC", R)
    mass: float = quantity("kg", "g", (0.1, 1e5), "piston mass m_p", R)
    com_below_top: float = quantity("m", "mm", (0, 500), "centre of mass below the top a_g", R,
                                    positive=False)
    pin_below_top: float = quantity("m", "mm", (0, 500), "piston pin below the top a_pin", R,
                                    positive=False)
    inertia: float = quantity("kg*m^2", "kg*m^2", (1e-12, 10),
                              "moment of inertia about the centre of mass I_p", R)
    #: Optional: None (or absent from the file) means a fully flooded bore.
    wall_oil_film: float | None = quantity(
        "m", "um", (0.001, 5000), "oil layer on the bore wall (jfo skirt); default flooded", R,
        default=None, unset="flooded")
    roughness: float = _roughness("skirt and bore")
    asperity_density_radius: float = _density_radius()
    asperity_ratio: float = _asperity_ratio()
    pattern_ratio: float = _pattern_ratio()
    skirt_modulus: float = _modulus("skirt E_1", 110e9)
    skirt_poisson_ratio: float = _poisson("skirt ν_1", 0.26)
    bore_modulus: float = _modulus("bore E_2", 110e9)
    bore_poisson_ratio: float = _poisson("bore ν_2", 0.26)
    #: Optional: None (or absent from the file) means E′ from the moduli.
    composite_modulus: float | None = _composite_modulus()
    boundary_friction: float = _boundary_friction()
    crown_height: float = quantity("m", "um", (0, 1000), "barrel: radius drop δ_c from the "
                                   "crown to the farther skirt end", R,
                                   positive=False, default=0.0)
    #: Optional: None (or absent from the file) means the middle of the skirt.
    crown_position: float | None = quantity(
        "m", "mm", (0, 500), "barrel: crown x_c below the top; default mid-skirt", R,
        positive=False, default=None, unset="mid-skirt")
    taper: float = quantity("m", "um", (-1000, 1000), "taper δ_t: clearance added at the "
                            "skirt bottom (signed)", R,
                            positive=False, default=0.0)
    ovality: float = quantity("m", "um", (0, 1000), "ovality δ_o: clearance added at the "
                              "pin bosses", R, positive=False, default=0.0)

    @property
    def radius(self) -> float:
        """Piston radius R_p [m]."""
        return 0.5 * self.diameter

    @property
    def area(self) -> float:
        """Piston crown area A_p = π R_p² [m²]."""
        return math.pi * self.radius**2


@section
class Rod:
    """Connecting rod."""

    length: float = quantity("m", "mm", (1, 2000), "rod length l, pin to pin", R)
    mass: float = quantity("kg", "g", (0.1, 1e5), "rod mass m_r", R)
    com_from_crank_pin: float = quantity("m", "mm", (0, 2000),
                                         "centre of mass from the crank pin l_g", R,
                                         positive=False)
    inertia: float = quantity("kg*m^2", "kg*m^2", (1e-12, 10),
                              "moment of inertia about the centre of mass I_r", R)


@section
class Crank:
    """Crank throw."""

    radius: float = quantity("m", "mm", (0.5, 500), "crank radius r", R)
    pin_offset: float = quantity("m", "mm", (-500, 500), "piston-pin offset δ along Y", R,
                                 positive=False, default=0.0)


@section
class Crankshaft:
    """Rigid shaft + rotor; heights z upwards from its centre of mass O (Theory, "Crankshaft
    whirl")."""

    mass: float = quantity("kg", "kg", (1e-3, 1000), "mass of shaft + rotor M", R)
    transverse_inertia: float = quantity("kg*m^2", "kg*m^2", (1e-9, 100),
                                         "transverse inertia about O, I_t", R)
    polar_inertia: float = quantity("kg*m^2", "kg*m^2", (1e-9, 100), "polar inertia I_p", R)
    pin_height: float = quantity("m", "mm", (-5000, 5000), "crank-pin height z_pin", R,
                                 positive=False)


@section
class Bearing:
    """Journal bearing (used for ``main_bearing`` and ``sub_bearing``)."""

    radius: float = quantity("m", "mm", (0.5, 500), "journal radius R", R)
    length: float = quantity("m", "mm", (0.1, 2000), "bearing length L", R)
    clearance: float = quantity("m", "um", (0.1, 5000), "radial clearance C", P)
    height: float = quantity("m", "mm", (-5000, 5000), "height of the bearing centre z", R,
                             positive=False)
    feed: str = choice(FEED_CHOICES, "oil feed (auto: groove under jfo, else none)", R, "auto")
    groove_angle: float = quantity("rad", "deg", (-360, 360),
                                   "groove centre from +X, in the direction of rotation", R,
                                   positive=False, default=0.0)
    groove_width: float = quantity("rad", "deg", (0, 360), "groove width (feed = groove)",
                                   R, positive=False, default=math.radians(20.0))
    supply_pressure: float = quantity("Pa", "MPa", (0, 50),
                                      "oil supply pressure, gauge (above the crankcase)", R,
                                      positive=False, default=0.0)
    #: Optional: None (absent from the file) means the feed given by the four fields above.
    feeds: FeedList | None = feed_list(
        "oil feeds, any number, instead of feed, groove_*, supply_pressure: axial_groove "
        "angle from +X in the direction of rotation; journal_hole/slot angle on the journal "
        "at crank angle 0", R)
    roughness: float = _roughness("journal and bushing")
    asperity_density_radius: float = _density_radius()
    asperity_ratio: float = _asperity_ratio()
    pattern_ratio: float = _pattern_ratio()
    journal_modulus: float = _modulus("journal E_1", 170e9)
    journal_poisson_ratio: float = _poisson("journal ν_1", 0.28)
    bushing_modulus: float = _modulus("bushing E_2", 110e9)
    bushing_poisson_ratio: float = _poisson("bushing ν_2", 0.26)
    #: Optional: None (or absent from the file) means E′ from the moduli.
    composite_modulus: float | None = _composite_modulus()
    boundary_friction: float = _boundary_friction()


@section
class EccentricMass:
    """An unbalance on the crankshaft (crank web, balancer weight)."""

    name: str = text("name", R)
    mass_radius: float = quantity("kg*m", "kg*m", (1e-9, 10), "mass × radius m_i r_i", R)
    angle: float = quantity("rad", "deg", (-360, 360), "angle ψ_i ahead of the crank pin", R,
                            positive=False)
    height: float = quantity("m", "mm", (-5000, 5000), "height z_i", R, positive=False)


@section
class Numerics:
    """Solver settings (optional in the file; defaults are the baseline's)."""

    bearing_model: str = choice(BEARING_MODELS, "journal bearing model", R, BEARING_MODELS[0])
    cavitation: str = choice(CAVITATION_MODELS, "cavitation condition of every film (jfo: "
                             "mass-conserving, finite model, fed bearings)", R,
                             CAVITATION_MODELS[0])
    piston_cavitation: str = choice(("same", *CAVITATION_MODELS), "cavitation condition of "
                                    "the skirt film (same: numerics.cavitation)", R, "same")
    bearing_grid: tuple[int, int] = grid("journal grid, circumferential x axial", BEARING_GRID)
    piston_grid: tuple[int, int] = grid("piston grid, circumferential x axial", PISTON_GRID)
    steps_per_cycle: int = whole(36, "time steps per revolution", R, STEPS_PER_CYCLE)
    max_cycles: int = whole(2, "most revolutions to find each attracting periodic orbit", R, 30)
    orbit_tolerance: float = number(
        (0.0, 1.0), "distance to the periodic orbit at which Newton stops, fraction of "
        "clearance", R, open_lo=True, open_hi=True, default=1e-4)
    collapse_fraction: float = number((0.0, 1.0), "h_min / C that counts as film collapse", R,
                                      open_lo=True, open_hi=True, default=COLLAPSE_FRACTION)


#: Section name → dataclass, in file order. ``eccentric_masses`` is an array of tables.
SECTIONS: dict[str, type] = {
    "operating": Operating,
    "gas": Gas,
    "oil": Oil,
    "piston": Piston,
    "rod": Rod,
    "crank": Crank,
    "crankshaft": Crankshaft,
    "main_bearing": Bearing,
    "sub_bearing": Bearing,
    "eccentric_masses": EccentricMass,
    "numerics": Numerics,
}


@dataclass(frozen=True)
class Case:
    """A complete, validated compressor description in SI units."""

    __pydantic_config__ = ConfigDict(extra="forbid")

    name: Annotated[str, Field(strict=True, pattern=r"\S")]
    operating: Operating
    gas: Gas
    oil: Oil
    piston: Piston
    rod: Rod
    crank: Crank
    crankshaft: Crankshaft
    main_bearing: Bearing
    sub_bearing: Bearing
    eccentric_masses: tuple[EccentricMass, ...] = ()
    numerics: Numerics = dataclasses.field(default_factory=Numerics)


@cache
def case_adapter() -> TypeAdapter:
    """The pydantic validator of a whole case in raw form (context: ``base_dir`` of
    gas.table); built on first use, since building it takes tenths of a second."""
    for cls in SECTIONS.values():
        resolve_types(cls)
    return TypeAdapter(Case)


def spec(section_name: str, name: str) -> dict[str, Any]:
    """The metadata of the field ``section_name.name``."""
    return next(f.metadata for f in dataclasses.fields(SECTIONS[section_name])
                if f.name == name)


def field_check(section_name: str, name: str):
    """(SI unit, range check) of the case field ``section_name.name``, for CLI options.

    ``check(si_value)`` returns why the value breaks the field's rules, or None.
    """
    md = spec(section_name, name)
    return md["unit"], md["check"]


def _default_text(md: dict[str, Any], default: Any) -> str:
    if default is dataclasses.MISSING:
        return ""
    if default is None:
        return md.get("unset", "")
    return format_value(md, default)


def field_table() -> list[dict[str, str]]:
    """Every case field with its metadata, in file order: one row per section and field.

    Keys: ``section, field, unit`` (SI), ``show`` (the unit of files and ``case show``),
    ``default`` (as written in a file; empty when required), ``range``, ``description``,
    ``source``.
    """
    rows = []
    for section_name, cls in SECTIONS.items():
        for f in dataclasses.fields(cls):
            md = f.metadata
            rows.append({"section": section_name, "field": f.name, "unit": md["unit"],
                         "show": md["show"], "default": _default_text(md, f.default),
                         "range": md["span"], "description": md["doc"],
                         "source": md["source"]})
    return rows
