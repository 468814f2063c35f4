"""Scan every JSON, CSV and netCDF file under a directory for a NaN or an infinity written
as a number (issue 21: nothing non-finite reaches a user as a result).

netCDF variables are read raw (no masking), so a declared missing value shows as its
finite ``_FillValue`` and only an undeclared NaN counts.

    python benchmarks/scan_nonfinite.py OUT_DIR   # e.g. the directory of a reproduce
"""

from __future__ import annotations

import json
import math
import re
import sys
from pathlib import Path

import numpy as np
import xarray as xr

#: A CSV cell that is a non-finite number.
_CELL = re.compile(r"(^|,)\s*[-+]?(nan|inf|infinity)\s*(,|$)", re.IGNORECASE | re.MULTILINE)


def _json(obj, where: str, bad: list[str]) -> None:
    if isinstance(obj, dict):
        for k, v in obj.items():
            _json(v, f"{where}.{k}", bad)
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            _json(v, f"{where}[{i}]", bad)
    elif isinstance(obj, float) and not math.isfinite(obj):
        bad.append(where)


def scan(root: Path) -> tuple[dict[str, int], list[str]]:
    """(files read per kind, the places holding a non-finite number)."""
    bad: list[str] = []
    counts = {"json": 0, "csv": 0, "nc": 0}
    for f in sorted(root.rglob("*.json")):
        counts["json"] += 1
        _json(json.loads(f.read_text(encoding="utf-8"), parse_constant=float), str(f), bad)
    for f in sorted(root.rglob("*.csv")):
        counts["csv"] += 1
        if _CELL.search(f.read_text(encoding="utf-8")):
            bad.append(f"{f}: a nan/inf cell")
    for f in sorted(root.rglob("*.nc")):
        counts["nc"] += 1
        with xr.open_dataset(f, mask_and_scale=False) as ds:
            bad += [f"{f}:{n}" for n, v in ds.variables.items()
                    if v.dtype.kind in "fc" and not np.all(np.isfinite(v.values))]
            bad += [f"{f}:@{k}" for k, a in ds.attrs.items()
                    if isinstance(a, float) and not math.isfinite(a)]
    return counts, bad


if __name__ == "__main__":
    counts, bad = scan(Path(sys.argv[1]))
    print(f"files read: {counts}; places with a non-finite number: {len(bad)}")
    print("\n".join(bad[:50]))
    sys.exit(1 if bad else 0)
