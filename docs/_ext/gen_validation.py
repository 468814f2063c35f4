"""The validation tables, rendered from :mod:`crankfilm.validation`.

The verification tests assert ``row.holds`` on the rows these same functions return, so
the page shows exactly what the tests check. Run alone to print the page:
``python docs/_ext/gen_validation.py``.

The long plain march takes a few minutes; the computed rows are kept (``cache``, JSON)
beside a hash of the package's code and data, docstrings and comments left out, and are
recomputed only when those change (the computations are deterministic).
"""

from __future__ import annotations

import ast
import dataclasses
import hashlib
import json
import time
from collections.abc import Callable
from pathlib import Path

import crankfilm
from crankfilm import validation as v

#: (title, what it checks, the function returning its rows), in page order.
SECTIONS: list[tuple[str, str, Callable[[], list[v.Comparison]]]] = [
    ("Raimondi–Boyd", "The finite model against Raimondi & Boyd's table: every row of the "
     "table shipped in `crankfilm/config/data/raimondi_boyd.csv` (L/D = 1 and 1/2), Reynolds "
     "cavitation, oil fed at zero pressure on the line of maximum film, default grid 72x24 "
     "(`validation.raimondi_boyd`).", v.raimondi_boyd),
    ("Lund–Thomsen", "The finite model with two 20° axial grooves at the horizontal "
     "split (160° pads, ambient supply, Reynolds cavitation), grid 144x48, against Lund & "
     "Thomsen's table of the equilibrium and the dimensionless stiffness and damping "
     "(`crankfilm/config/data/lund_thomsen_1978.csv`, L/D = 1/2 and 1; "
     "`validation.lund_thomsen`).", v.lund_thomsen),
    ("Ocvirk", "The short-bearing model against Ocvirk's closed forms "
     "(`validation.ocvirk_all`).", v.ocvirk_all),
    ("Finite model in the short limit", "The finite model's load capacity approaches the "
     "short model's as L/D → 0; the gap also closes monotonically over L/D = 1/2, 1/4, 1/8 "
     "(asserted by the test, `validation.finite_to_short_limit`).",
     lambda: [v.finite_to_short_limit(e) for e in (0.3, 0.6)]),
    ("Petroff", "A nearly concentric journal against Petroff's friction "
     "(`validation.petroff_friction`).", v.petroff_friction),
    ("Squeeze and sliding films", "The piston skirt, concentric, against the closed forms "
     "of a sleeve (`validation.squeeze_film_half`, `squeeze_film_full`, "
     "`concentric_sliding_film`).",
     lambda: [v.squeeze_film_half(), v.squeeze_film_full("reynolds"),
              v.squeeze_film_full("gumbel"), *v.concentric_sliding_film(0.0),
              *v.concentric_sliding_film(1.2e6)]),
    ("Work balance", "The mechanism's crank work and gas power against the p–V loop "
     "(`validation.work_balance`).", v.work_balance),
    ("Gyroscopic rotor", "A free spinning shaft given a tilt rate "
     "(`validation.gyroscopic_precession`).", lambda: [v.gyroscopic_precession()]),
    ("Constant-load orbits", "A journal marched from rest under a constant 300 N load "
     "against the steady solver's equilibrium (`validation.constant_load_orbit`).",
     lambda: [c for m, f, mass in (("short", "none", 0.0), ("finite", "none", 0.0),
                                   ("finite", "hmax", 0.0), ("finite", "none", 0.5))
              for c in v.constant_load_orbit(m, f, mass)]),
    ("Rotating-load orbit", "The mean film force over a periodic orbit under a rotating "
     "load (`validation.rotating_load_balance`).", lambda: [v.rotating_load_balance()]),
    ("Mass-conserving oscillatory squeeze", "The JFO film of Ausas, Jai & Buscaglia (2009, "
     "section 3): a 1-D film between two plates whose gap oscillates, on the paper's grid "
     "(450 nodes) and step; the cavity's front against the closed form of its growth and "
     "the mass-balance ODE of its re-formation, and the mass balance of every step "
     "(`validation.ausas_squeeze`).", v.ausas_squeeze),
    ("Periodic solver against a long plain march", "The piston's attracting orbit found by "
     "Newton shooting against the paper's procedure, revolutions from rest until the orbit "
     "repeats (`validation.long_plain_march`; the slowest check, a few minutes).",
     lambda: v.long_plain_march().rows),
]


def _num(x: float) -> str:
    return f"{x:.6g}"


def _error(c: v.Comparison) -> tuple[str, str, str]:
    if c.kind == "rel":
        return f"{c.error:.2e}", f"{c.tolerance:g} (rel.)", f"{c.margin:.2e}"
    unit = f" {c.unit}" if c.unit else ""
    return f"{c.error:.3g}{unit}", f"{c.tolerance:g}{unit}", f"{c.margin:.3g}{unit}"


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


def compute() -> list[dict]:
    """Run every comparison: one entry per section, its rows and the seconds it took."""
    out = []
    for title, _, fn in SECTIONS:
        t0 = time.perf_counter()
        rows = fn()
        out.append({"title": title, "seconds": time.perf_counter() - t0,
                    "rows": [dataclasses.asdict(c) for c in rows]})
    return out


def _cell(text: str) -> str:
    return str(text).replace("|", "\\|")


def render(computed: list[dict]) -> str:
    """The page body: a summary table, then one section per comparison."""
    what = {title: text for title, text, _ in SECTIONS}
    parts, summary = [], []
    for entry in computed:
        title, rows = entry["title"], [v.Comparison(**r) for r in entry["rows"]]
        worst = max(rows, key=lambda c: c.error / c.tolerance)
        anchor = title.lower().replace(" ", "-").replace("–", "")
        summary.append(f"| [{title}](#{anchor}) | {len(rows)} | {sum(c.holds for c in rows)} | "
                       f"{worst.error / worst.tolerance:.0%} ({_cell(worst.case)}, "
                       f"{_cell(worst.quantity)}) | {entry['seconds']:.1f} s |")
        sources = sorted({c.source for c in rows})
        parts += [f"## {title}", "", what[title], "",
                  "Reference: " + "; ".join(sources) + ".", "", *_table(rows), ""]
    head = ["| comparison | rows | holding | worst error, share of its tolerance | "
            "time to compute |", "|---|---|---|---|---|", *summary, ""]
    return "\n".join(head + parts)


def _code(path: Path) -> bytes:
    """A Python file's code without its comments and docstrings (which cannot change a
    number), or the bytes of a data file."""
    if path.suffix != ".py":
        return path.read_bytes()
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if (isinstance(body, list) and body and isinstance(body[0], ast.Expr)
                and isinstance(body[0].value, ast.Constant)
                and isinstance(body[0].value.value, str)):
            body[0] = ast.Pass()
    return ast.dump(tree).encode()


def _source_hash() -> str:
    """Hash of the package's code and data (not of this script's layout of the page)."""
    root = Path(crankfilm.__file__).resolve().parent
    h = hashlib.sha256()
    for p in sorted(root.rglob("*")):
        if p.suffix in (".py", ".csv", ".toml") and "__pycache__" not in p.parts:
            h.update(p.relative_to(root).as_posix().encode())
            h.update(_code(p))
    return h.hexdigest()


def markdown(cache: Path | None = None) -> str:
    """The page body; the comparisons come from ``cache`` (JSON) when the package's code
    and the list of sections are unchanged since it was written."""
    key = {"code": _source_hash(), "sections": [title for title, _, _ in SECTIONS]}
    if cache is not None and cache.exists():
        stored = json.loads(cache.read_text())
        if stored.get("key") == key:
            return render(stored["computed"])
    computed = compute()
    if cache is not None:
        cache.parent.mkdir(parents=True, exist_ok=True)
        cache.write_text(json.dumps({"key": key, "computed": computed}))
    return render(computed)


if __name__ == "__main__":
    print(markdown())
