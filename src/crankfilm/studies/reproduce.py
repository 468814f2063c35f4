"""Every study of Kim & Han (2004) on the baseline, its figures, Table 2 and a report.

Each study is a sweep (:mod:`crankfilm.studies.sweeps`) of coupled runs under both bearing
models, written under ``DIR/studies/<study>/`` (so a rerun resumes). From the results
come ``fig03.png`` … ``fig12.png`` (:mod:`crankfilm.studies.study_figures`, with their
captions), ``table2.csv`` and ``report.html``, which sets each finding of the paper's
results and conclusions beside our numbers, marked *holds* or *does not hold*, with the
test and its margin. The bearing
side is run again under the other cavitation models (:mod:`crankfilm.studies.cavitation`,
studies ``<study>@<model>``): Table 2 gains their columns, and ``report.html``,
``findings.json`` and ``findings.csv`` say under which models each bearing finding holds.
"""

from __future__ import annotations

import dataclasses
import threading
from collections.abc import Callable
from concurrent.futures import Executor, ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd
import xarray as xr

from crankfilm.constants import BEARING_MODELS
from crankfilm.errors import InputError
from crankfilm.results.files import write_atomic
from crankfilm.results.netcdf import open_dataset
from crankfilm.results.plots import save_figure
from crankfilm.studies.cavitation import (
    compare,
    comparison_studies,
    table2_columns,
    write_findings,
)
from crankfilm.studies.decomposition import decompose, decomposition_jobs
from crankfilm.studies.decomposition import table as decomposition_table
from crankfilm.studies.findings import findings
from crankfilm.studies.mixed import mixed_studies
from crankfilm.studies.plan import Study
from crankfilm.studies.points import MASS_SCALES, SYMBOLS, baseline
from crankfilm.studies.points import baseline_value as _baseline_value
from crankfilm.studies.points import mass_factors as _factors
from crankfilm.studies.points import point_label as _label
from crankfilm.studies.report import tally, write_report
from crankfilm.studies.study_figures import figure_captions, figures
from crankfilm.studies.sweeps import SweepSpec, parse_sweep, run_sweep

#: Coarse numerics of ``--quick`` (a report in a few minutes, not for conclusions).
QUICK_NUMERICS = {"numerics.bearing_grid": "36x12", "numerics.piston_grid": "18x8",
                  "numerics.steps_per_cycle": 90, "numerics.max_cycles": 30}
#: Resolution of the saved figures [dots per inch]: twice the screen's, sharp on HiDPI.
FIGURE_DPI = 200
#: The fields the mass study scales together, with their SI units.
MASS_FIELDS = (("piston.mass", "kg"), ("piston.inertia", "kg*m^2"), ("rod.mass", "kg"),
               ("rod.inertia", "kg*m^2"))


def _um(values) -> list[str]:
    return [f"{v} um" for v in values]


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
                coarse: bool | None = None, pool: Executor | None = None,
                ) -> dict[str, StudyResult]:
    """Run (or resume) every study and the cavitation comparison's
    (:func:`crankfilm.studies.cavitation.comparison_studies`); all share one pool of
    ``workers`` processes (``pool``, left open, or one of its own, closed at the end).
    ``quick``: fewer points; ``coarse`` (default: ``quick``): the coarse
    :data:`QUICK_NUMERICS`."""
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

    own = pool is None
    pool = local_pool(workers) if own else pool
    try:
        # One thread per study keeps the shared pool full across study boundaries.
        with ThreadPoolExecutor(max_workers=len(specs)) as threads:
            futs = {key: threads.submit(run_sweep, sp, out_dir / "studies" / key, run_case,
                                        executor=pool, progress=on_case)
                    for key, (_, sp) in specs.items()}
            results = {key: f.result() for key, f in futs.items()}
    finally:
        if own:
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
    from crankfilm.studies.executors import local_pool

    pool = local_pool(workers)
    try:
        results = run_studies(out, quick, workers, progress, coarse=quick or full_check,
                              pool=pool)
        main = {k: r for k, r in results.items()
                if r.study.cavitation is None and not r.study.mixed}
        # The film and orbit factors of every finite/short pair (two film evaluations of
        # a revolution each, a second a pair), the reason the finite/short findings give:
        # on the workers, while this process draws the figures.
        pending = {key: pool.submit(decompose, f, s) for key, f, s in decomposition_jobs(main)}
        figs = figures(main)
        # Each file written beside its name and renamed: an interrupted run leaves the old one.
        for k, fig in figs.items():
            write_atomic(out / f"{k}.png", lambda p, fig=fig: save_figure(fig, p, dpi=FIGURE_DPI))
        base = baseline().numerics.cavitation
        tab = table2_columns(table2(main), results, table2, base)
        write_atomic(out / "table2.csv", lambda p: tab.to_csv(p, index=False))
        decs = {key: fut.result() for key, fut in pending.items()}
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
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
