"""The comparison row every validation function returns, and the shared constants."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

__all__ = ["MU", "OMEGA", "Comparison"]

#: Speed [rad/s] and viscosity [Pa s] of the dimensional checks (the baseline's).
OMEGA = 3570 * 2 * np.pi / 60
MU = 5e-3


@dataclass(frozen=True)
class Comparison:
    """One computed number against its independent reference.

    ``kind`` says how ``error`` is measured: ``"rel"`` is ``|computed − reference| /
    |reference|``, ``"abs"`` is ``|computed − reference|`` in ``unit``. The comparison
    holds when ``error <= tolerance``.
    """

    group: str
    case: str
    quantity: str
    computed: float
    reference: float
    tolerance: float
    kind: Literal["rel", "abs"]
    source: str
    unit: str = ""

    @property
    def error(self) -> float:
        """Measured error, relative or absolute as ``kind`` says."""
        diff = abs(self.computed - self.reference)
        return diff / abs(self.reference) if self.kind == "rel" else diff

    @property
    def margin(self) -> float:
        """Tolerance left unused, ``tolerance − error`` (negative: the check fails)."""
        return self.tolerance - self.error

    @property
    def holds(self) -> bool:
        """Whether the error is within the tolerance."""
        return bool(self.error <= self.tolerance)

    def __str__(self) -> str:
        return (f"{self.group} / {self.case} / {self.quantity}: computed {self.computed:.6g}, "
                f"reference {self.reference:.6g}, {self.kind} error {self.error:.3g} "
                f"(tolerance {self.tolerance:g})")


# --------------------------------------------------------------------------------------
# steady bearings

