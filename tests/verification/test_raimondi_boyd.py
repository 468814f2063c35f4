"""Finite bearing against Raimondi & Boyd (1958), every row, at the default grid."""

from __future__ import annotations

import pytest

from crankfilm.film.steady import dimensionless
from tests.conftest import raimondi_boyd_rows

ROWS = raimondi_boyd_rows()


@pytest.mark.parametrize("row", ROWS, ids=[f"LD{r['l_over_d']:g}-eps{r['eps']:g}" for r in ROWS])
def test_finite_bearing_matches_raimondi_boyd(row):
    got = dimensionless(row["l_over_d"], row["eps"], "finite", "reynolds", "hmax")
    assert got["sommerfeld"] == pytest.approx(row["sommerfeld"], rel=0.02)
    assert abs(got["attitude_deg"] - row["attitude_deg"]) <= 1.5
    assert got["friction_variable"] == pytest.approx(row["friction_variable"], rel=0.02)
    assert got["flow_variable"] == pytest.approx(row["flow_variable"], rel=0.02)
    assert abs(got["side_flow_ratio"] - row["side_flow_ratio"]) <= 0.02
    assert got["p_over_pmax"] == pytest.approx(row["p_over_pmax"], rel=0.04)
    assert got["min_film_ratio"] == pytest.approx(1.0 - row["eps"], rel=1e-12)
