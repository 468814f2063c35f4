"""Short-bearing solver (Theory, "Journal films"): the θ-diffusion term dropped, one 1-D
problem per θ.

For each circumferential node the pressure solves ``d/dζ(h³ dp/dζ) = f(ζ)`` with the
edge pressures at ζ = ±L/2. On the grid and film of the finite model:

* aligned journal (h independent of ζ, f linear in ζ): closed form,
  ``p = a/(2h³)(ζ² - L²/4) + b/(6h³)(ζ³ - ζ L²/4)`` for ``f = a + b ζ``;
* tilted journal: ``h³ p' = F(ζ) + c`` with ``F = ∫ f``, integrated once more by
  Gauss–Legendre quadrature on each grid interval; ``c`` makes the far edge pressure.

Cavitation: the columns are uncoupled, so the Reynolds condition is applied per column
by setting ``p < 0`` to 0 (exact for the aligned journal, where each column's pressure
has one sign; the customary approximation when tilted), the same as Gümbel's; both names
are accepted so the models can be swapped freely.

Rough surfaces (``bearing.surface``): the asperity contact, the boundary friction and the
Patir–Cheng shear-stress factors apply to the short film unchanged (they are local:
:mod:`crankfilm.film.journal_contact`, through the shared loads), but its pressure is
still the smooth film's: the flow factors (φ_y and dh_T/dh as per-column factors of the
aligned closed form, 1/(φ_y h³) in the tilted quadrature) are not in it yet. They would
have to enter the exact boundary-following resultants (:mod:`crankfilm.film.short_loads`)
and the compiled column tangent as well, to keep the position derivative exact; until
then the short model is the smooth film plus contact. φ_s cannot enter the aligned closed
form as a factor at all (it would give the wedge its own factor and move the film's
cavitation cuts); it vanishes for equally rough surfaces (``variance_ratio = 0``).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from crankfilm.film.journal import Grid, JournalBearing, JournalState, zeta_nodes
from crankfilm.film.reynolds import FilmSolution, check_options
from crankfilm.film.short_loads import source_fields, state_vector

__all__ = ["ShortSolution", "short_position_jacobian", "solve_short", "source_fields"]

_GL_X, _GL_W = np.polynomial.legendre.leggauss(4)


@dataclass(frozen=True)
class ShortSolution(FilmSolution):
    """A short-bearing :class:`~crankfilm.film.problem.FilmSolution` with its resultants.

    Attributes
    ----------
    resultants : ndarray, shape (5, 4)
        (F_X, F_Y, M_X, M_Y) of the film [N, N m] and per unit of each velocity, from the
        exact column integrals of :mod:`crankfilm.film.short_loads` (the loads use them
        in place of the nodal trapezoidal rule).
    """

    resultants: np.ndarray = None  # type: ignore[assignment]


@lru_cache(maxsize=64)
def _frame(bearing: JournalBearing, grid: Grid):
    """cos θ, sin θ, ζ nodes [m] and axial weights [m] of a bearing and grid (built once)."""
    from crankfilm.film.loads import _weights

    out = (np.cos(grid.theta), np.sin(grid.theta), zeta_nodes(bearing, grid),
           _weights(grid, bearing)[1])
    for a in out:
        a.flags.writeable = False
    return out


def _film(bearing: JournalBearing, grid: Grid, state: JournalState, omega: float,
          viscosity: float, fields: bool, position: bool):
    """One call of the compiled film (:func:`crankfilm.film._short_kernels.short_film`)."""
    from crankfilm.film._short_kernels import short_film

    cos, sin, z, wz = _frame(bearing, grid)
    return short_film(bearing.clearance, bearing.length, bearing.radius, state_vector(state),
                      float(omega), float(viscosity), cos, sin, z, wz, grid.dtheta, _GL_X,
                      _GL_W, fields, position)


def solve_short(bearing: JournalBearing, grid: Grid, state: JournalState, omega: float,
                viscosity: float, cavitation: str = "reynolds") -> tuple[FilmSolution, np.ndarray]:
    """Short-bearing pressure on the finite model's grid, and its resultants.

    Parameters
    ----------
    bearing, grid, state
        Geometry [m], grid and journal state [m, rad, m/s, rad/s].
    omega, viscosity
        Journal speed [rad/s] and μ [Pa s].
    cavitation : {"reynolds", "gumbel"}
        The same for the short film (its columns are uncoupled).

    Returns
    -------
    solution : ShortSolution
        ``p`` [Pa] and ``dp`` per unit of (dx, dy, dalpha, dbeta), shape (n_θ, n_axial + 1),
        and their resultants (:mod:`crankfilm.film.short_loads`).
    h : ndarray
        Film thickness at the nodes [m].

    Raises
    ------
    ContactError
        If the journal touches the bearing (h ≤ 0 at a node).
    """
    check_options(cavitation)
    p0, dp, cav, h, res, _ = _film(bearing, grid, state, omega, viscosity, True, False)
    h_min = h.min()
    if h_min <= 0.0:
        from crankfilm.errors import ContactError

        raise ContactError(float(h_min))
    return ShortSolution(p=p0, dp=dp, cavitated=cav, iterations=0, resultants=res), h


def short_position_jacobian(bearing: JournalBearing, grid: Grid, state: JournalState,
                            omega: float, viscosity: float,
                            solution: FilmSolution | None = None) -> np.ndarray:
    """∂(F_X, F_Y, M_X, M_Y)/∂(x, y, alpha, beta) of the short film's resultants, the loads
    that :func:`solve_short` gives (:mod:`crankfilm.film.short_loads`).

    Forward mode through the same compiled pass, which then computes only the film's own
    pressure and its derivative (not the unit-velocity fields). The nodal sums move with
    the column quadrature's derivative, masked to the full-film nodes (the cavitation
    boundary moves, but p vanishes there); the aligned correction's (x, y) columns with the
    exact sums' at fixed limits. ``solution`` is not needed (kept for the callers).

    Returns
    -------
    ndarray, shape (4, 4)
        Columns per (x, y, alpha, beta) [N/m, N/m, N/rad, N/rad; N m/m, ..., N m/rad].
    """
    return _film(bearing, grid, state, omega, viscosity, False, True)[5]
