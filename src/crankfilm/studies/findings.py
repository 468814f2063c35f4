"""The paper's findings (BASELINE.md "What the paper found"), judged on our results.

Each finding is a :class:`Finding`: the paper's statement, what our runs give (with the
numbers), and whether it holds. They are judged on attracting periodic orbits only: the
report lists every run's largest Floquet multipliers beside them.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Protocol

import numpy as np
import pandas as pd
import xarray as xr

from crankfilm.constants import BEARING_MODELS
from crankfilm.studies.decomposition import Decomposition, explain, finite_short_pairs
from crankfilm.units import M_TO_UM, PAS_TO_MPAS, to_um


class StudyResult(Protocol):
    """What a finding reads of a finished study
    (:class:`crankfilm.studies.reproduce.StudyResult` provides it)."""

    table: pd.DataFrame

    def rows(self, model: str) -> pd.DataFrame:
        """Ok rows of one model, sorted along the varied field."""

    def dataset(self, case_id: str) -> xr.Dataset:
        """The result dataset of one case."""

    def labels(self, model: str) -> list[str]:
        """The figures' labels of the ok points of one model."""


@dataclass(frozen=True)
class Finding:
    """One finding of the paper beside our result.

    Attributes
    ----------
    text : str
        The paper's statement (the same text under every cavitation model).
    ours : str
        What our runs give, with the numbers.
    holds : bool
    models : tuple of str
        The bearing models whose runs it reads.
    """

    text: str
    ours: str
    holds: bool
    models: tuple[str, ...] = BEARING_MODELS


def _orbit_size(ds: xr.Dataset, name: str) -> float:
    """Largest journal-centre offset of bearing ``name`` (``main_bearing``, ``sub_bearing``)
    over the cycle [fraction of clearance]."""
    b = name.removesuffix("_bearing")
    c = float(ds["bearing_clearance"].sel(bearing=b))
    centre = ds["eccentricity"].sel(bearing=b, location="centre")
    return float(np.hypot(centre.sel(axis="x").values, centre.sel(axis="y").values).max() / c)


def _piston_swing(ds: xr.Dataset) -> float:
    """Peak-to-peak lateral motion of the piston top and bottom over the cycle [µm]."""
    off = ds["piston_offset"]
    return to_um(max(float(np.ptp(off.sel(skirt_point="top").values)),
                     float(np.ptp(off.sel(skirt_point="bottom").values))))


def _monotone(values, sign: int) -> bool:
    d = np.diff(np.asarray(values, dtype=float))
    return bool(np.all(sign * d > 0))


def _fmt(values, unit="") -> str:
    """``values`` as text for a finding (its ``ours`` in findings.json); a value that is not
    a finite number (a run without the result) is ``no result``, never ``nan``."""
    return ", ".join(f"{v:.4g}" if np.isfinite(v) else "no result" for v in values) + (
        f" {unit}" if unit else "")


def findings(results: dict[str, StudyResult],
             decompositions: Mapping[tuple[str, str], Decomposition] | None = None,
             ) -> list[Finding]:
    """Each finding of BASELINE.md "What the paper found", judged on our results.

    ``decompositions``: the film and orbit factors of finite/short pairs
    (:func:`finite_short_findings`), which the leakage and power findings give as their
    reason."""
    return [*finite_short_findings(results, decompositions), *_piston_findings(results),
            *_bearing_findings(results), *_mass_piston_findings(results),
            *_mass_shaft_findings(results)]


def bearing_findings(results: dict[str, StudyResult]) -> list[Finding]:
    """The findings about the bearings and the crankshaft, each judged on the studies of
    ``results`` it reads (a finding whose studies are absent is left out): finite against
    short at every study point, the bearings against clearance and μ, and the crankshaft
    orbit against the piston and rod masses."""
    return [*finite_short_findings(results), *_bearing_findings(results),
            *_mass_shaft_findings(results)]


def finite_short_findings(results: dict[str, StudyResult],
                          decompositions: Mapping[tuple[str, str], Decomposition] | None = None,
                          ) -> list[Finding]:
    """Finite against short at every study point of ``results`` (none without a pair).

    Each is judged on what the runs report (the net ratio). With ``decompositions``
    (keyed by study and the finite run's case id, :mod:`crankfilm.studies.decomposition`),
    the leakage and power findings also say why: the film factor (the two films on the
    same motion, the paper's argument), the orbit factor, and which decides."""
    out: list[Finding] = []
    bearings = ("main_bearing", "sub_bearing")
    pairs = finite_short_pairs(results)
    if not pairs:
        return out
    decs = decompositions or {}
    for what, col, sign, word in (
        ("larger crankshaft orbits", "max_eccentricity_ratio", 1, "orbit"),
        ("higher bearing friction power", "power_W", 1, "power"),
        ("lower side leakage", "leakage_cm3_per_h", -1, "leakage"),
    ):
        ok = [all(sign * (f[f"{b}.{col}"] - s[f"{b}.{col}"]) > 0 for b in bearings)
              for _, f, s in pairs]
        key0, base_f, base_s = pairs[0]
        ours = (f"finite {what.split()[0]} at {sum(ok)} of {len(ok)} study points (both "
                f"bearings); baseline main/sub {word}: finite "
                f"{base_f['main_bearing.' + col]:.4g}/{base_f['sub_bearing.' + col]:.4g}, short "
                f"{base_s['main_bearing.' + col]:.4g}/{base_s['sub_bearing.' + col]:.4g}")
        dec = decs.get((key0, str(base_f["case_id"])))
        if word in ("power", "leakage") and dec is not None:
            ours += "; " + explain(dec, word, what.split()[0], argument=word == "leakage")
            ours += _film_tally(pairs, decs, word, sign)
        out.append(Finding(f"Finite model: {what} than the short model.", ours, all(ok)))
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


def _piston_findings(results: dict[str, StudyResult]) -> list[Finding]:
    """Fig. 3, and the piston against C_p and μ (finite-model runs)."""
    out: list[Finding] = []
    out.append(_fig3_finding(results["baseline"]))
    pc = results["piston_clearance"].rows("finite")
    cps = pc["piston.clearance"].to_numpy() * M_TO_UM
    swing = [_piston_swing(results["piston_clearance"].dataset(c)) for c in pc["case_id"]]
    out.append(Finding("Piston: a smaller C_p damps the orbit.",
                       f"piston swing at C_p = {_fmt(cps, 'µm')}: {_fmt(swing, 'µm')}",
                       _monotone(swing, 1)))
    p, q = pc["piston.power_W"].to_numpy(), pc["piston.leakage_cm3_per_h"].to_numpy()
    out.append(Finding("Piston: friction power falls and leakage rises as C_p grows.",
                       f"power {_fmt(p, 'W')}; leakage {_fmt(q, 'cm³/h')}",
                       _monotone(p, -1) and _monotone(q, 1)))
    vi = results["viscosity"].rows("finite")
    mu = vi["oil.viscosity"].to_numpy()
    p, q = vi["piston.power_W"].to_numpy(), vi["piston.leakage_cm3_per_h"].to_numpy()
    lin = p / mu
    inv = q * mu
    out.append(Finding("Piston: power rises about linearly with μ.",
                       f"power {_fmt(p, 'W')} at μ = {_fmt(mu * PAS_TO_MPAS, 'mPa·s')}; "
                       f"power/μ varies by {np.ptp(lin) / lin.mean():.1%}",
                       _monotone(p, 1) and np.ptp(lin) / lin.mean() < 0.15))
    out.append(Finding("Piston: leakage falls about as 1/μ.",
                       f"leakage {_fmt(q, 'cm³/h')}; leakage·μ varies by "
                       f"{np.ptp(inv) / inv.mean():.1%}",
                       _monotone(q, -1) and np.ptp(inv) / inv.mean() < 0.15))

    return out


def _bearing_findings(results: dict[str, StudyResult]) -> list[Finding]:
    """The bearings against clearance and μ, and the finite-short gaps."""
    out: list[Finding] = []
    bearings = ("main_bearing", "sub_bearing")
    bc = results.get("bearing_clearance")
    for model in BEARING_MODELS if bc is not None else ():
        r = bc.rows(model)
        c = r["main_bearing.clearance"].to_numpy() * M_TO_UM
        size = [[_orbit_size(bc.dataset(cid), b) * C for cid, C in zip(
            r["case_id"], r[f"{b}.clearance"].to_numpy() * M_TO_UM, strict=True)] for b in bearings]
        pw = [r[f"{b}.power_W"].to_numpy() for b in bearings]
        lk = [r[f"{b}.leakage_cm3_per_h"].to_numpy() for b in bearings]
        holds = (all(_monotone(s, 1) for s in size) and all(_monotone(x, -1) for x in pw)
                 and all(_monotone(x, 1) for x in lk))
        out.append(Finding(
            f"Bearings ({model} model): a larger clearance gives a larger orbit, lower power, "
            "more leakage.",
            f"C = {_fmt(c, 'µm')}: main orbit {_fmt(size[0], 'µm')}, power {_fmt(pw[0], 'W')}, "
            f"leakage {_fmt(lk[0], 'cm³/h')}; sub orbit {_fmt(size[1], 'µm')}, power "
            f"{_fmt(pw[1], 'W')}, leakage {_fmt(lk[1], 'cm³/h')}", holds, (model,)))
    vres = results.get("viscosity")
    for model in BEARING_MODELS if vres is not None else ():
        r = vres.rows(model)
        size = [[_orbit_size(vres.dataset(cid), b) for cid in r["case_id"]] for b in bearings]
        pw = [r[f"{b}.power_W"].to_numpy() for b in bearings]
        lk = [r[f"{b}.leakage_cm3_per_h"].to_numpy() for b in bearings]
        holds = (all(_monotone(s, -1) for s in size) and all(_monotone(x, 1) for x in pw)
                 and all(_monotone(x, -1) for x in lk))
        out.append(Finding(
            f"Bearings ({model} model): a higher μ gives a smaller orbit, more power, less "
            "leakage.",
            f"μ = {_fmt(r['oil.viscosity'].to_numpy() * PAS_TO_MPAS, 'mPa·s')}: main ε_max "
            f"{_fmt(size[0])}, power {_fmt(pw[0], 'W')}, leakage {_fmt(lk[0], 'cm³/h')}; sub "
            f"ε_max {_fmt(size[1])}, power {_fmt(pw[1], 'W')}, leakage {_fmt(lk[1], 'cm³/h')}",
            holds, (model,)))
    if bc is None:
        return out
    # Finite–short gaps along the clearance: power and leakage relative, orbit in µm.
    f, s = bc.rows("finite"), bc.rows("short")
    c = f["main_bearing.clearance"].to_numpy() * M_TO_UM
    gaps, parts = [], []
    for b in bearings:
        for col, name in (("power_W", "power"), ("leakage_cm3_per_h", "leakage")):
            a, z = f[f"{b}.{col}"].to_numpy(), s[f"{b}.{col}"].to_numpy()
            gaps.append(100 * np.abs(a - z) / np.abs(z))
            parts.append(f"{b.split('_')[0]} {name} {_fmt(gaps[-1], '%')}")
        orb = [abs(_orbit_size(bc.dataset(i), b) - _orbit_size(bc.dataset(j), b)) * cc
               for i, j, cc in zip(f["case_id"], s["case_id"], c, strict=True)]
        gaps.append(np.asarray(orb))
        parts.append(f"{b.split('_')[0]} orbit {_fmt(orb, 'µm')}")
    out.append(Finding("Bearings: the finite–short differences shrink as the clearance "
                       "shrinks.",
                       f"finite–short gap at C = {_fmt(c, 'µm')}: " + "; ".join(parts),
                       all(_monotone(g, 1) for g in gaps)))
    return out


def _mass_piston_findings(results: dict[str, StudyResult]) -> list[Finding]:
    """Lighter piston and rod: the piston orbit (finite-model runs)."""
    ms = results["masses"]
    r = ms.rows("finite")
    swing = [_piston_swing(ms.dataset(c)) for c in r["case_id"]]
    return [Finding("Lighter piston and rod: the piston orbit is calmer.",
                    f"piston swing at mass {', '.join(ms.labels('finite'))}: "
                    f"{_fmt(swing, 'µm')}", _monotone(swing, 1), ("finite",))]


def _mass_shaft_findings(results: dict[str, StudyResult]) -> list[Finding]:
    """Lighter piston and rod: the crankshaft orbits, each model and bearing."""
    out: list[Finding] = []
    ms = results.get("masses")
    for model in BEARING_MODELS if ms is not None else ():
        r = ms.rows(model)
        for b in ("main_bearing", "sub_bearing"):
            size = [_orbit_size(ms.dataset(c), b) for c in r["case_id"]]
            out.append(Finding(
                f"Lighter piston and rod: the crankshaft orbit is larger ({model} model, "
                f"{b.replace('_', ' ')}).",
                f"ε_max at mass {', '.join(ms.labels(model))}: {_fmt(size)}",
                _monotone(size, -1), (model,)))
    return out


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
    return Finding(
        "Fig. 3: the piston top runs close to the thrust side of the bore, the bottom near "
        "the bore axis.",
        f"top {top.min():.2f}…{top.max():.2f} C_p towards the thrust side "
        f"({'+' if side > 0 else '-'}Y); bottom within {bottom.max():.2f} C_p of the axis",
        bool(top.min() > 0.5 and bottom.max() < 1.0 / 3.0))


def stability_table(results: dict[str, StudyResult]) -> pd.DataFrame:
    """Each run's largest Floquet multipliers (below 1: the orbit reported attracts).

    ``orbit``: what the multipliers are of: the periodic orbit, or (a search that gave up)
    its last Newton matrix, which says nothing of an orbit's stability.
    """
    rows = []
    for key, res in results.items():
        for _, r in res.table.iterrows():
            ok = r["status"] == "ok"
            rows.append({"study": key, "case_id": r["case_id"],
                         "bearing_model": r["bearing_model"], "status": r["status"],
                         "orbit": ("periodic orbit" if ok and bool(r["converged"]) else
                                   "none found: last Newton matrix" if ok else "run failed"),
                         "piston |λ|max": r.get("stability.piston_max_multiplier", np.nan),
                         "shaft |λ|max": r.get("stability.shaft_max_multiplier", np.nan),
                         "revolutions": r["cycles"]})
    return pd.DataFrame(rows)
