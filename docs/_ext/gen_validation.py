"""The validation tables, rendered from the rows a test session stored.

The verification tests compute the rows of :mod:`crankfilm.validation`, assert
``row.holds`` on them and record them (``tests/verification/conftest.py``); at the end of
the session the rows go to ``docs/_generated/validation.json`` (committed), and the docs
build renders that file without computing anything. Run alone, this script computes every
row itself (minutes: the long plain march) and prints the page:
``python docs/_ext/gen_validation.py``.
"""

from __future__ import annotations

import dataclasses
import json
import time
from collections.abc import Callable
from pathlib import Path
from typing import NamedTuple

from crankfilm import validation as v
from crankfilm.validation.films import OCVIRK_POINTS

#: The stored rows of the last full verification session (committed with the code).
STORE = Path(__file__).resolve().parents[1] / "_generated" / "validation.json"


class Section(NamedTuple):
    """One comparison of the page: its key in the stored file, title, what it checks, the
    rows computed directly, and how many rows a complete section has."""

    key: str
    title: str
    text: str
    compute: Callable[[], list[v.Comparison]]
    size: Callable[[], int]


_ORBITS = (("short", "none", 0.0), ("finite", "none", 0.0), ("finite", "hmax", 0.0),
           ("finite", "none", 0.5))

#: The sections, in page order.
SECTIONS: list[Section] = [
    Section("raimondi_boyd", "Raimondi–Boyd", "The finite model against Raimondi & Boyd's "
            "table: every row of the table shipped in "
            "`crankfilm/config/data/raimondi_boyd.csv` (L/D = 1 and 1/2), Reynolds "
            "cavitation, oil fed at zero pressure on the line of maximum film, default grid "
            "72x24 (`validation.raimondi_boyd`).", v.raimondi_boyd,
            lambda: 6 * len(v.raimondi_boyd_table())),
    Section("lund_thomsen", "Lund–Thomsen", "The finite model with two 20° axial grooves at "
            "the horizontal split (160° pads, ambient supply, Reynolds cavitation), grid "
            "144x48, against Lund & Thomsen's table of the equilibrium and the dimensionless "
            "stiffness and damping (`crankfilm/config/data/lund_thomsen_1978.csv`, L/D = 1/2 "
            "and 1; `validation.lund_thomsen`).", v.lund_thomsen,
            lambda: 10 * len(v.lund_thomsen_table())),
    Section("ocvirk", "Ocvirk", "The short-bearing model against Ocvirk's closed forms "
            "(`validation.ocvirk_all`).", v.ocvirk_all,
            lambda: 3 * len(OCVIRK_POINTS) + 2),
    Section("short_limit", "Finite model in the short limit", "The finite model's load "
            "capacity approaches the short model's as L/D → 0; the gap also closes "
            "monotonically over L/D = 1/2, 1/4, 1/8 (asserted by the test, "
            "`validation.finite_to_short_limit`).",
            lambda: [v.finite_to_short_limit(e) for e in (0.3, 0.6)], lambda: 2),
    Section("petroff", "Petroff", "A nearly concentric journal against Petroff's friction "
            "(`validation.petroff_friction`).", v.petroff_friction, lambda: 2),
    Section("sleeve_films", "Squeeze and sliding films", "The piston skirt, concentric, "
            "against the closed forms of a sleeve (`validation.squeeze_film_half`, "
            "`squeeze_film_full`, `concentric_sliding_film`).",
            lambda: [v.squeeze_film_half(), v.squeeze_film_full("reynolds"),
                     v.squeeze_film_full("gumbel"), *v.concentric_sliding_film(0.0),
                     *v.concentric_sliding_film(1.2e6)], lambda: 7),
    Section("work_balance", "Work balance", "The mechanism's crank work and gas power "
            "against the p–V loop (`validation.work_balance`).", v.work_balance, lambda: 3),
    Section("gyroscopic", "Gyroscopic rotor", "A free spinning shaft given a tilt rate "
            "(`validation.gyroscopic_precession`).", lambda: [v.gyroscopic_precession()],
            lambda: 1),
    Section("constant_load_orbits", "Constant-load orbits", "A journal marched from rest "
            "under a constant 300 N load against the steady solver's equilibrium "
            "(`validation.constant_load_orbit`).",
            lambda: [c for args in _ORBITS for c in v.constant_load_orbit(*args)],
            lambda: 2 * len(_ORBITS)),
    Section("rotating_load", "Rotating-load orbit", "The mean film force over a periodic "
            "orbit under a rotating load (`validation.rotating_load_balance`).",
            lambda: [v.rotating_load_balance()], lambda: 1),
    Section("ausas_squeeze", "Mass-conserving oscillatory squeeze", "The JFO film of Ausas, "
            "Jai & Buscaglia (2009, section 3): a 1-D film between two plates whose gap "
            "oscillates, on the paper's grid (450 nodes) and step; the cavity's front "
            "against the closed form of its growth and the mass-balance ODE of its "
            "re-formation, and the mass balance of every step (`validation.ausas_squeeze`).",
            v.ausas_squeeze, lambda: 7),
    Section("long_plain_march", "Periodic solver against a long plain march", "The "
            "piston's attracting orbit found by Newton shooting against the paper's "
            "procedure, revolutions from rest until the orbit repeats "
            "(`validation.long_plain_march`; the slowest check, a few minutes).",
            lambda: v.long_plain_march().rows, lambda: 4),
]


def _num(x: float) -> str:
    return f"{x:.6g}"


def _error(c: v.Comparison) -> tuple[str, str, str]:
    if c.kind == "rel":
        return f"{c.error:.2e}", f"{c.tolerance:g} (rel.)", f"{c.margin:.2e}"
    unit = f" {c.unit}" if c.unit else ""
    return f"{c.error:.3g}{unit}", f"{c.tolerance:g}{unit}", f"{c.margin:.3g}{unit}"


def _cell(text: str) -> str:
    return str(text).replace("|", "\\|")


def _table(rows: list[v.Comparison]) -> list[str]:
    out = ["| case | quantity | computed | reference | error | tolerance | margin | holds |",
           "|---|---|---|---|---|---|---|---|"]
    for c in rows:
        err, tol, margin = _error(c)
        unit = f" {c.unit}" if c.unit else ""
        out.append(f"| {_cell(c.case)} | {_cell(c.quantity)} | {_num(c.computed)}{unit} | "
                   f"{_num(c.reference)}{unit} | {err} | {tol} | {margin} | "
                   f"{'yes' if c.holds else '**no**'} |")
    return out


def compute() -> dict:
    """Every section computed directly (minutes), in the stored file's layout."""
    sections = {}
    for s in SECTIONS:
        t0 = time.perf_counter()
        rows = s.compute()
        sections[s.key] = {"title": s.title, "seconds": time.perf_counter() - t0,
                           "rows": [dataclasses.asdict(c) for c in rows],
                           "source": "computed by docs/_ext/gen_validation.py"}
    return {"sections": sections}


def _provenance(entry: dict) -> str:
    if "commit" not in entry:
        return entry.get("source", "")
    return (f"{entry.get('recorded', '?')[:10]}, crankfilm {entry.get('version', '?')}, "
            f"commit {entry['commit'][:12]}")


def render(stored: dict) -> str:
    """The page body: a summary table, then one section per comparison; a section with no
    stored rows is named, with how to produce them."""
    have = stored.get("sections", {})
    parts, summary = [], []
    missing = [s for s in SECTIONS if s.key not in have]
    for s in SECTIONS:
        if s.key not in have:
            continue
        entry = have[s.key]
        rows = [v.Comparison(**r) for r in entry["rows"]]
        worst = max(rows, key=lambda c: c.error / c.tolerance)
        anchor = s.title.lower().replace(" ", "-").replace("–", "")
        summary.append(f"| [{s.title}](#{anchor}) | {len(rows)} | "
                       f"{sum(c.holds for c in rows)} | "
                       f"{worst.error / worst.tolerance:.0%} ({_cell(worst.case)}, "
                       f"{_cell(worst.quantity)}) | {entry['seconds']:.1f} s | "
                       f"{_provenance(entry)} |")
        sources = sorted({c.source for c in rows})
        parts += [f"## {s.title}", "", s.text, "",
                  "Reference: " + "; ".join(sources) + ".", "", *_table(rows), ""]
    head = ["| comparison | rows | holding | worst error, share of its tolerance | "
            "time to compute | recorded |", "|---|---|---|---|---|---|", *summary, ""]
    if missing:
        head = ["```{warning}", "No stored rows for: " + ", ".join(
            f"{s.title} (`{s.key}`)" for s in missing) + ". Run the verification tests "
            "(`pytest tests/verification`) to store them in `docs/_generated/validation.json`"
            ", or `python docs/_ext/gen_validation.py` to compute them directly.", "```", "",
            *head]
    return "\n".join(head + parts)


def markdown(store: Path = STORE) -> str:
    """The page body from the stored rows (``store``, JSON); nothing is computed."""
    stored = json.loads(store.read_text()) if store.exists() else {}
    return render(stored)


if __name__ == "__main__":
    print(render(compute()))
