"""The strict quantity grammar: a number and a unit, of bounded length, nothing evaluated.

Every quantity a user types (case files, ``--set``, sweep files, CLI options) passes
:func:`parse_quantity`. The text must read::

    [sign] digits [. digits] [e|E [sign] 1-3 digits]  [unit]

where the unit is one or more unit names joined by ``*``, ``/``, ``·`` or a space, each
name optionally raised to a small whole power (``m^2``, ``m**2``, ``s^-1``). No
parentheses, no numbers inside the unit, no expressions. Only text that passed this
grammar is handed to pint, and only the unit part: the number is read by :func:`float`.

Rules kept the same everywhere:

- the text is at most :data:`MAX_LENGTH` characters;
- the number and the converted value must be finite (``nan``, ``inf``, ``1e999`` are
  refused);
- an angular quantity (target unit contains ``rad``) must name an angular unit
  (rpm, rev, rad, deg, turn, cycle, °). pint counts radians as dimensionless, so it
  would read ``60 Hz`` as 60 rad/s, not 60 rev/s, and a bare ``180`` as 180 rad: both are
  refused as ambiguous;
- the dimension is checked twice: pint's dimensionality (length, mass, time, ...), and
  the power of angle, which pint cannot see (to pint, ``rpm*deg`` is a speed, ``deg^2``
  an angle and ``rad*m`` a length). The angle power of a unit is the sum of the powers
  of its angular units (``/`` and ``^-1`` negating): the power of ``radian`` in pint's
  root units, where pint keeps radians apart (``rpm*deg`` -> rad²/s). It must equal the
  target's: +1 for a speed (rad/s) or an angle (rad), 0 for every other field.
"""

from __future__ import annotations

import math
import re
from functools import lru_cache
from typing import Any

from crankfilm.errors import InputError

__all__ = ["MAX_LENGTH", "dimension_words", "parse_quantity", "quantity_range"]

#: Longest quantity text accepted [characters].
MAX_LENGTH = 64
_NUMBER = r"[-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d{1,3})?"
_NAME = r"[A-Za-z][A-Za-z_]*"
_POWER = r"(?:(?:\^|\*\*)[-+]?\d)?"
_FACTOR = _NAME + _POWER
_UNIT = rf"{_FACTOR}(?:(?:\s*[*/]\s*|\s+){_FACTOR})*"
_GRAMMAR = re.compile(rf"^({_NUMBER})\s*({_UNIT})?$")
_NAMES = re.compile(_NAME)
# Each factor of a unit with the separator before it ("" for the first).
_FACTORS = re.compile(rf"(^|\s*[*/]\s*|\s+)({_FACTOR})")
# Spellings normalised before the grammar: micro signs, the middle dot, degree signs.
_SPELLINGS = (("µ", "u"), ("μ", "u"), ("·", "*"), ("°C", "degC"), ("°F", "degF"), ("°", "deg"))


def _shown(text: str) -> str:
    return text if len(text) <= 40 else f"{text[:37]}..."


def _split(text: str, field: str) -> tuple[float, str]:
    """(number, unit text) of ``text``, or an :class:`InputError` naming ``field``."""
    if len(text) > MAX_LENGTH:
        raise InputError(field, _shown(text), f"not a quantity: longer than {MAX_LENGTH} "
                         "characters (write a number and a unit, e.g. \"11 um\")")
    norm = text.strip()
    for a, b in _SPELLINGS:
        norm = norm.replace(a, b)
    m = _GRAMMAR.match(norm)
    if m is None:
        head = norm.split()[0] if norm.split() else ""
        if head.lstrip("+-").lower() in ("nan", "inf", "infinity", "∞"):
            raise InputError(field, _shown(text), "not a finite number")
        raise InputError(field, _shown(text), "not a quantity: write a number and a unit, "
                         'e.g. "11 um" or "5 mPa*s" (no expressions or parentheses)')
    number = float(m.group(1))
    if not math.isfinite(number):
        raise InputError(field, _shown(text), "not a finite number (out of range)")
    return number, m.group(2) or ""


@lru_cache(maxsize=512)
def _parse_units(unit_text: str):
    """pint's unit of ``unit_text``, cached: parsing units is most of the time validating a
    case takes (a case has some eighty fields, and a sweep validates hundreds of cases).
    A text that fails raises each time (exceptions are not cached)."""
    from crankfilm.units import registry

    return registry().parse_units(unit_text)


@lru_cache(maxsize=64)
def _need(unit: str) -> str:
    """What a value for the target ``unit`` needs, for the messages ("" for a pure number);
    cached: formatting a pint unit costs more than converting a value."""
    target = _parse_units(unit)
    return f"needs a unit convertible to {target:~P}" if not target.dimensionless else ""


@lru_cache(maxsize=512)
def _angle_power(unit: str) -> int:
    """The power of angle in the unit ``unit`` (text pint parses): that of ``radian`` in
    pint's root units, the sum of the powers of its angular units (``rpm*deg`` -> 2,
    ``deg/s`` -> 1, ``rpm/deg`` -> 0, ``m`` -> 0); cached like :func:`_parse_units`."""
    from crankfilm.units import registry

    ureg = registry()
    _, root = ureg.get_root_units(_parse_units(unit.replace("^", "**")))
    return round(dict(ureg.Quantity(1.0, root).unit_items()).get("radian", 0))


#: Words of pint's base dimensions, in the order they are written.
_DIMENSIONS = {"[mass]": "mass", "[length]": "length", "[time]": "time",
               "[temperature]": "temperature", "[current]": "current",
               "[substance]": "amount of substance", "[luminosity]": "luminosity"}
_SUPERSCRIPTS = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")
#: What a quantity of a dimension is called, by the dimension's words.
_KINDS = {"angle/time": "a speed", "angle": "an angle", "length": "a length", "mass": "a mass",
          "mass·length": "a mass × radius", "mass·length²": "a moment of inertia",
          "mass/(length·time²)": "a pressure", "mass/(length·time)": "a viscosity",
          "temperature": "a temperature", "mass·length/time²": "a force",
          "a pure number": "a pure number"}
#: The unit of the example in a message, by the SI unit (the SI unit where not listed).
_EXAMPLE_UNITS = {"rad/s": "rpm", "rad": "deg", "m": "mm", "Pa*s": "mPa*s", "Pa": "MPa",
                  "K": "degC", "dimensionless": ""}


def _power(name: str, n: int) -> str:
    return name if n == 1 else f"{name}{str(n).translate(_SUPERSCRIPTS)}"


@lru_cache(maxsize=512)
def dimension_words(unit: str) -> str:
    """The dimension of the unit ``unit`` in words, angle included: ``"angle²/time"`` for
    ``rpm*deg``, ``"mass/(length·time)"`` for ``Pa*s``, ``"a pure number"`` for ``percent``."""
    dims = dict(_parse_units(unit.replace("^", "**")).dimensionality.items())
    powers = [("angle", _angle_power(unit))]
    powers += [(w, round(dims.pop(d, 0))) for d, w in _DIMENSIONS.items()]
    powers += [(d.strip("[]"), round(n)) for d, n in sorted(dims.items())]
    up = "·".join(_power(w, n) for w, n in powers if n > 0)
    down = [_power(w, -n) for w, n in powers if n < 0]
    if not down:
        return up or "a pure number"
    below = down[0] if len(down) == 1 else f"({'·'.join(down)})"
    return f"{up or '1'}/{below}"


def _kind(unit: str) -> str:
    words = dimension_words(unit)
    return _KINDS.get(words, f"a quantity of dimension {words}")


def _example_unit(unit_text: str, unit: str, show: str) -> str:
    """The unit of the example that corrects ``unit_text``: the user's own unit without its
    angles where that is of the target's dimension (``um*deg`` -> ``um``), else ``show``
    or a usual unit of the target's."""
    if not _angle_power(unit):
        kept = "".join(m.group(1) + m.group(2) for m in _FACTORS.finditer(unit_text)
                       if not _angle_power(_NAMES.match(m.group(2)).group())).lstrip(" *")
        # "/s" (all that is left of "rad/s") is no unit: the grammar starts with a name
        same = kept[:1].isalpha() and (_parse_units(kept.replace("^", "**")).dimensionality
                                       == _parse_units(unit).dimensionality)
        if same:
            return kept
    return show or _EXAMPLE_UNITS.get(unit, unit)


def _angle_problem(number: float, unit_text: str, unit: str, show: str) -> str | None:
    """Why ``unit_text`` has the wrong power of angle for the target ``unit``, or None."""
    want, have = _angle_power(unit), _angle_power(unit_text)
    if have == want:
        return None
    if want and not any(_angle_power(name) for name in _NAMES.findall(unit_text)):
        units = "rpm, rev/s or rad/s" if _parse_units(unit).dimensionality else "deg or rad"
        return f"needs an angular unit, e.g. {units} (Hz, 1/s and bare numbers are ambiguous)"
    example = f"{number:.10g} {_example_unit(unit_text, unit, show)}".strip()
    return (f"not {_kind(unit)}: {unit_text} is {dimension_words(unit_text)}; "
            f'write e.g. "{example}"')


def _unit(unit_text: str, text: str, field: str):
    from crankfilm.units import pint_module

    pint = pint_module()
    for name in _NAMES.findall(unit_text):
        try:
            _parse_units(name)
        except (pint.errors.PintError, AttributeError, ValueError, TypeError):
            raise InputError(field, _shown(text), f"not a quantity: unknown unit {name!r}"
                             ) from None
    try:
        return _parse_units(unit_text.replace("^", "**"))
    except (pint.errors.PintError, AttributeError, ValueError, TypeError, SyntaxError) as exc:
        raise InputError(field, _shown(text), f"not a quantity ({type(exc).__name__})"
                         ) from None


def parse_quantity(text: Any, unit: str, field: str, show: str = "") -> float:
    """Convert ``text`` to a float in the SI unit ``unit``, by the strict grammar.

    Parameters
    ----------
    text
        A quantity such as ``"11 um"``, ``"5 mPa*s"`` or ``"3570 rpm"``; an int or float
        (from TOML) only when ``unit`` is dimensionless and not an angle.
    unit
        Target unit, e.g. ``"m"``, ``"Pa*s"``, ``"rad/s"``, ``"N"``; ``""`` or
        ``"dimensionless"`` for a pure number.
    field
        Name reported in the error message (``piston.clearance``, ``--speed``).
    show
        The unit of the example a message of the wrong dimension gives (the field's unit
        in case files, e.g. ``"um"``); by default a usual unit of the dimension.

    Returns
    -------
    float
        The finite magnitude in ``unit``.

    Raises
    ------
    InputError
        Naming ``field``, if the text breaks the grammar, names an unknown or ambiguous
        unit, has the wrong dimension or is not finite.
    """
    from crankfilm.units import pint_module, registry

    pint = pint_module()

    ureg = registry()
    target = _parse_units(unit or "dimensionless")
    angular = _angle_power(unit or "dimensionless") != 0
    need = _need(unit or "dimensionless")
    if isinstance(text, bool) or not isinstance(text, str | int | float):
        raise InputError(field, _shown(str(text)), "needs a number or a quantity with unit "
                         '(text such as "11 um")')
    if isinstance(text, int | float):
        if not math.isfinite(float(text)):
            raise InputError(field, text, "not a finite number")
        if angular:
            raise InputError(field, text, f"needs an angular unit, e.g. {text} deg "
                             "(Hz, 1/s and bare numbers are ambiguous)")
        if not target.dimensionless:
            raise InputError(field, text, need)
        return float(text)
    number, unit_text = _split(text, field)
    if not unit_text:
        if angular:
            raise InputError(field, _shown(text), "needs an angular unit, e.g. deg or rpm "
                             "(Hz, 1/s and bare numbers are ambiguous)")
        if not target.dimensionless:
            raise InputError(field, _shown(text), need)
        return number
    u = _unit(unit_text, text, field)
    try:
        q = ureg.Quantity(number, u)
        if q.dimensionless and not target.dimensionless:
            raise InputError(field, _shown(text), need)
        value = float(q.to(target).magnitude)
    except pint.errors.DimensionalityError:
        raise InputError(field, _shown(text), f"wrong dimension: {need or 'needs a pure number'}"
                         ) from None
    except pint.errors.OffsetUnitCalculusError:
        raise InputError(field, _shown(text), "an offset unit (degC, degF) must stand alone"
                         ) from None
    # pint converted the angles away (radians are dimensionless to it): count them.
    if (why := _angle_problem(number, unit_text, unit or "dimensionless", show)) is not None:
        raise InputError(field, _shown(text), why)
    if not math.isfinite(value):
        raise InputError(field, _shown(text), "not a finite number in SI units (out of range)")
    return value


def quantity_range(lo: float, hi: float, show: str, unit: str, *, positive: bool = True):
    """A check ``check(si_value) -> why | None`` for the physical range [lo, hi] ``show``.

    Parameters
    ----------
    lo, hi
        Bounds in the unit ``show`` (e.g. ``1, 500`` for ``"mm"``).
    show
        Unit the bounds and the message are in (``""`` for a pure number).
    unit
        SI unit of the value checked.
    positive
        Report values ``<= 0`` as "must be positive" (the bound then reads as the smallest
        value the model resolves).
    """
    from crankfilm.units import registry

    if show:
        ureg = registry()
        lo_si = float(ureg.Quantity(lo, show).to(unit).magnitude)
        hi_si = float(ureg.Quantity(hi, show).to(unit).magnitude)
    else:
        lo_si, hi_si = lo, hi
    span = f"[{lo:g}, {hi:g}]{' ' + show if show else ''}"

    def check(v: float) -> str | None:
        if not math.isfinite(v):
            return "not a finite number"
        if positive and v <= 0.0:
            return "must be positive"
        if lo == 0.0 and v < 0.0:
            return "must not be negative"
        # Bounds converted to SI may be off in the last bit: compare with a relative margin.
        if v < lo_si - 1e-12 * abs(lo_si) or v > hi_si + 1e-12 * abs(hi_si):
            return f"must be in {span} (physical range)"
        return None

    return check
