"""Finite bearing against Raimondi & Boyd (1958), every row, at the default grid."""

from __future__ import annotations

import pytest

from crankfilm import validation
from crankfilm.film.steady import dimensionless

ROWS = validation.raimondi_boyd_table()


@pytest.mark.parametrize("row", ROWS, ids=[f"LD{r['l_over_d']:g}-eps{r['eps']:g}" for r in ROWS])
def test_finite_bearing_matches_raimondi_boyd(row):
    # S, (R/C) f, Q/(RCNL) within 2 %, P/p_max within 4 %, attitude within 1.5°, Q_s/Q
    # within 0.02: the rows of the validation page.
    rows = validation.raimondi_boyd(row)
    assert [(c.tolerance, c.kind) for c in rows] == [
        (0.02, "rel"), (1.5, "abs"), (0.02, "rel"), (0.02, "rel"), (0.02, "abs"), (0.04, "rel")]
    for c in rows:
        assert c.holds, c
    got = dimensionless(row["l_over_d"], row["eps"], "finite", "reynolds", "hmax")
    assert got["min_film_ratio"] == pytest.approx(1.0 - row["eps"], rel=1e-12)
