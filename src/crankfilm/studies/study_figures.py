"""The reproduction's figures (the paper's Figs. 3–12) and their captions."""

from __future__ import annotations

from functools import cache

import xarray as xr

from crankfilm.constants import BEARING_MODELS
from crankfilm.results import plots
from crankfilm.studies.judged import StudyResult
from crankfilm.studies.points import mass_factors as _factors
from crankfilm.studies.points import point_label as _label
from crankfilm.studies.points import um_of as _um_of
from crankfilm.units import M_TO_UM, PAS_TO_MPAS

__all__ = ["PISTON_COLUMNS", "figure_captions", "figures", "piston_difference",
           "piston_line_label"]


def _by_point(res: StudyResult, model: str) -> dict[str, xr.Dataset]:
    f = res.field()
    return {(_label(r[f], f) if f else model): res.dataset(r["case_id"])
            for _, r in res.rows(model).iterrows()}


#: The piston's columns of a run's summary, which the bearing model should not change.
PISTON_COLUMNS = ("piston.power_W", "piston.leakage_cm3_per_h")


def piston_difference(res: StudyResult, field: str) -> float:
    """Largest relative difference of the piston's power and leakage between the bearing
    models over a study's points [-] (0: the same numbers; NaN: a point is missing)."""
    fin = res.rows("finite").set_index(field)
    sho = res.rows("short").set_index(field)
    if len(fin) != len(sho) or not fin.index.equals(sho.index):
        return float("nan")
    cols = list(PISTON_COLUMNS)
    rel = (fin[cols] - sho[cols]).abs() / fin[cols].abs()
    return float(rel.to_numpy().max()) if rel.size else float("nan")


def piston_line_label(res: StudyResult, field: str) -> str:
    """The legend of the piston's one trend line, saying how far the models agree."""
    d = piston_difference(res, field)
    if d == 0.0:
        return "piston (the same under the finite and the short bearing model)"
    if d == d:  # not NaN
        return f"piston, finite bearings (short bearings within {d:.1%})"
    return "piston, finite bearings"


@cache
def figure_captions() -> dict[str, str]:
    """Each figure's caption (fig key -> text): what is plotted, with its units; the
    report's, and any other user's."""
    orbit = ("journal-centre orbits of the main and sub bearings over one revolution of the "
             "periodic orbit, x and y offsets in µm, finite bearing model solid and short "
             "dashed; each panel is zoomed to its orbits (+: the bearing centre), the inset "
             "shows them inside the whole clearance circle (dashed), the box the zoomed view")
    trend = ("cycle-mean {b} friction power [W] and side leakage [cm³/h] against the "
             "{b} clearance {s} [µm], finite and short bearing models, the other bearing "
             "at the baseline")
    piston = ("cycle-mean piston friction power [W] and oil leakage past the skirt [cm³/h] "
              "against {x}, one line: the piston's numbers do not depend on the bearing "
              "model (the legend says whether the two models' numbers are identical)")
    return {
        "fig03": "Fig. 3: piston secondary motion on its periodic orbit at the baseline "
                 f"(C_p = {_um_of('piston.clearance')} µm): skirt-axis offset e/C_p [-] at "
                 "the top, the pin, the skirt boundary and the bottom against crank angle "
                 "φ [deg]; grey: the top's earlier revolutions integrated by the solver",
        "fig04": f"Fig. 4: {orbit}; the baseline (C₁ = {_um_of('main_bearing.clearance')} "
                 f"µm, C₂ = {_um_of('sub_bearing.clearance')} µm)",
        "fig05": "Fig. 5: piston offset e/C_p [-] at the top, the pin, the skirt boundary "
                 "and the bottom against crank angle φ [deg], one curve per piston "
                 "clearance C_p [µm]",
        "fig06": "Fig. 6: " + piston.format(x="the piston clearance C_p [µm]"),
        "fig07": "Fig. 7: " + piston.format(x="the oil viscosity μ [mPa·s]"),
        "fig08": f"Fig. 8: {orbit}; one curve per bearing clearance C₁ = C₂ [µm]",
        "fig09": "Fig. 9: " + trend.format(b="main-bearing", s="C₁"),
        "fig10": "Fig. 10: " + trend.format(b="sub-bearing", s="C₂"),
        "fig11": f"Fig. 11: {orbit}; one curve per oil viscosity μ [mPa·s], "
                 f"C₁ = {_um_of('main_bearing.clearance')} µm",
        "fig12": f"Fig. 12: {orbit}; one curve per factor on the baseline's piston and rod "
                 f"mass [g] and inertia [kg·m²] ({_factors()})",
    }


def figures(results: dict[str, StudyResult]) -> dict[str, object]:
    """fig03 … fig12 as matplotlib figures."""
    base = results["baseline"]
    fin = base.rows("finite").iloc[0]["case_id"]
    sho = base.rows("short").iloc[0]["case_id"]
    figs = {
        "fig03": plots.piston_orbits(base.dataset(fin),
                                     title="Fig. 3: piston orbits at 4 locations, baseline "
                                           f"(C_p = {_um_of('piston.clearance')} µm), "
                                           "attracting periodic orbit"),
        "fig04": plots.bearing_orbits({"finite": base.dataset(fin), "short": base.dataset(sho)},
                                      title="Fig. 4: crankshaft orbits, finite vs short bearing "
                                            "model"),
    }
    pc = results["piston_clearance"]
    figs["fig05"] = plots.piston_orbit_comparison(
        _by_point(pc, "finite"), title="Fig. 5: piston orbits for C_p (converged cycle)")
    vi = results["viscosity"]
    for fig, res, field, scale, axis, sym in (
            ("fig06", pc, "piston.clearance", M_TO_UM, "piston clearance C_p [µm]", "C_p"),
            ("fig07", vi, "oil.viscosity", PAS_TO_MPAS, "oil viscosity μ [mPa·s]", "μ")):
        # One line: the skirt sees the same pin-force history under either bearing model.
        figs[fig] = plots.trend_figure(
            {piston_line_label(res, field): res.rows("finite")}, field, scale, axis,
            [("piston.power_W", "piston friction power [W]"),
             ("piston.leakage_cm3_per_h", "piston oil leakage [cm³/h]")],
            title=f"Fig. {int(fig[3:])}: piston friction power and leakage against {sym}")
    bc = results["bearing_clearance"]
    figs["fig08"] = plots.bearing_orbits(
        {f"{m}, C = {k}": d for m in BEARING_MODELS for k, d in _by_point(bc, m).items()},
        title="Fig. 8: crankshaft orbits for C₁ = C₂")
    for key, fig, name, sym in (("main_clearance", "fig09", "main_bearing", "C₁"),
                                ("sub_clearance", "fig10", "sub_bearing", "C₂")):
        r = results[key]
        figs[fig] = plots.trend_figure(
            {m: r.rows(m) for m in BEARING_MODELS}, f"{name}.clearance", M_TO_UM,
            f"{name.replace('_', ' ')} clearance {sym} [µm]",
            [(f"{name}.power_W", f"{name.replace('_', ' ')} friction power [W]"),
             (f"{name}.leakage_cm3_per_h", f"{name.replace('_', ' ')} side leakage [cm³/h]")],
            title=f"Fig. {int(fig[3:])}: {name.replace('_', ' ')} power and leakage "
                  f"against {sym}")
    figs["fig11"] = plots.bearing_orbits(
        {f"{m}, μ = {k}": d for m in BEARING_MODELS for k, d in _by_point(vi, m).items()},
        title=f"Fig. 11: crankshaft orbits for μ (C = {_um_of('main_bearing.clearance')} µm)")
    ms = results["masses"]
    figs["fig12"] = plots.bearing_orbits(
        {f"{m}, mass {k}": d for m in BEARING_MODELS for k, d in _by_point(ms, m).items()},
        title=f"Fig. 12: crankshaft orbits, piston and rod mass and inertia {_factors()}")
    return figs
