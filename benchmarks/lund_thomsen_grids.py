"""Lund & Thomsen's two-axial-groove table on three grids, and with one groove only.

Prints, per grid, the largest error of any row's ε, attitude or coefficient as a share
of its tolerance (the validation page's grid is 144x48) and the largest change of any
value to the next finer grid, as a share of its tolerance; then how many rows fail with
only the upstream groove (at θ = π, 90° before the load) or only the downstream one.

Usage: ``python benchmarks/lund_thomsen_grids.py``
"""

from __future__ import annotations

import numpy as np

from crankfilm.film.feed import AxialGroove
from crankfilm.validation.grooves import lund_thomsen

GRIDS = ((72, 24), (144, 48), (288, 96))


def _share(rows) -> float:
    return max(c.error / c.tolerance for c in rows)


def main() -> None:
    by_grid = {g: lund_thomsen(grid=g) for g in GRIDS}
    for g, nxt in zip(GRIDS, (*GRIDS[1:], None), strict=True):
        change = "" if nxt is None else "{:.2f}".format(max(
            abs(a.computed - b.computed) / a.tolerance
            for a, b in zip(by_grid[g], by_grid[nxt], strict=True)))
        print(f"{g[0]}x{g[1]}: largest error / tolerance {_share(by_grid[g]):.2f}; "
              f"largest change to the next grid / tolerance {change or '-'}")
    w = np.radians(20.0)
    for name, feed in (("upstream (θ = π)", (AxialGroove(np.pi, w),)),
                       ("downstream (θ = 0)", (AxialGroove(0.0, w),))):
        rows = lund_thomsen(feed=feed, grid=(72, 24))
        cases = sorted({c.case for c in rows if not c.holds})
        print(f"one groove, {name}, 72x24: {len(cases)} of 10 rows fail: {'; '.join(cases)}")


if __name__ == "__main__":
    main()
