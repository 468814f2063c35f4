"""The paper's findings read its words right, on fabricated study results whose verdicts
are known: "almost linearly" is a straight line (not a proportion), every finding quotes
the paper and states its test, and a finding that fails says which point breaks it."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from crankfilm.studies import reproduce as rp
from crankfilm.studies.criteria import spread, steps, straight_line
from crankfilm.studies.findings import findings

BEARINGS = ("main_bearing", "sub_bearing")
N = 36  # crank-angle steps of a fabricated cycle
MASS = 0.035  # the built-in baseline's piston mass [kg]
POWER = "Piston: power rises about linearly with μ."
LEAKAGE = "Piston: leakage falls about as 1/μ."


def _dataset(cp: float, swing: float, ecc: tuple[float, float], clearance: float,
             mass: float = MASS) -> xr.Dataset:
    """A cycle of the piston (top on the thrust side +Y, bottom near the axis) and of the
    two journal centres (circles of radius ``ecc`` × ``clearance``)."""
    ang = np.arange(1.0, N + 1)
    phase = np.deg2rad(10 * ang)
    top = cp * 0.65 + 0.5 * swing * np.sin(phase)
    bottom = 0.5 * swing * np.sin(phase)
    e = np.zeros((N, 2, 1, 2))
    for k, r in enumerate(ecc):
        e[:, k, 0] = r * clearance * np.c_[np.cos(phase), np.sin(phase)]
    return xr.Dataset(
        {"piston_offset": (("crank_angle", "skirt_point"), np.c_[top, bottom]),
         "piston_rod_force": (("crank_angle", "axis"), np.c_[0 * ang, 100 + ang]),
         "eccentricity": (("crank_angle", "bearing", "location", "axis"), e),
         "bearing_clearance": (("bearing",), [clearance, clearance])},
        coords={"crank_angle": ang, "skirt_point": ["top", "bottom"], "axis": ["x", "y"],
                "bearing": ["main", "sub"], "location": ["centre"]},
        attrs={"piston.clearance": cp, "piston.mass": mass})


def _study(key: str, field: str | None, points: list[dict]) -> rp.StudyResult:
    """A finished study of ``points`` (each: the field's value, the model, the columns
    and the dataset)."""
    rows, dsets = [], {}
    for k, p in enumerate(points):
        cid = f"c{k:03d}-{p['model']}"
        rows.append({"case_id": cid, "bearing_model": p["model"], "status": "ok",
                     "converged": True, "cycles": 5, **p["columns"],
                     **({field: p["x"]} if field else {})})
        dsets[cid] = p["ds"]
    vary = {field: []} if field else {}
    return rp.StudyResult(rp.Study(key, key, (), vary), pd.DataFrame(rows), dsets)


def _bearing_columns(power: float, leak: float, ecc: float) -> dict:
    return {f"{b}.{c}": v for b in BEARINGS for c, v in (
        ("power_W", power), ("leakage_cm3_per_h", leak), ("max_eccentricity_ratio", ecc))}


def _point(model: str, x: float = 0.0, cp: float = 4e-6, swing: float = 0.8e-6,
           mass: float = MASS, clearance: float = 11e-6, mu: float = 5.0,
           piston: tuple[float, float] = (10.0, 4.0)) -> dict:
    """A run on the paper's side: finite has the larger orbit, more power, less leakage;
    the bearings' orbit and leakage grow and power falls with clearance (and the gaps
    with it), the orbit and leakage fall and power rises with μ, the orbit with mass."""
    c = clearance * 1e6
    fin = model == "finite"
    s = mass / MASS  # lighter: a larger orbit; heavier: barely a change
    ecc = ((0.5 if fin else 0.4) * (c / 11) * (5 / mu)
           * (1 + 0.33 * max(1 - s, 0.0) - 0.033 * max(s - 1, 0.0)))
    power = 20 / c * mu / 5 * (1 + (0.02 if fin else 0.0) * (c / 11) ** 2)
    leak = 500 * (c / 11) ** 3 * 5 / mu * (1 - (0.1 if fin else 0.0) * c / 11)
    return {"model": model, "x": x, "ds": _dataset(cp, swing, (ecc, ecc / 3), clearance, mass),
            "columns": {"piston.power_W": piston[0], "piston.leakage_cm3_per_h": piston[1],
                        **_bearing_columns(power, leak, ecc)}}


def _plan(piston_power=lambda mu: 1.2 * mu + 4.0) -> dict[str, rp.StudyResult]:
    """Every study the findings read; the piston's power against μ given by
    ``piston_power`` [W] of μ [mPa·s], its leakage exactly 20/μ cm³/h."""
    models = ("finite", "short")
    cps, mus, cbs, scales = (3e-6, 4e-6, 5e-6), (3.0, 5.0, 10.0), (7e-6, 11e-6, 13e-6), (
        0.7, 1.0, 1.3)
    return {
        "baseline": _study("baseline", None, [_point(m) for m in models]),
        "piston_clearance": _study("piston_clearance", "piston.clearance", [
            _point(m, x=cp, cp=cp, swing=0.2 * cp, piston=(30e-6 / cp, (cp * 1e6) ** 3 / 16))
            for cp in cps for m in models]),
        "viscosity": _study("viscosity", "oil.viscosity", [
            _point(m, x=mu * 1e-3, mu=mu, piston=(piston_power(mu), 20.0 / mu))
            for mu in mus for m in models]),
        "bearing_clearance": _study("bearing_clearance", "main_bearing.clearance", [
            {**p, "columns": {**p["columns"], "sub_bearing.clearance": c,
                              "main_bearing.clearance": c}}
            for c in cbs for m in models for p in [_point(m, x=c, clearance=c)]]),
        "masses": _study("masses", "piston.mass", [
            _point(m, x=s * MASS, mass=s * MASS, swing=0.8e-6 * s) for s in scales
            for m in models]),
    }


def _by_text(results) -> dict:
    return {f.text: f for f in findings(results)}


def test_every_finding_holds_on_results_made_to_the_papers_words():
    found = findings(_plan())
    assert len(found) == 18
    assert [f.text for f in found if not f.holds] == []


def test_an_affine_piston_power_is_almost_linear_though_power_over_mu_is_not_constant():
    # 1.2 μ + 4 W: power/μ is 2.53, 2.0, 1.6 W per mPa·s (a spread of 47 %, which the
    # old test of power/μ constant to 15 % rejected), but it lies on a straight line
    f = _by_text(_plan())[POWER]
    assert f.holds
    assert f.reason == ""
    assert "largest departure from the straight line 0.0% of the power's range" in f.margin
    assert "limit 5%" in f.margin


def test_a_curved_piston_power_is_not_almost_linear_and_names_the_point_off_the_line():
    f = _by_text(_plan(lambda mu: 0.3 * mu ** 2))[POWER]
    fit = straight_line([3.0, 5.0, 10.0], [0.3 * m ** 2 for m in (3.0, 5.0, 10.0)])
    assert fit.departure > 0.05
    assert not f.holds
    assert f"{fit.departure:.1%} of the power's range" in f.margin
    where = ("μ = 3 mPa·s", "μ = 5 mPa·s", "μ = 10 mPa·s")[fit.worst]
    assert where in f.reason and f"{fit.residuals[fit.worst]:+.3g} W" in f.reason


def test_a_piston_power_that_falls_somewhere_fails_and_says_where():
    f = _by_text(_plan(lambda mu: {3.0: 8.0, 5.0: 7.0, 10.0: 16.0}[mu]))[POWER]
    assert not f.holds
    assert "power falls by 1 W from μ = 3 mPa·s to μ = 5 mPa·s" in f.reason


def test_leakage_off_inverse_proportion_names_the_point_that_breaks_it():
    res = _plan()
    vi = res["viscosity"].table
    vi.loc[vi["oil.viscosity"] == 10e-3, "piston.leakage_cm3_per_h"] = 1.3  # 13, not 20
    f = _by_text(res)[LEAKAGE]
    assert not f.holds
    assert "leakage·μ varies by 39.6% of its mean (limit 15%)" in f.margin
    assert "leakage·μ at μ = 10 mPa·s is 13 cm³/h·mPa·s, 35% below" in f.reason


def test_every_finding_quotes_the_paper_and_states_its_test_and_margin():
    for f in findings(_plan()):
        assert f.quote and f.criterion and f.margin, f.text
        assert f.quote.split(":")[0] in ("Conclusion", "Results and discussion"), f.quote


def test_a_heavier_piston_and_rod_swinging_less_breaks_the_mass_finding():
    res = _plan()
    ms = res["masses"]
    light = ms.rows("finite").iloc[0]["case_id"]
    ms.datasets[light] = _dataset(4e-6, 1.2e-6, (0.6, 0.2), 11e-6, 0.7 * MASS)
    f = _by_text(res)["Lighter piston and rod: the piston orbit is calmer."]
    assert not f.holds
    assert "swing falls by 0.4 µm from mass ×0.7 to mass ×1" in f.reason


def test_the_crankshaft_orbit_moved_by_a_heavier_mass_as_much_as_by_a_lighter_one_fails():
    res = _plan()
    ms = res["masses"]
    heavy = ms.rows("finite").iloc[-1]["case_id"]
    # the main orbit barely moves (0.5 -> 0.495), the sub one grows (0.167 -> 0.25)
    ms.datasets[heavy] = _dataset(4e-6, 1.04e-6, (0.495, 0.25), 11e-6, 1.3 * MASS)
    found = _by_text(res)
    main = found["Lighter piston and rod: the crankshaft orbit is larger (finite model, "
                 "main bearing)."]
    sub = found["Lighter piston and rod: the crankshaft orbit is larger (finite model, "
                "sub bearing)."]
    assert main.holds and "heavier: ε_max moves at most 0.005 from the baseline" in main.margin
    assert not sub.holds and "mass ×1.3 moves ε_max by +0.0833" in sub.reason


def test_finite_short_gap_is_the_difference_of_the_curves_and_its_failure_names_the_step():
    res = _plan()
    t = res["bearing_clearance"].table
    t.loc[(t["bearing_model"] == "finite") & (t["main_bearing.clearance"] == 7e-6),
          "main_bearing.power_W"] = 4.0  # a gap of 1.14 W at 7 µm, more than at 11 µm
    f = _by_text(res)["Bearings: the finite–short differences shrink as the clearance "
                      "shrinks."]
    assert not f.holds
    assert "main power gap falls by" in f.reason and "from C = 7 µm to C = 11 µm" in f.reason


def test_trend_steps_and_spread_measure_what_the_margins_report():
    st = steps([1.0, 3.0, 2.0, 5.0], 1)
    assert not st.holds and st.wrong() == [1] and st.weakest == 1
    assert steps([3.0, 2.0, 1.0], -1).holds
    assert not steps([1.0, np.nan, 2.0], 1).holds
    sp = spread([20.0, 20.0, 21.0, 13.0])
    assert sp.outlier == 3 and sp.off == pytest.approx(13 / 20 - 1)
    assert straight_line([1.0, 2.0, 3.0], [5.0, 7.0, 9.0]).departure == pytest.approx(0, abs=1e-12)


def test_findings_files_give_each_findings_quote_criterion_margin_and_reason(tmp_path):
    import json

    from crankfilm.studies import cavitation as cav

    res = _plan(lambda mu: 0.3 * mu ** 2)
    found = findings(res)
    comp = cav.compare(res, quick=True)
    jpath, cpath = cav.write_findings(tmp_path, found, comp)
    rows = {r["finding"]: r for r in json.loads(jpath.read_text())["findings"]}
    csv = pd.read_csv(cpath, keep_default_na=False).set_index("finding")
    for f in found:
        for key in ("quote", "criterion", "margin", "reason"):
            assert rows[f.text][key] == getattr(f, key) == csv.loc[f.text, key], (f.text, key)
    assert rows[POWER]["reason"] and not rows[POWER]["holds"]
