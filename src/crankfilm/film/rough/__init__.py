"""Rough surfaces in a film (Theory, "Mixed lubrication"): the sub-models every film shares.

* :mod:`~crankfilm.film.rough.surface`: the surface pair of one film (:class:`Roughness`);
* :mod:`~crankfilm.film.rough.asperity`: Greenwood–Tripp asperity contact (exact F_n);
* :mod:`~crankfilm.film.rough.flow_factors`: Patir–Cheng average-flow and shear factors;
* :mod:`~crankfilm.film.rough.profile`: the skirt's barrel, taper and ovality.

Each is pure functions on arrays and plain parameters; the films (skirt, journals) call
them with their own film thickness.
"""

from __future__ import annotations

from crankfilm.film.rough import flow_factors
from crankfilm.film.rough.asperity import (
    asperity_pressure,
    boundary_shear,
    contact_area_ratio,
    gt_integral,
    gt_integrals,
)
from crankfilm.film.rough.flow_factors import (
    mean_gap,
    pressure_flow_factors,
    shear_flow_factor,
    shear_stress_factors,
)
from crankfilm.film.rough.profile import SkirtProfile
from crankfilm.film.rough.surface import Roughness, composite_modulus

__all__ = [
    "Roughness",
    "SkirtProfile",
    "asperity_pressure",
    "boundary_shear",
    "composite_modulus",
    "contact_area_ratio",
    "flow_factors",
    "gt_integral",
    "gt_integrals",
    "mean_gap",
    "pressure_flow_factors",
    "shear_flow_factor",
    "shear_stress_factors",
]
