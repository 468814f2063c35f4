"""The one guard of every result writer: no non-finite number passes for a result.

A NaN or an infinity in a JSON file, a table or a netCDF variable reads as a number to
most tools. Every writer goes through this module:

- JSON (:func:`json_text`, :func:`write_json`): strict JSON only; a value that is not
  defined must already be ``None`` (``null``), with its reason in a key beside it. A
  non-finite float left anywhere is refused, naming its place.
- netCDF (:func:`checked_for_netcdf`): a variable may hold NaN only where it declares
  them missing (the attribute :data:`MISSING_REASON`, saying why); its NaN are then
  written as the CF ``_FillValue`` (:data:`FILL_VALUE`), which every netCDF reader
  masks. Any other non-finite value, or one in an attribute, is refused.

Refusal is :class:`NonFiniteResultError`, an internal error (a writer upstream let a
non-finite number through), not a user's error.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from crankfilm.results.files import write_atomic

if TYPE_CHECKING:
    import xarray as xr

__all__ = ["FILL_VALUE", "MISSING_REASON", "NonFiniteResultError", "checked_for_netcdf",
           "finite_or_none", "json_text", "missing", "write_json"]

#: Attribute of a netCDF variable that holds missing values: why they are missing.
MISSING_REASON = "missing_reason"
#: CF default fill value of a double (netCDF's ``NC_FILL_DOUBLE``).
FILL_VALUE = 9.969209968386869e36


class NonFiniteResultError(RuntimeError):
    """A writer was handed a non-finite number not declared missing (an internal error).

    Parameters
    ----------
    where
        The variable, attribute or JSON key path holding it.
    value
        The value found.
    """

    def __init__(self, where: str, value: object) -> None:
        self.where = where
        super().__init__(f"internal error: {where} = {value} is not a finite number and is "
                         "not declared missing; a result writer must never write it as a "
                         "number")


def finite_or_none(value: float | None) -> float | None:
    """``value`` as a float, or None when it is None or not finite (``null`` in JSON)."""
    if value is None:
        return None
    v = float(value)
    return v if math.isfinite(v) else None


def _check_json(obj: Any, where: str) -> None:
    if isinstance(obj, Mapping):
        for k, v in obj.items():
            _check_json(v, f"{where}.{k}" if where else str(k))
    elif isinstance(obj, list | tuple):
        for i, v in enumerate(obj):
            _check_json(v, f"{where}[{i}]")
    elif isinstance(obj, float | np.floating) and not math.isfinite(obj):
        raise NonFiniteResultError(where or "the value", obj)


def json_text(obj: Any, **kwargs: Any) -> str:
    """``json.dumps(obj, allow_nan=False, **kwargs)``; a non-finite float anywhere in
    ``obj`` raises :class:`NonFiniteResultError` naming its key path
    (``stability.piston_max_multiplier``)."""
    _check_json(obj, "")
    return json.dumps(obj, allow_nan=False, **kwargs)


def write_json(path: str | os.PathLike, obj: Any, indent: int | None = 2) -> Path:
    """Write ``obj`` as strict JSON (:func:`json_text`) to ``path`` atomically."""
    text = json_text(obj, indent=indent, ensure_ascii=False) + "\n"
    path = Path(path)
    write_atomic(path, lambda p: p.write_text(text, encoding="utf-8"))
    return path


def missing(attrs: dict[str, Any], reason: str) -> dict[str, Any]:
    """``attrs`` of a variable whose NaN are missing values, with ``reason`` for them."""
    old = attrs.get(MISSING_REASON)
    if old and reason not in old.split("; "):
        reason = f"{old}; {reason}"
    return {**attrs, MISSING_REASON: reason}


def _bad_attr(value: Any) -> bool:
    arr = np.asarray(value)
    return arr.dtype.kind in "fc" and not np.all(np.isfinite(arr))


def checked_for_netcdf(ds: xr.Dataset) -> xr.Dataset:
    """``ds`` ready for netCDF: the NaN of each variable that declares them missing
    (:data:`MISSING_REASON`) encoded as ``_FillValue``; everything else finite.

    Raises
    ------
    NonFiniteResultError
        Naming the first variable (or attribute) with a non-finite value that is not a
        declared missing value: an infinity anywhere, a NaN in a variable without a
        reason, or a non-finite attribute.
    """
    for k, v in ds.attrs.items():
        if _bad_attr(v):
            raise NonFiniteResultError(f"attribute {k}", v)
    out = ds.copy()
    for name, var in ds.variables.items():
        for k, v in var.attrs.items():
            if _bad_attr(v):
                raise NonFiniteResultError(f"attribute {name}:{k}", v)
        if var.dtype.kind not in "fc":
            continue
        values = np.asarray(var.values)
        bad = ~np.isfinite(values)
        if not bad.any():
            continue
        if np.isinf(values).any() or not var.attrs.get(MISSING_REASON):
            first = values[bad].flat[0]
            raise NonFiniteResultError(f"variable {name}", first)
        out[name].encoding["_FillValue"] = FILL_VALUE
    return out
