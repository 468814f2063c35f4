"""``crankfilm reproduce --full-check``: every point of every study, every cavitation model,
on coarse numerics, reaches an attracting periodic orbit; and a report that counts a
failed run never says that every run attracts."""

from __future__ import annotations

import re
import subprocess
import sys
from types import SimpleNamespace

import pandas as pd
import pytest

from crankfilm.studies import reproduce as rp
from crankfilm.studies.cavitation import comparison_studies
from crankfilm.studies.mixed import mixed_studies
from crankfilm.studies.report import _lost_runs, tally


def _table(rows: list[dict]) -> SimpleNamespace:
    base = {"status": "ok", "error": "", "converged": True, "cycles": 5,
            "stability.piston_max_multiplier": 0.9, "stability.shaft_max_multiplier": 0.5}
    return SimpleNamespace(table=pd.DataFrame([{**base, **r} for r in rows]))


def test_a_failed_run_is_named_and_the_report_does_not_say_every_run_attracts():
    results = {"viscosity@jfo": _table([
        {"case_id": "c000"},
        {"case_id": "c003", "status": "failed", "converged": False,
         "error": "SolverError: Newton iteration of the step to crank angle 88.0 deg"}])}
    t = tally(results)
    assert t.total == 2 and not t.all_attract
    assert t.failed == ("viscosity@jfo c003: SolverError: Newton iteration of the step to "
                        "crank angle 88.0 deg",)
    text = _lost_runs(tally(results))
    assert "c003" in text and "Every run reached" not in text


def test_a_periodic_orbit_with_a_multiplier_outside_the_unit_circle_is_not_called_attracting():
    results = {"masses": _table([{"case_id": "c001", "stability.shaft_max_multiplier": 1.02},
                                 {"case_id": "c002", "stability.piston_max_multiplier": None}])}
    t = tally(results)
    assert t.loose == ("masses c001", "masses c002") and not t.failed and not t.lost
    assert "Every run reached" not in _lost_runs(tally(results))


def test_a_collapsed_film_is_a_finding_of_the_model_not_a_failed_run():
    results = {"bearing_clearance@jfo": _table([
        {"case_id": "c000", "status": "failed", "converged": False,
         "error": "FilmCollapseError: main bearing: film collapse at crank angle 88.0 deg"},
        {"case_id": "c001", "status": "failed", "converged": False,
         "error": "SolverError: piston: Newton on the piston velocities did not converge"}])}
    t = tally(results)
    assert t.collapsed == ("bearing_clearance@jfo c000: main bearing: film collapse at "
                           "crank angle 88.0 deg",)
    assert t.failed == ("bearing_clearance@jfo c001: SolverError: piston: Newton on the "
                        "piston velocities did not converge",)
    assert not t.answered
    assert "no lubricated periodic orbit, a finding of the model" in _lost_runs(tally(results))
    t_only = tally({"k": _table([results["bearing_clearance@jfo"].table.iloc[0].to_dict()])})
    assert t_only.answered and not t_only.all_attract


def test_every_run_attracting_is_said_only_then():
    results = {"baseline": _table([{"case_id": "c000"}, {"case_id": "c001"}])}
    assert tally(results).all_attract
    assert "Every run reached an attracting periodic orbit" in _lost_runs(tally(results))


def test_the_full_check_runs_every_point_of_the_full_run():
    full = rp.studies(quick=False)
    plan = [*full, *comparison_studies(full, quick=False), *mixed_studies(quick=False)]
    n = sum(len(rp._spec(s, coarse=True).cases) for s in plan)
    assert n == sum(len(rp._spec(s, coarse=False).cases) for s in plan) > 80
    coarse = rp.QUICK_NUMERICS["numerics.steps_per_cycle"]
    assert all(c.case.numerics.steps_per_cycle == coarse
               for s in plan for c in rp._spec(s, coarse=True).cases)


@pytest.mark.slow
def test_every_study_point_under_every_cavitation_model_reaches_an_attracting_orbit(tmp_path):
    # The nightly-size check of the full study set (README: "Checking every study
    # point"): every point of the full reproduce on the coarse numerics of --quick.
    r = subprocess.run([sys.executable, "-m", "crankfilm", "reproduce", "--full-check",
                        "--workers", "2", "--out", str(tmp_path / "check")],
                       capture_output=True, text=True, timeout=1500)
    tail = "\n".join(r.stdout.splitlines()[-20:]) + r.stderr[-2000:]
    assert r.returncode == 0, tail
    runs = next(line for line in r.stdout.splitlines() if line.startswith("runs: "))
    total, good, collapsed = (int(x) for x in re.findall(r": (\d+)", runs))
    assert total == good + collapsed and total > 80, tail
    report = (tmp_path / "check" / "report.html").read_text(encoding="utf-8")
    assert "Full check" in report
    assert ("Every run reached an attracting periodic orbit" in report) == (collapsed == 0)
