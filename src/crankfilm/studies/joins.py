"""Joining the case records of a sweep into ``sweep.csv`` and ``sweep.nc``.

``sweep.csv`` has one row per case: ``case_id``, ``bearing_model``, ``status``, ``error``,
each varied field (dotted name, SI value), then :data:`SUMMARY_COLUMNS` and any other
numbers the job returned.

``sweep.nc`` holds *every* case of the sweep along ``case`` (case id as index), each
case's ``result.nc`` variables with their own dimensions (``crank_angle``, ``bearing``,
``location``, ``axis``, ...), failed cases as NaN. ``status``, ``error``,
``bearing_model`` and each varied field (SI, ``units`` attribute) are coordinates along
``case``; the summary numbers are variables along ``case``, named as the CSV columns,
with their units. Its attributes are the case fields shared by every case (SI) and
``sweep.*`` (name, base, models, varied fields, fixed overrides, counts).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from crankfilm.errors import CrankfilmError
from crankfilm.results.files import write_atomic
from crankfilm.results.netcdf import open_dataset, save_dataset
from crankfilm.results.summaries import BEARING_KEYS, BEARINGS, PISTON_KEYS
from crankfilm.studies.fields import field_unit, value_text
from crankfilm.studies.jobs import error_text
from crankfilm.studies.spec import SweepSpec
from crankfilm.studies.store import RECORD_KEYS, case_dir, records
from crankfilm.units import summary_unit

if TYPE_CHECKING:
    import pandas as pd
    import xarray as xr

__all__ = ["SUMMARY_COLUMNS", "flatten_summary", "join_sweep"]

#: Summary numbers every job returns, flattened with dots, in the order of ``sweep.csv``.
SUMMARY_COLUMNS: tuple[str, ...] = (
    "converged", "cycles", "wall_time_s",
    *(f"piston.{k}" for k in PISTON_KEYS),
    *(f"{b}.{k}" for b in BEARINGS for k in BEARING_KEYS),
    "stability.piston_max_multiplier", "stability.shaft_max_multiplier",
)
#: Columns of ``sweep.csv`` before the varied fields.
_ID_COLUMNS = ("case_id", "bearing_model", "status", "error")


def flatten_summary(summary: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """The numbers of a summary, nested keys joined with dots.

    Text entries (``case``, ``bearing_model``) are left out; ``None`` (a NaN in JSON)
    becomes NaN.

    Examples
    --------
    >>> flatten_summary({"cycles": 5, "piston": {"power_W": 9.0}, "case": "baseline"})
    {'cycles': 5, 'piston.power_W': 9.0}
    """
    out: dict[str, Any] = {}
    for k, v in summary.items():
        name = f"{prefix}{k}"
        if isinstance(v, Mapping):
            out.update(flatten_summary(v, f"{name}."))
        elif v is None:
            out[name] = math.nan
        elif isinstance(v, bool | int | float):
            out[name] = v
    return out


def _table(spec: SweepSpec, recs: list[dict]) -> pd.DataFrame:
    import pandas as pd

    rows, extra = [], []
    for sc, rec in zip(spec.cases, recs, strict=True):
        numbers = flatten_summary({k: v for k, v in rec.items() if k not in RECORD_KEYS})
        extra += [k for k in numbers if k not in SUMMARY_COLUMNS and k not in extra]
        rows.append({"case_id": sc.case_id, "bearing_model": sc.bearing_model,
                     "status": rec.get("status", "failed"), "error": rec.get("error") or "",
                     **dict(sc.varied), **numbers})
    columns = [*_ID_COLUMNS, *spec.varied_fields, *SUMMARY_COLUMNS, *extra]
    table = pd.DataFrame(rows, columns=columns)
    for col in _number_columns(spec, table):
        # Failed cases leave holes: keep flags and counts as such (True / 5, not 1.0 / 5.0).
        given = [r[col] for r in rows if col in r]
        if given and all(isinstance(v, bool) for v in given):
            table[col] = table[col].astype("boolean")
        elif given and all(isinstance(v, int) and not isinstance(v, bool) for v in given):
            table[col] = table[col].astype("Int64")
    return table


def _number_columns(spec: SweepSpec, table: pd.DataFrame) -> list[str]:
    return list(table.columns[len(_ID_COLUMNS) + len(spec.varied_fields):])


def _cases_along(spec: SweepSpec, out: Path, table: pd.DataFrame) -> xr.Dataset:
    """The ok cases' datasets along ``case``, reindexed to every case (failed: NaN)."""
    import pandas as pd
    import xarray as xr

    ids = [sc.case_id for sc in spec.cases]
    ok = [sc for sc, s in zip(spec.cases, table["status"], strict=True) if s == "ok"]
    if not ok:
        return xr.Dataset(coords={"case": ids})
    parts = _common_coords([open_dataset(case_dir(out, sc) / "result.nc") for sc in ok])
    ds = xr.concat(parts, dim=pd.Index([sc.case_id for sc in ok], name="case"),
                   data_vars="all", coords="different", compat="equals", join="outer",
                   combine_attrs="drop_conflicts")
    return ds.reindex(case=ids)


def _common_coords(parts: list) -> list:
    """The datasets with every dimension coordinate any of them has: a field only some
    cases carry (the asperity pressure where the surfaces touched, the film fraction) brings
    its node coordinates, which the others then get too (their values are NaN there)."""
    coords: dict = {}
    for d in parts:
        for name in d.dims:
            if name in d.coords and name not in coords:
                coords[name] = d.coords[name]
    return [d.assign_coords({k: v for k, v in coords.items() if k not in d.coords})
            for d in parts]


def _case_coords(spec: SweepSpec, table: pd.DataFrame) -> dict[str, tuple]:
    import numpy as np

    coords: dict[str, tuple] = {
        "bearing_model": ("case", np.array([sc.bearing_model for sc in spec.cases], dtype=str)),
        "status": ("case", table["status"].to_numpy(dtype=str)),
        "error": ("case", table["error"].to_numpy(dtype=str),
                  {"long_name": "why a failed case failed"}),
    }
    for key in spec.varied_fields:
        vals = table[key].to_numpy()
        if vals.dtype == object:
            vals = vals.astype(str)
        unit = field_unit(key)
        attrs = {"long_name": f"varied case field {key}"}
        coords[key] = ("case", vals, {"units": unit, **attrs} if unit else attrs)
    return coords


def _joined_dataset(spec: SweepSpec, out: Path, table: pd.DataFrame) -> xr.Dataset:
    from crankfilm.results.datasets import case_attributes

    ds = _cases_along(spec, out, table)
    # Attributes: the case fields shared by every case of the sweep (whatever the ok
    # cases happen to share could mislead, e.g. a varied field whose other values all
    # failed), then the sweep's own. Per-case numbers are variables along ``case``.
    per_case = [case_attributes(sc.case) for sc in spec.cases]
    ds.attrs = {k: v for k, v in per_case[0].items()
                if k != "case" and all(a.get(k) == v for a in per_case[1:])}
    ds = ds.assign_coords(_case_coords(spec, table))
    for col in _number_columns(spec, table):
        if col not in ds.variables:
            ds[col] = ("case", table[col].astype(float).to_numpy(),
                       {"units": summary_unit(col),
                        "long_name": f"summary {col}, as in sweep.csv"})
    ds.attrs.update({
        "sweep.name": spec.name, "sweep.base": spec.base,
        "sweep.bearing_models": ",".join(spec.bearing_models),
        "sweep.varied_fields": ",".join(spec.varied_fields),
        "sweep.set": "; ".join(f"{k}={value_text(v)}" for k, v in spec.fixed),
        "sweep.cases": len(spec.cases), "sweep.failed": int((table["status"] != "ok").sum()),
    })
    return ds


def join_sweep(spec: SweepSpec, out_dir: str | Path) -> tuple[Path, Path, pd.DataFrame]:
    """Write ``sweep.csv`` and ``sweep.nc`` from the case records in ``out_dir``.

    Returns
    -------
    csv_path, nc_path : Path
    table : pandas.DataFrame
        The rows of ``sweep.csv`` (see the module docstring).

    Raises
    ------
    CrankfilmError
        If a case has no record, or the results cannot be joined (the per-case files and
        ``sweep.csv`` are kept).
    """
    out = Path(out_dir)
    table = _table(spec, records(spec, out))
    csv_path, nc_path = out / "sweep.csv", out / "sweep.nc"
    write_atomic(csv_path, lambda p: table.to_csv(p, index=False))
    try:
        save_dataset(_joined_dataset(spec, out, table), nc_path)
    except (ValueError, TypeError, OSError, KeyError) as exc:
        raise CrankfilmError(f"could not join the cases into {nc_path}: {error_text(exc)} "
                             f"(each case is in {out / 'cases'}, the table in {csv_path})"
                             ) from exc
    return csv_path, nc_path, table
