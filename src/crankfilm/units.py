"""Units at the input boundary: text with units in, SI floats out.

pint is used here and nowhere else; everything downstream is plain SI floats.
"""

from __future__ import annotations

import re
from functools import lru_cache

from crankfilm.errors import InputError


@lru_cache(maxsize=1)
def registry():
    """The shared pint registry (built lazily: it costs a few tenths of a second)."""
    import pint

    ureg = pint.UnitRegistry()
    ureg.define("rpm = revolution / minute")
    return ureg


_NUMBER_UNIT = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*)$")


def _parse(ureg, text: str):
    # "32.2 degC" must not be parsed as a product (offset units forbid it).
    m = _NUMBER_UNIT.match(text)
    if m and m.group(2):
        return ureg.Quantity(float(m.group(1)), m.group(2))
    return ureg.Quantity(text)


def parse_quantity(text: str | float | int, unit: str, field: str) -> float:
    """Convert ``text`` to a float in the SI unit ``unit``.

    Parameters
    ----------
    text
        A quantity such as ``"11 um"``, ``"5 mPa*s"`` or ``"3570 rpm"``. A bare number
        is accepted only when ``unit`` is dimensionless.
    unit
        Target unit, e.g. ``"m"``, ``"Pa*s"``, ``"rad/s"``, ``"N"``.
    field
        Name reported in the error message.

    Returns
    -------
    float
        Magnitude in ``unit``.

    Raises
    ------
    InputError
        If the text cannot be parsed or has the wrong dimension.
    """
    import pint

    ureg = registry()
    target = ureg.Unit(unit)
    if isinstance(text, int | float) and not isinstance(text, bool):
        if target.dimensionless:
            return float(text)
        raise InputError(field, text, f"needs a unit convertible to {target:~P}")
    try:
        q = _parse(ureg, str(text).strip().replace("µ", "u").replace("μ", "u"))
    except (pint.errors.PintError, AttributeError, TypeError, ValueError, SyntaxError,
            AssertionError) as exc:
        raise InputError(field, text, f"not a quantity ({exc.__class__.__name__})") from None
    if not isinstance(q, ureg.Quantity):
        q = ureg.Quantity(q)
    if q.dimensionless and not target.dimensionless:
        raise InputError(field, text, f"needs a unit convertible to {target:~P}")
    try:
        return float(q.to(target).magnitude)
    except pint.errors.DimensionalityError:
        raise InputError(
            field, text, f"wrong dimension: needs a unit convertible to {target:~P}"
        ) from None
