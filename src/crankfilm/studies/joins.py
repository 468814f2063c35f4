"""Joining the case records of a sweep into ``sweep.csv`` and ``sweep.nc``.

``sweep.csv`` has one row per case: ``case_id``, ``bearing_model``, ``status``, ``error``,
each varied field (dotted name, SI value), then :data:`SUMMARY_COLUMNS` and any other
numbers the job returned, then the texts :data:`TEXT_COLUMNS` (what each multiplier is
of, each search's verdict) and last :data:`EMPTY_COLUMN`: a number a case does not have
(a failed case, h/σ of smooth surfaces, the bearings of the piston job) is an empty
cell, never ``nan``, and that column says why.

``sweep.nc`` holds *every* case of the sweep along ``case`` (case id as index), each
case's ``result.nc`` variables with their own dimensions (``crank_angle``, ``bearing``,
``location``, ``axis``, ...). A value the join has no number for (a failed case, a field
a case does not carry, e.g. h/σ of smooth surfaces, a shorter history) is a missing
value: the CF ``_FillValue``, with the reasons in the variable's ``missing_reason``
attribute (:mod:`crankfilm.results.finite`). ``status``, ``error``,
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

__all__ = ["EMPTY_COLUMN", "SUMMARY_COLUMNS", "TEXT_COLUMNS", "flatten_summary",
           "join_sweep"]

#: Summary numbers every job returns, flattened with dots, in the order of ``sweep.csv``.
SUMMARY_COLUMNS: tuple[str, ...] = (
    "converged", "cycles", "wall_time_s",
    *(f"piston.{k}" for k in PISTON_KEYS),
    *(f"{b}.{k}" for b in BEARINGS for k in BEARING_KEYS),
    "stability.piston_max_multiplier", "stability.shaft_max_multiplier",
    *(f"orbit_search.{p}_{k}" for p in ("piston", "shaft")
      for k in ("converged", "revolutions", "residual")),
)
#: Columns of ``sweep.csv`` before the varied fields.
_ID_COLUMNS = ("case_id", "bearing_model", "status", "error")
#: Texts of the summary kept in ``sweep.csv`` after the numbers: what each multiplier is
#: of (an attracting orbit, or the last Newton matrix of a search that gave up) and each
#: search's verdict.
TEXT_COLUMNS: tuple[str, ...] = (
    "stability.piston_max_multiplier_of", "stability.shaft_max_multiplier_of",
    "orbit_search.piston_verdict", "orbit_search.shaft_verdict")
#: The last column of ``sweep.csv``: why the row's empty number cells are empty.
EMPTY_COLUMN = "empty_because"


def flatten_summary(summary: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """The numbers of a summary, nested keys joined with dots.

    Text entries (``case``, ``bearing_model``) are left out; ``None`` (``null`` in JSON:
    not defined for the case) becomes NaN, an empty cell in ``sweep.csv`` and a declared
    missing value in ``sweep.nc``.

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
    numbers = _number_columns(spec, table)
    for col in TEXT_COLUMNS:
        table[col] = [_text(rec, col) for rec in recs]
    table[EMPTY_COLUMN] = [_empty_because(r, numbers) for _, r in table.iterrows()]
    return table


def _text(rec: Mapping[str, Any], dotted: str) -> str:
    """The text at ``section.key`` of a case record ("" where it has none)."""
    sec, key = dotted.split(".", 1)
    value = rec.get(sec, {}).get(key) if isinstance(rec.get(sec), Mapping) else None
    return value if isinstance(value, str) else ""


def _empty_because(row: pd.Series, numbers: list[str]) -> str:
    """Why the empty number cells of a ``sweep.csv`` row are empty: ``reason: columns``
    per reason (a whole section as ``section.*``), ``;``-separated; "" if none is."""
    empty = [c for c in numbers if _is_na(row[c])]
    if not empty:
        return ""
    if row["status"] != "ok":
        return "failed case (see error): no results"
    # A section with no number at all was not computed (the bearings of the piston job).
    sections = {c.split(".")[0] for c in numbers if "." in c}
    whole = sorted(sec for sec in sections
                   if all(c in empty for c in numbers if c.startswith(f"{sec}.")))
    groups: dict[str, list[str]] = {}
    if whole:
        groups["not computed for this case"] = [f"{sec}.*" for sec in whole]
    for col in empty:
        if col.split(".")[0] not in whole:
            groups.setdefault(_column_reason(col), []).append(col)
    return "; ".join(f"{why}: {', '.join(cols)}" for why, cols in groups.items())


def _is_na(value) -> bool:
    import pandas as pd

    return bool(pd.isna(value))


def _number_columns(spec: SweepSpec, table: pd.DataFrame) -> list[str]:
    return [c for c in table.columns[len(_ID_COLUMNS) + len(spec.varied_fields):]
            if c != EMPTY_COLUMN and c not in TEXT_COLUMNS]


def _cases_along(spec: SweepSpec, out: Path, table: pd.DataFrame) -> xr.Dataset:
    """The ok cases' datasets along ``case``, reindexed to every case; every value the
    join leaves without a number (a failed case, a field a case does not carry, a shorter
    history) is a declared missing value (:func:`_declare_missing`)."""
    import pandas as pd
    import xarray as xr

    ids = [sc.case_id for sc in spec.cases]
    ok = [sc for sc, s in zip(spec.cases, table["status"], strict=True) if s == "ok"]
    if not ok:
        return xr.Dataset(coords={"case": ids})
    parts = _common_coords([open_dataset(case_dir(out, sc) / "result.nc") for sc in ok])
    absent = {name for d in parts for name in d.data_vars
              if any(name not in e.data_vars for e in parts)}
    padded = {dim for dim in set().union(*(d.dims for d in parts))
              if len({d.sizes.get(dim) for d in parts}) > 1}
    ds = xr.concat(parts, dim=pd.Index([sc.case_id for sc in ok], name="case"),
                   data_vars="all", coords="different", compat="equals", join="outer",
                   combine_attrs="drop_conflicts")
    ds = ds.reindex(case=ids)
    _declare_missing(ds, [i for i in ids if i not in {sc.case_id for sc in ok}], absent,
                     padded)
    return ds


#: Why a joined value is missing.
FAILED = "failed cases (status failed, see error): no results"
PADDED = ("beyond the end of the case's {dim} (the cases' lengths differ: the join pads "
          "the shorter ones)")
#: Why a case does not carry a variable: name fragment -> reason (else :data:`ABSENT`).
_ABSENT_WHY = {
    "min_film_parameter": "cases with smooth surfaces: no roughness, so the film parameter "
                          "h/sigma is not defined",
    "contact_pressure": "cases whose surfaces never touched: no asperity contact pressure",
    "film_fraction": "cases without a mass-conserving (jfo) film: no film fraction",
}
ABSENT = "cases whose result.nc has no such variable"


def _declare_missing(ds: xr.Dataset, failed: list[str], absent: set[str],
                     padded: set[str]) -> None:
    """Declare the NaN the join made in ``ds`` missing, with each reason that applies
    (failed cases, variables some cases lack, padded dimensions), beside the reasons
    the cases' own files gave."""
    import numpy as np

    from crankfilm.results.finite import missing

    for name, var in ds.data_vars.items():
        if var.dtype.kind not in "fc" or not np.isnan(var.values).any():
            continue
        attrs = dict(var.attrs)
        if failed and "case" in var.dims and bool(var.sel(case=failed).isnull().any()):
            attrs = missing(attrs, FAILED)
        if name in absent:
            attrs = missing(attrs, next((why for k, why in _ABSENT_WHY.items() if k in name),
                                        ABSENT))
        for dim in sorted(padded & set(var.dims)):
            attrs = missing(attrs, PADDED.format(dim=dim))
        var.attrs.update(attrs)


def _column_reason(col: str) -> str:
    """Why a summary column is empty for an ok case (its summary.json has ``null``)."""
    if col.endswith("min_film_parameter"):
        return _ABSENT_WHY["min_film_parameter"]
    if col.startswith(("main_bearing.", "sub_bearing.", "stability.shaft", "orbit_search.shaft")):
        return ("not computed where only the piston ran (the sweep's piston job), or "
                "null in the case's summary.json (see the texts beside it there)")
    if col.endswith("max_multiplier"):
        return ("the orbit search gave up before a revolution with tangent: no Newton matrix "
                "(see orbit_search in the case's summary.json)")
    return "null in the case's summary.json: not defined for that case"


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
    import numpy as np

    from crankfilm.results.datasets import case_attributes
    from crankfilm.results.finite import missing

    ds = _cases_along(spec, out, table)
    # Attributes: the case fields shared by every case of the sweep (whatever the ok
    # cases happen to share could mislead, e.g. a varied field whose other values all
    # failed), then the sweep's own. Per-case numbers are variables along ``case``.
    per_case = [case_attributes(sc.case) for sc in spec.cases]
    ds.attrs = {k: v for k, v in per_case[0].items()
                if k != "case" and all(a.get(k) == v for a in per_case[1:])}
    ds = ds.assign_coords(_case_coords(spec, table))
    ok = (table["status"] == "ok").to_numpy()
    for col in _number_columns(spec, table):
        if col not in ds.variables:
            values = table[col].astype(float).to_numpy()
            attrs = {"units": summary_unit(col), "long_name": f"summary {col}, as in sweep.csv"}
            if np.isnan(values[~ok]).any():
                attrs = missing(attrs, FAILED)
            if np.isnan(values[ok]).any():
                attrs = missing(attrs, _column_reason(col))
            ds[col] = ("case", values, attrs)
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
