"""Validation of grooved bearings: Lund & Thomsen's two-axial-groove coefficient table."""

from __future__ import annotations

import csv
from importlib import resources

import numpy as np

from crankfilm.validation.common import Comparison

LUND_THOMSEN = ("Lund & Thomsen (1978), ASME Topics in Fluid Film Bearing and Rotor Bearing "
                "System Design and Optimization, pp. 1–28, two 20° axial grooves")

#: 2.5° around, so that each 20° groove covers 9 node lines with its edges on nodes (the
#: pads are exactly 160°), and 48 axial intervals: halving the spacing again (288x96)
#: moves no value by more than a tenth of its tolerance.
GRID = (144, 48)
#: The table's tolerances (those of ROSS's literature tests): ε and the attitude
#: absolute, every coefficient within 0.06 + 0.06 of its magnitude.
EPS_TOL, ATTITUDE_TOL, COEFF_ABS, COEFF_REL = 0.01, 0.5, 0.06, 0.06
_COEFFS = ("K_xx", "K_xy", "K_yx", "K_yy", "B_xx", "B_xy", "B_yy")


def lund_thomsen_table() -> list[dict[str, float]]:
    """Rows of the Lund & Thomsen table shipped with the package
    (``config/data/lund_thomsen_1978.csv``)."""
    text = (resources.files("crankfilm").joinpath("config", "data", "lund_thomsen_1978.csv")
            .read_text(encoding="utf-8"))
    lines = [ln for ln in text.splitlines() if not ln.startswith("#")]
    return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(lines)]


def two_groove_numbers(l_over_d: float, sommerfeld: float, feed=None,
                       grid: tuple[int, int] = GRID) -> dict[str, float]:
    """ε, attitude [deg] and the dimensionless K and B of a steady bearing at Sommerfeld
    number ``sommerfeld``, in Lund & Thomsen's groups and frame.

    The load is along -Y and θ runs from +X in the direction of rotation, so the grooves
    at ±90° from the load lie at θ = 0 and π (``feed`` None: those two, 20° wide, at the
    crankcase pressure). :func:`~crankfilm.film.coefficients.film_coefficients` gives k
    and c in the frame of the load (x along it, y 90° ahead), which is theirs.
    """
    from crankfilm.film.coefficients import film_coefficients
    from crankfilm.film.feed import AxialGroove
    from crankfilm.film.journal import Grid, JournalBearing
    from crankfilm.film.steady import equilibrium

    if feed is None:
        w = np.radians(20.0)
        feed = (AxialGroove(0.0, w), AxialGroove(np.pi, w))
    g = Grid(*grid)
    R, C, mu, N = 0.05, 1e-4, 0.02, 50.0  # scale-free: any consistent sizes [m, Pa s, 1/s]
    bearing = JournalBearing(R, 2 * R * l_over_d, C)
    omega = 2 * np.pi * N
    load = mu * N * bearing.length * 2 * R * (R / C) ** 2 / sommerfeld
    eq = equilibrium(bearing, omega, mu, load, "finite", "reynolds", feed, g)
    co = film_coefficients(bearing, g, eq.film_frame_state(C), omega, mu, eq.film,
                           "finite", "reynolds", feed)
    return {"eps": eq.eccentricity, "attitude_deg": eq.attitude_deg, "load": co.load,
            "applied_load": load, **co.dimensionless(C, omega)}


def lund_thomsen(row: dict[str, float] | None = None, feed=None,
                 grid: tuple[int, int] = GRID) -> list[Comparison]:
    """The finite model with two 20° axial grooves at the horizontal split (Reynolds
    cavitation, ambient supply) against one row of Lund & Thomsen's table, or every row
    (``feed`` and ``grid`` as :func:`two_groove_numbers` takes them).

    The table prints one off-diagonal damping; the film's damping is symmetric, so both
    of ours are compared with it. A coefficient's tolerance is ``0.06 + 0.06 |ref|``.
    """
    rows = lund_thomsen_table() if row is None else [row]
    out = []
    for r in rows:
        got = two_groove_numbers(r["l_over_d"], r["sommerfeld"], feed, grid)
        case = f"L/D = {r['l_over_d']:g}, S = {r['sommerfeld']:g}"
        out.append(Comparison("Lund–Thomsen", case, "eccentricity ratio ε", got["eps"],
                              r["eps"], EPS_TOL, "abs", LUND_THOMSEN))
        out.append(Comparison("Lund–Thomsen", case, "attitude angle", got["attitude_deg"],
                              r["attitude_deg"], ATTITUDE_TOL, "abs", LUND_THOMSEN, "deg"))
        pairs = [(k, k) for k in _COEFFS] + [("B_yx", "B_xy")]
        for ours, theirs in pairs:
            ref = r[theirs]
            out.append(Comparison("Lund–Thomsen", case, ours, got[ours], ref,
                                  COEFF_ABS + COEFF_REL * abs(ref), "abs", LUND_THOMSEN))
    return out
