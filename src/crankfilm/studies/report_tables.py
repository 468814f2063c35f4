"""The tables of ``report.html``: the findings with their test and margin, Table 2 laid out
as the paper's, and the stability of every run by its study point.

Every table sits in its own horizontally scrolling box (:func:`scroll`), so that a wide
one scrolls inside the page instead of widening it.
"""

from __future__ import annotations

import html
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

__all__ = ["TABLE2_QUANTITIES", "findings_html", "scroll", "stability_html",
           "table2_html"]

#: Table 2's quantities: (column prefix, header with its unit).
TABLE2_QUANTITIES = (("power_W", "friction power [W]"),
                     ("leakage_cm3_per_h", "side leakage [cm³/h]"))
#: Table 2's bearings: (column section, header).
_BEARINGS = (("main_bearing", "main bearing"), ("sub_bearing", "sub bearing"))
#: The findings table's optional columns: (Finding attribute, header).
_FINDING_FIELDS = (("criterion", "criterion"), ("margin", "margin"))


def scroll(table: str) -> str:
    """``table`` (HTML) in a box that scrolls sideways when it is wider than the page."""
    return f"<div class='scroll' style='overflow-x:auto'>\n{table}\n</div>"


def _num(v: Any) -> str:
    return "" if v is None or pd.isna(v) else f"{float(v):.4g}"


def findings_html(found: Sequence[Any]) -> str:
    """The findings table: the paper's finding (and its words, where given), the test it is
    judged by, crankfilm's numbers, the margin, and the verdict with its reason.

    Reads the optional ``quote``, ``criterion``, ``margin`` and ``reason`` of each finding
    (empty: not given); a column no finding fills is left out.
    """
    cols = [(a, h) for a, h in _FINDING_FIELDS if any(getattr(f, a, "") for f in found)]
    head = ("<tr><th>the paper's finding</th>"
            + "".join(f"<th>{h}</th>" for a, h in cols if a == "criterion")
            + "<th>crankfilm's numbers</th>"
            + "".join(f"<th>{h}</th>" for a, h in cols if a == "margin")
            + "<th>verdict</th></tr>")
    rows = []
    for f in found:
        quote = getattr(f, "quote", "")
        paper = html.escape(f.text) + (f"<br><small>the paper, {html.escape(quote)}"
                                       "</small>" if quote else "")
        cells = {a: f"<td>{html.escape(getattr(f, a, ''))}</td>" for a, _ in cols}
        reason = getattr(f, "reason", "")
        word = "holds" if f.holds else "does not hold"
        verdict = (f"<td class='{'ok' if f.holds else 'no'}'><b>{word}</b>"
                   + (f"<br><small>{html.escape(reason)}</small>" if reason else "") + "</td>")
        rows.append(f"<tr data-finding='{html.escape(f.text, quote=True)}'><td>{paper}</td>"
                    + cells.get("criterion", "") + f"<td>{html.escape(f.ours)}</td>"
                    + cells.get("margin", "") + verdict + "</tr>")
    return scroll("<table class='findings'>" + head + "\n" + "\n".join(rows) + "\n</table>")


def _title(results: Mapping[str, Any], key: str) -> str:
    res = results.get(key)
    study = getattr(res, "study", None)
    return getattr(study, "title", key) or key


def table2_html(table: pd.DataFrame, results: Mapping[str, Any], base: str) -> str:
    """Table 2 as the paper's: each study point a row, bearing friction power and side
    leakage of the main and the sub bearing under the finite and the short model; then
    the finite model's values under the other cavitation conditions (the ``…@<model>``
    columns of ``table2.csv``), a row per condition."""
    keys = list(dict.fromkeys(zip(table["study"], table["point"], strict=True)))
    by = table.set_index(["study", "point", "bearing_model"])
    models = [m for m in ("finite", "short") if m in set(table["bearing_model"])]
    sub = "".join(f"<th>{b}<br>{m}</th>" for _, b in _BEARINGS for m in models)
    head = ("<tr><th rowspan='2'>study</th><th rowspan='2'>point</th>"
            + "".join(f"<th colspan='{2 * len(models)}'>{h}</th>" for _, h in TABLE2_QUANTITIES)
            + f"</tr>\n<tr>{sub * len(TABLE2_QUANTITIES)}</tr>")
    rows = []
    for study, point in keys:
        cells = "".join(
            f"<td class='num'>{_num(_at(by, (study, point, m), f'{b}.{q}'))}</td>"
            for q, _ in TABLE2_QUANTITIES for b, _ in _BEARINGS for m in models)
        rows.append(f"<tr><td>{html.escape(_title(results, study))}</td>"
                    f"<td>{html.escape(str(point))}</td>{cells}</tr>")
    lost = ([f"{_title(results, r['study'])} {r['point']} ({r['bearing_model']})"
             for _, r in table.iterrows() if not bool(r["converged"])]
            if "converged" in table else [])
    note = (" Runs with no periodic orbit within the revolution limit (their last "
            f"revolution is shown): {html.escape('; '.join(lost))}." if lost else "")
    out = [f"<p>Cycle means under {html.escape(base)} cavitation, the finite and the short "
           f"bearing model side by side.{note}</p>",
           scroll("<table class='table2'>" + head + "\n" + "\n".join(rows) + "\n</table>")]
    extra = _conditions_html(table, results, base)
    return "\n".join([*out, extra] if extra else out)


def _at(by: pd.DataFrame, key: tuple, col: str) -> Any:
    return by.at[key, col] if key in by.index and col in by.columns else np.nan


def _conditions_html(table: pd.DataFrame, results: Mapping[str, Any], base: str) -> str:
    """The finite model under each cavitation condition, where the other conditions ran."""
    others = sorted({c.split("@", 1)[1] for c in table.columns if "@" in c})
    if not others:
        return ""
    fin = table[table["bearing_model"] == "finite"]
    cols = [f"{b}.{q}" for q, _ in TABLE2_QUANTITIES for b, _ in _BEARINGS]
    head = ("<tr><th>study</th><th>point</th><th>cavitation</th>"
            + "".join(f"<th>{b}<br>{h}</th>" for _, h in TABLE2_QUANTITIES for _, b in _BEARINGS)
            + "</tr>")
    rows = []
    for _, r in fin.iterrows():
        runs = [(m, [r.get(c if m == base else f"{c}@{m}") for c in cols])
                for m in (base, *others)]
        runs = [(m, v) for m, v in runs if not all(pd.isna(x) for x in v)]
        if len(runs) < 2:  # this point ran under the base condition only
            continue
        for i, (m, values) in enumerate(runs):
            lead = (f"<td rowspan='{len(runs)}'>{html.escape(_title(results, r['study']))}</td>"
                    f"<td rowspan='{len(runs)}'>{html.escape(str(r['point']))}</td>"
                    if i == 0 else "")
            rows.append(f"<tr>{lead}<td>{html.escape(m)}</td>"
                        + "".join(f"<td class='num'>{_num(v)}</td>" for v in values) + "</tr>")
    if not rows:
        return ""
    listed = ", ".join(f"<code>{html.escape(c)}</code>" for c in table.columns if "@" in c)
    return ("<h3>The finite model under each cavitation condition</h3>\n<p>Where the "
            "studies ran again under the other conditions (the short model runs once, under "
            f"{html.escape(base)}). In <code>table2.csv</code> these are the columns "
            f"{listed}.</p>\n"
            + scroll("<table class='table2-cavitation'>" + head + "\n" + "\n".join(rows)
                     + "\n</table>"))


def stability_html(stab: pd.DataFrame) -> str:
    """The stability table (:func:`crankfilm.studies.findings.stability_table`, a row per
    run, with its study point), laid out for the report."""
    t = stab.rename(columns={"bearing_model": "bearing model", "case_id": "case"})
    return scroll(t.to_html(index=False, float_format=lambda v: f"{v:.4f}", na_rep=""))
