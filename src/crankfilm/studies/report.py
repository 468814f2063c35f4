"""``report.html`` of the reproduction: the findings beside the paper's, Table 2, the
figures, the cavitation comparison, the mixed-lubrication studies, every run's friction
power split and its stability."""

from __future__ import annotations

import html
from collections.abc import Mapping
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
from crankfilm.studies.report_tables import findings_html, scroll, stability_html, table2_html

__all__ = ["PARAMETERS_NOTE", "SCOPES", "RunTally", "run_summary", "tally", "write_report"]


#: What the report's first line says of each scope of the run.
SCOPES = {
    "quick": "<b>Quick run</b>: coarse grids and few points; not for conclusions.",
    "full-check": "<b>Full check</b>: every study point, on the coarse grids of the quick "
                  "run: it checks that every point reaches an attracting orbit; its numbers "
                  "are not for conclusions.",
    "full": "Full run at the default numerics.",
}


#: Said once, at the top: what the baseline's numbers rest on.
PARAMETERS_NOTE = (
    "<p class='note'><b>The paper's parameters.</b> The paper's Table 1 (the design "
    "parameters of its compressor) is lost from the copy this reproduction works from; its "
    "text gives the speed (3570 rpm), the suction and discharge pressures (0.132 and 1.352 "
    "MPa), the oil viscosity (5 mPa·s), the piston clearance (4 µm) and the bearing "
    "clearances (7 to 13 µm, 11 µm at the baseline). The rest of the baseline is "
    "representative of such a compressor, not the paper's. A finding that does not hold "
    "may therefore fail for the parameters rather than for the model.</p>")


def write_report(out_dir: Path, figs: dict, table: pd.DataFrame, found: list[Finding],
                 scope: str, results: dict[str, Any],
                 comp: Comparison | None = None,
                 decomposition: pd.DataFrame | None = None,
                 captions: Mapping[str, str] | None = None) -> Path:
    """``report.html``: figures, Table 2 and the findings, side by side with the paper, and
    (with ``comp``) the bearing findings under every cavitation model. ``scope``: a key
    of :data:`SCOPES`. ``decomposition``: the finite/short film and orbit factors
    (``decomposition.csv``), shown under the findings. ``captions``: fig key -> caption
    (``reproduce.figure_captions``); a figure without one is captioned by its key."""
    t = tally(results)
    base = _baseline_cavitation()
    cav_html = ("" if comp is None else "<h2>The bearing findings under each cavitation "
                "model</h2>\n" + comparison_html(comp, html.escape))
    caps = captions or {}
    figs_html = "\n".join(
        f"<figure id='{k}'><img src='{k}.png' alt='{html.escape(caps.get(k, k), quote=True)}'>"
        f"<figcaption>{html.escape(caps.get(k, k))}</figcaption></figure>" for k in sorted(figs))
    page = f"""<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>crankfilm: Kim &amp; Han (2004) reproduced
</title><style>
body {{ font-family: sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; }}
table {{ border-collapse: collapse; font-size: 0.9em; }}
td, th {{ border: 1px solid #ccc; padding: 4px 8px; vertical-align: top; }}
td.num {{ text-align: right; font-variant-numeric: tabular-nums; }}
.ok {{ background: #d8f5d0; }} .no {{ background: #f8d4d4; }} .na {{ background: #eee; }}
.scroll {{ max-width: 100%; margin: 0.5em 0 1em; }}
.note {{ background: #fff7d6; padding: 0.5em 1em; border-left: 4px solid #e0b400; }}
figure {{ margin: 1.5em 0; }} figcaption {{ font-size: 0.9em; color: #333; }}
img {{ max-width: 100%; height: auto; }}
</style></head><body>
<h1>Kim &amp; Han (2004) reproduced with crankfilm</h1>
<p>{SCOPES[scope]}</p>
{run_summary(t)}
{_lost_runs(t)}
{PARAMETERS_NOTE}
<h2>What the paper found, and what we find</h2>
{findings_html(found)}
{_decomposition_html(decomposition)}
{cav_html}
<h2>Table 2: bearing friction power and side leakage, finite vs short</h2>
{table2_html(table, results, base)}
<h2>Figures</h2>
{figs_html}
{mixed_html(results)}
<h2>Friction power of every run: hydrodynamic and boundary</h2>
<p>Cycle means per film; the boundary part is the asperities' (μ_b p_c), the rest the
oil's shear. h/σ is the smallest film parameter over the orbit (empty for smooth films).</p>
{scroll(power_split_table(results).to_html(index=False, float_format=lambda v: f"{v:.4g}",
                                           na_rep=""))}
<h2>Stability of every run: largest Floquet multipliers</h2>
{stability_html(stability_table(results))}
</body></html>
"""
    path = out_dir / "report.html"
    write_atomic(path, lambda p: p.write_text(page, encoding="utf-8"))
    return path


def run_summary(t: RunTally) -> str:
    """One sentence on how every run ended; its counts add up to the number of runs."""
    parts = [f"{t.attracting} on attracting periodic orbits of both the piston and the shaft",
             f"{len(t.collapsed)} collapsed films (no lubricated periodic orbit: a finding "
             "of the model, not a failure)",
             f"{len(t.failed)} failed"]
    if t.lost:
        parts.append(f"{len(t.lost)} with no periodic orbit within the revolution limit")
    if t.loose:
        parts.append(f"{len(t.loose)} on a periodic orbit not shown to attract")
    return f"<p class='summary'><b>{t.total} runs</b>: " + "; ".join(parts) + ".</p>"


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
            + scroll(dec[cols].to_html(index=False, float_format=lambda v: f"{v:.4g}",
                                       na_rep="")))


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
