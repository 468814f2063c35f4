"""``report.html`` explains itself: one run count that adds up, the paper's lost parameters
said once, each finding with its test, margin and reason, Table 2 laid out as the paper's
with units, captions that say what is plotted, the stability table by study point, and
orbit plots zoomed to the orbit. All on synthetic results, in seconds."""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from crankfilm.results import plots
from crankfilm.studies import reproduce as rp
from crankfilm.studies import study_figures as sf
from crankfilm.studies.report import write_report

#: Units a caption may name.
UNITS = ("µm", "[W]", "[cm³/h]", "[mPa·s]", "[deg]", "[-]")


@dataclass(frozen=True)
class StandIn:
    """A finding with the explaining fields (``quote``, ``criterion``, ``margin``,
    ``reason``), standing in for :class:`crankfilm.studies.findings.Finding`."""

    text: str
    ours: str
    holds: bool
    quote: str = ""
    criterion: str = ""
    margin: str = ""
    reason: str = ""


def _study(key: str):
    return next(s for s in rp.studies() if s.key == key)


def _row(case_id: str, model: str, **kw) -> dict:
    return {"case_id": case_id, "bearing_model": model, "status": "ok", "error": "",
            "converged": True, "cycles": 6, "stability.piston_max_multiplier": 0.4,
            "stability.shaft_max_multiplier": 0.6, "piston.power_W": 10.0,
            "piston.leakage_cm3_per_h": 4.0, "main_bearing.power_W": 4.3,
            "main_bearing.leakage_cm3_per_h": 517.0, "sub_bearing.power_W": 3.2,
            "sub_bearing.leakage_cm3_per_h": 199.0, **kw}


def _results() -> dict:
    """Two studies: the bearing clearances (one point under both models, one collapsed film
    and one failed run) and the viscosity (one point under both models)."""
    cb = {"main_bearing.clearance": 11e-6, "sub_bearing.clearance": 11e-6}
    bc = pd.DataFrame([
        _row("c000", "finite", **cb), _row("c001", "short", **cb),
        _row("c002", "finite", status="failed", converged=False,
             error="FilmCollapseError: main bearing: film collapse at crank angle 88.0 deg",
             **{"main_bearing.clearance": 15e-6, "sub_bearing.clearance": 15e-6}),
        _row("c003", "short", status="failed", converged=False,
             error="SolverError: Newton iteration did not converge",
             **{"main_bearing.clearance": 15e-6, "sub_bearing.clearance": 15e-6})])
    vi = pd.DataFrame([_row("c000", "finite", **{"oil.viscosity": 8e-3}),
                       _row("c001", "short", **{"oil.viscosity": 8e-3})])
    return {"bearing_clearance": rp.StudyResult(_study("bearing_clearance"), bc, {}),
            "viscosity": rp.StudyResult(_study("viscosity"), vi, {})}


@pytest.fixture(scope="module")
def page(tmp_path_factory) -> str:
    results = _results()
    found = [StandIn("Finite model: lower side leakage than the short model.",
                     "finite lower at 0 of 27 study points", False,
                     quote="axial oil leakage of a finite bearing model is lower",
                     criterion="finite < short leakage at ≥ 80 % of the study points",
                     margin="0 % of the points against 80 %",
                     reason="the finite run's larger orbit outweighs its film's lower leakage"),
             StandIn("Finite model: larger crankshaft orbits.", "finite larger at 27 of 27",
                     True, criterion="finite > short largest e/C at ≥ 80 % of points",
                     margin="100 % against 80 %")]
    table = rp.table2(results)
    table["main_bearing.power_W@jfo"] = table["main_bearing.power_W"] * 1.01
    table.loc[table["bearing_model"] == "short", "main_bearing.power_W@jfo"] = np.nan
    out = tmp_path_factory.mktemp("report")
    figs = {s: None for st in rp.studies() for s in st.figures}
    path = write_report(out, figs, table, found, "full", results,
                        captions=rp.figure_captions())
    return path.read_text(encoding="utf-8")


def _section(page: str, heading: str) -> str:
    start = page.index(heading)
    end = page.find("<h2>", start + 1)
    return page[start:end if end > 0 else None]


def test_the_run_count_adds_up_and_never_says_every_run_attracts_when_one_did_not(page):
    text = re.sub(r"<[^>]+>", "", re.sub(r"\s+", " ", page))
    assert "6 runs: 4 on attracting periodic orbits" in text
    assert "1 collapsed film" in text and "1 failed" in text
    assert "Every run reached an attracting periodic orbit" not in page


def test_the_lost_table_1_is_said_once_before_the_findings(page):
    assert page.count("Table 1") == 1
    assert page.index("Table 1") < page.index("What the paper found")
    assert "fail for the parameters rather than for the model" in page


def test_each_finding_shows_the_papers_words_its_criterion_margin_and_reason(page):
    part = _section(page, "What the paper found")
    for words in ("axial oil leakage of a finite bearing model is lower",
                  "finite &lt; short leakage at ≥ 80 % of the study points",
                  "0 % of the points against 80 %",
                  "the finite run&#x27;s larger orbit outweighs its film&#x27;s lower leakage"):
        assert words in part, words
    assert "<th>criterion</th>" in part and "<th>margin</th>" in part
    # the reason sits in the verdict cell of the finding that does not hold
    assert re.search(r"<td class='no'><b>does not hold</b><br><small>the finite run", part)


def test_findings_without_the_explaining_fields_still_render(tmp_path):
    @dataclass(frozen=True)
    class Bare:
        text: str
        ours: str
        holds: bool

    out = write_report(tmp_path, {}, rp.table2(_results()), [Bare("a finding", "ours", True)],
                       "quick", _results()).read_text(encoding="utf-8")
    assert "data-finding='a finding'" in out and "<th>criterion</th>" not in out


def test_table2_has_unit_headers_human_names_and_scrolls_in_its_own_box(page):
    part = _section(page, "<h2>Table 2")
    assert "friction power [W]" in part and "side leakage [cm³/h]" in part
    assert "main bearing<br>finite" in part and "sub bearing<br>short" in part
    assert "<th>main_bearing.power_W" not in part  # machine names stay in table2.csv
    tables = part.count("<table")
    assert tables == 2 and part.count("<div class='scroll' style='overflow-x:auto'>") == tables
    assert "both bearing clearances C₁ = C₂" in part  # the study by its title
    # the finite model under the other condition, a row per condition
    assert re.search(r"<td>jfo</td><td class='num'>4\.343</td>", part)


def test_table2_names_a_run_that_found_no_periodic_orbit(tmp_path):
    results = _results()
    table = rp.table2(results)
    table.loc[0, "converged"] = False
    page = write_report(tmp_path, {}, table, [], "quick", results).read_text("utf-8")
    part = _section(page, "<h2>Table 2")
    assert "no periodic orbit within the revolution limit" in part
    assert "both bearing clearances C₁ = C₂ 11 µm (finite)" in part


def test_every_figure_has_a_caption_that_says_what_is_plotted_with_units(page):
    caps = rp.figure_captions()
    assert set(caps) == {f for s in rp.studies() for f in s.figures}
    for key, cap in caps.items():
        assert key not in cap and len(cap) > 60, key
        assert any(u in cap for u in UNITS), (key, cap)
        assert f"<figcaption>{cap}</figcaption>" in page.replace("&#x27;", "'"), key


def test_the_stability_table_lists_the_values_varied(page):
    part = _section(page, "Stability of every run")
    for point in ("C₁ = C₂ = 11 µm", "C₁ = C₂ = 15 µm", "μ = 8 mPa·s"):
        assert f"<td>{point}</td>" in part, point
    assert "<div class='scroll' style='overflow-x:auto'>" in part


def _piston_study(short_factor: float) -> rp.StudyResult:
    rows = [_row(f"c{i}{m[0]}", m, **{"piston.clearance": c,
                                      "piston.power_W": 10.0 * c / 4e-6 * (
                                          short_factor if m == "short" else 1.0)})
            for i, c in enumerate((3e-6, 4e-6)) for m in ("finite", "short")]
    return rp.StudyResult(_study("piston_clearance"), pd.DataFrame(rows), {})


def test_the_piston_line_says_whether_the_bearing_models_give_the_same_numbers():
    same = _piston_study(1.0)
    assert sf.piston_difference(same, "piston.clearance") == 0.0
    assert "the same under the finite and the short" in sf.piston_line_label(
        same, "piston.clearance")
    near = _piston_study(1.01)
    assert sf.piston_difference(near, "piston.clearance") == pytest.approx(0.01)
    assert "within 1.0%" in sf.piston_line_label(near, "piston.clearance")


def _orbit_dataset(ratio: float, clearance: float = 11e-6) -> xr.Dataset:
    """A circular journal-centre orbit of radius ``ratio`` × clearance, off centre."""
    t = np.linspace(0, 2 * np.pi, 90, endpoint=False)
    xy = np.stack([0.3 + ratio * np.cos(t), -0.2 + ratio * np.sin(t)]) * clearance
    ecc = np.broadcast_to(xy, (2, 1, 2, t.size)).copy()
    return xr.Dataset(
        {"eccentricity": (("bearing", "location", "axis", "crank_angle"), ecc),
         "bearing_clearance": (("bearing",), [clearance, clearance])},
        coords={"bearing": ["main", "sub"], "location": ["centre"], "axis": ["x", "y"]})


def test_a_small_orbit_fills_its_panel_and_the_whole_clearance_is_in_an_inset():
    fig = plots.bearing_orbits({"finite": _orbit_dataset(0.02)}, title="t")
    for ax in fig.axes[:2]:
        line = next(ln for ln in ax.lines if ln.get_label() == "finite")
        x = line.get_xdata()
        assert np.ptp(x) / np.ptp(ax.get_xlim()) > 0.4  # readable, not a speck
    insets = [a for ax in fig.axes for a in ax.child_axes
              if a.get_label() == "whole clearance"]
    assert len(insets) == 2
    assert np.ptp(insets[0].get_xlim()) >= 2 * 11.0  # the clearance circle, in µm


def test_figures_are_saved_at_twice_the_screen_resolution():
    assert rp.FIGURE_DPI >= 200
