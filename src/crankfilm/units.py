"""Units: the shared pint registry (input side) and the output conversions (result side).

A leaf module: it imports nothing from crankfilm. pint is used here and in
:mod:`crankfilm.config.quantity` (the strict grammar that guards it, and the home of
``parse_quantity``), nowhere else; everything downstream is plain SI floats.

The conversions below are the only place the outputs leave SI: the summaries
(``summary.json``, ``sweep.csv``) report films in µm, pressures in MPa and flows in cm³/h,
and the figures and the report label clearances in µm and viscosities in mPa·s.
"""

from __future__ import annotations

import importlib
import sys
from functools import lru_cache
from types import ModuleType

__all__ = ["M3S_TO_CM3H", "M_TO_UM", "PAS_TO_MPAS", "PA_TO_MPA", "KG_TO_G", "pint_module",
           "registry", "summary_unit", "to_cm3_per_h", "to_mpa", "to_um"]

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


def pint_module() -> ModuleType:
    """pint, imported without dask: import pint only through this function.

    pint imports ``dask.base`` at its own import when dask is installed (for quantities
    that wrap dask arrays, which crankfilm never makes): some 0.15 s on every command
    that reads a case. pint asks ``importlib.util.find_spec("dask")``, which answers None
    while ``sys.modules["dask"]`` is None; the entry is removed right after, so dask
    imports as usual later (the sweeps use it); only a thread importing dask during that
    first import of pint would be refused. Where dask or pint is loaded already, this is a
    plain import.
    """
    if (pint := sys.modules.get("pint")) is not None:
        return pint
    if "dask" in sys.modules:
        return importlib.import_module("pint")
    sys.modules["dask"] = None  # type: ignore[assignment]
    try:
        return importlib.import_module("pint")
    finally:
        if sys.modules.get("dask", 0) is None:
            del sys.modules["dask"]


@lru_cache(maxsize=1)
def registry():
    """The shared pint registry, built on first use.

    pint's own disk cache (``cache_folder=":auto:"``, the user's cache folder) keeps its
    parsed unit definitions: parsing them is most of the cost of a registry (about 1 s
    against 0.15 s on a busy 2-core machine), paid on every command that reads a case.
    Where the cache cannot be written or read, the definitions are parsed afresh.
    """
    pint = pint_module()
    try:
        ureg = pint.UnitRegistry(cache_folder=":auto:")
    except Exception:  # an unwritable cache folder, a cache file cut short by another run
        ureg = pint.UnitRegistry()
    ureg.define("rpm = revolution / minute")
    ureg.define("rev = revolution")  # "3 rev/s": the short name users write
    return ureg
