"""``crankfilm reproduce --quick`` splits finite/short leakage and power into a film
factor and an orbit factor (``decomposition.csv``), and the findings give it as their
reason (the shared quick run of ``tests/conftest.py``)."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

pytestmark = pytest.mark.slow


def test_reproduce_writes_the_film_and_orbit_factors_of_every_finite_short_pair(
        quick_reproduce):
    dec = pd.read_csv(quick_reproduce / "decomposition.csv")
    table2 = pd.read_csv(quick_reproduce / "table2.csv")
    # one row per study point, bearing and quantity, for every point Table 2 pairs
    points = table2.groupby(["study", "point"])["bearing_model"].nunique().eq(2).sum()
    assert len(dec) == 4 * points
    np.testing.assert_allclose(dec["net"], dec["film_on_finite_orbit"]
                               * dec["orbit_of_short_film"], rtol=1e-15)
    np.testing.assert_allclose(dec["net"], dec["finite_on_finite"] / dec["short_on_short"],
                               rtol=1e-15)
    # the net is what the runs report: Table 2's finite/short at the baseline
    base = table2[table2["study"] == "baseline"].set_index("bearing_model")
    for b in ("main", "sub"):
        for q, col in (("leakage", "leakage_cm3_per_h"), ("power", "power_W")):
            row = dec[(dec["study"] == "baseline") & (dec["bearing"] == b)
                      & (dec["quantity"] == q)].iloc[0]
            ratio = base.loc["finite", f"{b}_bearing.{col}"] / base.loc["short",
                                                                       f"{b}_bearing.{col}"]
            np.testing.assert_allclose(row["net"], ratio, rtol=1e-9)


def test_leakage_finding_gives_the_baseline_film_factor_as_its_reason(quick_reproduce):
    found = {r["finding"]: r for r in
             json.loads((quick_reproduce / "findings.json").read_text())["findings"]}
    leak = found["Finite model: lower side leakage than the short model."]
    dec = pd.read_csv(quick_reproduce / "decomposition.csv")
    base = dec[(dec["study"] == "baseline") & (dec["quantity"] == "leakage")]
    film = "/".join(f"{v:.3g}" for v in base["film_on_finite_orbit"])
    # the reason of a finding that fails, else part of what our runs give
    why = leak["ours"] if leak["holds"] else leak["reason"]
    assert f"film factor, finite over short film on the same journal motion, {film}" in why
    assert "the paper's argument" in why
    assert "film factor" in found["Finite model: higher bearing friction power than the "
                                  "short model."]["ours"]
