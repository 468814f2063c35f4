"""The paper's findings, judged on our results.

Each finding is a :class:`Finding`: the paper's statement and its own words, the test it
is judged by (in words and numbers), what our runs give, the margin by which the test is
passed or missed, and (when it does not hold) the reason the data show. They are judged
on attracting periodic orbits only: the report lists every run's largest Floquet
multipliers beside them. The tests themselves are in :mod:`crankfilm.studies.criteria`.

How the paper's words are read: "larger", "lower", "damps", "stabilized", "shrink",
"increases", "decreases" as a trend with a step the same way between every pair of
neighbouring study points (strictly); a smaller orbit or piston swing is a "stabilized"
trajectory; "almost linearly" as a small departure from the least-squares straight line
(intercept free: linear, not proportional) and "nonlinearly" as a departure beyond it;
"in inverse proportion" as a product (leakage·μ) constant within a stated spread.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from crankfilm.studies.criteria import LINE_TOLERANCE, SPREAD_TOLERANCE, spread, straight_line
from crankfilm.studies.criteria import fmt as _fmt
from crankfilm.studies.criteria import trend as _trend
from crankfilm.studies.criteria import trends as _trends
from crankfilm.studies.decomposition import Decomposition
from crankfilm.studies.judged import Finding, StudyResult
from crankfilm.studies.judged import piston_swing as _piston_swing
from crankfilm.studies.quotes import QUOTES
from crankfilm.studies.shaft_findings import (
    bearing_trend_findings,
    finite_short_findings,
    mass_shaft_findings,
)
from crankfilm.units import M_TO_UM, PAS_TO_MPAS

__all__ = ["Finding", "StudyResult", "bearing_findings", "finite_short_findings", "findings",
           "stability_table"]


def findings(results: dict[str, StudyResult],
             decompositions: Mapping[tuple[str, str], Decomposition] | None = None,
             ) -> list[Finding]:
    """Each of the paper's findings, judged on our results.

    ``decompositions``: the film and orbit factors of finite/short pairs
    (:func:`finite_short_findings`), which the leakage and power findings give as their
    reason."""
    return [*finite_short_findings(results, decompositions), *_piston_findings(results),
            *bearing_trend_findings(results), *_mass_piston_findings(results),
            *mass_shaft_findings(results)]


def bearing_findings(results: dict[str, StudyResult]) -> list[Finding]:
    """The findings about the bearings and the crankshaft, each judged on the studies of
    ``results`` it reads (a finding whose studies are absent is left out): finite against
    short at every study point, the bearings against clearance and μ, and the crankshaft
    orbit against the piston and rod masses."""
    return [*finite_short_findings(results), *bearing_trend_findings(results),
            *mass_shaft_findings(results)]


def _piston_findings(results: dict[str, StudyResult]) -> list[Finding]:
    """Fig. 3, and the piston against C_p and μ (finite-model runs)."""
    out: list[Finding] = [_fig3_finding(results["baseline"])]
    pc = results["piston_clearance"].rows("finite")
    cps = pc["piston.clearance"].to_numpy() * M_TO_UM
    at = [f"C_p = {v:g} µm" for v in cps]
    swing = [_piston_swing(results["piston_clearance"].dataset(c)) for c in pc["case_id"]]
    holds, margin, reason = _trend("swing", at, swing, "µm", 1)
    out.append(Finding("Piston: a smaller C_p damps the orbit.",
                       f"piston swing at C_p = {_fmt(cps, 'µm')}: {_fmt(swing, 'µm')}",
                       holds, quote=QUOTES["piston_clearance_orbit"],
                       criterion="the piston's swing (peak-to-peak lateral motion of its top "
                                 "and bottom) grows at every step of C_p",
                       margin=margin, reason=reason))
    p, q = pc["piston.power_W"].to_numpy(), pc["piston.leakage_cm3_per_h"].to_numpy()
    holds, margin, reason = _trends([("power", at, p, "W", -1),
                                     ("leakage", at, q, "cm³/h", 1)])
    line = straight_line(cps, p)
    curved = bool(line.departure > LINE_TOLERANCE)
    margin += (f"; power departs from a straight line in C_p by up to {line.departure:.1%} of "
               f"its range (nonlinear beyond {LINE_TOLERANCE:.0%})")
    if not curved:
        reason = "; ".join(x for x in (reason, f"power within {line.departure:.1%} of its range "
                                       "of a straight line in C_p: linear, not nonlinear") if x)
    out.append(Finding("Piston: friction power falls and leakage rises as C_p grows.",
                       f"power {_fmt(p, 'W')}; leakage {_fmt(q, 'cm³/h')}",
                       holds and curved, quote=QUOTES["piston_clearance_power"],
                       criterion=("power falls and leakage rises at every step of C_p, and the "
                                  "power departs from its least-squares straight line in C_p "
                                  f"by more than {LINE_TOLERANCE:.0%} of its range somewhere "
                                  "(\"nonlinearly\")"),
                       margin=margin, reason=reason))
    out.extend(_viscosity_piston(results["viscosity"]))
    return out


def _viscosity_piston(vres: StudyResult) -> list[Finding]:
    """The piston's power ("almost linearly") and leakage ("in inverse proportion")
    against μ.

    "Almost linearly" is judged by the largest departure from the least-squares straight
    line in μ (intercept free: a linear rise need not pass through 0, which a test of
    power/μ constant would demand), within :data:`~crankfilm.studies.criteria.LINE_TOLERANCE`
    of the power's range over the study: the range is what Fig. 7 spans, and unlike the
    mean it does not grow with an offset of the power. "In inverse proportion" is a
    proportionality: leakage·μ constant within
    :data:`~crankfilm.studies.criteria.SPREAD_TOLERANCE` (max − min over mean).
    """
    vi = vres.rows("finite")
    mu = vi["oil.viscosity"].to_numpy() * PAS_TO_MPAS
    at = [f"μ = {v:g} mPa·s" for v in mu]
    p, q = vi["piston.power_W"].to_numpy(), vi["piston.leakage_cm3_per_h"].to_numpy()
    rise, m_rise, r_rise = _trend("power", at, p, "W", 1)
    line = straight_line(mu, p)
    straight = bool(line.departure <= LINE_TOLERANCE)
    w = line.worst
    off = (f"largest departure from the straight line {line.departure:.1%} of the power's "
           f"range, at {at[w]} ({line.residuals[w]:+.3g} W; limit {LINE_TOLERANCE:.0%})"
           if w >= 0 else "no straight line: a point has no result")
    lin = Finding("Piston: power rises about linearly with μ.",
                  f"power {_fmt(p, 'W')} at μ = {_fmt(mu, 'mPa·s')}; least-squares line "
                  f"{line.slope:.4g} W per mPa·s × μ + {line.intercept:.4g} W",
                  rise and straight, quote=QUOTES["piston_viscosity_power"],
                  criterion=("power rises at every step of μ, and no point departs from its "
                             "least-squares straight line in μ (intercept free) by more than "
                             f"{LINE_TOLERANCE:.0%} of the power's range"),
                  margin=f"{off}; {m_rise}",
                  reason="; ".join(x for x in (r_rise, "" if straight else off) if x))
    fall, m_fall, r_fall = _trend("leakage", at, q, "cm³/h", -1)
    sp = spread(q * mu)
    flat = bool(sp.relative <= SPREAD_TOLERANCE)
    k = sp.outlier
    worst = (f"leakage·μ at {at[k]} is {sp.values[k]:.4g} cm³/h·mPa·s, {abs(sp.off):.0%} "
             f"{'below' if sp.off < 0 else 'above'} the median of the other points"
             if k >= 0 else "a point has no result")
    inv = Finding("Piston: leakage falls about as 1/μ.",
                  f"leakage {_fmt(q, 'cm³/h')}; leakage·μ {_fmt(sp.values, 'cm³/h·mPa·s')}",
                  fall and flat, quote=QUOTES["piston_viscosity_leakage"],
                  criterion=("leakage falls at every step of μ, and leakage·μ stays constant: "
                             f"its spread (max − min over mean) at most {SPREAD_TOLERANCE:.0%}"),
                  margin=(f"leakage·μ varies by {sp.relative:.1%} of its mean (limit "
                          f"{SPREAD_TOLERANCE:.0%}); {m_fall}"),
                  reason="; ".join(x for x in (r_fall, "" if flat else worst) if x))
    return [lin, inv]


def _mass_piston_findings(results: dict[str, StudyResult]) -> list[Finding]:
    """Lighter piston and rod: the piston orbit (finite-model runs)."""
    ms = results["masses"]
    r = ms.rows("finite")
    at = [f"mass {x}" for x in ms.labels("finite")]
    swing = [_piston_swing(ms.dataset(c)) for c in r["case_id"]]
    holds, margin, reason = _trend("swing", at, swing, "µm", 1)
    if reason:
        reason += " (a lighter piston and rod swinging more)"
    return [Finding("Lighter piston and rod: the piston orbit is calmer.",
                    f"piston swing at mass {', '.join(ms.labels('finite'))}: "
                    f"{_fmt(swing, 'µm')}", holds, ("finite",), quote=QUOTES["mass_piston"],
                    criterion=("the piston's swing (peak-to-peak lateral motion of its top "
                               "and bottom) grows at every step up in the piston and rod "
                               "masses and inertias"),
                    margin=margin, reason=reason)]


def _fig3_finding(base: StudyResult) -> Finding:
    """Fig. 3: the piston top runs close to the thrust side, the bottom near the axis.

    The thrust side is the side the rod force pushes the piston to where that force is
    largest (+Y when T_y > 0). "Close" is read as the top staying beyond half the
    clearance on that side all cycle, "near the axis" as the bottom within a third of it.
    """
    ds = base.dataset(base.rows("finite").iloc[0]["case_id"])
    c = float(ds.attrs["piston.clearance"])
    t_y = ds["piston_rod_force"].sel(axis="y").values
    side = float(np.sign(t_y[np.argmax(np.abs(t_y))]))
    top = side * ds["piston_offset"].sel(skirt_point="top").values / c
    bottom = np.abs(ds["piston_offset"].sel(skirt_point="bottom").values) / c
    angle = ds["crank_angle"].values
    near_top, near_bottom = bool(top.min() > 0.5), bool(bottom.max() < 1.0 / 3.0)
    reason = "; ".join(x for x, ok in (
        (f"the top comes to {top.min():.2f} C_p of the thrust side at crank angle "
         f"{angle[np.argmin(top)]:g}° (must stay beyond 0.50)", near_top),
        (f"the bottom strays {bottom.max():.2f} C_p from the axis at crank angle "
         f"{angle[np.argmax(bottom)]:g}° (must stay within 0.33)", near_bottom)) if not ok)
    return Finding(
        "Fig. 3: the piston top runs close to the thrust side of the bore, the bottom near "
        "the bore axis.",
        f"top {top.min():.2f}…{top.max():.2f} C_p towards the thrust side "
        f"({'+' if side > 0 else '-'}Y); bottom within {bottom.max():.2f} C_p of the axis",
        near_top and near_bottom, quote=QUOTES["fig3"],
        criterion=("all cycle, the piston top beyond half the clearance (0.50 C_p) on the "
                   "thrust side, and the bottom within a third of it (0.33 C_p) of the axis"),
        margin=(f"top at least {top.min():.2f} C_p on the thrust side (limit above 0.50); "
                f"bottom at most {bottom.max():.2f} C_p from the axis (limit below 0.33)"),
        reason=reason)


def stability_table(results: dict[str, StudyResult]) -> pd.DataFrame:
    """Each run's largest Floquet multipliers (below 1: the orbit reported attracts).

    ``point``: the run's study point by its varied values (``C₁ = C₂ = 11 µm``; its case id
    where the study result cannot say). ``orbit``: what the multipliers are of: the
    periodic orbit, or (a search that gave up) its last Newton matrix, which says nothing
    of an orbit's stability.
    """
    rows = []
    for key, res in results.items():
        for _, r in res.table.iterrows():
            ok = r["status"] == "ok"
            rows.append({"study": key, "point": _point(res, r), "case_id": r["case_id"],
                         "bearing_model": r["bearing_model"], "status": r["status"],
                         "orbit": ("periodic orbit" if ok and bool(r["converged"]) else
                                   "none found: last Newton matrix" if ok else "run failed"),
                         "piston |λ|max": r.get("stability.piston_max_multiplier", np.nan),
                         "shaft |λ|max": r.get("stability.shaft_max_multiplier", np.nan),
                         "revolutions": r["cycles"]})
    return pd.DataFrame(rows)


def _point(res: StudyResult, row: pd.Series) -> str:
    """A run's study point (``res.point``), or its case id."""
    point = getattr(res, "point", None)
    return point(row) if callable(point) else str(row["case_id"])
