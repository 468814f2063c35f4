"""Compressor case files: TOML with units as text in, frozen SI dataclasses out.

A case file has the sections ``[operating]``, ``[gas]``, ``[oil]``, ``[piston]``,
``[rod]``, ``[crank]``, ``[crankshaft]``, ``[main_bearing]``, ``[sub_bearing]``,
``[[eccentric_masses]]`` and ``[numerics]``; every dimensional value is text with a unit
(``clearance = "11 um"``). Units are converted once, here, with
:func:`crankfilm.units.parse_quantity`; everything downstream is SI floats.

The field tables below (dataclass metadata) are the single source of truth for names,
units, ranges and documentation: parsing, validation, ``--set`` overrides and
``case show`` all read them.

Validation runs before any work and collects every problem into one
:class:`~crankfilm.errors.CaseError`, each line ``section.field = value: why``.
"""

from __future__ import annotations

import dataclasses
import json
import math
import tomllib
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from crankfilm.config.quantity import parse_quantity, quantity_range
from crankfilm.constants import (
    BEARING_GRID,
    BEARING_MODELS,
    CAVITATION_MODELS,
    COLLAPSE_FRACTION,
    GAS_MODELS,
    MAX_CLEARANCE_RATIO,
    PISTON_GRID,
    STEPS_PER_CYCLE,
)
from crankfilm.errors import CaseError, InputError

__all__ = [
    "BASELINE_NAME",
    "Bearing",
    "Case",
    "Crank",
    "Crankshaft",
    "EccentricMass",
    "Gas",
    "Numerics",
    "Oil",
    "Operating",
    "Piston",
    "Rod",
    "apply_overrides",
    "baseline_text",
    "case_to_text",
    "load_case",
    "validate",
]

BASELINE_NAME = "baseline"

#: Largest radial clearance / radius for which thin-film lubrication theory holds.

_MISSING = dataclasses.MISSING


# --------------------------------------------------------------------------------------
# field metadata helpers


def _between(lo: float, hi: float, *, open_lo: bool = False, open_hi: bool = False):
    lb, rb = "(" if open_lo else "[", ")" if open_hi else "]"

    def check(v: float) -> str | None:
        ok_lo = v > lo if open_lo else v >= lo
        ok_hi = v < hi if open_hi else v <= hi
        return None if ok_lo and ok_hi else f"must be in {lb}{lo:g}, {hi:g}{rb}"

    return check


def _at_least(n: int):
    def check(v: int) -> str | None:
        return None if v >= n else f"must be at least {n}"

    return check


def _grid_check(n: int):
    # The film solver's own rules (crankfilm.film.journal.Grid): an even number of circumferential
    # nodes, at least 8; at least n in each direction.
    def check(v: tuple[int, int]) -> str | None:
        if min(v) < n:
            return f"needs at least {n} nodes in each direction"
        if v[0] < 8 or v[0] % 2:
            return "needs an even number of circumferential nodes, at least 8"
        return None

    return check


def _q(unit: str, show: str, doc: str, rng: tuple[float, float], positive: bool = True,
       default: Any = _MISSING):
    """A dimensional field: stored in SI ``unit``, shown in ``show``, within ``rng`` [show].

    ``rng`` is the physical range the models are meant for (generous bounds: a value
    outside is a typo or a unit mistake, such as mm for um).
    """
    check = quantity_range(*rng, show, unit, positive=positive)
    md = {"kind": "quantity", "unit": unit, "show": show, "doc": doc, "check": check}
    return field(default=default, metadata=md)


def _num(doc: str, check, default: Any = _MISSING):
    md = {"kind": "quantity", "unit": "", "show": "", "doc": doc, "check": check}
    return field(default=default, metadata=md)


def _int(doc: str, check, default: Any = _MISSING):
    return field(default=default, metadata={"kind": "int", "doc": doc, "check": check})


def _choice(choices: tuple[str, ...], doc: str, default: Any = _MISSING):
    def check(v: str) -> str | None:
        return None if v in choices else f"must be one of {', '.join(choices)}"

    return field(default=default, metadata={"kind": "text", "doc": doc, "check": check})


def _text(doc: str, default: Any = _MISSING):
    def check(v: str) -> str | None:
        return None if v.strip() else "must not be empty"

    return field(default=default, metadata={"kind": "text", "doc": doc, "check": check})


def _grid(doc: str, default: tuple[int, int]):
    return field(default=default, metadata={"kind": "grid", "doc": doc, "check": _grid_check(4)})


def _path(doc: str):
    return field(default=None, metadata={"kind": "path", "doc": doc, "check": None})


# --------------------------------------------------------------------------------------
# the sections


@dataclass(frozen=True)
class Operating:
    """Operating point."""

    speed: float = _q("rad/s", "rpm", "shaft speed ω", (10, 30000))
    suction_pressure: float = _q("Pa", "MPa", "suction pressure p_s (absolute)", (1e-3, 50))
    discharge_pressure: float = _q("Pa", "MPa", "discharge pressure p_d (absolute)",
                                    (1e-3, 50))
    #: Optional: None (or absent from the file) means the suction pressure (a low-side shell).
    case_pressure: float = _q("Pa", "MPa", "shell pressure p_case (absolute); default p_s",
                              (1e-3, 50), default=None)

    def __post_init__(self) -> None:
        if self.case_pressure is None:
            object.__setattr__(self, "case_pressure", self.suction_pressure)


@dataclass(frozen=True)
class Gas:
    """Refrigerant and cylinder-pressure model (DESIGN.md §3)."""

    model: str = _choice(GAS_MODELS, "cylinder-pressure model")
    refrigerant: str = _text("refrigerant, a CoolProp fluid name")
    suction_temperature: float = _q("K", "degC", "suction gas temperature T_s (real-gas)",
                                     (-150, 300), positive=False)
    polytropic_exponent: float = _num("polytropic exponent n (polytropic)", _between(1.0, 2.0))
    clearance_volume_ratio: float = _num(
        "clearance volume / swept volume c_v", _between(0.0, 1.0, open_lo=True, open_hi=True)
    )
    table: Path | None = _path("measured p-phi CSV (table model): crank_angle_deg, p_cyl_Pa")


@dataclass(frozen=True)
class Oil:
    """Lubricant (isoviscous)."""

    viscosity: float = _q("Pa*s", "mPa*s", "dynamic viscosity μ", (0.01, 1000))


@dataclass(frozen=True)
class Piston:
    """Ringless piston in its bore (DESIGN.md §4)."""

    diameter: float = _q("m", "mm", "piston diameter 2 R_p", (1, 500))
    skirt_length: float = _q("m", "mm", "skirt length L_p", (1, 500))
    clearance: float = _q("m", "um", "radial clearance C_p", (0.1, 5000))
    bore_length: float = _q("m", "mm", "bore length L_c, from the piston top at TDC",
                            (1, 1000))
    mass: float = _q("kg", "g", "piston mass m_p", (0.1, 1e5))
    com_below_top: float = _q("m", "mm", "centre of mass below the top a_g", (0, 500),
                              positive=False)
    pin_below_top: float = _q("m", "mm", "piston pin below the top a_pin", (0, 500),
                              positive=False)
    inertia: float = _q("kg*m^2", "kg*m^2", "moment of inertia about the centre of mass I_p",
                        (1e-12, 10))

    @property
    def radius(self) -> float:
        """Piston radius R_p [m]."""
        return 0.5 * self.diameter

    @property
    def area(self) -> float:
        """Piston crown area A_p = π R_p² [m²]."""
        return math.pi * self.radius**2


@dataclass(frozen=True)
class Rod:
    """Connecting rod."""

    length: float = _q("m", "mm", "rod length l, pin to pin", (1, 2000))
    mass: float = _q("kg", "g", "rod mass m_r", (0.1, 1e5))
    com_from_crank_pin: float = _q("m", "mm", "centre of mass from the crank pin l_g",
                                   (0, 2000), positive=False)
    inertia: float = _q("kg*m^2", "kg*m^2", "moment of inertia about the centre of mass I_r",
                        (1e-12, 10))


@dataclass(frozen=True)
class Crank:
    """Crank throw."""

    radius: float = _q("m", "mm", "crank radius r", (0.5, 500))
    pin_offset: float = _q("m", "mm", "piston-pin offset δ along Y", (-500, 500),
                            positive=False, default=0.0)


@dataclass(frozen=True)
class Crankshaft:
    """Rigid shaft + rotor; heights z upwards from its centre of mass O (DESIGN.md §5)."""

    mass: float = _q("kg", "kg", "mass of shaft + rotor M", (1e-3, 1000))
    transverse_inertia: float = _q("kg*m^2", "kg*m^2", "transverse inertia about O, I_t",
                                   (1e-9, 100))
    polar_inertia: float = _q("kg*m^2", "kg*m^2", "polar inertia I_p", (1e-9, 100))
    pin_height: float = _q("m", "mm", "crank-pin height z_pin", (-5000, 5000),
                            positive=False)


@dataclass(frozen=True)
class Bearing:
    """Journal bearing (used for ``main_bearing`` and ``sub_bearing``)."""

    radius: float = _q("m", "mm", "journal radius R", (0.5, 500))
    length: float = _q("m", "mm", "bearing length L", (0.1, 2000))
    clearance: float = _q("m", "um", "radial clearance C", (0.1, 5000))
    height: float = _q("m", "mm", "height of the bearing centre z", (-5000, 5000),
                        positive=False)

    def span(self) -> tuple[float, float]:
        """Lowest and highest z of the bearing [m]."""
        return self.height - 0.5 * self.length, self.height + 0.5 * self.length


@dataclass(frozen=True)
class EccentricMass:
    """An unbalance on the crankshaft (crank web, balancer weight)."""

    name: str = _text("name")
    mass_radius: float = _q("kg*m", "kg*m", "mass × radius m_i r_i", (1e-9, 10))
    angle: float = _q("rad", "deg", "angle ψ_i ahead of the crank pin", (-360, 360),
                       positive=False)
    height: float = _q("m", "mm", "height z_i", (-5000, 5000), positive=False)


@dataclass(frozen=True)
class Numerics:
    """Solver settings (optional in the file; defaults are the baseline's)."""

    bearing_model: str = _choice(BEARING_MODELS, "journal bearing model", BEARING_MODELS[0])
    cavitation: str = _choice(CAVITATION_MODELS, "cavitation condition", CAVITATION_MODELS[0])
    bearing_grid: tuple[int, int] = _grid("journal grid, circumferential x axial", BEARING_GRID)
    piston_grid: tuple[int, int] = _grid("piston grid, circumferential x axial", PISTON_GRID)
    steps_per_cycle: int = _int("time steps per revolution", _at_least(36), STEPS_PER_CYCLE)
    max_cycles: int = _int("most revolutions to find each attracting periodic orbit",
                           _at_least(2), 30)
    orbit_tolerance: float = _num(
        "distance to the periodic orbit at which Newton stops, fraction of clearance",
        _between(0.0, 1.0, open_lo=True, open_hi=True),
        1e-4,
    )
    collapse_fraction: float = _num(
        "h_min / C that counts as film collapse",
        _between(0.0, 1.0, open_lo=True, open_hi=True),
        COLLAPSE_FRACTION,
    )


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

    name: str
    operating: Operating
    gas: Gas
    oil: Oil
    piston: Piston
    rod: Rod
    crank: Crank
    crankshaft: Crankshaft
    main_bearing: Bearing
    sub_bearing: Bearing
    eccentric_masses: tuple[EccentricMass, ...]
    numerics: Numerics


# --------------------------------------------------------------------------------------
# converting single values


def _convert(md: dict, value: Any, where: str, base_dir: Path | None) -> Any:
    kind = md["kind"]
    if kind == "quantity":
        return parse_quantity(value, md["unit"] or "dimensionless", where)
    if kind == "int":
        if isinstance(value, str):
            try:
                if len(value) > 16:
                    raise ValueError(value)
                value = int(value.strip())
            except ValueError:
                raise InputError(where, value, "must be a whole number") from None
        if isinstance(value, bool) or not isinstance(value, int):
            raise InputError(where, value, "must be a whole number")
        if abs(value) > 10**12:
            raise InputError(where, value, "must be a whole number below 10^12")
        return value
    if kind == "text":
        if not isinstance(value, str):
            raise InputError(where, value, "must be text (quoted)")
        return value
    if kind == "grid":
        parts = str(value).lower().replace(" ", "").split("x")
        if len(parts) != 2 or not all(p.isdigit() and p.isascii() and len(p) <= 9
                                      for p in parts):
            raise InputError(where, value, 'must be two whole numbers like "72x24"')
        return int(parts[0]), int(parts[1])
    if kind == "path":
        if not isinstance(value, str) or not value.strip():
            raise InputError(where, value, "must be a file path (quoted text)")
        p = Path(value).expanduser()
        if not p.is_absolute() and base_dir is not None:
            p = base_dir / p
        return p
    raise AssertionError(kind)  # pragma: no cover


def _affine(show: str, unit: str) -> tuple[float, float]:
    # SI = a * shown + b; b is non-zero only for offset units such as degC.
    b = parse_quantity(f"0 {show}", unit, show)
    return parse_quantity(f"1 {show}", unit, show) - b, b


def _format(md: dict, value: Any) -> str:
    """A value as it would be written in a case file (TOML right-hand side)."""
    kind = md["kind"]
    if kind == "quantity":
        if not md["unit"]:
            return f"{value:.10g}"
        a, b = _affine(md["show"], md["unit"])
        return json.dumps(f"{(value - b) / a:.10g} {md['show']}", ensure_ascii=False)
    if kind == "grid":
        return json.dumps(f"{value[0]}x{value[1]}", ensure_ascii=False)
    if kind == "int":
        return str(value)
    return json.dumps(str(value), ensure_ascii=False)


def _si_text(md: dict, value: Any) -> Any:
    """A value as exact SI text, for round trips of a :class:`Case` through raw form."""
    kind = md["kind"]
    if kind == "quantity":
        return f"{value!r} {md['unit']}" if md["unit"] else value
    if kind == "grid":
        return f"{value[0]}x{value[1]}"
    if kind == "path":
        return None if value is None else str(value)
    return value


# --------------------------------------------------------------------------------------
# raw (TOML) form → values


def _mass_label(i: int, entry: Any) -> str:
    name = entry.get("name") if isinstance(entry, dict) else None
    if isinstance(name, str) and name.strip() and "." not in name:
        return f"eccentric_masses.{name}"
    return f"eccentric_masses.{i}"


def _parse_table(
    cls: type, raw: Any, prefix: str, base_dir: Path | None, problems: list[InputError],
    shown: dict[str, str],
) -> dict[str, Any]:
    if not isinstance(raw, dict):
        problems.append(InputError(prefix, raw, "must be a table of fields"))
        return {}
    spec = {f.name: f for f in dataclasses.fields(cls)}
    for key, value in raw.items():
        if key not in spec:
            problems.append(
                InputError(f"{prefix}.{key}", value,
                           f"unknown field; {prefix.split('.')[0]} has {', '.join(spec)}")
            )
    values: dict[str, Any] = {}
    for name, f in spec.items():
        where = f"{prefix}.{name}"
        if name not in raw or raw[name] is None:
            if f.default is not _MISSING:
                values[name] = f.default
                continue
            unit = f.metadata.get("show")
            hint = f" [{unit}]" if unit else ""
            problems.append(InputError(where, "<missing>", f"required: {f.metadata['doc']}{hint}"))
            continue
        shown[where] = str(raw[name])
        try:
            values[name] = _convert(f.metadata, raw[name], where, base_dir)
        except InputError as exc:
            problems.append(exc)
    return values


def _parse(raw: dict, default_name: str, base_dir: Path | None):
    problems: list[InputError] = []
    shown: dict[str, str] = {}
    vals: dict[str, Any] = {}
    for key, value in raw.items():
        if key != "name" and key not in SECTIONS:
            problems.append(
                InputError(key, value if not isinstance(value, dict) else "[...]",
                           f"unknown section; expected {', '.join(SECTIONS)}")
            )
    name = raw.get("name", default_name)
    if not isinstance(name, str) or not name.strip():
        problems.append(InputError("name", name, "must be non-empty text"))
        name = default_name
    vals["name"] = name
    for section, cls in SECTIONS.items():
        if section == "eccentric_masses":
            entries = raw.get(section, [])
            if not isinstance(entries, list):
                problems.append(InputError(section, entries, "must be [[eccentric_masses]] tables"))
                entries = []
            vals[section] = [
                _parse_table(cls, e, _mass_label(i, e), base_dir, problems, shown)
                for i, e in enumerate(entries)
            ]
            continue
        if section not in raw:
            if all(f.default is not _MISSING for f in dataclasses.fields(cls)):
                vals[section] = {f.name: f.default for f in dataclasses.fields(cls)}
            else:
                problems.append(InputError(section, "<missing>", "required section"))
                vals[section] = {}
            continue
        vals[section] = _parse_table(cls, raw[section], section, base_dir, problems, shown)
    return vals, shown, problems


# --------------------------------------------------------------------------------------
# validation


def _check(vals: dict[str, Any], shown: dict[str, str]) -> list[InputError]:
    """Per-field ranges and the rules that tie fields together."""
    problems: list[InputError] = []

    def show(where: str, value: Any) -> str:
        return shown.get(where, str(value))

    def blame(where: str, value: Any, why: str) -> None:
        problems.append(InputError(where, show(where, value), why))

    def tables() -> Iterable[tuple[str, type, dict]]:
        for section, cls in SECTIONS.items():
            if section == "eccentric_masses":
                for i, e in enumerate(vals[section]):
                    yield _mass_label(i, e), cls, e
            else:
                yield section, cls, vals[section]

    for prefix, cls, table in tables():
        for f in dataclasses.fields(cls):
            check: Callable | None = f.metadata.get("check")
            v = table.get(f.name)
            if check is not None and v is not None:
                why = check(v)
                if why:
                    blame(f"{prefix}.{f.name}", v, why)
    bad = {p.field for p in problems}

    def get(*paths: str) -> list[Any] | None:
        """Values at ``section.field`` paths, or None if any is absent or already wrong."""
        out = []
        for p in paths:
            section, name = p.split(".")
            v = vals[section].get(name)
            if v is None or p in bad:
                return None
            out.append(v)
        return out

    _geometry_rules(get, blame)
    _shaft_rules(get, blame)
    _size_rules(get, show, problems)
    _gas_rules(vals, get, blame, bad)

    names = [e.get("name") for e in vals["eccentric_masses"]]
    for i, n in enumerate(names):
        if n is not None and n in names[:i]:
            blame(f"eccentric_masses.{i}.name", n, "duplicate name; names must be unique")
    return problems


def clearance_problem(clearance: float, radius: float) -> str | None:
    """Why a radial clearance is too large for thin-film theory at ``radius``, or None.

    The one rule for every film (piston, bearings) in case files and on the command line:
    C / R <= :data:`MAX_CLEARANCE_RATIO`. Both in [m].
    """
    if clearance / radius > MAX_CLEARANCE_RATIO:
        return (f"must be small against the radius: C/R = {clearance / radius:.3g} > "
                f"{MAX_CLEARANCE_RATIO:g}")
    return None


def field_check(section: str, name: str) -> tuple[str, Callable[[float], str | None]]:
    """(SI unit, range check) of the case field ``section.name``, for CLI options."""
    f = next(f for f in dataclasses.fields(SECTIONS[section]) if f.name == name)
    return f.metadata["unit"], f.metadata["check"]


def _mm(x: float) -> str:
    return f"{x * 1e3:.4g} mm"


def _geometry_rules(get, blame) -> None:
    from crankfilm.mechanism import kinematics
    if v := get("crank.radius", "rod.length", "crank.pin_offset"):
        r, l_rod, delta = v
        if l_rod <= r + abs(delta):
            blame("rod.length", l_rod,
                  f"must exceed crank radius + |pin offset| = {_mm(r + abs(delta))} (l > r)")
        elif v2 := get("piston.bore_length"):
            s_max = kinematics.stroke(r, l_rod, delta)
            if v2[0] <= s_max:
                blame("piston.bore_length", v2[0],
                      f"must be longer than the stroke {_mm(s_max)}, or the piston top "
                      "leaves the bore")
            elif (v3 := get("piston.skirt_length")) and v3[0] > v2[0]:
                # bore_length is measured from the piston top at TDC: a longer skirt sticks
                # out of the bore even at TDC, its lower end swinging free of any film.
                blame("piston.skirt_length", v3[0],
                      f"must fit in the bore: longer than bore_length = {_mm(v2[0])}")
    if (v := get("piston.clearance", "piston.diameter")) and (
            why := clearance_problem(v[0], 0.5 * v[1])):
        blame("piston.clearance", v[0], why)
    for b in ("main_bearing", "sub_bearing"):
        if (v := get(f"{b}.clearance", f"{b}.radius")) and (why := clearance_problem(*v)):
            blame(f"{b}.clearance", v[0], why)
    for name in ("com_below_top", "pin_below_top"):
        if v := get(f"piston.{name}", "piston.skirt_length"):
            if v[0] > v[1]:
                blame(f"piston.{name}", v[0],
                      f"must lie on the skirt, within skirt_length = {_mm(v[1])}")
    if (v := get("rod.com_from_crank_pin", "rod.length")) and v[0] > v[1]:
        blame("rod.com_from_crank_pin", v[0], f"must lie on the rod, within length = {_mm(v[1])}")
    if (v := get("operating.discharge_pressure", "operating.suction_pressure")) and v[0] <= v[1]:
        blame("operating.discharge_pressure", v[0],
              f"must exceed suction_pressure = {v[1] / 1e6:.4g} MPa")


def _size_rules(get, show, problems: list[InputError]) -> None:
    """Grids and step counts whose memory or time is beyond the limits (crankfilm.config.limits)."""
    from crankfilm.config import limits
    v = get("numerics.piston_grid", "numerics.bearing_grid", "numerics.steps_per_cycle",
            "numerics.max_cycles")
    if v is None:
        return
    pg, bg, steps, cycles = v
    for where, grid, films in (("numerics.piston_grid", pg, 1),
                               ("numerics.bearing_grid", bg, 2)):
        est = limits.Estimate(films * limits.film_memory(grid), 0.0)
        if (p := limits.size_problem(where, show(where, grid), est)) is not None:
            problems.append(p)
            return
    # Blame the grids if the baseline's 360 steps x 30 cycles would already be too long.
    at_baseline = limits.run_estimate(pg, bg, 360, 30)
    if limits.size_problem("", "", at_baseline) is not None:
        where = "numerics.bearing_grid"
        p = limits.size_problem(where, show(where, bg), at_baseline)
    else:
        where = "numerics.steps_per_cycle"
        p = limits.size_problem(where, f"{steps} (x {cycles} cycles)",
                                limits.run_estimate(pg, bg, steps, cycles))
    if p is not None:
        problems.append(p)


def _shaft_rules(get, blame) -> None:
    spans = {}
    for b in ("main_bearing", "sub_bearing"):
        if v := get(f"{b}.height", f"{b}.length"):
            spans[b] = (v[0] - 0.5 * v[1], v[0] + 0.5 * v[1])

    def text(span: tuple[float, float]) -> str:
        return f"{_mm(span[0])} to {_mm(span[1])}"

    if len(spans) == 2:
        (a0, a1), (b0, b1) = spans["main_bearing"], spans["sub_bearing"]
        if a0 < b1 and b0 < a1:
            blame("sub_bearing.height", get("sub_bearing.height")[0],
                  f"sub bearing (z = {text(spans['sub_bearing'])}) overlaps the main bearing "
                  f"(z = {text(spans['main_bearing'])})")
    if v := get("crankshaft.pin_height"):
        for b, (lo, hi) in spans.items():
            if lo <= v[0] <= hi:
                blame("crankshaft.pin_height", v[0],
                      f"lies inside the {b.replace('_', ' ')} (z = {text((lo, hi))})")


def _gas_rules(vals, get, blame, bad: set[str]) -> None:
    gas = vals["gas"]
    model = gas.get("model")
    fluid = None
    # Only the real-gas model uses the refrigerant; importing CoolProp costs ~2 s, so
    # polytropic and table cases do not pay for it.
    if model == "real-gas" and (v := get("gas.refrigerant")):
        import CoolProp.CoolProp as CP

        try:
            CP.get_fluid_param_string(v[0], "CAS")
            fluid = v[0]
        except ValueError:
            blame("gas.refrigerant", v[0], "not a fluid CoolProp knows (e.g. R134a, R600a, R290)")
    if model == "table":
        if gas.get("table") is None and "gas.table" not in bad:
            blame("gas.table", "<missing>", "required by the table model: a p-phi CSV file")
        elif v := get("gas.table"):
            from crankfilm.mechanism.gas import read_pressure_table

            try:
                read_pressure_table(v[0])
            except InputError as exc:
                blame("gas.table", exc.value, exc.why)
        return
    p = get("operating.suction_pressure", "operating.discharge_pressure")
    if p is None or p[1] <= p[0]:
        return
    p_s, p_d = p
    ratio = None  # rho_d / rho_s of the compression curve
    if model == "polytropic" and (v := get("gas.polytropic_exponent")):
        ratio = (p_d / p_s) ** (1.0 / v[0])
    elif model == "real-gas" and fluid and (v := get("gas.suction_temperature")):
        t_s = v[0]
        t_min, t_max = CP.PropsSI("Tmin", fluid), CP.PropsSI("Tmax", fluid)
        if not t_min < t_s < t_max:
            blame("gas.suction_temperature", t_s,
                  f"outside CoolProp's range for {fluid}: {t_min - 273.15:.4g} to "
                  f"{t_max - 273.15:.4g} degC")
            return
        if p_s < CP.PropsSI("pcrit", fluid):
            t_sat = CP.PropsSI("T", "P", p_s, "Q", 1, fluid)
            if t_s <= t_sat:
                blame("gas.suction_temperature", t_s,
                      f"suction gas must be superheated vapour: above the saturation "
                      f"temperature {t_sat - 273.15:.4g} degC of {fluid} at p_s")
                return
        try:
            rho_s = CP.PropsSI("D", "P", p_s, "T", t_s, fluid)
            s_1 = CP.PropsSI("S", "P", p_s, "T", t_s, fluid)
            ratio = CP.PropsSI("D", "P", p_d, "S", s_1, fluid) / rho_s
        except ValueError as exc:
            blame("operating.discharge_pressure", p_d,
                  f"CoolProp cannot follow the isentrope of {fluid} to it: {exc}")
            return
    # The clearance gas must re-expand to p_s before BDC, or nothing is delivered.
    if ratio is not None and (v := get("gas.clearance_volume_ratio")):
        c_v = v[0]
        if c_v * ratio >= 1.0 + c_v:
            blame("gas.clearance_volume_ratio", c_v,
                  f"too large: the clearance gas re-expands past BDC and no gas is delivered "
                  f"(needs c_v < {1.0 / (ratio - 1.0):.3g} at p_d/p_s = {p_d / p_s:.3g})")


# --------------------------------------------------------------------------------------
# public API


def baseline_text() -> str:
    """The commented TOML text of the baseline case shipped with crankfilm."""
    return resources.files("crankfilm.config").joinpath("data/baseline.toml").read_text("utf-8")


def _read_raw(path: str | Path | None) -> tuple[dict, str, Path | None]:
    if path is None:
        text, name, base = baseline_text(), BASELINE_NAME, None
    else:
        from crankfilm.textfiles import read_text

        p = Path(path)
        text, name, base = read_text(p, "CASE", "case file"), p.stem, p.resolve().parent
    try:
        return tomllib.loads(text), name, base
    except tomllib.TOMLDecodeError as exc:
        raise InputError("CASE", str(path or BASELINE_NAME), f"not valid TOML: {exc}") from None
    except RecursionError:  # tomllib recurses once per level of nested arrays or tables
        raise InputError("CASE", str(path), "not valid TOML for a case: nested too deeply"
                         ) from None


def _set_raw(raw: dict, overrides: Iterable[str], problems: list[InputError]) -> None:
    """Write ``section.field=value`` texts into the raw TOML dict, in place."""
    for item in overrides:
        key, sep, value = item.partition("=")
        key, value = key.strip(), value.strip()
        parts = key.split(".")
        if not sep or len(parts) not in (2, 3) or not all(parts):
            problems.append(InputError("--set", item, "expected section.field=value, e.g. "
                                       '"piston.clearance=5 um"'))
            continue
        section = parts[0]
        if section not in SECTIONS or (len(parts) == 3) != (section == "eccentric_masses"):
            problems.append(InputError(
                "--set", item,
                f"unknown section {section!r}; expected {', '.join(SECTIONS)} "
                "(eccentric masses as eccentric_masses.NAME.field)"))
            continue
        name = parts[-1]
        cls = SECTIONS[section]
        spec = {f.name: f for f in dataclasses.fields(cls)}
        if name not in spec:
            problems.append(
                InputError(key, value, f"unknown field; {section} has {', '.join(spec)}")
            )
            continue
        if spec[name].metadata["kind"] == "path" and value:
            value = str(Path(value).expanduser().resolve())  # relative to where --set was typed
        if section == "eccentric_masses":
            entries = raw.get(section, [])
            target = next(
                (e for i, e in enumerate(entries)
                 if isinstance(e, dict) and parts[1] in (e.get("name"), str(i))),
                None,
            )
            if target is None:
                known = [e.get("name") for e in entries if isinstance(e, dict)]
                problems.append(InputError(key, value, f"no eccentric mass {parts[1]!r}; have "
                                           f"{', '.join(map(str, known)) or 'none'}"))
                continue
            target[name] = value
        else:
            table = raw.setdefault(section, {})
            if isinstance(table, dict):
                table[name] = value


def _build(vals: dict[str, Any]) -> Case:
    kw: dict[str, Any] = {"name": vals["name"]}
    for section, cls in SECTIONS.items():
        if section == "eccentric_masses":
            kw[section] = tuple(cls(**e) for e in vals[section])
        else:
            kw[section] = cls(**vals[section])
    return Case(**kw)


def _from_raw(raw: dict, overrides: Iterable[str], name: str, base_dir: Path | None) -> Case:
    problems: list[InputError] = []
    _set_raw(raw, overrides, problems)
    vals, shown, parse_problems = _parse(raw, name, base_dir)
    problems += parse_problems
    problems += _check(vals, shown)
    if problems:
        raise CaseError(problems, vals["name"])
    return _build(vals)


def load_case(path: str | Path | None = None, overrides: Iterable[str] = ()) -> Case:
    """Read, override and validate a case file.

    Parameters
    ----------
    path
        TOML case file; None loads the shipped baseline. A relative ``gas.table`` path is
        taken relative to the case file.
    overrides
        ``section.field=value`` texts applied before validation, e.g.
        ``"piston.clearance=5 um"`` or ``"eccentric_masses.balancer.angle=170 deg"``.

    Returns
    -------
    Case
        The validated case in SI units.

    Raises
    ------
    CaseError
        Listing every problem, one ``section.field = value: why`` per line.
    InputError
        If the file is missing or is not TOML.
    """
    raw, name, base = _read_raw(path)
    return _from_raw(raw, overrides, name, base)


def _to_raw(case: Case) -> dict:
    raw: dict[str, Any] = {"name": case.name}
    for section in SECTIONS:
        obj = getattr(case, section)
        items = obj if section == "eccentric_masses" else [obj]
        tables = [
            {f.name: _si_text(f.metadata, getattr(o, f.name)) for f in dataclasses.fields(o)}
            for o in items
        ]
        raw[section] = tables if section == "eccentric_masses" else tables[0]
    return raw


def apply_overrides(case: Case, overrides: Iterable[str]) -> Case:
    """A copy of ``case`` with ``section.field=value`` overrides applied and validated.

    Parameters
    ----------
    case
        Starting case.
    overrides
        Texts as for :func:`load_case`, e.g. ``["oil.viscosity=8 mPa*s"]``.

    Raises
    ------
    CaseError
        If an override is malformed or the result breaks a rule.
    """
    return _from_raw(_to_raw(case), overrides, case.name, None)


def validate(case: Case) -> None:
    """Check a :class:`Case` built in code against every rule of the case files.

    Raises
    ------
    CaseError
        Listing every problem.
    """
    _from_raw(_to_raw(case), (), case.name, None)


def case_to_text(case: Case) -> str:
    """The resolved case as TOML, values in readable units, one comment per field.

    The text loads back with :func:`load_case` to the same case (to 10 significant
    digits).
    """
    lines = [f"# crankfilm case {case.name!r}, resolved (all defaults and overrides applied)",
             f"name = {json.dumps(case.name, ensure_ascii=False)}"]
    for section in SECTIONS:
        obj = getattr(case, section)
        items = obj if section == "eccentric_masses" else [obj]
        for o in items:
            lines.append("")
            lines.append(f"[[{section}]]" if section == "eccentric_masses" else f"[{section}]")
            for f in dataclasses.fields(o):
                value = getattr(o, f.name)
                if value is None:
                    lines.append(f"# {f.name} = (not set)  # {f.metadata['doc']}")
                    continue
                lhs = f"{f.name} = {_format(f.metadata, value)}"
                lines.append(f"{lhs:<40} # {f.metadata['doc']}")
    return "\n".join(lines) + "\n"
