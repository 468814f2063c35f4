"""The paper's findings about the bearings and the crankshaft, judged on our results:
finite against short at every study point, the bearings against clearance and μ, the
finite–short gaps against clearance, and the crankshaft orbit against the piston and rod
masses (see :mod:`crankfilm.studies.findings` for how the paper's words are read)."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from crankfilm.constants import BEARING_MODELS
from crankfilm.studies.criteria import fmt as _fmt
from crankfilm.studies.criteria import trend as _trend
from crankfilm.studies.criteria import trends as _trends
from crankfilm.studies.decomposition import Decomposition, explain, finite_short_pairs
from crankfilm.studies.judged import BEARINGS as _BEARINGS
from crankfilm.studies.judged import Finding, StudyResult
from crankfilm.studies.judged import orbit_size as _orbit_size
from crankfilm.studies.quotes import QUOTES
from crankfilm.units import M_TO_UM, PAS_TO_MPAS

__all__ = ["bearing_trend_findings", "finite_short_findings", "mass_shaft_findings"]


def finite_short_findings(results: dict[str, StudyResult],
                          decompositions: Mapping[tuple[str, str], Decomposition] | None = None,
                          ) -> list[Finding]:
    """Finite against short at every study point of ``results`` (none without a pair).

    Each is judged on what the runs report (finite/short above 1, or below it for the
    leakage, on both bearings at every point). With ``decompositions`` (keyed by study and
    the finite run's case id, :mod:`crankfilm.studies.decomposition`), the leakage and
    power findings also say why: the film factor (the two films on the same motion, the
    paper's argument), the orbit factor, and which decides; the reason of a finding that
    fails, else part of what our runs give."""
    out: list[Finding] = []
    pairs = finite_short_pairs(results)
    if not pairs:
        return out
    decs = decompositions or {}
    for what, col, sign, word in (
        ("larger crankshaft orbits", "max_eccentricity_ratio", 1, "orbit"),
        ("higher bearing friction power", "power_W", 1, "power"),
        ("lower side leakage", "leakage_cm3_per_h", -1, "leakage"),
    ):
        ratio = np.array([[f[f"{b}.{col}"] / s[f"{b}.{col}"] for b in _BEARINGS]
                          for _, f, s in pairs])
        ok = np.all(sign * np.log(ratio) > 0, axis=1)
        k, j = np.unravel_index(np.argmin(np.nan_to_num(sign * np.log(ratio), nan=-np.inf)),
                                ratio.shape)
        where = (f"{_BEARINGS[j].replace('_', ' ')}, {pairs[k][0]} "
                 f"{pairs[k][1]['case_id']}")
        adj = what.split()[0]
        key0, base_f, base_s = pairs[0]
        ours = (f"finite {adj} at {ok.sum()} of {len(ok)} study points (both "
                f"bearings); baseline main/sub {word}: finite "
                f"{base_f['main_bearing.' + col]:.4g}/{base_f['sub_bearing.' + col]:.4g}, short "
                f"{base_s['main_bearing.' + col]:.4g}/{base_s['sub_bearing.' + col]:.4g}")
        holds = bool(ok.all())
        reason = ("" if holds else f"finite not {adj} at {len(ok) - ok.sum()} of {len(ok)} "
                  f"study points; furthest: finite/short {ratio[k, j]:.4g} ({where})")
        dec = decs.get((key0, str(base_f["case_id"])))
        if word in ("power", "leakage") and dec is not None:
            why = (explain(dec, word, adj, argument=word == "leakage")
                   + _film_tally(pairs, decs, word, sign))
            reason, ours = ((reason + "; " + why, ours) if not holds else
                            (reason, ours + "; " + why))
        out.append(Finding(
            f"Finite model: {what} than the short model.", ours, holds,
            quote=QUOTES[word],
            criterion=(f"finite/short {word} {'above' if sign > 0 else 'below'} 1 on both "
                       "bearings at every study point with both runs"),
            margin=(f"finite {adj} at {ok.sum()} of {len(ok)} points; weakest: finite/short "
                    f"{ratio[k, j]:.4g} ({where}; limit 1)"),
            reason=reason))
    return out


def _film_tally(pairs, decs, word: str, sign: int) -> str:
    """How many decomposed study points have the film factor on the paper's side (both
    bearings, both orbits), when more than the baseline was decomposed."""
    done = [decs[k, str(f["case_id"])] for k, f, _ in pairs if (k, str(f["case_id"])) in decs]
    if len(done) < 2:
        return ""
    side = sum(all(np.all(sign * np.log(x) > 0) for x in (
        getattr(d, word).film_on_finite_orbit, getattr(d, word).film_on_short_orbit))
        for d in done)
    return (f"; the film factor is on the paper's side at {side} of {len(done)} decomposed "
            "study points")


def bearing_trend_findings(results: dict[str, StudyResult]) -> list[Finding]:
    """The bearings against clearance and μ, and the finite-short gaps."""
    out: list[Finding] = []
    bc = results.get("bearing_clearance")
    for model in BEARING_MODELS if bc is not None else ():
        r = bc.rows(model)
        c = r["main_bearing.clearance"].to_numpy() * M_TO_UM
        at = [f"C = {v:g} µm" for v in c]
        size = [[_orbit_size(bc.dataset(cid), b) * C for cid, C in zip(
            r["case_id"], r[f"{b}.clearance"].to_numpy() * M_TO_UM, strict=True)]
            for b in _BEARINGS]
        pw = [r[f"{b}.power_W"].to_numpy() for b in _BEARINGS]
        lk = [r[f"{b}.leakage_cm3_per_h"].to_numpy() for b in _BEARINGS]
        holds, margin, reason = _trends([
            part for i, b in enumerate(("main", "sub")) for part in (
                (f"{b} orbit", at, size[i], "µm", 1), (f"{b} power", at, pw[i], "W", -1),
                (f"{b} leakage", at, lk[i], "cm³/h", 1))])
        out.append(Finding(
            f"Bearings ({model} model): a larger clearance gives a larger orbit, lower power, "
            "more leakage.",
            f"C = {_fmt(c, 'µm')}: main orbit {_fmt(size[0], 'µm')}, power {_fmt(pw[0], 'W')}, "
            f"leakage {_fmt(lk[0], 'cm³/h')}; sub orbit {_fmt(size[1], 'µm')}, power "
            f"{_fmt(pw[1], 'W')}, leakage {_fmt(lk[1], 'cm³/h')}", holds, (model,),
            quote=QUOTES["bearing_clearance"],
            criterion=("on both bearings, at every step up in C₁ = C₂: the orbit (largest "
                       "journal-centre offset, µm) grows, the power falls, the leakage grows"),
            margin=margin, reason=reason))
    vres = results.get("viscosity")
    for model in BEARING_MODELS if vres is not None else ():
        r = vres.rows(model)
        mu = r["oil.viscosity"].to_numpy() * PAS_TO_MPAS
        at = [f"μ = {v:g} mPa·s" for v in mu]
        size = [[_orbit_size(vres.dataset(cid), b) for cid in r["case_id"]] for b in _BEARINGS]
        pw = [r[f"{b}.power_W"].to_numpy() for b in _BEARINGS]
        lk = [r[f"{b}.leakage_cm3_per_h"].to_numpy() for b in _BEARINGS]
        holds, margin, reason = _trends([
            part for i, b in enumerate(("main", "sub")) for part in (
                (f"{b} ε_max", at, size[i], "", -1), (f"{b} power", at, pw[i], "W", 1),
                (f"{b} leakage", at, lk[i], "cm³/h", -1))])
        out.append(Finding(
            f"Bearings ({model} model): a higher μ gives a smaller orbit, more power, less "
            "leakage.",
            f"μ = {_fmt(mu, 'mPa·s')}: main ε_max "
            f"{_fmt(size[0])}, power {_fmt(pw[0], 'W')}, leakage {_fmt(lk[0], 'cm³/h')}; sub "
            f"ε_max {_fmt(size[1])}, power {_fmt(pw[1], 'W')}, leakage {_fmt(lk[1], 'cm³/h')}",
            holds, (model,), quote=QUOTES["bearing_viscosity"],
            criterion=("on both bearings, at every step up in μ: the orbit (largest "
                       "eccentricity ratio ε_max) shrinks, the power grows, the leakage falls"),
            margin=margin, reason=reason))
    if bc is not None:
        out.append(_gap_finding(bc))
    return out


def _gap_finding(bc: StudyResult) -> Finding:
    """The finite–short differences of power and leakage against the clearance.

    The paper names "the differences of power consumption and oil leakage": the gap
    between the two models' curves of power and of leakage (``abs(finite − short)``, W
    and cm³/h), not their ratio and not the orbits; the relative gaps and the orbit gaps
    are given beside it."""
    f, s = bc.rows("finite"), bc.rows("short")
    c = f["main_bearing.clearance"].to_numpy() * M_TO_UM
    at = [f"C = {v:g} µm" for v in c]
    parts, judged = [], []
    for b in _BEARINGS:
        name = b.split("_")[0]
        for col, what, unit in (("power_W", "power", "W"),
                                ("leakage_cm3_per_h", "leakage", "cm³/h")):
            a, z = f[f"{b}.{col}"].to_numpy(), s[f"{b}.{col}"].to_numpy()
            gap = np.abs(a - z)
            judged.append((f"{name} {what} gap", at, gap, unit, 1))
            parts.append(f"{name} {what} {_fmt(gap, unit)} ({_fmt(100 * gap / np.abs(z), '%')})")
        orb = [abs(_orbit_size(bc.dataset(i), b) - _orbit_size(bc.dataset(j), b)) * cc
               for i, j, cc in zip(f["case_id"], s["case_id"], c, strict=True)]
        parts.append(f"{name} orbit {_fmt(orb, 'µm')}")
    holds, margin, reason = _trends(judged)
    return Finding("Bearings: the finite–short differences shrink as the clearance shrinks.",
                   f"finite–short gap at C = {_fmt(c, 'µm')} (relative to short in "
                   "brackets; orbit not judged): " + "; ".join(parts), holds,
                   quote=QUOTES["gap"],
                   criterion=("on both bearings, the finite–short difference of power (W) "
                              "and of leakage (cm³/h) shrinks at every step down in C₁ = C₂ "
                              "(grows at every step up)"),
                   margin=margin, reason=reason)


def _baseline_point(results: dict[str, StudyResult], masses: np.ndarray) -> int:
    """Index of the mass study's baseline point: the one at the baseline run's piston
    mass (the middle point when the baseline run is not among ``results``)."""
    base = results.get("baseline")
    rows = base.rows("finite") if base is not None else pd.DataFrame()
    if len(rows):
        m0 = float(base.dataset(rows.iloc[0]["case_id"]).attrs["piston.mass"])
        return int(np.argmin(np.abs(masses - m0)))
    return len(masses) // 2


def mass_shaft_findings(results: dict[str, StudyResult]) -> list[Finding]:
    """Lighter piston and rod: the crankshaft orbits, each model and bearing.

    The paper gives the two sides of the baseline apart: the orbit grows "with a decrease
    of mass", and is "not largely affected by the increase". So the points lighter than
    the baseline must give a larger orbit at every step down in mass, and no heavier
    point may move it from the baseline's by as much as the first step down grows it.
    """
    out: list[Finding] = []
    ms = results.get("masses")
    for model in BEARING_MODELS if ms is not None else ():
        r = ms.rows(model)
        b0 = _baseline_point(results, r["piston.mass"].to_numpy())
        labels = ms.labels(model)
        at = [f"mass {x}" for x in labels]
        for b in _BEARINGS:
            size = np.array([_orbit_size(ms.dataset(c), b) for c in r["case_id"]])
            holds, margin, reason = _trend("ε_max up to the baseline mass", at[:b0 + 1],
                                           size[:b0 + 1], "", -1)
            heavy = np.abs(size[b0 + 1:] - size[b0])
            if b0 > 0 and heavy.size:
                grow = size[b0 - 1] - size[b0]
                j = b0 + 1 + int(np.argmax(heavy))
                calm = bool(heavy.max() < abs(grow))
                margin += (f"; heavier: ε_max moves at most {heavy.max():.3g} from the "
                           f"baseline (at {at[j]}; limit: the first step down's "
                           f"{abs(grow):.3g})")
                holds = holds and calm
                if not calm:
                    reason = "; ".join(x for x in (reason, (
                        f"{at[j]} moves ε_max by {size[j] - size[b0]:+.3g} from the baseline, "
                        f"no less than {at[b0 - 1]} grows it ({grow:+.3g})")) if x)
            out.append(Finding(
                f"Lighter piston and rod: the crankshaft orbit is larger ({model} model, "
                f"{b.replace('_', ' ')}).",
                f"ε_max at mass {', '.join(labels)}: {_fmt(size)}", holds, (model,),
                quote=QUOTES["mass_shaft"],
                criterion=("the largest eccentricity ratio ε_max grows at every step down in "
                           "mass from the baseline's, and no heavier mass moves it from the "
                           "baseline's by as much as the first step down grows it"),
                margin=margin, reason=reason))
    return out
