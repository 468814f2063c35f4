"""How the reproduction names its study points: the baseline's values, the paper's
symbols of the varied fields, and each point's label (``11 µm``, ``8 mPa·s``, ``×0.7``)."""

from __future__ import annotations

from functools import cache

from crankfilm.units import KG_TO_G, M_TO_UM, PAS_TO_MPAS

__all__ = ["MASS_SCALES", "SYMBOLS", "baseline", "baseline_value", "mass_factors",
           "point_label", "um_of"]

#: Factors of the mass study on the baseline's piston and rod masses and inertias.
MASS_SCALES = (0.7, 1.0, 1.3)


@cache
def baseline():
    """The built-in baseline case, as loaded (the studies vary it)."""
    from crankfilm.config import load_case

    return load_case(None, [])


def baseline_value(key: str) -> float:
    """The baseline's value of the dotted field ``key`` [SI]."""
    section, field = key.split(".")
    return float(getattr(getattr(baseline(), section), field))


def um_of(key: str) -> str:
    """The baseline's length ``key`` in µm, as text."""
    return f"{baseline_value(key) * M_TO_UM:g}"


#: The paper's symbol of each varied field.
SYMBOLS = {"piston.clearance": "C_p", "main_bearing.clearance": "C₁",
           "sub_bearing.clearance": "C₂", "oil.viscosity": "μ",
           "piston.roughness": "σ", "main_bearing.roughness": "σ", "sub_bearing.roughness": "σ"}


def mass_factors() -> str:
    """The mass study's factors as text (``×0.7, ×1, ×1.3``)."""
    return ", ".join(f"×{s:g}" for s in MASS_SCALES)


def point_label(value: float, field: str) -> str:
    """The label of a study point by the value of its varied ``field`` [SI]."""
    if field.endswith(("clearance", "roughness")):
        return f"{value * M_TO_UM:g} µm"
    if field.endswith("viscosity"):
        return f"{value * PAS_TO_MPAS:g} mPa·s"
    if field == "piston.mass":  # the mass study: the factor on the baseline
        return f"×{value / baseline_value(field):.2g}"
    if field.endswith("mass"):
        return f"{value * KG_TO_G:g} g"
    return f"{value:g}"
