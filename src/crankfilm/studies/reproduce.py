"""Every study of Kim & Han (2004) on the baseline, its figures, Table 2 and a report.

Each study is a sweep (:mod:`crankfilm.studies.sweeps`) of coupled runs under both bearing
models, written under ``DIR/studies/<study>/`` (so a rerun resumes). From the results
come ``fig03.png`` … ``fig12.png`` (captions: :func:`figure_captions`), ``table2.csv`` and
``report.html``, which sets each finding of the paper's results and conclusions beside our
numbers, marked *holds* or *does not hold*, with the test and its margin. The bearing
side is run again under the other cavitation models (:mod:`crankfilm.studies.cavitation`,
studies ``<study>@<model>``): Table 2 gains their columns, and ``report.html``,
``findings.json`` and ``findings.csv`` say under which models each bearing finding holds.
"""

from __future__ import annotations

import dataclasses
import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

import pandas as pd
import xarray as xr

from crankfilm.constants import BEARING_MODELS
from crankfilm.errors import InputError
from crankfilm.results import plots
from crankfilm.results.files import write_atomic
from crankfilm.results.netcdf import open_dataset
from crankfilm.studies.cavitation import (
    compare,
    comparison_studies,
    table2_columns,
    write_findings,
)
from crankfilm.studies.decomposition import study_decompositions
from crankfilm.studies.decomposition import table as decomposition_table
from crankfilm.studies.findings import findings
from crankfilm.studies.mixed import mixed_studies
from crankfilm.studies.plan import Study
from crankfilm.studies.report import tally, write_report
from crankfilm.studies.sweeps import SweepSpec, parse_sweep, run_sweep
from crankfilm.units import KG_TO_G, M_TO_UM, PAS_TO_MPAS

#: Coarse numerics of ``--quick`` (a report in a few minutes, not for conclusions).
QUICK_NUMERICS = {"numerics.bearing_grid": "36x12", "numerics.piston_grid": "18x8",
                  "numerics.steps_per_cycle": 90, "numerics.max_cycles": 30}
#: Factors of the mass study on the baseline's piston and rod masses and inertias.
MASS_SCALES = (0.7, 1.0, 1.3)
#: Resolution of the saved figures [dots per inch]: twice the screen's, sharp on HiDPI.
FIGURE_DPI = 200
#: The fields the mass study scales together, with their SI units.
MASS_FIELDS = (("piston.mass", "kg"), ("piston.inertia", "kg*m^2"), ("rod.mass", "kg"),
               ("rod.inertia", "kg*m^2"))


def _um(values) -> list[str]:
    return [f"{v} um" for v in values]


@cache
def baseline():
    """The built-in baseline case, as loaded (the studies vary it)."""
    from crankfilm.config import load_case

    return load_case(None, [])


def _baseline_value(key: str) -> float:
    section, field = key.split(".")
    return float(getattr(getattr(baseline(), section), field))


def _um_of(key: str) -> str:
    """The baseline's length ``key`` in µm, as text."""
    return f"{_baseline_value(key) * M_TO_UM:g}"


def _scaled(key: str, unit: str) -> list[str]:
    """The baseline's ``key`` times each of :data:`MASS_SCALES`, as text in SI ``unit``."""
    return [f"{_baseline_value(key) * s!r} {unit}" for s in MASS_SCALES]


def studies(quick: bool = False) -> list[Study]:
    """The paper's studies (its Figs. 3–12), with fewer points when ``quick``."""
    cp = [3, 4, 5] if quick else [3, 3.5, 4, 4.5, 5]
    mu = [3, 5, 10] if quick else [3, 4, 5, 6.5, 8, 10]
    cb = [7, 11, 13] if quick else [7, 9, 11, 13]
    return [
        Study("baseline", "baseline, finite vs short bearings", ("fig03", "fig04"), {}),
        Study("piston_clearance", "piston clearance C_p", ("fig05", "fig06"),
              {"piston.clearance": _um(cp)}),
        Study("viscosity", "oil viscosity μ", ("fig07", "fig11"),
              {"oil.viscosity": [f"{m} mPa*s" for m in mu]}),
        Study("bearing_clearance", "both bearing clearances C₁ = C₂", ("fig08",), {},
              {"main_bearing.clearance": _um(cb), "sub_bearing.clearance": _um(cb)}),
        Study("main_clearance", "main-bearing clearance C₁", ("fig09",),
              {"main_bearing.clearance": _um(cb)}),
        Study("sub_clearance", "sub-bearing clearance C₂", ("fig10",),
              {"sub_bearing.clearance": _um(cb)}),
        Study("masses", f"piston and rod mass and inertia {_factors()}", ("fig12",), {},
              {key: _scaled(key, unit) for key, unit in MASS_FIELDS}),
    ]


def _spec(study: Study, coarse: bool) -> SweepSpec:
    raw = {"base": "baseline", "bearing_models": list(study.bearing_models),
           "vary": study.vary}
    if study.vary_together:
        raw["vary_together"] = study.vary_together
    fixed = dict(QUICK_NUMERICS) if coarse else {}
    if study.cavitation is not None:
        # The bearings' condition changes; the skirt keeps the baseline's (unless the study
        # says otherwise), so that every condition sees the same piston and pin-force history.
        fixed["numerics.cavitation"] = study.cavitation
        fixed["numerics.piston_cavitation"] = (study.piston_cavitation
                                               or baseline().numerics.cavitation)
    if fixed:
        raw["set"] = fixed
    return parse_sweep(raw, name=study.key)


@dataclass
class StudyResult:
    """A finished study: its table (one row per case), the per-case datasets and the
    cases themselves (case id -> Case; what the finite/short decomposition re-solves)."""

    study: Study
    table: pd.DataFrame
    datasets: dict[str, xr.Dataset]
    cases: dict[str, Any] = dataclasses.field(default_factory=dict)

    def field(self) -> str | None:
        """The dotted name of the study's first varied field (its x axis)."""
        keys = [*self.study.vary, *(self.study.vary_together or {})]
        return keys[0] if keys else None

    def rows(self, model: str) -> pd.DataFrame:
        """Ok rows of one model, sorted along the varied field."""
        t = self.table[(self.table["bearing_model"] == model) & (self.table["status"] == "ok")]
        f = self.field()
        return t.sort_values(f) if f else t

    def dataset(self, case_id: str) -> xr.Dataset:
        """The result dataset of one case."""
        return self.datasets[case_id]

    def point(self, row: pd.Series) -> str:
        """The study point of one run (failed or not) by its varied values:
        ``C₁ = C₂ = 11 µm``, ``μ = 8 mPa·s``, ``masses ×0.7``; ``baseline`` if none."""
        f = self.field()
        if f is None or f not in row or pd.isna(row[f]):
            return "baseline"
        keys = [*self.study.vary, *(self.study.vary_together or {})]
        if f == "piston.mass":
            return f"masses {_label(row[f], f)}"
        names = " = ".join(dict.fromkeys(SYMBOLS.get(k, k) for k in keys))
        return f"{names} = {_label(row[f], f)}"

    def labels(self, model: str) -> list[str]:
        """How the figures label the ok points of one model (``11 µm``, ``×0.7``)."""
        f = self.field()
        return [_label(v, f) for v in self.rows(model)[f]] if f else [model]


def run_studies(out_dir: Path, quick: bool = False, workers: int = 2,
                progress: Callable[[int, int], None] | None = None,
                coarse: bool | None = None) -> dict[str, StudyResult]:
    """Run (or resume) every study and the cavitation comparison's
    (:func:`crankfilm.studies.cavitation.comparison_studies`); all share one pool of
    ``workers`` processes. ``quick``: fewer points; ``coarse`` (default: ``quick``): the
    coarse :data:`QUICK_NUMERICS`."""
    from crankfilm.runs import run_case
    from crankfilm.studies.executors import local_pool

    plan = studies(quick)
    extra = [*comparison_studies(plan, quick, baseline().numerics.cavitation),
             *mixed_studies(quick)]
    coarse = quick if coarse is None else coarse
    specs = {s.key: (s, _spec(s, coarse)) for s in [*plan, *extra]}
    total = sum(len(sp.cases) for _, sp in specs.values())
    lock = threading.Lock()
    counts = {"done": 0}

    def on_case(done, n, outcome):
        if outcome is not None and progress is not None:
            with lock:
                counts["done"] += 1
                progress(counts["done"], total)

    pool = local_pool(workers)
    try:
        # One thread per study keeps the shared pool full across study boundaries.
        with ThreadPoolExecutor(max_workers=len(specs)) as threads:
            futs = {key: threads.submit(run_sweep, sp, out_dir / "studies" / key, run_case,
                                        executor=pool, progress=on_case)
                    for key, (_, sp) in specs.items()}
            results = {key: f.result() for key, f in futs.items()}
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
    out = {}
    for key, (study, sp) in specs.items():
        res = results[key]
        table = res.table
        dsets = {cid: open_dataset(res.out_dir / "cases" / cid / "result.nc")
                 for cid in table.loc[table["status"] == "ok", "case_id"]}
        out[key] = StudyResult(study, table, dsets, {c.case_id: c.case for c in sp.cases})
    return out


# --------------------------------------------------------------------------------------
# figures


#: The paper's symbol of each varied field.
SYMBOLS = {"piston.clearance": "C_p", "main_bearing.clearance": "C₁",
           "sub_bearing.clearance": "C₂", "oil.viscosity": "μ",
           "piston.roughness": "σ", "main_bearing.roughness": "σ", "sub_bearing.roughness": "σ"}


def _factors() -> str:
    return ", ".join(f"×{s:g}" for s in MASS_SCALES)


def _label(value: float, field: str) -> str:
    if field.endswith(("clearance", "roughness")):
        return f"{value * M_TO_UM:g} µm"
    if field.endswith("viscosity"):
        return f"{value * PAS_TO_MPAS:g} mPa·s"
    if field == "piston.mass":  # the mass study: the factor on the baseline
        return f"×{value / _baseline_value(field):.2g}"
    if field.endswith("mass"):
        return f"{value * KG_TO_G:g} g"
    return f"{value:g}"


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


# --------------------------------------------------------------------------------------
# Table 2 and the findings


def table2(results: dict[str, StudyResult]) -> pd.DataFrame:
    """Bearing friction power and side leakage, finite vs short, for every study point."""
    rows = []
    for key, res in results.items():
        f = res.field()
        for model in BEARING_MODELS:
            for _, r in res.rows(model).iterrows():
                rows.append({
                    "study": key,
                    "point": _label(r[f], f) if f else "baseline",
                    "bearing_model": model,
                    "main_bearing.power_W": r["main_bearing.power_W"],
                    "main_bearing.leakage_cm3_per_h": r["main_bearing.leakage_cm3_per_h"],
                    "sub_bearing.power_W": r["sub_bearing.power_W"],
                    "sub_bearing.leakage_cm3_per_h": r["sub_bearing.leakage_cm3_per_h"],
                    "converged": bool(r["converged"]),
                })
    return pd.DataFrame(rows)


def reproduce(out_dir: str | Path, quick: bool = False, workers: int = 2,
              progress: Callable[[int, int], None] | None = None,
              full_check: bool = False) -> dict:
    """Run every study and write the figures, ``table2.csv``, ``report.html`` and
    ``findings.json`` / ``findings.csv``, and ``decomposition.csv``: finite against short
    leakage and power at every study point split into a film and an orbit factor
    (:mod:`crankfilm.studies.decomposition`), the reason the finite/short findings give.

    ``quick``: few points on coarse numerics (:data:`QUICK_NUMERICS`). ``full_check``:
    every point of the full run, on those coarse numerics: a check, in minutes, that
    every study point reaches an attracting orbit, not numbers to conclude from.

    Every file is written atomically (:func:`crankfilm.results.files.write_atomic`): a run
    interrupted while writing leaves each file as it was, or whole and new.

    Returns
    -------
    dict
        ``report`` (path), ``findings`` (judged on the studies under the baseline's
        cavitation model), ``cavitation`` (:class:`~crankfilm.studies.cavitation.Comparison`
        of the bearing findings under every model), ``table2``, ``figures`` (paths),
        ``runs`` (:class:`~crankfilm.studies.report.RunTally`: how every run ended),
        ``decomposition`` (the table of ``decomposition.csv``).
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    if quick and full_check:
        raise InputError("full_check", True, "is a full set of points: not with quick")
    results = run_studies(out, quick, workers, progress, coarse=quick or full_check)
    main = {k: r for k, r in results.items()
            if r.study.cavitation is None and not r.study.mixed}
    base = baseline().numerics.cavitation
    figs = figures(main)
    # Each file written beside its name and renamed: an interrupted run leaves the old one.
    for k, fig in figs.items():
        write_atomic(out / f"{k}.png", lambda p, fig=fig: fig.savefig(p, dpi=FIGURE_DPI))
    tab = table2_columns(table2(main), results, table2, base)
    write_atomic(out / "table2.csv", lambda p: tab.to_csv(p, index=False))
    # The film and orbit factors of every finite/short pair (two film evaluations of a
    # revolution each, seconds a pair): the reason the finite/short findings give.
    decs = study_decompositions(main)
    dtab = decomposition_table(decs)
    write_atomic(out / "decomposition.csv", lambda p: dtab.to_csv(p, index=False))
    found = findings(main, decs)
    comp = compare(results, quick, base)
    write_findings(out, found, comp)
    scope = "quick" if quick else "full-check" if full_check else "full"
    report = write_report(out, figs, tab, found, scope, results, comp, decomposition=dtab,
                          captions=figure_captions())
    return {"report": report, "findings": found, "cavitation": comp, "table2": tab,
            "decomposition": dtab,
            "figures": [out / f"{k}.png" for k in sorted(figs)], "runs": tally(results)}
