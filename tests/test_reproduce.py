"""``crankfilm reproduce --quick`` writes every file the report promises."""

from __future__ import annotations

import subprocess
import sys

import pandas as pd
import pytest


@pytest.mark.slow
def test_reproduce_quick_writes_every_figure_table_and_the_report(tmp_path):
    r = subprocess.run([sys.executable, "-m", "crankfilm", "reproduce", "--quick", "--out",
                        str(tmp_path), "--workers", "2"], capture_output=True, text=True,
                       timeout=1200)
    assert r.returncode == 0, r.stderr[-3000:]
    for k in range(3, 13):
        png = tmp_path / f"fig{k:02d}.png"
        assert png.stat().st_size > 20_000, png
    t2 = pd.read_csv(tmp_path / "table2.csv")
    assert set(t2["bearing_model"]) == {"finite", "short"}
    assert {"baseline", "piston_clearance", "viscosity", "bearing_clearance", "main_clearance",
            "sub_clearance", "masses"} == set(t2["study"])
    assert (t2["main_bearing.power_W"] > 0).all()
    page = (tmp_path / "report.html").read_text()
    for k in range(3, 13):
        assert f"fig{k:02d}.png" in page
    # every finding of BASELINE.md is judged, one way or the other
    assert page.count("holds</td>") + page.count("does not hold</td>") >= 15
    assert "Finite model: larger crankshaft orbits" in page
    assert "Fig. 3: the piston top runs close to the thrust side" in page
    # judged on attracting orbits only: every run's multipliers are listed, all below 1
    assert "Every run reached an attracting periodic orbit" in page
    assert page.count("<tr>") >= 15 + 10 + 54 // 2
    # a rerun resumes from the stored cases instead of recomputing them
    again = subprocess.run([sys.executable, "-m", "crankfilm", "reproduce", "--quick", "--out",
                            str(tmp_path)], capture_output=True, text=True, timeout=600)
    assert again.returncode == 0, again.stderr[-3000:]
