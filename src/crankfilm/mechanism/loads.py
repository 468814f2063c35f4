"""Newton–Euler loads of the piston and connecting rod (Theory, "Mechanism loads").

T = (T_x, T_y) is the force of the rod on the piston at the piston pin P;
S = (S_x, S_y) is the force of the rod on the crankshaft at the crank pin C.

- Piston, axial: m_p ẍ_P = −(p_cyl − p_case) A_p + F_f,X + T_x gives T_x.
- Rod: m_r a_G = −T − S and I_r β̈ = (P − G) × (−T) + (C − G) × (−S). With
  P − G = (l − l_g) e and C − G = −l_g e (e the unit vector C → P), eliminating S gives
  e × T = −(I_r β̈ + m_r l_g e × a_G)/l, hence T_y; then S = −T − m_r a_G.

The piston's lateral (secondary) motion is microns and is not fed back (Theory, "Mechanism loads");
T_y is what the piston film and the piston's own inertia must carry.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from crankfilm.mechanism import kinematics

__all__ = ["Mechanism", "MechanismLoads", "crank_pin_force", "crank_torque", "mechanism_loads"]


@dataclass(frozen=True)
class Mechanism:
    """The moving parts of the slider crank and the pressure behind the piston (SI).

    Attributes
    ----------
    crank
        Geometry and speed.
    piston_mass, piston_area
        m_p [kg] and A_p [m²].
    rod_mass, rod_inertia
        m_r [kg] and I_r about its centre of mass [kg·m²].
    case_pressure
        Shell pressure on the crankcase side of the piston, p_case [Pa] (absolute).
    """

    crank: kinematics.SliderCrank
    piston_mass: float
    piston_area: float
    rod_mass: float
    rod_inertia: float
    case_pressure: float


class _Pressure(Protocol):
    def p(self, phi: ArrayLike) -> NDArray: ...


@dataclass(frozen=True)
class MechanismLoads:
    """Pin forces at the crank angles of the call [N].

    Attributes
    ----------
    T_x, T_y
        Force of the rod on the piston, at the piston pin P [N].
    S_x, S_y
        Force of the rod on the crankshaft, at the crank pin C [N].
    """

    T_x: NDArray
    T_y: NDArray
    S_x: NDArray
    S_y: NDArray


def mechanism_loads(
    phi: ArrayLike,
    p_cyl: ArrayLike,
    mech: Mechanism,
    friction: ArrayLike = 0.0,
    motion: kinematics.Motion | None = None,
) -> MechanismLoads:
    """Pin forces T (on the piston) and S (on the crankshaft) from Newton–Euler.

    Pure and vectorised; with scalar ``phi``, ``p_cyl`` and ``friction`` it is cheap
    enough to call once per time step of a piston model.

    Parameters
    ----------
    phi
        Crank angle [rad].
    p_cyl
        Cylinder pressure at ``phi`` [Pa] (absolute; ``mech.case_pressure`` acts on the
        other side of the piston).
    mech
        Geometry, masses, inertias and speed.
    friction
        Axial skirt friction force on the piston F_f,X [N] (+X towards the head).
    motion
        Precomputed :func:`kinematics.motion` at ``phi``, to avoid recomputing it.

    Returns
    -------
    MechanismLoads
        T_x, T_y, S_x, S_y [N], broadcast over the inputs.
    """
    m = kinematics.motion(phi, mech.crank) if motion is None else motion
    p_gauge = np.asarray(p_cyl, dtype=float) - mech.case_pressure
    t_x = mech.piston_mass * m.a_P + p_gauge * mech.piston_area - np.asarray(friction, dtype=float)
    cb, sb = np.cos(m.beta), np.sin(m.beta)
    e_cross_aG = cb * m.a_Gy - sb * m.a_Gx
    # cos β > 0 always (l > r + |δ|), so this division is safe.
    rod_moment = mech.rod_inertia * m.beta_ddot + mech.rod_mass * mech.crank.rod_com * e_cross_aG
    t_y = (sb * t_x - rod_moment / mech.crank.rod_length) / cb
    s_x = -t_x - mech.rod_mass * m.a_Gx
    s_y = -t_y - mech.rod_mass * m.a_Gy
    return MechanismLoads(T_x=t_x, T_y=t_y, S_x=s_x, S_y=s_y)


def crank_pin_force(mech: Mechanism, pressure: _Pressure) -> Callable[[NDArray], NDArray]:
    """Crank-pin force S(φ) without piston friction, as ``phi [rad] -> (n, 2) [N]``.

    Parameters
    ----------
    mech
        The mechanism.
    pressure
        Cylinder pressure, anything with ``p(phi)`` [Pa] (a
        :class:`crankfilm.mechanism.gas.CylinderPressure`).
    """

    def pin_force(phi: NDArray) -> NDArray:
        phi = np.asarray(phi, dtype=float)
        f = mechanism_loads(phi, pressure.p(phi), mech)
        return np.stack([np.broadcast_to(f.S_x, phi.shape), np.broadcast_to(f.S_y, phi.shape)],
                        axis=-1)

    return pin_force


def crank_torque(phi: ArrayLike, s_x: ArrayLike, s_y: ArrayLike, r: float) -> NDArray:
    """Torque about +Z of the crank-pin force S on the crankshaft [N·m].

    M_z = x_C S_y − y_C S_x with C = r (cos φ, sin φ). For a compressor its cycle mean
    is negative: the motor supplies −M_z.

    Parameters
    ----------
    phi
        Crank angle [rad].
    s_x, s_y
        Crank-pin force on the crankshaft [N].
    r
        Crank radius [m].
    """
    phi = np.asarray(phi, dtype=float)
    return r * (np.cos(phi) * np.asarray(s_y) - np.sin(phi) * np.asarray(s_x))
