"""What Newton shooting returns (:mod:`crankfilm.dynamics.shooting`): one revolution's
evaluation, a periodic orbit with its Floquet multipliers, and the search's result, the
orbits it found and, for a search that gave up, its last Newton matrix and residual."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["CycleEval", "Orbit", "ShootingResult", "floquet"]


def floquet(monodromy: np.ndarray) -> np.ndarray:
    """Eigenvalues of a monodromy matrix, largest magnitude first."""
    lam = np.linalg.eigvals(monodromy)
    return lam[np.argsort(-np.abs(lam), kind="stable")]


@dataclass(frozen=True)
class CycleEval:
    """One revolution of a model from a start vector.

    Attributes
    ----------
    start : ndarray, shape (n,)
        Start state x (scaled).
    end : ndarray, shape (n,)
        End state P(x) (scaled alike).
    orbit : ndarray, shape (steps, m)
        The orbit over the revolution, in fractions of the clearances.
    monodromy : ndarray, shape (n, n) or None
        ∂P/∂x, when the tangent was integrated.
    extra : Any
        The model's other outputs of the revolution.
    """

    start: np.ndarray
    end: np.ndarray
    orbit: np.ndarray
    monodromy: np.ndarray | None = None
    extra: Any = None

    @property
    def residual(self) -> float:
        """Largest component of P(x) - x (scaled units)."""
        return float(np.max(np.abs(self.end - self.start)))


@dataclass(frozen=True)
class Orbit:
    """A periodic orbit and its stability.

    Attributes
    ----------
    state : ndarray
        Start vector x* of the orbit (scaled).
    cycle : CycleEval
        The revolution from x* (with its monodromy matrix).
    multipliers : ndarray of complex
        Floquet multipliers, largest magnitude first.
    iterations : int
        Newton iterations that found it.
    correction : ndarray or None
        Newton's last correction ``(M - I)⁻¹ (x* - P(x*))``, within the tolerance.
    """

    state: np.ndarray
    cycle: CycleEval
    multipliers: np.ndarray
    iterations: int
    correction: np.ndarray | None = None

    @property
    def refined(self) -> np.ndarray:
        """``state`` moved by Newton's last correction: the orbit's start to second order
        in the correction (a coarse level's orbit, handed to the finer level)."""
        return self.state if self.correction is None else self.state + self.correction

    @property
    def max_multiplier(self) -> float:
        """Largest multiplier magnitude: below 1 for an attracting orbit."""
        return float(np.abs(self.multipliers[0]))

    @property
    def attracts(self) -> bool:
        """All multipliers inside the unit circle."""
        return self.max_multiplier < 1.0


@dataclass(frozen=True)
class ShootingResult:
    """Outcome of :func:`attracting_orbit`.

    Attributes
    ----------
    orbit : Orbit or None
        The attracting orbit (None if none was found).
    repelling : tuple of Orbit
        Periodic orbits found on the way that repel, in the order found.
    cycles : int
        Revolutions integrated, plain and with tangent.
    converged : bool
        An attracting orbit was found within the budget.
    residual : float
        ``max |P(x) - x|`` of the orbit's revolution; of a search that gave up, the
        smallest of all its revolutions (scaled units).
    message : str
        What happened, for the report.
    last_monodromy : ndarray or None
        The monodromy matrix of the last revolution integrated with tangent: Newton's
        (shooting) matrix is ``last_monodromy - I``. None if no revolution had one.
    """

    orbit: Orbit | None
    repelling: tuple[Orbit, ...] = ()
    cycles: int = 0
    converged: bool = False
    residual: float = float("inf")
    message: str = ""
    last_monodromy: np.ndarray | None = None

    @property
    def monodromy(self) -> np.ndarray | None:
        """The monodromy to report: the attracting orbit's when the search converged, else
        its last Newton matrix's (None without one)."""
        if self.converged and self.orbit is not None:
            return self.orbit.cycle.monodromy
        return self.last_monodromy

    @property
    def multipliers(self) -> np.ndarray | None:
        """The multipliers to report, largest magnitude first: the attracting orbit's when
        the search converged, else those of its last Newton matrix (None without one)."""
        if self.converged and self.orbit is not None:
            return self.orbit.multipliers
        return None if self.last_monodromy is None else floquet(self.last_monodromy)

    @property
    def max_multiplier(self) -> float | None:
        """Largest magnitude of :attr:`multipliers` (None without them)."""
        lam = self.multipliers
        return None if lam is None else float(np.abs(lam[0]))
