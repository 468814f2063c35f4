"""The cavitation comparison of ``crankfilm reproduce``: which runs it plans, how Table 2
and the bearing findings are judged under each cavitation model (on fabricated study
results whose verdicts are known), and what the report files say."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from crankfilm.constants import CAVITATION_MODELS
from crankfilm.studies import cavitation as cav
from crankfilm.studies import reproduce as rp
from crankfilm.studies.findings import Finding

BEARINGS = ("main_bearing", "sub_bearing")


def test_full_plan_reruns_the_bearing_finding_studies_under_gumbel_and_jfo_finite_only():
    plan = rp.studies(quick=False)
    extra = cav.comparison_studies(plan, quick=False)
    assert sorted(s.key for s in extra) == sorted(f"{k}@{m}" for m in ("gumbel", "jfo")
                                                  for k in cav.COMPARED)
    assert "piston_clearance" not in cav.COMPARED  # no bearing finding reads it
    for s in extra:
        assert s.bearing_models == ("finite",) and s.figures == ()
        spec = rp._spec(s, coarse=False)
        assert {c.case.numerics.cavitation for c in spec.cases} == {s.cavitation}
        assert {c.bearing_model for c in spec.cases} == {"finite"}
        if s.cavitation == "jfo":  # fed at h_max by the case's feed = "auto"
            c = spec.cases[0].case
            assert c.main_bearing.feed == "auto" == c.sub_bearing.feed
    # the extra runs of the full reproduce: 14 points under each of the two conditions
    assert sum(len(rp._spec(s, False).cases) for s in extra) == 2 * 14


def test_quick_plan_adds_the_baseline_point_under_each_other_condition_only():
    extra = cav.comparison_studies(rp.studies(quick=True), quick=True)
    assert [s.key for s in extra] == ["baseline@gumbel", "baseline@jfo"]
    specs = [rp._spec(s, coarse=True) for s in extra]
    assert [len(sp.cases) for sp in specs] == [1, 1]
    c = specs[1].cases[0].case
    assert c.numerics.cavitation == "jfo" and c.numerics.bearing_grid == (36, 12)


# --------------------------------------------------------------------------------------
# fabricated results: the baseline point under three conditions


def _row(model: str, power: float, orbit: float, leak: float, status: str = "ok") -> dict:
    r = {"case_id": f"c000-{model}", "bearing_model": model, "status": status,
         "error": "" if status == "ok" else "SolverError: piston film collapse",
         "converged": status == "ok", "cycles": 10,
         "stability.piston_max_multiplier": 0.5, "stability.shaft_max_multiplier": 0.6}
    for b in BEARINGS:
        r.update({f"{b}.power_W": power, f"{b}.max_eccentricity_ratio": orbit,
                  f"{b}.leakage_cm3_per_h": leak})
    return r


def _study(key: str, rows: list[dict], cavitation: str | None = None) -> rp.StudyResult:
    study = rp.Study(key, key, (), {}, cavitation=cavitation)
    return rp.StudyResult(study, pd.DataFrame(rows), {r["case_id"]: None for r in rows})


@pytest.fixture
def results():
    # finite under reynolds: larger orbit, more power, less leakage than short (all hold);
    # under gumbel: less power than short (that finding fails); under jfo: the run failed
    return {
        "baseline": _study("baseline", [_row("finite", 4.3, 0.37, 500.0),
                                        _row("short", 4.1, 0.27, 520.0)]),
        "baseline@gumbel": _study("baseline@gumbel", [_row("finite", 4.0, 0.39, 460.0)],
                                  "gumbel"),
        "baseline@jfo": _study("baseline@jfo", [_row("finite", np.nan, np.nan, np.nan,
                                                     "failed")], "jfo"),
    }


def test_each_condition_is_judged_against_the_same_short_runs(results):
    res, why = cav.condition_results(results, "gumbel", "reynolds", ("baseline",))
    t = res["baseline"].table
    assert sorted(t["bearing_model"]) == ["finite", "short"] and why == ""
    assert float(t.loc[t["bearing_model"] == "finite", "main_bearing.power_W"].iloc[0]) == 4.0
    res, why = cav.condition_results(results, "jfo", "reynolds", ("baseline",))
    assert res == {} and why.startswith("1 of 1 jfo runs failed (first: SolverError")


def test_verdicts_side_by_side_say_under_which_models_each_finding_holds(results):
    comp = cav.compare(results, quick=True)
    assert comp.models == tuple(CAVITATION_MODELS)
    power = comp.verdicts["Finite model: higher bearing friction power than the short model."]
    assert power["reynolds"].holds is True and power["gumbel"].holds is False
    assert power["jfo"].holds is None and "jfo runs failed" in power["jfo"].ours
    orbit = "Finite model: larger crankshaft orbits than the short model."
    assert comp.holds_under(orbit) == ["reynolds", "gumbel"]
    assert comp.held("reynolds") == (3, 3) and comp.held("gumbel") == (2, 3)
    assert comp.held("jfo") == (0, 0)


def test_table2_gains_each_conditions_finite_values_beside_the_base_ones(results):
    main = {"baseline": results["baseline"]}
    tab = cav.table2_columns(rp.table2(main), results, rp.table2)
    assert len(tab) == 2 and list(tab.columns[:8]) == list(rp.table2(main).columns)
    fin = tab[tab["bearing_model"] == "finite"].iloc[0]
    sho = tab[tab["bearing_model"] == "short"].iloc[0]
    assert fin["main_bearing.power_W"] == 4.3 and fin["main_bearing.power_W@gumbel"] == 4.0
    assert np.isnan(fin["main_bearing.power_W@jfo"])  # failed: no value
    assert np.isnan(sho["main_bearing.power_W@gumbel"])  # the short model runs once


def test_findings_files_and_report_section_list_the_models_each_finding_holds_under(
        results, tmp_path):
    comp = cav.compare(results, quick=True)
    found = [Finding("Finite model: higher bearing friction power than the short model.",
                     "x", True),
             Finding("Piston: a smaller C_p damps the orbit.", "y", False)]
    jpath, cpath = cav.write_findings(tmp_path, found, comp)
    data = json.loads(jpath.read_text())
    rows = {r["finding"]: r for r in data["findings"]}
    power = rows["Finite model: higher bearing friction power than the short model."]
    assert power["holds_under"] == ["reynolds"]
    assert power["cavitation"]["gumbel"]["verdict"] == "does not hold"
    assert power["cavitation"]["jfo"]["verdict"] == "not judged"
    assert rows["Piston: a smaller C_p damps the orbit."]["holds_under"] == []
    assert data["not_judged"]["jfo"].startswith("1 of 1 jfo runs failed")
    csv = pd.read_csv(cpath).set_index("finding")
    assert csv.loc["Piston: a smaller C_p damps the orbit.", "gumbel"] == "not compared"
    assert csv.loc["Finite model: larger crankshaft orbits than the short model.",
                   "holds_under"] == "reynolds;gumbel"
    page = cav.comparison_html(comp, str)
    assert page.count("<tr><th>") == 1 + 3  # the header and one row per finding
    assert "reynolds: 3 of 3 hold; gumbel: 2 of 3 hold; jfo: none judged" in page
