"""The discrete film problem and its solution: the data every film solver shares.

A leaf of :mod:`crankfilm.film`: the solvers (:mod:`~crankfilm.film.reynolds`,
:mod:`~crankfilm.film.jfo`), their twins and the multilevel start all import it, and it
imports none of them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

__all__ = ["METHODS", "Cavitation", "FilmProblem", "FilmSolution", "Method"]

Cavitation = Literal["reynolds", "gumbel"]
Method = Literal["direct", "sor"]

METHODS = ("direct", "sor")


@dataclass(frozen=True)
class FilmProblem:
    """One discrete film problem (all arrays SI, read-only by convention).

    Attributes
    ----------
    gt : ndarray, shape (n_t, n_a + 1)
        Conductance of the circumferential face between ``i`` and ``i + 1``
        [m^3 / (Pa s) per unit area scaling, consistent with ``f``].
    ga : ndarray, shape (n_t, n_a)
        Conductance of the axial face between ``j`` and ``j + 1``.
    f : ndarray, shape (n_f, n_t, n_a + 1)
        Source fields at the nodes [Pa * conductance units].
    p_lo, p_hi : ndarray, shape (n_t,)
        Edge pressures at ``j = 0`` and ``j = n_a`` [Pa], field 0 only.
    held : ndarray of bool, shape (n_t, n_a - 1)
        Interior nodes held at the supply pressure (oil feed).
    p_held : float or ndarray, shape (n_t, n_a - 1)
        The supply pressure of the held nodes [Pa] (default 0): one for all, or one per
        node (read where ``held``).
    """

    gt: np.ndarray
    ga: np.ndarray
    f: np.ndarray
    p_lo: np.ndarray
    p_hi: np.ndarray
    held: np.ndarray
    p_held: float | np.ndarray = 0.0

    @property
    def supplied(self) -> bool:
        """True when a held node is at a supply pressure other than 0."""
        if isinstance(self.p_held, float):  # one for all: the common case, asked every solve
            return bool(self.p_held != 0.0)
        return bool(np.any(np.asarray(self.p_held) != 0.0))

    def held_pressures(self) -> np.ndarray:
        """Supply pressure of the held nodes, in the order of ``p[:, 1:-1][held]`` [Pa]."""
        return np.broadcast_to(self.p_held, self.held.shape)[self.held]


@dataclass(frozen=True)
class FilmSolution:
    """Pressure fields of a solved film.

    Attributes
    ----------
    p : ndarray, shape (n_t, n_a + 1)
        Pressure of the actual state [Pa], edges included.
    dp : ndarray, shape (n_f - 1, n_t, n_a + 1)
        Pressure per unit of each velocity component on the same cavitation set.
    cavitated : ndarray of bool, shape (n_t, n_a - 1)
        Interior nodes where ``p`` is at the cavitation pressure (not held).
    iterations : int
        Active-set iterations (``direct``) or sweeps (``sor``).
    """

    p: np.ndarray
    dp: np.ndarray
    cavitated: np.ndarray
    iterations: int
