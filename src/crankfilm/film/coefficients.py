"""Linearised dynamic coefficients of a journal bearing about its steady position.

The film force of a journal displaced by (δx, δy) and moving at (δẋ, δẏ) about the
equilibrium is ``F ≈ F_0 - k δx - c δẋ``: the stiffness ``k = -∂F/∂x`` comes from the
position derivative of the film (:func:`crankfilm.film.bearing.position_jacobian`), the damping
``c = -∂F/∂ẋ`` from the unit-velocity fields (``BearingLoads.jacobian``), both exact on the
film's cavitation set.

Frame of the load: axis ``x`` along the static load W (the way it pushes the journal),
axis ``y`` 90° ahead of it in the direction of rotation. Dimensionless forms:
``K_ij = k_ij C / W`` and ``B_ij = c_ij C ω / W``.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from crankfilm.film.bearing import BearingFilm, position_jacobian
from crankfilm.film.journal import Grid, JournalBearing, JournalState

#: Index pairs of the coefficients, in the order of the output keys.
PAIRS = ("xx", "xy", "yx", "yy")


@dataclass(frozen=True)
class Coefficients:
    """Stiffness and damping of a film in the frame of its load.

    Attributes
    ----------
    stiffness : ndarray, shape (2, 2)
        k_ij [N/m].
    damping : ndarray, shape (2, 2)
        c_ij [N s/m].
    load : float
        Static load W carried by the film [N].
    """

    stiffness: np.ndarray
    damping: np.ndarray
    load: float

    def dimensionless(self, clearance: float, omega: float) -> dict[str, float]:
        """``K_ij = k_ij C/W`` and ``B_ij = c_ij C ω/W`` keyed ``K_xx .. B_yy``."""
        K = self.stiffness * clearance / self.load
        B = self.damping * clearance * omega / self.load
        out = {f"K_{p}": float(K.flat[i]) for i, p in enumerate(PAIRS)}
        out.update({f"B_{p}": float(B.flat[i]) for i, p in enumerate(PAIRS)})
        return out


def load_frame(force: np.ndarray) -> np.ndarray:
    """Rows: the unit axes x (along the load ``-force``) and y (x turned +90°) [-]."""
    ex = -np.asarray(force, dtype=float) / np.hypot(*force)
    return np.array([ex, [-ex[1], ex[0]]])


def film_coefficients(bearing: JournalBearing, grid: Grid, state: JournalState, omega: float,
                      viscosity: float, film: BearingFilm, model: str = "finite",
                      cavitation: str = "reynolds", feed: str = "none") -> Coefficients:
    """Coefficients of a solved, aligned film about its own state (translations only).

    Parameters are those :func:`crankfilm.film.bearing.solve_bearing` was given for ``film``;
    the state should be steady (zero velocities) for the result to be the linearisation
    about an equilibrium.
    """
    k = -position_jacobian(bearing, grid, state, omega, viscosity, film, model, cavitation,
                           feed)[:2, :2]
    c = -film.loads.jacobian[:2, :2]
    T = load_frame(film.loads.force)
    return Coefficients(T @ k @ T.T, T @ c @ T.T, float(np.hypot(*film.loads.force)))


def short_bearing_closed_form(eps: float) -> tuple[np.ndarray, np.ndarray]:
    """Short-bearing (Ocvirk, π film) K_ij and B_ij in the frame of the load.

    The classical closed forms (e.g. Friswell et al., *Dynamics of Rotating Machines*,
    2010, §5.5, with their horizontal u = our y and vertical v = our -x), valid for any
    L/D since the coefficients scale with the load.
    """
    e2 = eps * eps
    pi2 = np.pi**2
    h0 = 1.0 / (pi2 * (1 - e2) + 16 * e2) ** 1.5
    s = np.sqrt(1 - e2)
    a_uu = 4 * h0 * (pi2 * (2 - e2) + 16 * e2)
    a_uv = h0 * np.pi * (pi2 * (1 - e2) ** 2 - 16 * e2 * e2) / (eps * s)
    a_vu = -h0 * np.pi * (pi2 * (1 - e2) * (1 + 2 * e2) + 32 * e2 * (1 + e2)) / (eps * s)
    a_vv = 4 * h0 * (pi2 * (1 + 2 * e2) + 32 * e2 * (1 + e2) / (1 - e2))
    b_uu = 2 * np.pi * h0 * s * (pi2 * (1 + 2 * e2) - 16 * e2) / eps
    b_uv = -8 * h0 * (pi2 * (1 + 2 * e2) - 16 * e2)
    b_vv = 2 * np.pi * h0 * (pi2 * (1 - e2) ** 2 + 48 * e2) / (eps * s)
    # (x, y) = (-v, u)
    K = np.array([[a_vv, -a_vu], [-a_uv, a_uu]])
    B = np.array([[b_vv, -b_uv], [-b_uv, b_uu]])
    return K, B


def dimensionless_coefficients(l_over_d: float, eps: float, model: str = "finite",
                               cavitation: str = "reynolds", feed: str = "hmax",
                               grid: Grid | None = None) -> dict[str, float]:
    """K_xx..K_yy, B_xx..B_yy of an aligned bearing at eccentricity ratio ``eps``.

    With an oil feed the line of centres lies on the grid's θ = 0 (the feed line on a
    node, as in :func:`crankfilm.film.steady.dimensionless`); without one it lies half a cell
    off, so the rupture and re-formation lines of an aligned film (at the extremes of h
    for the short model) fall between nodes, where the rectangle rule integrates their
    kink to second order instead of first.
    """
    from crankfilm.film.bearing import solve_bearing
    from crankfilm.film.steady import check_eccentricity

    check_eccentricity(eps)
    grid = grid or Grid()
    R, C, mu, N = 0.01, 1e-5, 0.01, 50.0  # scale-free, as in steady.dimensionless
    bearing = JournalBearing(R, 2 * R * l_over_d, C)
    omega = 2 * np.pi * N
    from crankfilm.film.feed import as_feed

    ang = 0.0 if not as_feed(feed).empty and model == "finite" else 0.5 * grid.dtheta
    st = JournalState(x=eps * C * np.cos(ang), y=eps * C * np.sin(ang))
    bf = solve_bearing(bearing, grid, st, omega, mu, model, cavitation, feed,
                       where="steady bearing")
    co = film_coefficients(bearing, grid, st, omega, mu, bf, model, cavitation, feed)
    return co.dimensionless(C, omega)


def equilibrium_coefficients(bearing: JournalBearing, omega: float, viscosity: float,
                             load: float, model: str = "finite", cavitation: str = "reynolds",
                             feed: str = "hmax", grid: Grid | None = None) -> Coefficients:
    """Coefficients about the equilibrium under a steady load [N/m, N s/m]."""
    from crankfilm.film.steady import equilibrium

    grid = grid or Grid()
    eq = equilibrium(bearing, omega, viscosity, load, model, cavitation, feed, grid)
    st = eq.film_frame_state(bearing.clearance)
    return film_coefficients(bearing, grid, st, omega, viscosity, eq.film, model, cavitation,
                             feed)


#: Columns of the speed table, named as ROSS's ``BearingElement`` keywords.
ROSS_COLUMNS = ("frequency", "kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy")


def speed_table(bearing: JournalBearing, viscosity: float, load: float, speeds: np.ndarray,
                model: str = "finite", cavitation: str = "reynolds", feed: str = "hmax",
                grid: Grid | None = None) -> list[dict[str, float]]:
    """Coefficients over a range of speeds, in the axes of a rotordynamics model.

    ROSS (and most rotor codes) take x horizontal and y vertical with the load (gravity)
    along -y and the shaft turning from x towards y; in the frame of the load that is
    ``x_rotor = y_load`` and ``y_rotor = -x_load``.

    Parameters
    ----------
    speeds : array of float
        Shaft speeds [rad/s] (the synchronous frequency of each row).

    Returns
    -------
    list of dict
        One row per speed with the keys :data:`ROSS_COLUMNS` [rad/s, N/m, N s/m].
    """
    P = np.array([[0.0, 1.0], [-1.0, 0.0]])
    rows = []
    for w in np.asarray(speeds, dtype=float):
        co = equilibrium_coefficients(bearing, float(w), viscosity, load, model, cavitation,
                                      feed, grid)
        k = P @ co.stiffness @ P.T
        c = P @ co.damping @ P.T
        row = {"frequency": float(w)}
        row.update({f"k{p}": float(k.flat[i]) for i, p in enumerate(PAIRS)})
        row.update({f"c{p}": float(c.flat[i]) for i, p in enumerate(PAIRS)})
        rows.append(row)
    return rows


def write_ross_table(path: Path, rows: list[dict[str, float]]) -> None:
    """Write :func:`speed_table` rows as CSV, one column per ROSS keyword.

    Read back with ``df = pandas.read_csv(path)`` and
    ``ross.BearingElement(n=..., **{c: df[c].to_numpy() for c in ROSS_COLUMNS})``.
    """
    with Path(path).open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(ROSS_COLUMNS))
        w.writeheader()
        for r in rows:
            w.writerow({k: repr(r[k]) for k in ROSS_COLUMNS})
