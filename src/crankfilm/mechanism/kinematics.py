"""Exact slider-crank kinematics of the piston and the connecting rod (Theory, "Frames and
kinematics").

Frame: X along the cylinder axis towards the head, Y = Z × X, Z the shaft axis. The
crank pin is at C = r (cos φ, sin φ) with φ = ωt (φ = 0: crank pin on +X); the piston
pin is at P = (x_P, δ) with x_P = r cos φ + sqrt(l² − (r sin φ − δ)²). The rod angle β
is the angle of the vector C → P from +X, so P − C = l (cos β, sin β).

Every derivative is analytic (no differencing). Velocities and accelerations assume a
constant shaft speed ω, so d/dt = ω d/dφ. All functions are vectorised over φ and
cheap for a scalar φ as well.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "Motion",
    "SliderCrank",
    "bdc_angle",
    "engaged_length",
    "motion",
    "piston_pin",
    "rod_angle",
    "skirt_exit_angles",
    "slider_crank",
    "stroke",
    "stroke_position",
    "tdc_angle",
    "top_position",
]


def _u(phi: ArrayLike, r: float, rod_length: float, delta: float):
    # u = r sin φ − δ is the lateral rise of C above the pin line; w = l cos β > 0.
    phi = np.asarray(phi, dtype=float)
    s, c = np.sin(phi), np.cos(phi)
    u = r * s - delta
    du = r * c
    ddu = -r * s
    w = np.sqrt(rod_length**2 - u * u)
    return s, c, u, du, ddu, w


def piston_pin(
    phi: ArrayLike, r: float, rod_length: float, delta: float = 0.0
) -> tuple[NDArray, NDArray, NDArray]:
    """Piston-pin position and its first two derivatives with respect to crank angle.

    Parameters
    ----------
    phi
        Crank angle φ [rad].
    r
        Crank radius [m].
    rod_length
        Rod length, pin to pin [m]; must exceed ``r + |delta|``.
    delta
        Piston-pin offset along Y [m].

    Returns
    -------
    x, dx, ddx
        x_P [m], dx_P/dφ [m/rad], d²x_P/dφ² [m/rad²].
    """
    s, c, u, du, ddu, w = _u(phi, r, rod_length, delta)
    x = r * c + w
    dx = -r * s - u * du / w
    ddx = -r * c - (du * du + u * ddu) / w - (u * du) ** 2 / w**3
    return x, dx, ddx


def rod_angle(
    phi: ArrayLike, r: float, rod_length: float, delta: float = 0.0
) -> tuple[NDArray, NDArray, NDArray]:
    """Rod angle β (of C → P from +X) and its derivatives with respect to crank angle.

    Parameters
    ----------
    phi
        Crank angle φ [rad].
    r, rod_length, delta
        Crank radius, rod length and pin offset [m].

    Returns
    -------
    beta, dbeta, ddbeta
        β [rad], dβ/dφ [-], d²β/dφ² [1/rad].
    """
    _, _, u, du, ddu, w = _u(phi, r, rod_length, delta)
    beta = -np.arcsin(u / rod_length)  # sin β = (δ − r sin φ) / l
    dbeta = -du / w
    ddbeta = -ddu / w - u * du * du / w**3
    return beta, dbeta, ddbeta


def top_position(r: float, rod_length: float, delta: float = 0.0) -> float:
    """x_P at top dead centre, where crank and rod are aligned [m]."""
    return float(np.sqrt((rod_length + r) ** 2 - delta**2))


def stroke(r: float, rod_length: float, delta: float = 0.0) -> float:
    """Piston stroke, TDC to BDC [m]; 2r without pin offset."""
    return top_position(r, rod_length, delta) - float(np.sqrt((rod_length - r) ** 2 - delta**2))


def tdc_angle(r: float, rod_length: float, delta: float = 0.0) -> float:
    """Crank angle of top dead centre [rad]; 0 without pin offset."""
    return float(np.arcsin(delta / (rod_length + r)))


def bdc_angle(r: float, rod_length: float, delta: float = 0.0) -> float:
    """Crank angle of bottom dead centre [rad], in (π/2, 3π/2); π without pin offset."""
    return float(np.pi + np.arcsin(delta / (rod_length - r)))


def stroke_position(phi: ArrayLike, r: float, rod_length: float, delta: float = 0.0) -> NDArray:
    """Distance of the piston below its top dead centre position, s(φ) ≥ 0 [m].

    Measured from the true TDC (the largest x_P), which is φ = 0 when ``delta`` = 0
    and then equals s(φ) = x_P(0) − x_P(φ) (Theory, "Frames and kinematics").
    """
    x, _, _ = piston_pin(phi, r, rod_length, delta)
    return top_position(r, rod_length, delta) - x


@dataclass(frozen=True)
class Motion:
    """Kinematic state of piston and rod at the crank angles ``phi`` (all SI).

    Attributes
    ----------
    phi
        Crank angle [rad].
    x_P, v_P, a_P
        Piston-pin X position [m], velocity V_p [m/s], acceleration [m/s²].
    beta, beta_dot, beta_ddot
        Rod angle [rad], angular velocity [rad/s], angular acceleration [rad/s²].
    v_Gx, v_Gy, a_Gx, a_Gy
        Velocity [m/s] and acceleration [m/s²] of the rod centre of mass G_r.
    """

    phi: NDArray
    x_P: NDArray
    v_P: NDArray
    a_P: NDArray
    beta: NDArray
    beta_dot: NDArray
    beta_ddot: NDArray
    v_Gx: NDArray
    v_Gy: NDArray
    a_Gx: NDArray
    a_Gy: NDArray


def slider_crank(
    phi: ArrayLike,
    r: float,
    rod_length: float,
    delta: float = 0.0,
    omega: float = 1.0,
    l_g: float = 0.0,
) -> Motion:
    """Exact piston and rod motion of a slider crank at constant speed.

    Parameters
    ----------
    phi
        Crank angle φ = ωt [rad].
    r, rod_length, delta
        Crank radius, rod length (pin to pin) and piston-pin offset along Y [m].
    omega
        Shaft speed ω [rad/s].
    l_g
        Distance of the rod centre of mass from the crank pin C along C → P [m].

    Returns
    -------
    Motion
        Positions, velocities and accelerations (analytic).
    """
    phi = np.asarray(phi, dtype=float)
    x, dx, ddx = piston_pin(phi, r, rod_length, delta)
    beta, db, ddb = rod_angle(phi, r, rod_length, delta)
    k = l_g / rod_length
    w2 = omega * omega
    s, c = np.sin(phi), np.cos(phi)
    # G = (1 − k) C + k P, with C on the crank circle and P on the pin line y = δ.
    v_Gx = omega * ((1 - k) * (-r * s) + k * dx)
    v_Gy = omega * (1 - k) * r * c
    a_Gx = w2 * ((1 - k) * (-r * c) + k * ddx)
    a_Gy = -w2 * (1 - k) * r * s
    return Motion(
        phi=phi,
        x_P=x,
        v_P=omega * dx,
        a_P=w2 * ddx,
        beta=beta,
        beta_dot=omega * db,
        beta_ddot=w2 * ddb,
        v_Gx=v_Gx,
        v_Gy=v_Gy,
        a_Gx=a_Gx,
        a_Gy=a_Gy,
    )


@dataclass(frozen=True)
class SliderCrank:
    """Geometry and speed of a slider crank (all SI).

    Attributes
    ----------
    radius
        Crank radius r [m].
    rod_length
        Rod length l, pin to pin [m].
    pin_offset
        Piston-pin offset δ along Y [m].
    speed
        Shaft speed ω [rad/s].
    rod_com
        Distance of the rod centre of mass from the crank pin, l_g [m].
    """

    radius: float
    rod_length: float
    pin_offset: float = 0.0
    speed: float = 1.0
    rod_com: float = 0.0

    @property
    def geometry(self) -> tuple[float, float, float]:
        """(r, l, δ) [m], the arguments of the position functions."""
        return self.radius, self.rod_length, self.pin_offset


def motion(phi: ArrayLike, crank: SliderCrank) -> Motion:
    """:func:`slider_crank` of the mechanism ``crank``."""
    return slider_crank(phi, *crank.geometry, crank.speed, crank.rod_com)


def engaged_length(phi: ArrayLike, crank: SliderCrank, skirt_length: float,
                   bore_length: float) -> NDArray:
    """Wetted skirt length l_p(φ) = min(L_p, L_c − s(φ)) [m] (Theory, "Skirt film").

    Parameters
    ----------
    phi
        Crank angle [rad].
    crank
        The slider crank.
    skirt_length, bore_length
        Skirt length L_p and bore length L_c from the piston top at TDC [m].
    """
    s = stroke_position(phi, *crank.geometry)
    return np.minimum(skirt_length, bore_length - s)


def skirt_exit_angles(crank: SliderCrank, skirt_length: float,
                      bore_length: float) -> tuple[float, float] | None:
    """Crank angles where the skirt bottom leaves the bore and comes back [rad].

    Parameters
    ----------
    crank
        The slider crank.
    skirt_length, bore_length
        Skirt length L_p and bore length L_c from the piston top at TDC [m].

    Returns
    -------
    (phi_out, phi_in) or None
        ``phi_out`` in (φ_TDC, φ_BDC), ``phi_in`` in (φ_BDC, φ_TDC + 2π): the skirt is
        partly outside the bore (l_p < L_p) for ``phi_out < φ < phi_in``. None when
        the skirt never leaves the bore; (φ_TDC, φ_TDC + 2π) when it is never wholly
        inside.
    """
    from scipy.optimize import brentq

    r, lr, d = crank.geometry
    gap = bore_length - skirt_length  # s at which the skirt exits
    tdc, bdc = tdc_angle(r, lr, d), bdc_angle(r, lr, d)
    if gap >= stroke(r, lr, d):
        return None
    if gap <= 0.0:
        return tdc, tdc + 2 * np.pi

    def f(p: float) -> float:
        return float(stroke_position(p, r, lr, d)) - gap

    # s(φ) rises monotonically from TDC to BDC and falls back: one root on each side.
    return (
        brentq(f, tdc, bdc, xtol=1e-13, rtol=1e-14),
        brentq(f, bdc, tdc + 2 * np.pi, xtol=1e-13, rtol=1e-14),
    )
