"""Pure-numpy twin of the compiled short-bearing film (:mod:`crankfilm.film._short_kernels`),
for the tests: the film, its resultants and its position Jacobian as numpy computed them
before the kernel, derivatives by complex step."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from crankfilm.film.journal import JournalBearing, JournalState, film_thickness, zeta_nodes
from crankfilm.film.loads import pressure_resultants_reference
from crankfilm.film.reynolds import gumbel_weight
from crankfilm.film.short_loads import source_fields

_GL_X, _GL_W = np.polynomial.legendre.leggauss(4)


def short_film_reference(bearing: JournalBearing, grid, state: JournalState, omega: float,
                         viscosity: float):
    """Cavitated pressure, unit fields, cavitated interior, nodal film and resultants (5, 4)
    of the short film, as :func:`crankfilm.film._short_kernels.short_film` gives them."""
    z = zeta_nodes(bearing, grid)
    if state.aligned:
        h, p = aligned_fields(bearing, grid, state, omega, viscosity, z)
    else:
        h, p = tilted_fields(bearing, grid, state, omega, viscosity, z)
    p0, dp, cav = cavitated(p)
    mid = replace(state, alpha=0.0, beta=0.0)
    exact = exact_resultants(bearing, mid, omega, viscosity, grid.dtheta)
    if state.aligned:
        res = exact
    else:  # nodal integrals + the aligned film's quadrature correction
        res = (pressure_resultants_reference(np.concatenate([p0[None], dp]), bearing, grid)
               + exact - nodal_resultants(bearing, grid, mid, omega, viscosity))
    return p0, dp, cav, np.asarray(h), res


def short_position_jacobian_reference(bearing: JournalBearing, grid, state: JournalState,
                                      omega: float, viscosity: float) -> np.ndarray:
    """∂(F_X, F_Y, M_X, M_Y)/∂(x, y, alpha, beta) of :func:`short_film_reference`'s
    resultants (4, 4): the nodal part by complex step through the column quadrature, the
    aligned correction's (x, y) columns by complex step through the exact sums."""
    jac = pressure_resultants_reference(position_derivative(bearing, grid, state, omega,
                                                            viscosity), bearing, grid).T
    mid = replace(state, alpha=0.0, beta=0.0)
    if state.aligned:
        jac[:, :2] = 0.0
    else:
        jac[:, :2] -= pressure_resultants_reference(position_derivative(
            bearing, grid, mid, omega, viscosity)[:2], bearing, grid).T
    step = 1e-30 * bearing.clearance
    for k, name in enumerate(("x", "y")):
        st = replace(mid, **{name: getattr(mid, name) + 1j * step})
        jac[:, k] += exact_resultants(bearing, st, omega, viscosity, grid.dtheta)[0].imag / step
    return jac


def aligned_fields(bearing, grid, state, omega, viscosity, z):
    """Closed-form pressure (5, n_θ, n_ζ) of an aligned journal before cavitation, and h."""
    L = bearing.length
    th = grid.theta
    h_c = film_thickness(bearing, state, th, np.zeros(1))  # the same at every ζ
    # f = a + b ζ exactly (∂h/∂θ and ∂h/∂t are linear in ζ).
    f_mid = source_fields(bearing, th, np.array([0.0, 1.0]), state, omega, viscosity)
    a = f_mid[:, :, :1]
    b = f_mid[:, :, 1:2] - a
    zz = z[None, None, :]
    p = (a * 0.5 * (zz**2 - 0.25 * L**2) + b / 6.0 * (zz**3 - 0.25 * L**2 * zz)) / h_c[None] ** 3
    return np.broadcast_to(h_c, (th.size, z.size)), p


def tilted_fields(bearing, grid, state, omega, viscosity, z):
    """Column-wise quadrature for a tilted journal; returns h at nodes and p (5, n_θ, n_ζ)
    (any dtype: also under a complex step)."""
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


def cavitated(p: np.ndarray):
    """The Reynolds/Gümbel condition per node: pressure, unit fields, cavitated interior."""
    positive = p[0] > 0.0
    return np.where(positive, p[0], 0.0), p[1:] * gumbel_weight(p[0]), ~positive[:, 1:-1]


def position_derivative(bearing, grid, state, omega, viscosity) -> np.ndarray:
    """∂p/∂(x, y, alpha, beta) of the column quadrature (4, n_θ, n_ζ) by complex step,
    masked to its full-film nodes [Pa/m, Pa/m, Pa/rad, Pa/rad]."""
    z = zeta_nodes(bearing, grid)
    out = np.empty((4, grid.n_theta, z.size))
    for k, (name, scale) in enumerate((("x", bearing.clearance), ("y", bearing.clearance),
                                       ("alpha", bearing.clearance / bearing.length),
                                       ("beta", bearing.clearance / bearing.length))):
        step = 1e-30 * scale
        st = replace(state, **{name: getattr(state, name) + 1j * step})
        _, p = tilted_fields(bearing, grid, st, omega, viscosity, z)
        out[k] = p[0].imag / step
    return out * gumbel_weight(p[0].real)


def nodal_resultants(bearing, grid, state, omega, viscosity) -> np.ndarray:
    """The nodal rule's resultants (5, 4) of the cavitated aligned film at ``state``."""
    _, p = aligned_fields(bearing, grid, state, omega, viscosity, zeta_nodes(bearing, grid))
    p0, dp, _ = cavitated(p)
    return pressure_resultants_reference(np.concatenate([p0[None], dp]), bearing, grid)


def exact_resultants(bearing, state, omega, viscosity, dtheta) -> np.ndarray:
    """(F_X, F_Y, M_X, M_Y) (5, 4) of the cavitated aligned film at the mid-plane position
    of ``state``: exact ζ integrals, boundary-following θ panels (any dtype)."""
    st = replace(state, alpha=0.0, beta=0.0)
    f_q = source_fields(bearing, np.array([0.0, 0.5 * np.pi]), np.array([0.0, 1.0]), st,
                        omega, viscosity)  # (5, 2 angles, 2 ζ)
    hq = film_thickness(bearing, st, np.array([0.0, 0.5 * np.pi, np.pi]), np.zeros(1))[:, 0]
    mean = 0.5 * (hq[0] + hq[2])
    a_h, b_h = f_q[:, :, 0], f_q[:, :, 1] - f_q[:, :, 0]
    h_h = np.array([mean, 0.5 * (hq[0] - hq[2]), hq[1] - mean])
    L = bearing.length
    th, w = theta_points(cuts(a_h[0].real, b_h[0].real, 0.5 * L), dtheta)
    return aligned_sums_reference(a_h, b_h, h_h, th, w, L, bearing.radius)


def cuts(a: np.ndarray, b: np.ndarray, half_length: float) -> np.ndarray:
    """Angles where ``a ± b L/6`` vanish, for first harmonics given at θ = 0 and π/2."""
    out = []
    for sign in (1.0, -1.0):
        c0 = a[0] + sign * b[0] * half_length / 3.0  # value at θ = 0: the cos coefficient
        c1 = a[1] + sign * b[1] * half_length / 3.0  # at θ = π/2: the sin coefficient
        if c0 == 0.0 and c1 == 0.0:
            continue
        root = np.arctan2(-c0, c1)  # c0 cos θ + c1 sin θ = 0
        out += [root, root + np.pi]
    return np.sort(np.mod(out, 2.0 * np.pi))


def theta_points(cuts: np.ndarray, dtheta: float) -> tuple[np.ndarray, np.ndarray]:
    """Gauss–Legendre points and weights on the arcs between ``cuts`` (the whole circle)."""
    edges = (np.concatenate([cuts, [cuts[0] + 2.0 * np.pi]]) if cuts.size
             else np.array([0.0, 2.0 * np.pi]))
    lo, span = edges[:-1], np.diff(edges)
    n = np.maximum(1, np.ceil(span / dtheta - 1e-9).astype(np.int64))
    n[span <= 0.0] = 0
    arc = np.repeat(np.arange(lo.size), n)  # the arc of every panel
    first = np.repeat(np.cumsum(n) - n, n)
    width = (span / np.maximum(n, 1))[arc]
    mid = lo[arc] + (np.arange(arc.size) - first + 0.5) * width
    half = 0.5 * width[:, None]
    return (mid[:, None] + half * _GL_X[None]).ravel(), (half * _GL_W[None]).ravel()


def aligned_sums_reference(a_h, b_h, h_h, th, w, L, R):
    """The exact sums from the harmonic coefficients of the sources ``a_h, b_h`` (5, 2) and
    the film ``h_h`` (3,) at the points ``th`` (weights ``w``); any dtype."""
    cs, sn = np.cos(th), np.sin(th)
    a = a_h[:, :1] * cs + a_h[:, 1:] * sn
    c = (b_h[:, :1] * cs + b_h[:, 1:] * sn) / 3.0
    h3 = (h_h[0] + h_h[1] * cs + h_h[2] * sn) ** 3
    # Where field 0 is positive: s(ζ) = a_0 + c_0 ζ < 0. The limits (and the cuts) are
    # taken from the real parts: under a complex step the pressure vanishes at them, so
    # their motion does not enter the derivative of the film's own resultants.
    half = 0.5 * L
    a0, c0 = a[0].real, c[0].real
    with np.errstate(divide="ignore", invalid="ignore"):
        root = np.clip(np.where(c0 != 0.0, -a0 / c0, 0.0), -half, half)
    z1 = np.where(c0 < 0.0, root, -half)
    z2 = np.where(c0 > 0.0, root, np.where((c0 == 0.0) & (a0 >= 0.0), -half, half))
    q = half**2

    def basis(z):  # z³/3 - q z, z⁴/4 - q z²/2, z⁵/5 - q z³/3
        zz = z * z
        return z * (zz / 3.0 - q), zz * (zz / 4.0 - q / 2.0), z * zz * (zz / 5.0 - q / 3.0)

    lo, hi = basis(z1), basis(z2)
    i0, i1, i2 = hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]
    scale = w / (2.0 * h3)
    col = (a * i0 + c * i1) * scale
    colz = (a * i1 + c * i2) * scale
    return np.stack([-R * (col @ cs), -R * (col @ sn), R * (colz @ sn), -R * (colz @ cs)],
                    axis=-1)
