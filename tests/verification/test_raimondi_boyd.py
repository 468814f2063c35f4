"""Finite bearing against Raimondi & Boyd (1958), every row, at the default grid."""

from __future__ import annotations

import pytest

from crankfilm import validation
from crankfilm.film.steady import dimensionless

ROWS = validation.raimondi_boyd_table()


@pytest.mark.parametrize("row", ROWS, ids=[f"LD{r['l_over_d']:g}-eps{r['eps']:g}" for r in ROWS])
def test_finite_bearing_matches_raimondi_boyd(row, validation_rows):
    # S, (R/C) f, Q/(RCNL) within 2 %, P/p_max within 4 %, attitude within 1.5°, Q_s/Q
    # within 0.02: the rows of the validation page.
    rows = validation.raimondi_boyd(row)
    validation_rows("raimondi_boyd", rows)
    assert [(c.tolerance, c.kind) for c in rows] == [
        (0.02, "rel"), (1.5, "abs"), (0.02, "rel"), (0.02, "rel"), (0.02, "abs"), (0.04, "rel")]
    for c in rows:
        assert c.holds, c
    got = dimensionless(row["l_over_d"], row["eps"], "finite", "reynolds", "hmax")
    assert got["min_film_ratio"] == pytest.approx(1.0 - row["eps"], rel=1e-12)


@pytest.mark.parametrize("row", ROWS, ids=[f"LD{r['l_over_d']:g}-eps{r['eps']:g}" for r in ROWS])
def test_default_grid_is_within_half_a_percent_of_the_grid_converged_bearing(row):
    """S, attitude and friction variable on the default grid against the Richardson
    extrapolation (second order) of the grids 2x and 4x finer, every Raimondi–Boyd row
    (up to 0.65 % off with the trapezoidal rule across the film; 0.41 % now)."""
    from crankfilm.film.journal import Grid

    grids = (Grid(), Grid(144, 48), Grid(288, 96))
    v = [dimensionless(row["l_over_d"], row["eps"], "finite", "reynolds", "hmax", g)
         for g in grids]
    for key in ("sommerfeld", "attitude_deg", "friction_variable"):
        a, b, c = (x[key] for x in v)
        assert a == pytest.approx(c + (c - b) / 3.0, rel=5e-3), key
