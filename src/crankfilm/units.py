"""Units: the shared pint registry (input side) and the output conversions (result side).

A leaf module: it imports nothing from crankfilm. pint is used here and in
:mod:`crankfilm.config.quantity` (the strict grammar that guards it, and the home of
``parse_quantity``), nowhere else; everything downstream is plain SI floats.

The conversions below are the only place the outputs leave SI: the summaries
(``summary.json``, ``sweep.csv``) report films in µm, pressures in MPa and flows in cm³/h,
and the figures and the report label clearances in µm and viscosities in mPa·s.
"""

from __future__ import annotations

from functools import lru_cache

__all__ = ["M3S_TO_CM3H", "M_TO_UM", "PAS_TO_MPAS", "PA_TO_MPA", "KG_TO_G", "registry",
           "summary_unit", "to_cm3_per_h", "to_mpa", "to_um"]

#: 1 m in µm.
M_TO_UM = 1e6
#: 1 Pa in MPa.
PA_TO_MPA = 1e-6
#: 1 m³/s in cm³/h.
M3S_TO_CM3H = 3.6e9
#: 1 Pa·s in mPa·s.
PAS_TO_MPAS = 1e3
#: 1 kg in g.
KG_TO_G = 1e3

#: Units of the summary numbers, by the suffix of their names (``power_W`` -> W).
_SUFFIX_UNITS = (("_cm3_per_h", "cm^3/h"), ("_um", "um"), ("_MPa", "MPa"), ("_W", "W"),
                 ("_s", "s"))


def to_um(x: float) -> float:
    """A length [m] in µm."""
    return float(x) * M_TO_UM


def to_mpa(p: float) -> float:
    """A pressure [Pa] in MPa."""
    return float(p) * PA_TO_MPA


def to_cm3_per_h(q: float) -> float:
    """A flow [m³/s] in cm³/h."""
    return float(q) * M3S_TO_CM3H


def summary_unit(name: str) -> str:
    """The unit of a summary number named ``name`` (``piston.power_W`` -> ``"W"``; ``"1"``
    for ratios, counts, flags and multipliers)."""
    return next((u for suffix, u in _SUFFIX_UNITS if name.endswith(suffix)), "1")


@lru_cache(maxsize=1)
def registry():
    """The shared pint registry (built lazily: it costs a few tenths of a second)."""
    import pint

    ureg = pint.UnitRegistry()
    ureg.define("rpm = revolution / minute")
    ureg.define("rev = revolution")  # "3 rev/s": the short name users write
    return ureg
