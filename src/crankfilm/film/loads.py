"""Loads of a journal-bearing film, one integration routine for both models (Theory,
"Loads, friction and leakage").

Sign conventions (on the journal, fixed frame):

* ``F_X = -∬ p cos θ R dθ dζ``, ``F_Y = -∬ p sin θ R dθ dζ``,
  ``M_X = ∬ ζ p sin θ R dθ dζ``, ``M_Y = -∬ ζ p cos θ R dθ dζ``;
* friction torque ``T_f = ∬ τ R² dθ dζ`` with ``τ = μ ω R / h + (h / 2R) ∂p/∂θ``, taken
  over the whole circumference: in the cavitated zone the Couette term acts on the full
  gap (the pressure term vanishes there), which is Petroff's value as ε → 0;
* side leakage ``Q`` [m³/s] = outward flow ``-h³/(12 μ) ∂p/∂ζ`` through both ends,
  summed over the full-film region (zero where the film is cavitated).

Quadrature: rectangle rule around θ (spectral for periodic integrands), Simpson's rule in
ζ on an even number of intervals (else the trapezoidal rule). The short model brings its
own resultants (:mod:`crankfilm.film.short_loads`). The sums are one compiled pass
(:func:`_load_sums`); :func:`pressure_resultants` is the numpy form the tests compare.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from crankfilm.film._jit import njit
from crankfilm.film._resultant_kernels import resultant_sums
from crankfilm.film.journal import (
    Grid,
    JournalBearing,
    JournalState,
    min_film_thickness,
    zeta_nodes,
)
from crankfilm.film.reynolds import FilmSolution
from crankfilm.film.rough.surface import is_rough


@dataclass(frozen=True)
class BearingLoads:
    """Film loads on the journal at one instant.

    Attributes
    ----------
    force : ndarray, shape (2,)
        (F_X, F_Y) [N].
    moment : ndarray, shape (2,)
        (M_X, M_Y) about the bearing centre [N m].
    jacobian : ndarray, shape (4, 4)
        ∂(F_X, F_Y, M_X, M_Y)/∂(dx, dy, dalpha, dbeta): minus the damping matrix
        [N s/m, N s, N m s/m, N m s].
    friction_torque : float
        Viscous torque resisting the rotation [N m].
    power : float
        Friction power ``T_f ω`` [W].
    leakage : float
        Side leakage through both ends, outward positive [m³/s].
    max_pressure : float
        Peak film pressure [Pa] (parabolic interpolation about the peak node).
    min_film : float
        Smallest film thickness [m].
    contact : ndarray, shape (4,), or None
        (F_X, F_Y, M_X, M_Y) of the asperity pressure [N, N m] on a rough surface (None:
        smooth). ``force`` and ``moment`` stay the film's alone.
    contact_stiffness : ndarray, shape (4, 4), or None
        ∂contact/∂(x, y, alpha, beta) (:mod:`crankfilm.film.journal_contact`).
    contact_pressure : ndarray or None
        Asperity pressure at the nodes [Pa] (rough surfaces only).
    boundary_torque : float
        The asperities' share of ``friction_torque`` [N m] (``friction_torque`` and
        ``power`` are the totals, viscous + boundary).
    min_film_parameter : float
        Smallest h/σ [-]; NaN on smooth surfaces.
    boundary_power : float
        ``boundary_torque ω`` [W], the asperities' share of ``power``.
    """

    force: np.ndarray
    moment: np.ndarray
    jacobian: np.ndarray
    friction_torque: float
    power: float
    leakage: float
    max_pressure: float
    min_film: float
    contact: np.ndarray | None = None
    contact_stiffness: np.ndarray | None = None
    contact_pressure: np.ndarray | None = None
    boundary_torque: float = 0.0
    min_film_parameter: float = float("nan")
    boundary_power: float = 0.0

    @property
    def contact_force(self) -> np.ndarray:
        """(F_X, F_Y) of the asperity pressure [N] (zeros on smooth surfaces)."""
        return np.zeros(2) if self.contact is None else self.contact[:2]


def _weights(grid: Grid, bearing: JournalBearing) -> tuple[float, np.ndarray]:
    """Quadrature weights: Δθ (periodic trapezoid) and the axial weights [m].

    Axially Simpson's rule when the grid has an even number of intervals (the film's
    axial profile is smooth and vanishes at the edges with a finite slope, where the
    trapezoidal rule is second order: 0.2 % of the load on the default grid), else the
    trapezoidal rule.
    """
    return grid.dtheta, _axial_weights(grid.n_axial, float(bearing.length))


@lru_cache(maxsize=64)
def _axial_weights(n: int, length: float) -> np.ndarray:
    # Once per grid and length (every load integral takes them). Shared: never written.
    # Left writable, as the compiled sums take every other weight array (a read-only one
    # is another type to numba, and would compile them twice).
    dz = length / n
    if n % 2 == 0:
        w = np.full(n + 1, dz / 3.0)
        w[1:-1:2] *= 4.0
        w[2:-1:2] *= 2.0
    else:
        w = np.full(n + 1, dz)
        w[0] = w[-1] = 0.5 * dz
    return w


def pressure_resultants(p: np.ndarray, bearing: JournalBearing, grid: Grid) -> np.ndarray:
    """(F_X, F_Y, M_X, M_Y) of pressure fields ``p`` (..., n_θ, n_ζ) [N, N m]."""
    p = np.asarray(p)
    if np.iscomplexobj(p):
        return pressure_resultants_reference(p, bearing, grid)
    dth, wz = _weights(grid, bearing)
    flat = np.ascontiguousarray(p.reshape((-1,) + p.shape[-2:]), dtype=float)
    out = resultant_sums(flat, np.cos(grid.theta), np.sin(grid.theta), wz,
                          zeta_nodes(bearing, grid))
    return (bearing.radius * dth) * out.reshape(p.shape[:-2] + (4,))


def pressure_resultants_reference(p: np.ndarray, bearing: JournalBearing,
                                 grid: Grid) -> np.ndarray:
    """Numpy form of :func:`pressure_resultants` (any dtype: also under a complex step)."""
    dth, wz = _weights(grid, bearing)
    R = bearing.radius
    z = zeta_nodes(bearing, grid)
    c, s = np.cos(grid.theta), np.sin(grid.theta)
    col = p @ wz  # ∫ p dζ per θ
    colz = p @ (wz * z)  # ∫ ζ p dζ per θ
    fx = -R * dth * (col @ c)
    fy = -R * dth * (col @ s)
    mx = R * dth * (colz @ s)
    my = -R * dth * (colz @ c)
    return np.stack([fx, fy, mx, my], axis=-1)


def peak_pressure(p: np.ndarray) -> float:
    """Largest pressure [Pa], refined by a parabola through the peak node and its θ-neighbours."""
    i, j = np.unravel_index(np.argmax(p), p.shape)
    pm = p[i, j]
    if pm <= 0.0:
        return 0.0
    a, b = p[(i - 1) % p.shape[0], j], p[(i + 1) % p.shape[0], j]
    curv = a - 2.0 * pm + b
    if curv < 0.0:
        pm = pm - 0.125 * (b - a) ** 2 / curv
    return float(pm)


def bearing_loads(sol: FilmSolution, h: np.ndarray, bearing: JournalBearing, grid: Grid,
                  state: JournalState, omega: float, viscosity: float) -> BearingLoads:
    """Integrate a solved film into loads, friction, leakage and extremes.

    Parameters
    ----------
    sol
        Solution of either model on ``grid``.
    h
        Film thickness at the nodes [m], shape (n_θ, n_axial + 1).
    bearing, grid, state
        As used to build the film.
    omega : float
        Journal speed [rad/s].
    viscosity : float
        μ [Pa s].
    """
    R = bearing.radius
    dth, wz = _weights(grid, bearing)
    z = zeta_nodes(bearing, grid)
    theta = getattr(sol, "theta", None)  # JFO: the Couette shear acts on the oil's share
    fill = np.ones_like(h) if theta is None else np.asarray(theta, dtype=float)
    given = getattr(sol, "resultants", None)  # the short model's exact column integrals
    res, torque, leak = _load_sums(
        np.ascontiguousarray(sol.p), np.ascontiguousarray(sol.dp), np.ascontiguousarray(h),
        np.ascontiguousarray(fill), np.cos(grid.theta), np.sin(grid.theta), wz, z, R, dth,
        bearing.length / grid.n_axial, viscosity * omega * R, viscosity, given is None)
    if given is not None:
        res = given
    if is_rough(bearing.surface):
        return _rough_loads(sol, h, bearing, grid, state, omega, viscosity, res, fill)
    return BearingLoads(
        force=res[0, :2], moment=res[0, 2:], jacobian=res[1:].T, friction_torque=torque,
        power=torque * omega, leakage=leak, max_pressure=peak_pressure(sol.p),
        min_film=min_film_thickness(bearing, state),
    )


def _rough_loads(sol, h, bearing, grid, state, omega, viscosity, res, fill) -> BearingLoads:
    """:class:`BearingLoads` of a rough film: Patir–Cheng friction and leakage, asperity
    contact and boundary friction (:mod:`crankfilm.film.journal_contact`)."""
    from crankfilm.film.journal import node_unit_fields
    from crankfilm.film.journal_contact import contact, rough_friction

    wz = _weights(grid, bearing)[1]
    torque, leak = rough_friction(bearing, grid, sol.p, h, fill, omega, viscosity, wz)
    c = contact(bearing, grid, h, omega, node_unit_fields(bearing, grid), pressure_resultants,
                wz)
    h_min = min_film_thickness(bearing, state)
    total = torque + c.torque
    return BearingLoads(
        force=res[0, :2], moment=res[0, 2:], jacobian=res[1:].T, friction_torque=total,
        power=total * omega, leakage=leak, max_pressure=peak_pressure(sol.p), min_film=h_min,
        contact=c.resultants, contact_stiffness=c.stiffness, contact_pressure=c.pressure,
        boundary_torque=c.torque, min_film_parameter=h_min / bearing.surface.sigma,
        boundary_power=c.torque * omega)


@njit(cache=True)
def _load_sums(p, dp, h, fill, cos, sin, wz, z, R, dth, dz, couette, mu, resultants):
    """Resultants of p and the unit fields (if ``resultants``), friction torque, leakage.

    Torque: ``τ = μωR θ/h + h/(2R) ∂p/∂θ`` (central difference, periodic); leakage: the
    second-order one-sided edge gradients, outward positive. Units as
    :func:`bearing_loads`.
    """
    n_t, n_z = p.shape
    n_f = dp.shape[0] + 1
    res = np.zeros((n_f, 4))
    if resultants:  # copied by loops: a slice assignment compiles numba's shape check
        r0 = resultant_sums(p.reshape(1, n_t, n_z), cos, sin, wz, z)
        r1 = resultant_sums(dp, cos, sin, wz, z)
        for c in range(4):
            res[0, c] = r0[0, c]
            for k in range(n_f - 1):
                res[k + 1, c] = r1[k, c]
    torque = 0.0
    leak = 0.0
    for i in range(n_t):
        ip = (i + 1) % n_t
        im = (i - 1) % n_t
        for j in range(n_z):
            tau = couette * fill[i, j] / h[i, j] + h[i, j] / (2.0 * R) * (
                p[ip, j] - p[im, j]) / (2.0 * dth)
            torque += tau * wz[j]
        g_hi = (3.0 * p[i, -1] - 4.0 * p[i, -2] + p[i, -3]) / (2.0 * dz)
        g_lo = -(-3.0 * p[i, 0] + 4.0 * p[i, 1] - p[i, 2]) / (2.0 * dz)
        leak -= (h[i, -1] ** 3 * g_hi + h[i, 0] ** 3 * g_lo) / (12.0 * mu)
    scale = R * dth
    for k in range(n_f):  # in place: res * scale would compile an array expression
        for c in range(4):
            res[k, c] = res[k, c] * scale
    return res, torque * R * R * dth, leak * R * dth


def load_sums_reference(sol: FilmSolution, h: np.ndarray, bearing: JournalBearing, grid: Grid,
                        omega: float, viscosity: float) -> tuple[np.ndarray, float, float]:
    """Numpy twin of :func:`_load_sums` (nodal resultants, torque, leakage) for the tests."""
    R = bearing.radius
    dth, wz = _weights(grid, bearing)
    res = pressure_resultants_reference(np.concatenate([sol.p[None], sol.dp]), bearing, grid)
    theta = getattr(sol, "theta", None)
    fill = 1.0 if theta is None else theta
    dp_dth = (np.roll(sol.p, -1, axis=0) - np.roll(sol.p, 1, axis=0)) / (2.0 * dth)
    tau = viscosity * omega * R * fill / h + h / (2.0 * R) * dp_dth
    torque = float(R**2 * dth * (tau @ wz).sum())
    dz = bearing.length / grid.n_axial
    p = sol.p
    g_hi = (3.0 * p[:, -1] - 4.0 * p[:, -2] + p[:, -3]) / (2.0 * dz)
    g_lo = -(-3.0 * p[:, 0] + 4.0 * p[:, 1] - p[:, 2]) / (2.0 * dz)
    q_out = -(h[:, -1] ** 3 * g_hi + h[:, 0] ** 3 * g_lo) / (12.0 * viscosity)
    return res, torque, float(R * dth * np.sum(q_out))


def circumferential_flow(sol: FilmSolution, h: np.ndarray, bearing: JournalBearing, grid: Grid,
                         omega: float, viscosity: float, i: int,
                         pressure_flow: bool = True) -> float:
    """Volume flow [m³/s] in the direction of rotation across the face between nodes i, i+1.

    ``pressure_flow=False`` keeps the Couette part only, as the short-bearing model
    (which neglects circumferential pressure flow) must.
    """
    R = bearing.radius
    dth, wz = _weights(grid, bearing)
    ip = (i + 1) % grid.n_theta
    hf = 0.5 * (h[i] + h[ip])
    dp = (sol.p[ip] - sol.p[i]) / dth
    q = omega * R * hf / 2.0 - (hf**3 / (12.0 * viscosity * R) * dp if pressure_flow else 0.0)
    return float(q @ wz)
