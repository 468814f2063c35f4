"""``report.html`` of the reproduction: the findings beside the paper's, Table 2, the
figures, the cavitation comparison, the mixed-lubrication studies, every run's friction
power split and its stability."""

from __future__ import annotations

import html
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from crankfilm.dynamics.journal import FilmCollapseError
from crankfilm.errors import FilmCollapse
from crankfilm.results.files import write_atomic
from crankfilm.studies.cavitation import Comparison, comparison_html
from crankfilm.studies.findings import Finding, stability_table
from crankfilm.studies.mixed import mixed_html, power_split_table

__all__ = ["SCOPES", "RunTally", "tally", "write_report"]


#: What the report's first line says of each scope of the run.
SCOPES = {
    "quick": "<b>Quick run</b>: coarse grids and few points; not for conclusions.",
    "full-check": "<b>Full check</b>: every study point, on the coarse grids of the quick "
                  "run: it checks that every point reaches an attracting orbit; its numbers "
                  "are not for conclusions.",
    "full": "Full run at the default numerics.",
}


def write_report(out_dir: Path, figs: dict, table: pd.DataFrame, found: list[Finding],
                 scope: str, results: dict[str, Any],
                 comp: Comparison | None = None,
                 decomposition: pd.DataFrame | None = None) -> Path:
    """``report.html``: figures, Table 2 and the findings, side by side with the paper, and
    (with ``comp``) the bearing findings under every cavitation model. ``scope``: a key
    of :data:`SCOPES`. ``decomposition``: the finite/short film and orbit factors
    (``decomposition.csv``), shown under the findings."""
    n_conv = sum(int(r.table["converged"].eq(True).sum())
                 for r in results.values())
    rows = "\n".join(
        f"<tr><td>{html.escape(f.text)}</td><td>{html.escape(f.ours)}</td>"
        f"<td class='{'ok' if f.holds else 'no'}'>{'holds' if f.holds else 'does not hold'}"
        "</td></tr>" for f in found)
    stab = stability_table(results)
    t = tally(results)
    lost_html = _lost_runs(t)
    base = _baseline_cavitation()
    cav_html = ("" if comp is None else "<h2>The bearing findings under each cavitation "
                "model</h2>\n" + comparison_html(comp, html.escape))
    figs_html = "\n".join(f"<figure><img src='{k}.png' alt='{k}'><figcaption>{k}</figcaption>"
                          "</figure>" for k in sorted(figs))
    page = f"""<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>crankfilm: Kim &amp; Han (2004) reproduced
</title><style>
body {{ font-family: sans-serif; max-width: 1100px; margin: 2em auto; }}
table {{ border-collapse: collapse; font-size: 0.9em; }}
td, th {{ border: 1px solid #ccc; padding: 4px 8px; vertical-align: top; }}
.ok {{ background: #d8f5d0; }} .no {{ background: #f8d4d4; }} .na {{ background: #eee; }}
img {{ max-width: 100%; }}
</style></head><body>
<h1>Kim &amp; Han (2004) reproduced with crankfilm</h1>
<p>{SCOPES[scope]} {t.total} runs, {len(t.failed) + len(t.collapsed)} failed, {n_conv} converged
to the periodic orbit within the revolution limit, {t.attracting} on attracting orbits of both
the piston and the shaft.</p>
{lost_html}
<h2>What the paper found, and what we find</h2>
<table><tr><th>paper</th><th>crankfilm</th><th></th></tr>
{rows}
</table>
{_decomposition_html(decomposition)}
{cav_html}
<h2>Table 2: bearing friction power and side leakage, finite vs short</h2>
<p>Under {html.escape(base)} cavitation; the columns <code>…@gumbel</code>, <code>…@jfo</code>
give the finite model's values under the other conditions where they were run.</p>
{table.to_html(index=False, float_format=lambda v: f"{v:.4g}", na_rep="")}
<h2>Figures</h2>
{figs_html}
{mixed_html(results)}
<h2>Friction power of every run: hydrodynamic and boundary</h2>
<p>Cycle means per film; the boundary part is the asperities' (μ_b p_c), the rest the
oil's shear. h/σ is the smallest film parameter over the orbit (empty for smooth films).</p>
{power_split_table(results).to_html(index=False, float_format=lambda v: f"{v:.4g}",
                                    na_rep="")}
<h2>Stability of every run: largest Floquet multipliers</h2>
{stab.to_html(index=False, float_format=lambda v: f"{v:.4f}", na_rep="")}
</body></html>
"""
    path = out_dir / "report.html"
    write_atomic(path, lambda p: p.write_text(page, encoding="utf-8"))
    return path


def _decomposition_html(dec: pd.DataFrame | None) -> str:
    """The finite/short section: film factor (the two films on the same orbit) and orbit
    factor (one film on the two orbits) of the leakage and the power, per study point."""
    if dec is None or dec.empty:
        return ""
    cols = ["study", "case_id", "bearing", "quantity", "L_over_D", "film_on_finite_orbit",
            "film_on_short_orbit", "orbit_of_short_film", "orbit_of_finite_film", "net"]
    return ("<h2>Finite against short: film factor and orbit factor</h2>\n<p>Film factor: "
            "finite / short film on the same journal motion (the finite run's orbit, the "
            "short run's): below 1 for the leakage is the paper's argument. Orbit factor: one "
            "film on the finite orbit / on the short orbit. net = finite run / short run = "
            "film factor (finite orbit) × orbit factor (short film) (also written to "
            "<code>decomposition.csv</code>).</p>\n"
            + dec[cols].to_html(index=False, float_format=lambda v: f"{v:.4g}", na_rep=""))


def _attracts(row: pd.Series) -> bool:
    """Both largest multipliers of a run's orbit are inside the unit circle."""
    values = [row.get(f"stability.{b}_max_multiplier") for b in ("piston", "shaft")]
    return all(v is not None and pd.notna(v) and float(v) < 1.0 for v in values)


@dataclass(frozen=True)
class RunTally:
    """How the runs of a reproduction ended, each run named ``<study> <case_id>``.

    ``collapsed``: design points whose film cannot carry the load
    (:class:`~crankfilm.errors.FilmCollapse`, with where): no lubricated periodic orbit, a
    finding of the model; ``failed``: runs whose solver stopped with any other error
    (with it); ``lost``: runs that found no periodic orbit within the revolution limit
    (with the revolutions); ``loose``: runs on a periodic orbit not shown to attract.
    """

    total: int
    failed: tuple[str, ...]
    lost: tuple[str, ...]
    loose: tuple[str, ...]
    collapsed: tuple[str, ...] = ()

    @property
    def attracting(self) -> int:
        """How many runs reached an attracting periodic orbit."""
        return self.total - sum(map(len, (self.failed, self.lost, self.loose,
                                          self.collapsed)))

    @property
    def all_attract(self) -> bool:
        """Every run reached an attracting periodic orbit."""
        return self.attracting == self.total

    @property
    def answered(self) -> bool:
        """Every run either attracts or is a finding of the model (a collapsed film)."""
        return not (self.failed or self.lost or self.loose)


def tally(results: dict[str, Any]) -> RunTally:
    """The :class:`RunTally` of ``results`` (study key -> StudyResult)."""
    rows = [(key, r) for key, res in results.items() for _, r in res.table.iterrows()]
    ok = [(k, r) for k, r in rows if r["status"] == "ok"]
    bad = [(k, r, _is_collapse(str(r["error"]))) for k, r in rows if r["status"] != "ok"]
    return RunTally(
        total=len(rows),
        failed=tuple(f"{k} {r['case_id']}: {r['error']}" for k, r, c in bad if not c),
        collapsed=tuple(f"{k} {r['case_id']}: {str(r['error']).split(': ', 1)[-1]}"
                        for k, r, c in bad if c),
        lost=tuple(f"{k} {r['case_id']} ({r['cycles']} revolutions)" for k, r in ok
                   if not bool(r["converged"])),
        loose=tuple(f"{k} {r['case_id']}" for k, r in ok
                    if bool(r["converged"]) and not _attracts(r)))


#: The exception names of a collapsed film, as a failed run's ``error`` starts.
COLLAPSES = frozenset({FilmCollapse.__name__, FilmCollapseError.__name__})


def _is_collapse(error: str) -> bool:
    """Whether a failed run's ``"<ExceptionType>: <message>"`` is a collapsed film."""
    return error.split(":", 1)[0] in COLLAPSES


def _lost_runs(t: RunTally) -> str:
    """The paragraph on runs that failed, found no periodic orbit, or one that does not
    attract; the sentence that every run attracts only when that is so."""
    parts = []
    if t.collapsed:
        parts.append("<p>Design points with no lubricated periodic orbit, a finding of the "
                     "model (the film cannot carry the load there; left out of the figures, "
                     "tables and findings):</p><ul>"
                     + "".join(f"<li>{html.escape(x)}</li>" for x in t.collapsed) + "</ul>")
    if t.failed:
        parts.append("<p>Runs that failed (left out of the figures, tables and findings):</p>"
                     "<ul>" + "".join(f"<li>{html.escape(x)}</li>" for x in t.failed) + "</ul>")
    if t.lost:
        parts.append("<p>Runs that found no attracting periodic orbit within the revolution "
                     "limit (their last revolution is used above): "
                     + html.escape(", ".join(t.lost)) + "</p>")
    if t.loose:
        parts.append("<p>Runs whose periodic orbit is not shown to attract (a Floquet "
                     "multiplier on or outside the unit circle, or none computed): "
                     + html.escape(", ".join(t.loose)) + "</p>")
    return "\n".join(parts) or ("<p>Every run reached an attracting periodic orbit (all "
                                 "Floquet multipliers inside the unit circle, listed "
                                 "below).</p>")


def _baseline_cavitation() -> str:
    from crankfilm.config import load_case

    return load_case(None, []).numerics.cavitation
