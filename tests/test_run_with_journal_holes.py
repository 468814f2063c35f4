"""The baseline compressor with each bearing fed only through a hole in its journal,
under the mass-conserving film: the coupled run reaches an attracting orbit."""

from __future__ import annotations

import json

import pytest

from tests.cli import run_cli

HOLES = ["--set", "main_bearing.feeds=journal_hole 0deg 0mm 3mm",
         "--set", "sub_bearing.feeds=journal_hole 0deg 0mm 3mm"]
# Coarse numerics a run with holes still settles on (36x12, 180 steps: the level the
# default run starts its fine search from).
COARSE = ["--set", "numerics.bearing_grid=36x12", "--set", "numerics.piston_grid=18x8",
          "--set", "numerics.steps_per_cycle=180"]


@pytest.mark.slow
def test_baseline_fed_through_journal_holes_reaches_an_attracting_orbit_under_jfo(tmp_path):
    r = run_cli("run", "--set", "numerics.cavitation=jfo",
                "--set", "numerics.piston_cavitation=reynolds", *HOLES, *COARSE,
                "--out", str(tmp_path))
    assert r.returncode == 0, r.stdout + r.stderr
    s = json.loads((tmp_path / "summary.json").read_text())
    search = s["orbit_search"]
    assert search["shaft_converged"], search["shaft_search"]
    assert s["stability"]["shaft_max_multiplier"] < 1.0
    assert "attracting orbit" in s["stability"]["shaft_max_multiplier_of"]
    for b in ("main_bearing", "sub_bearing"):
        # a periodic content (to the orbit tolerance): the holes feed what the sides leak
        assert s[b]["leakage_cm3_per_h"] == pytest.approx(s[b]["supply_cm3_per_h"], rel=2e-3)
        assert s[b]["cavitated_fraction"] > 0.3
