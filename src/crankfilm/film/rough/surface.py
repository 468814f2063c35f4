"""The surface pair of one film: roughness, asperities, elasticity, boundary friction.

One :class:`Roughness` per film (the skirt on the bore, each journal in its bushing). A
film without one (``None``), or with ``sigma = 0``, is smooth: its results are the smooth
model's exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from crankfilm.constants import BOUNDARY_SLIP_SPEED, PATTERN_RATIO_RANGE
from crankfilm.errors import InputError

__all__ = ["Roughness", "composite_modulus"]


def composite_modulus(e1: float, nu1: float, e2: float, nu2: float) -> float:
    """E′ = [(1 - ν₁²)/E₁ + (1 - ν₂²)/E₂]⁻¹ of two elastic surfaces [Pa].

    Parameters
    ----------
    e1, e2 : float
        Young's moduli of the two surfaces [Pa].
    nu1, nu2 : float
        Their Poisson ratios [-].
    """
    for name, v in (("modulus", e1), ("modulus", e2)):
        if not (math.isfinite(v) and v > 0.0):
            raise InputError(name, v, "must be a positive Young's modulus [Pa]")
    for v in (nu1, nu2):
        if not (math.isfinite(v) and 0.0 <= v < 0.5):
            raise InputError("poisson_ratio", v, "must be in [0, 0.5)")
    return 1.0 / ((1.0 - nu1**2) / e1 + (1.0 - nu2**2) / e2)


@dataclass(frozen=True)
class Roughness:
    """Rough surfaces of one film (Greenwood–Tripp asperities, Patir–Cheng flow).

    Attributes
    ----------
    sigma : float
        Composite r.m.s. roughness σ = (σ₁² + σ₂²)^½ [m]; 0: smooth surfaces.
    density_radius : float
        σβη, the asperity density η times summit radius β times σ [-].
    asperity_ratio : float
        σ/β [-].
    pattern_ratio : float
        Peklenik number γ, the ratio of the roughness correlation lengths along and
        across the sliding direction (1: isotropic, < 1 transverse ridges, > 1
        longitudinal ridges) [-].
    modulus : float
        Composite elastic modulus E′ [Pa].
    boundary_friction : float
        Coulomb coefficient μ_b of the asperity contacts [-].
    variance_ratio : float
        (σ₁² - σ₂²)/σ², surface 1 the moving one, in [-1, 1]: the weight of the
        shear-flow factor φ_s and of the shear-stress factor φ_fs (0: equally rough,
        the shear-flow term vanishes) [-].
    slip_speed : float
        Sliding speed below which the boundary friction is regularised,
        ``μ_b p_c tanh(u / slip_speed)`` [m/s].
    """

    sigma: float
    density_radius: float = 0.04
    asperity_ratio: float = 0.001
    pattern_ratio: float = 1.0
    modulus: float = 1.0e11
    boundary_friction: float = 0.1
    variance_ratio: float = 0.0
    slip_speed: float = BOUNDARY_SLIP_SPEED

    def __post_init__(self) -> None:
        checks = (
            ("roughness", self.sigma, self.sigma >= 0.0, "must be >= 0 m (0: smooth)"),
            ("asperity_density_radius", self.density_radius, self.density_radius > 0.0,
             "must be > 0"),
            ("asperity_ratio", self.asperity_ratio, 0.0 < self.asperity_ratio < 1.0,
             "must be in (0, 1)"),
            ("pattern_ratio", self.pattern_ratio,
             PATTERN_RATIO_RANGE[0] <= self.pattern_ratio <= PATTERN_RATIO_RANGE[1],
             f"must be in [{PATTERN_RATIO_RANGE[0]:.4g}, {PATTERN_RATIO_RANGE[1]:g}] (the "
             "Patir–Cheng tables)"),
            ("composite_modulus", self.modulus, self.modulus > 0.0, "must be > 0 Pa"),
            ("boundary_friction", self.boundary_friction, 0.0 <= self.boundary_friction < 1.0,
             "must be in [0, 1)"),
            ("variance_ratio", self.variance_ratio, -1.0 <= self.variance_ratio <= 1.0,
             "must be in [-1, 1]"),
            ("slip_speed", self.slip_speed, self.slip_speed > 0.0, "must be > 0 m/s"),
        )
        for name, value, ok, why in checks:
            if not (isinstance(value, (int, float)) and math.isfinite(value) and ok):
                raise InputError(name, value, why)

    @property
    def active(self) -> bool:
        """True for rough surfaces (σ > 0)."""
        return self.sigma > 0.0

    @property
    def k_prime(self) -> float:
        """K′ = (16√2/15) π (σβη)² √(σ/β) of the Greenwood–Tripp pressure [-]."""
        return 16.0 * math.sqrt(2.0) / 15.0 * math.pi * self.density_radius**2 * math.sqrt(
            self.asperity_ratio)

    @property
    def contact_scale(self) -> float:
        """K′E′, the asperity pressure per unit F_{5/2} [Pa]."""
        return self.k_prime * self.modulus

    @property
    def area_scale(self) -> float:
        """π² (σβη)², the real contact area fraction per unit F₂ [-]."""
        return math.pi**2 * self.density_radius**2


def is_rough(surface: Roughness | None) -> bool:
    """True when ``surface`` is given and rough (σ > 0)."""
    return surface is not None and surface.sigma > 0.0
