"""The skirt profile: barrel, taper and ovality added to the straight skirt's film.

With x′ from the piston top downwards and θ from +Y (the thrust side) around the piston,
the profile adds to the film thickness

    δ(θ, x′) = δ_c ((x′ - x_c)/ℓ_c)² + δ_t x′/L_p + δ_o (1 - cos 2θ)/2,

ℓ_c the distance from the crown x_c to the farther skirt end: the barrel's radius falls
parabolically by δ_c at that end, a taper opens the clearance by δ_t at the skirt bottom
(negative: a skirt wider at the bottom), and an ovality opens it by δ_o at the pin bosses
(θ = ±90°) while keeping the clearance C_p on the thrust sides. A straight cylinder
(all zero) is the paper's skirt.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from crankfilm.errors import InputError

__all__ = ["SkirtProfile"]


@dataclass(frozen=True)
class SkirtProfile:
    """Profile of the skirt (deviations from a straight cylinder), SI.

    Attributes
    ----------
    crown_height : float
        δ_c, the barrel's drop of radius from the crown to the farther end [m] (≥ 0).
    crown_position : float
        x_c, the crown's distance below the piston top [m].
    taper : float
        δ_t, the clearance opened at the skirt bottom against the top [m] (signed).
    ovality : float
        δ_o, the clearance opened at the pin bosses against the thrust sides [m] (≥ 0).
    skirt_length : float
        L_p [m].
    """

    crown_height: float = 0.0
    crown_position: float = 0.0
    taper: float = 0.0
    ovality: float = 0.0
    skirt_length: float = 1.0

    def __post_init__(self) -> None:
        for name in ("crown_height", "crown_position", "taper", "ovality", "skirt_length"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v)):
                raise InputError(name, v, "must be a finite length [m]")
        if self.skirt_length <= 0.0:
            raise InputError("skirt_length", self.skirt_length, "must be > 0 m")
        if self.crown_height < 0.0:
            raise InputError("crown_height", self.crown_height, "must be >= 0 m")
        if self.ovality < 0.0:
            raise InputError("ovality", self.ovality, "must be >= 0 m")
        if not 0.0 <= self.crown_position <= self.skirt_length:
            raise InputError("crown_position", self.crown_position,
                             f"must lie on the skirt, in [0, {self.skirt_length:g}] m")

    @property
    def straight(self) -> bool:
        """True for the straight cylinder (no profile)."""
        return self.crown_height == 0.0 and self.taper == 0.0 and self.ovality == 0.0

    @property
    def _reach(self) -> float:
        return max(self.crown_position, self.skirt_length - self.crown_position)

    def axial(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The axial part of δ and ∂δ/∂x′ at ``x`` [m, -]."""
        x = np.asarray(x, dtype=float)
        u = (x - self.crown_position) / self._reach
        d = self.crown_height * u * u + self.taper * x / self.skirt_length
        dd = 2.0 * self.crown_height * u / self._reach + self.taper / self.skirt_length
        return d, dd

    def circumferential(self, theta: np.ndarray) -> np.ndarray:
        """The ovality part of δ at ``theta`` (from +Y) [m]."""
        return 0.5 * self.ovality * (1.0 - np.cos(2.0 * np.asarray(theta, dtype=float)))

    def offset(self, theta: np.ndarray, x: np.ndarray) -> np.ndarray:
        """δ(θ, x′) on the outer product of ``theta`` [rad] and ``x`` [m], shape (n_θ, n_x) [m]."""
        return self.circumferential(theta)[:, None] + self.axial(x)[0][None, :]
