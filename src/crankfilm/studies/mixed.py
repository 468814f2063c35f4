"""Mixed-lubrication studies beside the paper's (which has smooth films only).

* ``baseline_jfo``: the baseline with every film mass-conserving (jfo), the skirt
  included: with smooth surfaces its piston drifts into the wall; with the rough
  surfaces of the case the asperities carry it and the orbit attracts;
* ``roughness``: the composite roughness σ of every film together, from smooth (0) over a
  representative range of honed and ground surfaces;
* ``low_viscosity``: oil diluted by refrigerant, where the skirt film falls to a few
  roughness heights.

:func:`power_split_table` gives, for every run of the reproduction, the friction power of
each film split into its hydrodynamic (viscous) and boundary (asperity) parts.
"""

from __future__ import annotations

import html
from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from crankfilm.studies.plan import Study

__all__ = ["FILMS", "ROUGHNESS_UM", "mixed_html", "mixed_studies", "power_split_table"]

#: Composite roughness σ of every film in the roughness study [µm] (0: smooth).
ROUGHNESS_UM = (0.0, 0.1, 0.2, 0.3, 0.5, 0.8)
#: The same, with ``--quick``.
QUICK_ROUGHNESS_UM = (0.0, 0.3, 0.8)
#: Oil viscosity of the diluted-oil point [mPa s].
LOW_VISCOSITY_MPAS = 1.5
#: Film sections of a run's summary, and how the report names them.
FILMS = (("piston", "piston"), ("main_bearing", "main"), ("sub_bearing", "sub"))


def mixed_studies(quick: bool = False) -> list[Study]:
    """The mixed-lubrication studies (finite bearings; the piston does not depend on the
    bearing model)."""
    sig = QUICK_ROUGHNESS_UM if quick else ROUGHNESS_UM
    rough = [f"{s:g} um" for s in sig]
    return [
        Study("baseline_jfo", "baseline, every film mass-conserving (jfo), rough surfaces",
              (), {}, cavitation="jfo", piston_cavitation="jfo", bearing_models=("finite",),
              mixed=True),
        Study("roughness", "composite roughness σ of the skirt and both bearings", (), {},
              {f"{f}.roughness": rough for f, _ in FILMS}, bearing_models=("finite",),
              mixed=True),
        Study("low_viscosity", f"diluted oil, μ = {LOW_VISCOSITY_MPAS:g} mPa·s", (),
              {"oil.viscosity": [f"{LOW_VISCOSITY_MPAS:g} mPa*s"]}, bearing_models=("finite",),
              mixed=True),
    ]


def power_split_table(results: Mapping[str, Any]) -> pd.DataFrame:
    """Every run's friction power per film, hydrodynamic and boundary [W], and the smallest
    film parameter h/σ (empty for smooth films); one row per run."""
    rows = []
    for key, res in results.items():
        for _, r in res.table.iterrows():
            row = {"study": key, "point": _point(res, r), "case": r["case_id"],
                   "status": r["status"]}
            for sec, name in FILMS:
                total = r.get(f"{sec}.power_W", np.nan)
                boundary = r.get(f"{sec}.contact_power_W", np.nan)
                row[f"{name} hydrodynamic [W]"] = total - boundary
                row[f"{name} boundary [W]"] = boundary
                row[f"{name} min h/σ"] = r.get(f"{sec}.min_film_parameter", np.nan)
            rows.append(row)
    return pd.DataFrame(rows)


def _study_rows(res: Any) -> str:
    t = res.table
    out = []
    for _, r in t.iterrows():
        if r["status"] != "ok":
            out.append(f"<tr><td>{html.escape(r['case_id'])}</td><td colspan='6'>failed: "
                       f"{html.escape(str(r.get('error', '')))}</td></tr>")
            continue
        lam_p = r.get("stability.piston_max_multiplier", np.nan)
        lam_s = r.get("stability.shaft_max_multiplier", np.nan)
        attracts = bool(r["converged"]) and lam_p < 1 and lam_s < 1
        point = _point(res, r)
        h = r.get("piston.min_film_parameter", np.nan)
        out.append(
            f"<tr><td>{html.escape(point)}</td>"
            f"<td>{r.get('piston.power_W', np.nan):.3f}</td>"
            f"<td>{r.get('piston.contact_power_W', np.nan):.3f}</td>"
            f"<td>{'' if pd.isna(h) else f'{h:.2f}'}</td>"
            f"<td>{r.get('piston.contact_fraction', np.nan):.2f}</td>"
            f"<td>{lam_p:.4f} / {lam_s:.4f}</td>"
            f"<td class='{'ok' if attracts else 'no'}'>"
            f"{'attracts' if attracts else 'no attracting orbit'}</td></tr>")
    return "\n".join(out)


def _point(res: Any, row: pd.Series) -> str:
    """A run's study point: ``res.point(row)`` (``σ = 0.3 µm``) where the study result
    names it, else its varied fields in SI."""
    point = getattr(res, "point", None)
    if callable(point):
        return point(row)
    return ", ".join(f"{k} = {_fmt(row.get(k))}" for k in _varied(res)) or "baseline"


def _varied(res: Any) -> list[str]:
    return [*res.study.vary, *list(res.study.vary_together or {})[:1]]


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.3g}"
    return html.escape(str(v))


def mixed_html(results: Mapping[str, Any]) -> str:
    """The report's mixed-lubrication section: one table per mixed study."""
    parts = []
    for res in results.values():
        if not res.study.mixed:
            continue
        parts.append(
            f"<h3>{html.escape(res.study.title)}</h3>\n<div style='overflow-x:auto'>"
            "<table><tr><th>point</th>"
            "<th>piston power [W]</th><th>of which boundary [W]</th>"
            "<th>smallest h/σ</th><th>share of the cycle in contact</th>"
            "<th>|λ|max piston / shaft</th><th></th></tr>\n"
            f"{_study_rows(res)}\n</table></div>")
    if not parts:
        return ""
    return ("<h2>Mixed lubrication (beyond the paper)</h2>\n<p>The paper's films are smooth. "
            "With the rough surfaces of the case (composite roughness σ, Greenwood–Tripp "
            "asperity contact, Patir–Cheng average flow), the asperities carry what the film "
            "cannot and add a boundary friction μ_b p_c. An orbit attracts when every Floquet "
            "multiplier lies inside the unit circle.</p>\n" + "\n".join(parts))
