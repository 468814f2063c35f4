"""The short-bearing film's sources, and its pressure resultants by exact column integrals
and a θ quadrature that follows the film's cavitation boundaries.

On the nodes, the loads integrate the cavitated pressure by the trapezoidal rule in θ
and ζ (:func:`crankfilm.film.loads.pressure_resultants`). The cavitated field has kinks
in θ where it meets zero, so that rule is second order: 0.2-0.4 % off Ocvirk's closed
forms on the default grid, 1.3 % at ε = 0.9 (Theory, "Short bearing"). For an aligned
journal the short-bearing pressure of every field is, per column,

    p_k(θ, ζ) = (ζ² - L²/4) (a_k(θ) + b_k(θ) ζ / 3) / (2 h(θ)³)

(``f_k = a_k + b_k ζ`` the source), positive where ``s(ζ) = a_0 + b_0 ζ/3 < 0``. The ζ
integrals of ``p`` and ``ζ p`` over that interval are polynomials, taken exactly; in θ the
sources are first harmonics, so the columns change from empty to full only at the
roots of ``a_0 ± b_0 L/6``: the circle is cut there and each arc integrated by
Gauss–Legendre panels (4 points, panels no wider than the grid's Δθ), which converges
at high order on the smooth arcs.

A tilted journal keeps its nodal integrals plus the same correction as the aligned film
at its mid-plane position (the aligned film's exact resultants minus its nodal ones):
the quadrature error of the two differs by the tilt only, and the loads stay
continuous as the tilt vanishes.

All of it is one compiled pass (:mod:`crankfilm.film._short_sums_kernels`, called by the
film kernel :func:`crankfilm.film._short_kernels.short_film`); the numpy forms it
replaced are its test twin (:mod:`crankfilm.film._short_twin`).
"""

from __future__ import annotations

import numpy as np

from crankfilm.film.journal import JournalBearing, JournalState, squeeze_unit_fields

_GL4_X, _GL4_W = np.polynomial.legendre.leggauss(4)


def source_fields(bearing: JournalBearing, theta: np.ndarray, zeta: np.ndarray,
                  state: JournalState, omega: float, viscosity: float) -> np.ndarray:
    """Sources ``f = 6 μ ω ∂h/∂θ + 12 μ ∂h/∂t`` (field 0) [Pa m] and per unit velocity
    (1-4), shape (5, n_θ, n_ζ)."""
    c, s = np.cos(theta)[:, None], np.sin(theta)[:, None]
    z = np.asarray(zeta)[None, :]
    dh_dtheta = (state.x + z * state.beta) * s - (state.y - z * state.alpha) * c
    unit = 12.0 * viscosity * squeeze_unit_fields(theta, zeta)
    f0 = 6.0 * viscosity * omega * dh_dtheta + np.tensordot(state.velocities(), unit, axes=1)
    return np.concatenate([f0[None], unit])


def state_vector(state: JournalState) -> np.ndarray:
    """(x, y, alpha, beta, dx, dy, dalpha, dbeta) of ``state``, as the kernels take it."""
    return np.array([state.x, state.y, state.alpha, state.beta, state.dx, state.dy,
                     state.dalpha, state.dbeta], dtype=float)


def aligned_resultants(bearing: JournalBearing, state: JournalState, omega: float,
                       viscosity: float, dtheta: float) -> np.ndarray:
    """(F_X, F_Y, M_X, M_Y) of the cavitated short-bearing film of an aligned journal and of
    its four unit-velocity fields, by exact ζ integrals and boundary-following θ panels.

    Parameters
    ----------
    bearing, state
        Geometry [m] and journal state (its tilt is ignored: the mid-plane position).
    omega, viscosity
        Journal speed [rad/s] and μ [Pa s].
    dtheta
        Widest θ panel [rad] (the grid's spacing).

    Returns
    -------
    ndarray, shape (5, 4)
        Row 0 the film [N, N, N m, N m]; rows 1-4 per unit of (dx, dy, dalpha, dbeta).
    """
    from crankfilm.film._short_sums_kernels import exact_sums, harmonics

    a_h, b_h, h_h, da, dh = harmonics(bearing.clearance, state_vector(state), omega, viscosity)
    return exact_sums(a_h, b_h, h_h, da, dh, bearing.length, bearing.radius, dtheta, _GL4_X,
                      _GL4_W, False)[0]


def aligned_nodal_resultants(bearing: JournalBearing, grid, state: JournalState, omega: float,
                             viscosity: float, wz: np.ndarray) -> np.ndarray:
    """The nodal rule's resultants (:func:`crankfilm.film.loads.pressure_resultants` with
    axial weights ``wz`` [m]) of the cavitated aligned film at the mid-plane position of
    ``state``: what the nodal sums of a tilted journal tend to as the tilt vanishes.

    Returns
    -------
    ndarray, shape (5, 4)
        As :func:`aligned_resultants`.
    """
    from crankfilm.film._short_sums_kernels import harmonics, nodal_sums
    from crankfilm.film.journal import zeta_nodes

    a_h, b_h, h_h, da, dh = harmonics(bearing.clearance, state_vector(state), omega, viscosity)
    return nodal_sums(a_h, b_h, h_h, da, dh, np.cos(grid.theta), np.sin(grid.theta),
                      zeta_nodes(bearing, grid), np.asarray(wz, dtype=float), grid.dtheta,
                      bearing.length, bearing.radius, False)[0]
