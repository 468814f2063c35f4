"""How many revolutions the orbit searches of two ``crankfilm reproduce`` directories took.

    python benchmarks/search_revolutions.py OLD_DIR NEW_DIR

Reads ``orbit_search.piston_revolutions`` and ``orbit_search.shaft_revolutions`` (the
revolutions on each case's own numerics; coarser levels are not counted) of every run's
``summary.json`` under ``DIR/studies/*/cases/*`` in both directories, and prints, per
body, how many runs took fewer, as many and more revolutions in NEW than in OLD, the
totals, and the runs that changed. A revolution count is what a change to a search can
be read from without the machine's scatter.
"""

from __future__ import annotations

import argparse
import json
from collections import Counter
from pathlib import Path

BODIES = ("piston", "shaft")


def revolutions(root: Path) -> dict[str, dict[str, int]]:
    """Run (``study/case``) -> body -> revolutions on its own numerics."""
    out = {}
    for f in sorted(root.glob("studies/*/cases/*/summary.json")):
        search = json.loads(f.read_text()).get("orbit_search", {})
        out[f"{f.parent.parent.parent.name}/{f.parent.name}"] = {
            b: int(search[f"{b}_revolutions"]) for b in BODIES
            if search.get(f"{b}_revolutions") is not None}
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("old", type=Path)
    ap.add_argument("new", type=Path)
    a = ap.parse_args()
    old, new = revolutions(a.old), revolutions(a.new)
    runs = sorted(old.keys() & new.keys())
    print(f"{len(runs)} runs in both")
    for b in BODIES:
        pairs = [(r, old[r][b], new[r][b]) for r in runs if b in old[r] and b in new[r]]
        tally = Counter("fewer" if n < o else "more" if n > o else "same" for _, o, n in pairs)
        print(f"{b}: {sum(o for _, o, _ in pairs)} -> {sum(n for *_, n in pairs)} revolutions; "
              f"fewer in {tally['fewer']}, the same in {tally['same']}, more in {tally['more']} "
              "runs")
        for r, o, n in pairs:
            if o != n:
                print(f"  {r:40s} {o} -> {n}")


if __name__ == "__main__":
    main()
