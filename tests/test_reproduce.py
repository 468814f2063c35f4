"""``crankfilm reproduce --quick``: every file the report promises, the finite-vs-short
findings the quick run must show, and a rerun that recomputes nothing."""

from __future__ import annotations

import html
import json
import re
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

STUDIES = {"baseline", "piston_clearance", "viscosity", "bearing_clearance", "main_clearance",
           "sub_clearance", "masses"}
#: Cases of the quick run: the baseline and 6 studies of 3 points, under both models.
N_CASES = 2 * (1 + 6 * 3)
#: And the cavitation comparison's: the baseline point, finite model, under gumbel and jfo.
N_COMPARED = 2
#: The mixed-lubrication studies beside the paper's (finite model only), and their cases:
#: the baseline under jfo, the roughness at 0, 0.3 and 0.8 µm, the diluted oil.
MIXED = {"baseline_jfo": 1, "roughness": 3, "low_viscosity": 1}
BEARINGS = ("main_bearing", "sub_bearing")


def _reproduce(out: Path, *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "crankfilm", "reproduce", "--quick", "--out",
                           str(out), *extra], capture_output=True, text=True, timeout=1200)


def _verdicts(page: str) -> dict[str, bool]:
    """Each finding of the report, and whether it is marked as holding."""
    rows = re.findall(r"<tr data-finding='(.*?)'>.*?<td class='(ok|no)'><b>", page, re.S)
    return {html.unescape(text): mark == "ok" for text, mark in rows}


def _records(out: Path) -> dict[str, int]:
    """Every file of every case record, with its modification time [ns]."""
    return {str(p.relative_to(out)): p.stat().st_mtime_ns
            for p in out.glob("studies/*/cases/*/*")}


def _models(table: pd.DataFrame, point: str) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The finite and the short rows, aligned on (study, ``point``)."""
    fin = table[table["bearing_model"] == "finite"].set_index(["study", point]).sort_index()
    sho = table[table["bearing_model"] == "short"].set_index(["study", point]).sort_index()
    assert list(fin.index) == list(sho.index)
    return fin, sho


def _check_mixed_runs_reported(out: Path, page: str) -> None:
    """The mixed-lubrication studies ran (finite model), and the report says how each run
    ended: the headline counts every run, a failed run is listed with its error in its
    study's table, a run without a periodic orbit is named in the list of those, and only
    when there is none of either does the report say that every run attracts.

    (At the quick numerics, as of the merge of the mixed-lubrication model, baseline_jfo's
    piston finds no periodic orbit in 30 revolutions and the diluted-oil point fails: the
    main bearing's rough surfaces are pressed through each other, h/σ < 0.)"""
    runs = {p.parent.name: pd.read_csv(p) for p in out.glob("studies/*/sweep.csv")}
    assert {k: len(runs[k]) for k in MIXED} == MIXED
    assert all(set(runs[k]["bearing_model"]) == {"finite"} for k in MIXED)
    table = pd.concat(runs.values())
    n_failed = int((table["status"] != "ok").sum())
    headline = re.sub(r"<[^>]+>", "", re.sub(r"\s+", " ", page))
    counts = re.search(r"(\d+) runs: (\d+) on attracting periodic orbits.*?; (\d+) collapsed "
                       r"films.*?; (\d+) failed", headline)
    assert counts and int(counts[1]) == len(table), headline[:600]
    assert int(counts[3]) + int(counts[4]) == n_failed
    lost = [f"{k} {r['case_id']} ({r['cycles']} revolutions)" for k, t in runs.items()
            for _, r in t.iterrows() if r["status"] == "ok" and not bool(r["converged"])]
    for k in MIXED:
        for _, r in runs[k][runs[k]["status"] != "ok"].iterrows():
            assert (f"<td>{html.escape(r['case_id'])}</td><td colspan='6'>failed: "
                    f"{html.escape(r['error'])}</td>") in page, (k, r["case_id"])
    for name in lost:
        assert html.escape(name) in page, name
    every = "Every run reached an attracting periodic orbit"
    assert (every in page) == (not lost), lost


@pytest.mark.slow
def test_reproduce_quick_writes_every_figure_table_and_the_report(quick_reproduce):
    # the run itself (``--quick --workers 2``) is the session fixture of tests/conftest.py,
    # shared with the browser test of its report
    tmp_path = quick_reproduce
    for k in range(3, 13):
        png = tmp_path / f"fig{k:02d}.png"
        assert png.stat().st_size > 20_000, png
    t2 = pd.read_csv(tmp_path / "table2.csv")
    assert set(t2["bearing_model"]) == {"finite", "short"}
    assert STUDIES == set(t2["study"])
    assert (t2["main_bearing.power_W"] > 0).all()
    page = (tmp_path / "report.html").read_text()
    for k in range(3, 13):
        assert f"fig{k:02d}.png" in page
    # every finding of BASELINE.md is judged, one way or the other
    assert len(_verdicts(page)) >= 15
    assert "Finite model: larger crankshaft orbits" in page
    assert "Fig. 3: the piston top runs close to the thrust side" in page
    # every run's multipliers are listed; the report names each run that failed or found
    # no attracting orbit (the paper's studies all attract, below)
    assert page.count("<tr>") >= 15 + 10 + 54 // 2
    _check_mixed_runs_reported(tmp_path, page)

    # What the quick run has to show, finite against short at every study point, both
    # bearings: the finite film carries less (larger orbits) and dissipates more.
    assert len(t2) == N_CASES and t2["converged"].all()
    fin, sho = _models(t2, "point")
    for b in BEARINGS:
        assert (fin[f"{b}.power_W"] > sho[f"{b}.power_W"]).all(), b
    runs = pd.concat([pd.read_csv(p).assign(study=p.parent.name)
                      for p in tmp_path.glob("studies/*/sweep.csv")
                      if "@" not in p.parent.name and p.parent.name not in MIXED])
    runs["point"] = runs["case_id"].str.split("-").str[0]
    fin, sho = _models(runs, "point")
    for b in BEARINGS:
        col = f"{b}.max_eccentricity_ratio"
        assert (fin[col] > sho[col]).all(), col
    verdicts = _verdicts(page)
    assert verdicts["Finite model: larger crankshaft orbits than the short model."]
    assert verdicts["Finite model: higher bearing friction power than the short model."]

    # The bearing findings under every cavitation model, at the baseline point.
    for m in ("gumbel", "jfo"):
        assert f"main_bearing.power_W@{m}" in t2
    fin_base = t2[(t2["study"] == "baseline") & (t2["bearing_model"] == "finite")].iloc[0]
    assert fin_base["main_bearing.power_W@gumbel"] > 0
    found = json.loads((tmp_path / "findings.json").read_text())
    assert found["cavitation_models"] == ["reynolds", "gumbel", "jfo"]
    rows = {r["finding"]: r for r in found["findings"]}
    power = rows["Finite model: higher bearing friction power than the short model."]
    assert "reynolds" in power["holds_under"]
    assert power["cavitation"]["gumbel"]["verdict"] in ("holds", "does not hold")
    assert "The bearing findings under each cavitation model" in page

    # A rerun resumes from the stored cases: it recomputes (rewrites) none of them.
    before = _records(tmp_path)
    assert len([k for k in before if k.endswith("summary.json")]) == (
        N_CASES + N_COMPARED + sum(MIXED.values()))
    again = _reproduce(tmp_path)
    assert again.returncode == 0, again.stderr[-3000:]
    assert _records(tmp_path) == before
    pd.testing.assert_frame_equal(pd.read_csv(tmp_path / "table2.csv"), t2)
