"""Two-axial-groove journal bearing against Lund & Thomsen's published table.

Source: Lund, J. W. & Thomsen, K. K. (1978), "A calculation method and data for the
dynamic coefficients of oil-lubricated journal bearings", in *Topics in Fluid Film
Bearing and Rotor Bearing System Design and Optimization*, ASME, pp. 1-28: the table of
the plain bearing with two 20° axial grooves at the horizontal split (two 160° pads),
isoviscous, ambient supply, Swift–Stieber cavitation (our ``cavitation="reynolds"``).
The rows are those the literature tests of ROSS use (``ross/tests/test_fluid_film_literature.py``
in petrobras/ross), at their tolerances.

The L/D = 1 table's S = 0.358 row is left out, as there: its printed Kyy (1.48, against
1.56 and 1.55 in the rows on either side) breaks the column's otherwise smooth trend, a
misprint in the table rather than physics: this film's Kyy runs smoothly through a
broad maximum there (1.565, 1.594, 1.617, 1.630, 1.629, 1.561 at S = 0.635, 0.5, 0.42,
0.358, 0.3, 0.235), 0.15 above the printed value, just outside the tolerance.

Frames. L&T put x along the (downward) load and y horizontal, 90° ahead of x in the
direction of rotation; ``S = μ N L D (R/C)² / W`` with N [rev/s], ``K_ij = k_ij C / W``,
``B_ij = c_ij C ω / W``. Our load is along -Y, θ runs from +X in the direction of
rotation, so the grooves ±90° from the load are at θ = 3π/2 ± π/2, i.e. θ = 0 and π; and
:func:`~crankfilm.film.coefficients.film_coefficients` already gives k and c in the frame
of the load (x = -Y, y = +X), which is L&T's: their K_xx is our ``K_xx`` and so on, no
sign change.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from crankfilm.film.coefficients import film_coefficients
from crankfilm.film.feed import AxialGroove, FeedSet
from crankfilm.film.journal import Grid, JournalBearing
from crankfilm.film.steady import equilibrium

# (S, ε, attitude [deg], Kxx, Kxy, Kyx, Kyy, Bxx, Bxy, Byy) per L/D.
LUND_THOMSEN = {
    0.5: [
        (1.656, 0.244, 65.85, 1.69, 5.06, -2.20, 1.95, 9.93, 2.15, 4.80),
        (0.917, 0.372, 57.45, 2.12, 4.01, -1.30, 1.85, 7.70, 2.06, 3.23),
        (0.580, 0.477, 51.01, 2.67, 3.70, -0.78, 1.75, 6.96, 1.94, 2.40),
        (0.379, 0.570, 45.43, 3.33, 3.64, -0.43, 1.68, 6.76, 1.87, 1.89),
        (0.244, 0.655, 40.25, 4.21, 3.74, -0.13, 1.64, 6.87, 1.82, 1.54),
    ],
    1.0: [
        (0.991, 0.150, 70.58, 1.56, 7.29, -2.16, 1.52, 14.66, 1.58, 4.49),
        (0.635, 0.224, 63.54, 1.62, 5.33, -1.57, 1.56, 10.80, 1.70, 3.41),
        (0.235, 0.460, 49.27, 2.19, 3.57, -0.80, 1.55, 7.36, 1.89, 2.19),
        (0.159, 0.559, 44.33, 2.73, 3.36, -0.48, 1.48, 6.94, 1.78, 1.74),
        (0.108, 0.650, 39.72, 3.45, 3.34, -0.23, 1.44, 6.89, 1.72, 1.43),
    ],
}
CASES = [(ld, row) for ld, rows in LUND_THOMSEN.items() for row in rows]
IDS = [f"L/D={ld}-S={row[0]}" for ld, row in CASES]

#: 2.5° around (each 20° groove covers 9 node lines, its edges on nodes: the pads are
#: exactly 160°), 48 axial intervals. Halving the spacing again (288x96) moves no value
#: by more than a tenth of its tolerance; the default 72x24 passes too, but moves by up
#: to half a tolerance to this grid.
GRID = Grid(144, 48)
GROOVE_WIDTH = np.radians(20.0)
TWO_GROOVES = (AxialGroove(0.0, GROOVE_WIDTH), AxialGroove(np.pi, GROOVE_WIDTH))
# The numbers are scale-free; any consistent sizes give them [m, m, Pa s, rev/s].
R, C, MU, N = 0.05, 1e-4, 0.02, 50.0


def _lund_thomsen_numbers(l_over_d: float, sommerfeld: float, feed) -> dict[str, float]:
    """ε, attitude and K, B of the equilibrium at Sommerfeld number S, in L&T's groups."""
    bearing = JournalBearing(R, 2 * R * l_over_d, C)
    omega = 2 * np.pi * N
    load = MU * N * bearing.length * 2 * R * (R / C) ** 2 / sommerfeld
    eq = equilibrium(bearing, omega, MU, load, "finite", "reynolds", feed, GRID)
    co = film_coefficients(bearing, GRID, eq.film_frame_state(C), omega, MU, eq.film,
                           "finite", "reynolds", feed)
    assert co.load == pytest.approx(load, rel=1e-8)  # balanced: the groups use W
    return {"eps": eq.eccentricity, "phi": eq.attitude_deg, **co.dimensionless(C, omega)}


@pytest.mark.parametrize(("l_over_d", "row"), CASES, ids=IDS)
def test_two_axial_groove_bearing_matches_lund_thomsen(l_over_d, row):
    sommerfeld, eps, phi, kxx, kxy, kyx, kyy, bxx, bxy, byy = row
    got = _lund_thomsen_numbers(l_over_d, sommerfeld, TWO_GROOVES)
    assert_allclose(got["eps"], eps, atol=0.01, err_msg=f"ε at S={sommerfeld}")
    assert_allclose(got["phi"], phi, atol=0.5, err_msg=f"attitude at S={sommerfeld}")
    # L&T print one off-diagonal damping: the film's is symmetric.
    for key, ref in (("K_xx", kxx), ("K_xy", kxy), ("K_yx", kyx), ("K_yy", kyy),
                     ("B_xx", bxx), ("B_xy", bxy), ("B_yx", bxy), ("B_yy", byy)):
        assert_allclose(got[key], ref, rtol=0.06, atol=0.06,
                        err_msg=f"{key} at L/D={l_over_d}, S={sommerfeld} vs Lund & Thomsen")


def test_each_twenty_degree_groove_holds_nine_node_lines_leaving_160_degree_pads():
    held, _ = FeedSet(TWO_GROOVES).held(GRID.theta, np.linspace(-0.5, 0.5, GRID.n_axial + 1),
                                        R, None)
    lines = np.flatnonzero(held[:, 0])
    assert np.all(held == held[:, :1])  # along the whole length
    assert lines.tolist() == [*range(0, 5), *range(68, 77), *range(140, 144)]
    pads = np.diff(np.r_[lines, lines[0] + GRID.n_theta]) - 1  # free lines between grooves
    assert sorted(pads[pads > 0] + 1) == [64, 64]  # 64 x 2.5° = 160° from edge to edge
