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

from dataclasses import dataclass, replace

import numpy as np

from crankfilm.film.journal import (
    JournalBearing,
    JournalState,
    film_thickness,
    zeta_nodes,
)
from crankfilm.film.reynolds import FilmSolution, check_options, gumbel_weight
from crankfilm.film.short_loads import source_fields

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


def short_pressure(bearing: JournalBearing, grid, state: JournalState, omega: float,
                   viscosity: float) -> tuple[np.ndarray, np.ndarray]:
    """Short-bearing pressure before any cavitation condition.

    Returns
    -------
    p : ndarray, shape (5, n_θ, n_axial + 1)
        Field 0 at the state, fields 1-4 per unit of (dx, dy, dalpha, dbeta) [Pa, Pa/unit].
    h : ndarray
        Film thickness at the nodes [m].
    """
    L = bearing.length
    z = zeta_nodes(bearing, grid)
    th = grid.theta
    h_c = film_thickness(bearing, state, th, np.zeros(1))  # aligned: the same at every ζ
    if state.aligned:
        h = np.broadcast_to(h_c, (th.size, z.size))
        # f = a + b ζ exactly (∂h/∂θ and ∂h/∂t are linear in ζ).
        f_mid = source_fields(bearing, th, np.array([0.0, 1.0]), state, omega, viscosity)
        a = f_mid[:, :, :1]
        b = f_mid[:, :, 1:2] - a
        zz = z[None, None, :]
        inv = 1.0 / h_c[None] ** 3
        p = (a * 0.5 * (zz**2 - 0.25 * L**2) + b / 6.0 * (zz**3 - 0.25 * L**2 * zz)) * inv
    else:
        h, p = _tilted_compiled(bearing, grid, state, omega, viscosity, z)
    if np.any(h <= 0.0):
        from crankfilm.errors import ContactError

        raise ContactError(float(np.min(h)))
    return p, np.asarray(h)


def solve_short(bearing: JournalBearing, grid, state: JournalState, omega: float,
                viscosity: float, cavitation: str = "reynolds") -> tuple[FilmSolution, np.ndarray]:
    """Short-bearing pressure on the finite model's grid.

    Returns
    -------
    solution : ShortSolution
        ``p`` [Pa] and ``dp`` per unit of (dx, dy, dalpha, dbeta), shape (n_θ, n_axial + 1),
        and their resultants (:mod:`crankfilm.film.short_loads`).
    h : ndarray
        Film thickness at the nodes [m].
    """
    from crankfilm.film.loads import _weights, pressure_resultants
    from crankfilm.film.short_loads import aligned_resultants, tilt_correction

    check_options(cavitation)
    p, h = short_pressure(bearing, grid, state, omega, viscosity)
    p0, dp, cav = _cavitated(p)
    if state.aligned:
        res = aligned_resultants(bearing, state, omega, viscosity, grid.dtheta)
    else:  # nodal integrals + the aligned film's quadrature correction
        res = pressure_resultants(np.concatenate([p0[None], dp]), bearing, grid) \
            + tilt_correction(bearing, grid, state, omega, viscosity, _weights(grid, bearing)[1])
    return ShortSolution(p=p0, dp=dp, cavitated=cav, iterations=0, resultants=res), h


def _cavitated(p: np.ndarray):
    """The Reynolds/Gümbel condition per node: pressure, unit fields, cavitated interior."""
    positive = p[0] > 0.0
    return np.where(positive, p[0], 0.0), p[1:] * gumbel_weight(p[0]), ~positive[:, 1:-1]


def _tilted_compiled(bearing, grid, state, omega, viscosity, z):
    """:func:`_tilted` by the compiled column kernel (the numpy version is its test twin)."""
    from crankfilm.film._short_kernels import short_columns
    th = grid.theta
    h = film_thickness(bearing, state, th, z)
    f_ends = source_fields(bearing, th, np.array([z[0], z[-1]]), state, omega, viscosity)
    f_lo = np.ascontiguousarray(f_ends[:, :, 0])
    f_slope = (f_ends[:, :, 1] - f_lo) / bearing.length
    h_slope = (h[:, -1] - h[:, 0]) / bearing.length
    return h, short_columns(h[:, 0].copy(), h_slope, f_lo, f_slope, z, _GL_X, _GL_W)


def _tilted(bearing, grid, state, omega, viscosity, z):
    """Column-wise quadrature for a tilted journal; returns h at nodes and p (5, n_θ, n_ζ).

    Pure numpy; the solver uses :func:`_tilted_compiled`, and the tests compare the two.
    """
    th = grid.theta
    dz = z[1] - z[0]
    zq = (z[:-1, None] + 0.5 * dz * (1.0 + _GL_X[None, :])).ravel()  # quadrature points
    wq = np.tile(0.5 * dz * _GL_W, z.size - 1)
    h = film_thickness(bearing, state, th, z)
    hq = film_thickness(bearing, state, th, zq)
    # F(ζ) = ∫_{-L/2}^{ζ} f, exact for the linear f: F = f(-L/2)(ζ+L/2) + slope (ζ+L/2)²/2.
    f_ends = source_fields(bearing, th, np.array([z[0], z[-1]]), state, omega, viscosity)
    f_lo = f_ends[:, :, :1]
    slope = (f_ends[:, :, 1:] - f_lo) / bearing.length
    u = zq[None, None, :] - z[0]
    Fq = f_lo * u + 0.5 * slope * u**2
    inv_h3 = 1.0 / hq[None] ** 3
    i1 = np.cumsum((Fq * inv_h3 * wq).reshape(*Fq.shape[:2], z.size - 1, -1).sum(-1), axis=-1)
    i0 = np.cumsum((inv_h3 * wq).reshape(1, th.size, z.size - 1, -1).sum(-1), axis=-1)
    # p(ζ) = I1(ζ) + c I0(ζ), with p = 0 at both edges (gauge edge pressure 0).
    c = -i1[..., -1:] / i0[..., -1:]
    p = np.zeros((f_ends.shape[0], th.size, z.size), dtype=np.result_type(i1))
    p[..., 1:] = i1 + c * i0
    p[..., -1] = 0.0
    return h, p


def position_derivative_short_reference(bearing: JournalBearing, grid, state: JournalState,
                                        omega: float, viscosity: float,
                                        solution: FilmSolution) -> np.ndarray:
    """∂p/∂(x, y, alpha, beta) of the short-bearing pressure [Pa/m, Pa/m, Pa/rad, Pa/rad].

    Complex step (derivative exact to rounding, no difference error) through the numpy
    column quadrature, masked to the full-film nodes of ``solution`` (the cavitation
    boundary moves, but p vanishes there). Shape (4, n_θ, n_axial + 1). The test twin of
    :func:`position_derivative_short`.
    """
    from dataclasses import replace

    z = zeta_nodes(bearing, grid)
    out = np.empty((4,) + solution.p.shape)
    for k, (name, scale) in enumerate((("x", bearing.clearance), ("y", bearing.clearance),
                                       ("alpha", bearing.clearance / bearing.length),
                                       ("beta", bearing.clearance / bearing.length))):
        step = 1e-30 * scale
        st = replace(state, **{name: getattr(state, name) + 1j * step})
        _, p = _tilted(bearing, grid, st, omega, viscosity, z)
        out[k] = p[0].imag / step
    return out * gumbel_weight(p[0].real)


def position_derivative_short(bearing: JournalBearing, grid, state: JournalState, omega: float,
                              viscosity: float, solution: FilmSolution) -> np.ndarray:
    """∂p/∂(x, y, alpha, beta) of the short-bearing pressure [Pa/m, Pa/m, Pa/rad, Pa/rad].

    Forward-mode derivative of the compiled column quadrature
    (:func:`crankfilm.film._short_kernels.short_columns_tangent`), masked to the full-film
    nodes (those where the pressure before cavitation is positive, as in ``solution``).
    Shape (4, n_θ, n_axial + 1).
    """
    from crankfilm.film._short_kernels import short_columns_tangent
    z = zeta_nodes(bearing, grid)
    th = grid.theta
    c, s = np.cos(th), np.sin(th)
    z0, L = z[0], bearing.length
    h = film_thickness(bearing, state, th, np.array([z[0], z[-1]]))
    f_ends = source_fields(bearing, th, np.array([z[0], z[-1]]), state, omega, viscosity)[0]
    w6 = 6.0 * viscosity * omega
    zero = np.zeros_like(c)
    # h = C - (x + ζβ) cos θ - (y - ζα) sin θ; f_0 = 6 μ ω ∂h/∂θ + 12 μ ∂h/∂t
    dh_lo = np.stack([-c, -s, z0 * s, -z0 * c])
    dh_slope = np.stack([zero, zero, s, -c])
    df_lo = w6 * np.stack([s, -c, z0 * c, z0 * s])
    df_slope = w6 * np.stack([zero, zero, c, s])
    p0, dp = short_columns_tangent(h[:, 0].copy(), (h[:, 1] - h[:, 0]) / L, f_ends[:, 0].copy(),
                                   (f_ends[:, 1] - f_ends[:, 0]) / L, dh_lo, dh_slope, df_lo,
                                   df_slope, z, _GL_X, _GL_W)
    return dp * gumbel_weight(p0)


def short_position_jacobian(bearing: JournalBearing, grid, state: JournalState, omega: float,
                            viscosity: float, solution: FilmSolution) -> np.ndarray:
    """∂(F_X, F_Y, M_X, M_Y)/∂(x, y, alpha, beta) of the short film's resultants, the loads
    that :func:`solve_short` gives (:mod:`crankfilm.film.short_loads`).

    The aligned film's exact resultants move with (x, y) (complex step); the tilted
    journal's nodal part and its aligned correction differ in the tilt only, so the tilt
    columns and the difference of the position columns come from the nodal derivative
    (:func:`position_derivative_short`).

    Returns
    -------
    ndarray, shape (4, 4)
        Columns per (x, y, alpha, beta) [N/m, N/m, N/rad, N/rad; N m/m, ..., N m/rad].
    """
    from crankfilm.film.loads import pressure_resultants
    from crankfilm.film.short_loads import aligned_position_derivative

    jac = pressure_resultants(position_derivative_short(bearing, grid, state, omega, viscosity,
                                                        solution), bearing, grid).T
    mid = replace(state, alpha=0.0, beta=0.0)
    if not state.aligned:  # (the derivative finds its own full-film nodes)
        jac[:, :2] -= pressure_resultants(position_derivative_short(
            bearing, grid, mid, omega, viscosity, solution)[:2], bearing, grid).T
    else:
        jac[:, :2] = 0.0
    jac[:, :2] += aligned_position_derivative(bearing, mid, omega, viscosity, grid.dtheta)
    return jac
