"""Units at the input boundary: text with units in, SI floats out.

pint is used here and in :mod:`crankfilm.config.quantity` (the strict grammar that guards
it, and the parser), nowhere else; everything downstream is plain SI floats.
"""

from __future__ import annotations

from functools import lru_cache

__all__ = ["registry"]


@lru_cache(maxsize=1)
def registry():
    """The shared pint registry (built lazily: it costs a few tenths of a second)."""
    import pint

    ureg = pint.UnitRegistry()
    ureg.define("rpm = revolution / minute")
    ureg.define("rev = revolution")  # "3 rev/s": the short name users write
    return ureg
