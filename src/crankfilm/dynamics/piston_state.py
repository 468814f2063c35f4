"""The piston's state and the inputs and outputs of its time steps (plain frozen data)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crankfilm.film.skirt import PistonFilm

__all__ = ["CycleInputs", "PistonState", "PistonStep"]


@dataclass(frozen=True)
class CycleInputs:
    """Everything the piston needs per time step that does not depend on its own motion.

    Arrays over the steps of one cycle (crank angles ``phi``, at the end of each step).
    ``T = T0 + F_f,X * dT`` because the mechanism loads are linear in the friction force.
    """

    phi: np.ndarray
    v_p: np.ndarray
    l_p: np.ndarray
    p_top: np.ndarray
    T0: np.ndarray
    dT: np.ndarray
    S0: np.ndarray
    dS: np.ndarray


@dataclass(frozen=True)
class PistonState:
    """Position (e_t, e_b) [m] and velocity [m/s] of the skirt axis.

    ``dv`` is the velocity change of the last step, used only to predict the next one;
    ``stiffness`` and ``friction_q`` are the film's ∂(F_h, M_h + M_f)/∂(e_t, e_b)
    [N/m, N] and ∂F_f,X/∂(e_t, e_b) [N/m] at the end of the last step (asperities
    excluded), used only in the next step's Newton matrix (None: not known, e.g. at the
    start of a revolution).
    """

    q: np.ndarray
    v: np.ndarray
    dv: np.ndarray | None = None
    stiffness: np.ndarray | None = None
    friction_q: np.ndarray | None = None

    @classmethod
    def at_rest(cls) -> PistonState:
        """Concentric and at rest (the start of the paper's procedure)."""
        return cls(np.zeros(2), np.zeros(2))


@dataclass(frozen=True)
class PistonStep:
    """Outputs of one time step (at its end)."""

    film: PistonFilm
    T: np.ndarray
    S: np.ndarray
    newton_iterations: int
