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

from crankfilm.film.feed import AxialGroove, FeedSet
from crankfilm.film.journal import Grid
from crankfilm.validation.grooves import GRID, lund_thomsen, lund_thomsen_table, two_groove_numbers

ROWS = lund_thomsen_table()
IDS = [f"L/D={r['l_over_d']:g}-S={r['sommerfeld']:g}" for r in ROWS]
GROOVE_WIDTH = np.radians(20.0)
TWO_GROOVES = (AxialGroove(0.0, GROOVE_WIDTH), AxialGroove(np.pi, GROOVE_WIDTH))
R = 0.05


def test_the_table_has_its_ten_rows_at_both_length_ratios():
    assert len(ROWS) == 10
    assert sorted({r["l_over_d"] for r in ROWS}) == [0.5, 1.0]


@pytest.mark.parametrize("row", ROWS, ids=IDS)
def test_two_axial_groove_bearing_matches_lund_thomsen(row, validation_rows):
    rows = lund_thomsen(row)
    validation_rows("lund_thomsen", rows)
    assert len(rows) == 10  # ε, attitude, four K, four B
    failed = [str(c) for c in rows if not c.holds]
    assert not failed, failed


def test_equilibrium_balances_the_load_the_sommerfeld_number_gives():
    """The groups divide by W: the film must carry exactly the applied load."""
    got = two_groove_numbers(0.5, 0.58)
    assert got["load"] == pytest.approx(got["applied_load"], rel=1e-8)


def test_each_twenty_degree_groove_holds_nine_node_lines_leaving_160_degree_pads():
    g = Grid(*GRID)
    zeta = np.linspace(-0.5, 0.5, g.n_axial + 1)
    held, _ = FeedSet(TWO_GROOVES).held(g.theta, zeta, R, None)
    lines = np.flatnonzero(held[:, 0])
    assert np.all(held == held[:, :1])  # along the whole length
    assert lines.tolist() == [*range(0, 5), *range(68, 77), *range(140, 144)]
    pads = np.diff(np.r_[lines, lines[0] + g.n_theta]) - 1  # free lines between grooves
    assert sorted(pads[pads > 0] + 1) == [64, 64]  # 64 x 2.5° = 160° from edge to edge
