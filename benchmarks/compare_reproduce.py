"""How far the numbers of two ``crankfilm reproduce`` directories lie apart.

    python benchmarks/compare_reproduce.py OLD_DIR NEW_DIR [--top 12]

Reads every run's ``summary.json`` under ``OLD_DIR/studies/*/cases/*`` and the same file
under ``NEW_DIR``, and compares each number of its piston, bearing and stability sections
(both below 1e-12 in size counts as no change). Prints the largest relative changes of
the main results (power, leakage, largest eccentricity ratio, smallest film, peak
pressure) with the median and largest over them, then the largest of the asperity
contact numbers and the Floquet multipliers. A change of code that should move results
by rounding only shows here as changes near 1e-12; one that moves an orbit shows at the
orbit tolerance (1e-4).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

SECTIONS = ("piston", "main_bearing", "sub_bearing", "stability")
MAIN = ("power_W", "leakage_cm3_per_h", "max_eccentricity_ratio", "min_film_um",
        "max_pressure_MPa")


def _number(x) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool)


def changes(old: Path, new: Path) -> tuple[list[tuple], list[str]]:
    """(relative change, run, field, old, new) of every number, largest first, and the
    runs of ``old`` that ``new`` lacks."""
    rows, missing = [], []
    for f in sorted(old.glob("studies/*/cases/*/summary.json")):
        run = str(f.parent.relative_to(old / "studies"))
        g = new / f.relative_to(old)
        if not g.exists():
            missing.append(run)
            continue
        a, b = json.loads(f.read_text()), json.loads(g.read_text())
        for sec in SECTIONS:
            for k, v in a.get(sec, {}).items():
                w = b.get(sec, {}).get(k)
                if not (_number(v) and _number(w)):
                    continue
                small = abs(v) < 1e-12 and abs(w) < 1e-12
                rel = 0.0 if v == w or small else abs(w - v) / max(abs(v), 1e-30)
                rows.append((rel, run, f"{sec}.{k}", v, w))
    rows.sort(key=lambda r: r[0], reverse=True)
    return rows, missing


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old", type=Path)
    ap.add_argument("new", type=Path)
    ap.add_argument("--top", type=int, default=12)
    a = ap.parse_args()
    rows, missing = changes(a.old, a.new)
    for run in missing:
        print(f"missing in {a.new}: {run}")
    main_rows = [r for r in rows if r[2].split(".", 1)[1] in MAIN]
    print(f"{len(rows)} numbers compared; the largest relative changes of the main results:")
    for rel, run, field, v, w in main_rows[:a.top]:
        print(f"  {rel:.2e}  {run:34s} {field:36s} {v:.6g} -> {w:.6g}")
    if main_rows:
        r = np.array([row[0] for row in main_rows])
        print(f"main results: median {np.median(r):.2e}, largest {r.max():.2e}")
    other = [r for r in rows if "contact" in r[2] or "multiplier" in r[2]]
    if other:
        rel, run, field, v, w = other[0]
        print(f"contact numbers and multipliers: largest {rel:.2e} ({run}, {field}: "
              f"{v:.6g} -> {w:.6g})")


if __name__ == "__main__":
    main()
