"""The bearing side of the paper under every cavitation model: Table 2 and the bearing
findings judged under Reynolds (Swift–Stieber), Gümbel (half-Sommerfeld) and the
mass-conserving JFO condition, side by side.

The plan (:func:`comparison_studies`): the studies of :data:`COMPARED` (those the bearing
findings read: the baseline, C₁ = C₂, μ and the masses; ``--quick``: the baseline point
only, :data:`QUICK_COMPARED`) run again under each condition other than the baseline's,
finite model only, as the studies ``<study>@<cavitation>``. ``numerics.cavitation`` is the
condition of every film of the case, the skirt's included, and the feed is the case's
``feed = "auto"`` (the line at h_max under jfo, none otherwise). The short model has one
film (Ocvirk's, cut at p = 0) and takes no jfo, so it runs once, under the baseline's
condition; each condition's finite runs are set against those short runs
(:func:`condition_results`). A study any of whose runs under a condition failed is not
judged under it (a trend with holes would be judged on the points that happened to run).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from crankfilm.constants import CAVITATION_MODELS
from crankfilm.results.files import write_atomic
from crankfilm.results.finite import write_json
from crankfilm.studies.findings import Finding, StudyResult, bearing_findings

__all__ = ["COMPARED", "QUICK_COMPARED", "Comparison", "Verdict", "compare",
           "comparison_html", "comparison_studies", "condition_results", "study_key",
           "table2_columns", "write_findings"]

#: Studies the cavitation comparison runs again (the full run): those of the bearing
#: findings (finite against short, clearance, μ, masses); 14 points under each condition.
COMPARED = ("baseline", "bearing_clearance", "viscosity", "masses")
#: Studies it runs again in ``--quick`` (one point: the baseline).
QUICK_COMPARED = ("baseline",)
#: The columns of Table 2 given under each condition.
TABLE2_VALUES = ("main_bearing.power_W", "main_bearing.leakage_cm3_per_h",
                 "sub_bearing.power_W", "sub_bearing.leakage_cm3_per_h", "converged")


def study_key(key: str, cavitation: str) -> str:
    """The key (and directory) of study ``key`` run under ``cavitation``."""
    return f"{key}@{cavitation}"


def _others(base: str) -> tuple[str, ...]:
    return tuple(m for m in CAVITATION_MODELS if m != base)


def comparison_studies(plan: list, quick: bool, base: str = "reynolds") -> list:
    """The studies of ``plan`` named in :data:`COMPARED` (:data:`QUICK_COMPARED` when
    ``quick``), once per cavitation model other than ``base``, finite model only."""
    keep = QUICK_COMPARED if quick else COMPARED
    return [dataclasses.replace(s, key=study_key(s.key, m), title=f"{s.title}, {m} cavitation",
                                figures=(), cavitation=m, bearing_models=("finite",))
            for m in _others(base) for s in plan if s.key in keep]


def _failures(res: StudyResult) -> tuple[int, str]:
    """(failed runs of a study, the first one's error)."""
    bad = res.table[res.table["status"] != "ok"]
    return len(bad), (str(bad["error"].iloc[0]) if len(bad) else "")


def condition_results(results: dict[str, StudyResult], cavitation: str, base: str,
                      keys: tuple[str, ...]) -> tuple[dict[str, StudyResult], str]:
    """The studies ``keys`` as judged under ``cavitation``, and why any are missing.

    Under ``base``, the studies themselves. Under another condition, each study's finite
    runs under it with the short runs of the base condition (one table, one set of
    datasets), for every study whose runs under it all finished; the text says how
    many runs failed (with the first error) or that a study was not run.
    """
    if cavitation == base:
        return {k: results[k] for k in keys if k in results}, ""
    out, failed, total, first, absent = {}, 0, 0, "", []
    for k in keys:
        comp = results.get(study_key(k, cavitation))
        if comp is None or k not in results:
            absent.append(k)
            continue
        n_bad, err = _failures(comp)
        failed, total, first = failed + n_bad, total + len(comp.table), first or err
        if n_bad:
            continue
        main = results[k]
        short = main.table[main.table["bearing_model"] == "short"]
        table = pd.concat([comp.table, short], ignore_index=True)
        dsets = {cid: d for cid, d in main.datasets.items() if cid in set(short["case_id"])}
        out[k] = dataclasses.replace(main, table=table, datasets={**dsets, **comp.datasets})
    why = []
    if failed:
        why.append(f"{failed} of {total} {cavitation} runs failed (first: {first})")
    if absent:
        why.append(f"not run under {cavitation}: {', '.join(absent)}")
    return out, "; ".join(why)


@dataclass(frozen=True)
class Verdict:
    """One finding under one cavitation model: holds (True/False) or not judged (None),
    and our numbers or why it was not judged."""

    holds: bool | None
    ours: str

    @property
    def word(self) -> str:
        """``holds``, ``does not hold`` or ``not judged``."""
        return {True: "holds", False: "does not hold", None: "not judged"}[self.holds]


@dataclass(frozen=True)
class Comparison:
    """The bearing findings under every cavitation model.

    Attributes
    ----------
    models : tuple of str
        The cavitation models, the base first.
    studies : tuple of str
        The studies compared.
    verdicts : dict
        Finding text -> cavitation model -> :class:`Verdict`, findings in report order.
    missing : dict
        Cavitation model -> why some of its runs are not judged ("" when all are).
    """

    models: tuple[str, ...]
    studies: tuple[str, ...]
    verdicts: dict[str, dict[str, Verdict]]
    missing: dict[str, str]

    def holds_under(self, text: str) -> list[str]:
        """The cavitation models under which the finding ``text`` holds."""
        return [m for m, v in self.verdicts.get(text, {}).items() if v.holds]

    def held(self, model: str) -> tuple[int, int]:
        """(findings that hold, findings judged) under ``model``."""
        vs = [row[model] for row in self.verdicts.values() if row[model].holds is not None]
        return sum(bool(v.holds) for v in vs), len(vs)


def compare(results: dict[str, StudyResult], quick: bool, base: str = "reynolds"
            ) -> Comparison:
    """Judge :func:`~crankfilm.studies.findings.bearing_findings` under every cavitation
    model on the compared studies (the base condition on the same studies, so that each
    row compares like with like)."""
    keys = QUICK_COMPARED if quick else COMPARED
    models = (base, *_others(base))
    found: dict[str, dict[str, Finding]] = {}
    missing: dict[str, str] = {}
    for m in models:
        res, why = condition_results(results, m, base, keys)
        missing[m] = why
        found[m] = {f.text: f for f in bearing_findings(res)} if res else {}
    texts = list(dict.fromkeys(t for m in models for t in found[m]))
    verdicts: dict[str, dict[str, Verdict]] = {}
    for t in texts:
        ref = found[base].get(t)
        row = {}
        for m in models:
            f = found[m].get(t)
            if m != base and ref is not None and "finite" not in ref.models:
                row[m] = Verdict(None, f"the short film takes no other condition: the "
                                       f"{base} runs")
            elif f is not None:
                row[m] = Verdict(bool(f.holds), f.ours)
            else:
                row[m] = Verdict(None, missing[m] or f"its studies are not run under {m}"
                                 + (" in --quick" if quick else ""))
        verdicts[t] = row
    return Comparison(models, keys, verdicts, missing)


def table2_columns(table: pd.DataFrame, results: dict[str, StudyResult],
                   rows_of: Any, base: str = "reynolds") -> pd.DataFrame:
    """Table 2 with each other condition's values beside the base's: columns
    ``<column>@<cavitation>`` for :data:`TABLE2_VALUES`, on the finite rows of the
    compared studies (NaN elsewhere: the short model runs once, under ``base``).

    ``rows_of(study_results)`` builds Table 2's rows of a mapping of studies (the
    reproduce module's ``table2``).
    """
    keys = ["study", "point", "bearing_model"]
    out = table
    for m in _others(base):
        comp = {k: results[study_key(k, m)] for k in table["study"].unique()
                if study_key(k, m) in results}
        cols = [f"{c}@{m}" for c in TABLE2_VALUES]
        extra = rows_of(comp) if comp else pd.DataFrame()
        if extra.empty:  # nothing ran under m (or every run failed)
            extra = pd.DataFrame(columns=[*keys, *TABLE2_VALUES])
        extra = extra[[*keys, *TABLE2_VALUES]].rename(columns=dict(zip(TABLE2_VALUES, cols,
                                                                       strict=True)))
        out = out.merge(extra, on=keys, how="left")
    return out


def _rows(found: list[Finding], comp: Comparison) -> list[dict[str, Any]]:
    # what each finding gives beside its verdict: the paper's words, the test, the margin
    # and (when it fails) why; a finding only some conditions judged has none of them
    explained = ("quote", "criterion", "margin", "reason")
    rows = []
    for f in found:
        per = comp.verdicts.get(f.text)
        rows.append({"finding": f.text, "holds": bool(f.holds), "ours": f.ours,
                     **{k: getattr(f, k) for k in explained},
                     "holds_under": (comp.holds_under(f.text) if per else
                                     ([comp.models[0]] if f.holds else [])),
                     "cavitation": ({m: {"verdict": v.word, "ours": v.ours}
                                     for m, v in per.items()} if per else
                                    {comp.models[0]: {"verdict": "holds" if f.holds else
                                                      "does not hold", "ours": f.ours}})})
    # bearing findings judged only under some condition (none today; kept for safety)
    listed = {f.text for f in found}
    for text, per in comp.verdicts.items():
        if text not in listed:
            rows.append({"finding": text, "holds": None, "ours": "",
                         **dict.fromkeys(explained, ""),
                         "holds_under": comp.holds_under(text),
                         "cavitation": {m: {"verdict": v.word, "ours": v.ours}
                                        for m, v in per.items()}})
    return rows


def write_findings(out_dir: Path, found: list[Finding], comp: Comparison) -> tuple[Path, Path]:
    """``findings.json`` and ``findings.csv``: every finding, its verdict on the whole
    study plan (``holds``, ``ours``), the paper's words for it (``quote``), the test it is
    judged by (``criterion``), the measured value against the test's threshold
    (``margin``) and, when it does not hold, why (``reason``); and under which cavitation
    models it holds (``holds_under``, with each model's verdict): a bearing finding judged
    under every model on the compared studies, like with like; any other finding under the
    base condition only, on the whole plan."""
    rows = _rows(found, comp)
    jpath, cpath = out_dir / "findings.json", out_dir / "findings.csv"
    write_json(jpath, {"cavitation_models": list(comp.models),
                       "compared_studies": list(comp.studies), "not_judged": comp.missing,
                       "findings": rows})
    flat = [{"finding": r["finding"], "holds": r["holds"], "ours": r["ours"],
             **{k: r[k] for k in ("quote", "criterion", "margin", "reason")},
             "holds_under": ";".join(r["holds_under"]),
             **{m: r["cavitation"].get(m, {}).get("verdict", "not compared")
                for m in comp.models}} for r in rows]
    write_atomic(cpath, lambda p: pd.DataFrame(flat).to_csv(p, index=False))
    return jpath, cpath


def comparison_html(comp: Comparison, escape: Any) -> str:
    """The report's section: each bearing finding under every cavitation model."""
    head = "".join(f"<th>{m}</th>" for m in comp.models)
    cls = {True: "ok", False: "no", None: "na"}
    rows = []
    for text, per in comp.verdicts.items():
        cells = "".join(f"<td class='{cls[v.holds]}'><b>{v.word}</b><br><small>"
                        f"{escape(v.ours)}</small></td>" for v in per.values())
        under = ", ".join(comp.holds_under(text)) or "none"
        rows.append(f"<tr><th>{escape(text)}</th>{cells}<td>{escape(under)}</td></tr>")
    score = "; ".join(f"{m}: {h} of {n} hold" if n else f"{m}: none judged"
                      for m in comp.models for h, n in [comp.held(m)])
    notes = "".join(f"<li>{escape(m)}: {escape(w)}</li>" for m, w in comp.missing.items() if w)
    return (f"<p>Bearing findings judged on the studies {escape(', '.join(comp.studies))} "
            f"under each cavitation model (finite model; the short model runs once, under "
            f"{escape(comp.models[0])}): {escape(score)}.</p>"
            + (f"<ul>{notes}</ul>" if notes else "")
            + f"<table><tr><th>paper</th>{head}<th>holds under</th></tr>\n"
            + "\n".join(rows) + "\n</table>")
