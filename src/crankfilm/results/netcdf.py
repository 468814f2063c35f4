"""netCDF files of results: every variable with its units, written atomically, read whole.

Nothing non-finite is written as a number: missing values are declared and written as
the CF ``_FillValue`` (:mod:`crankfilm.results.finite`), anything else is refused.

The HDF5 library under netCDF4 is not thread-safe: every netCDF read or write of this
process goes through :data:`NETCDF_LOCK` (sweeps may run side by side in threads).
"""

from __future__ import annotations

import os
import threading
from pathlib import Path
from typing import TYPE_CHECKING

from crankfilm.results.files import write_atomic
from crankfilm.results.finite import checked_for_netcdf

if TYPE_CHECKING:  # xarray (and pandas under it) is imported where a file is read
    import xarray as xr

__all__ = ["ENGINE", "NETCDF_LOCK", "open_dataset", "save_dataset"]

#: Every netCDF read or write of this process holds this lock.
NETCDF_LOCK = threading.RLock()
#: The netCDF library used for results.
ENGINE = "netcdf4"


def save_dataset(ds: xr.Dataset, path: str | os.PathLike) -> Path:
    """Write ``ds`` to ``path`` atomically (a reader sees the old file or the whole new one).

    Raises
    ------
    ValueError
        If a data variable has no ``units`` attribute (every result names its units), or
        netCDF cannot hold an attribute.
    NonFiniteResultError
        If a variable or attribute holds a non-finite value that it does not declare
        missing (:func:`crankfilm.results.finite.checked_for_netcdf`); declared missing
        values are written as the CF ``_FillValue``.
    """
    missing = [str(k) for k, v in ds.data_vars.items() if "units" not in v.attrs]
    if missing:
        raise ValueError(f"variables without a units attribute: {', '.join(missing)}")
    ds = checked_for_netcdf(ds)
    path = Path(path)
    with NETCDF_LOCK:
        write_atomic(path, lambda p: ds.to_netcdf(p, engine=ENGINE))
    return path


def open_dataset(path: str | os.PathLike) -> xr.Dataset:
    """The dataset at ``path``, loaded into memory (the file is closed on return)."""
    import xarray as xr

    with NETCDF_LOCK:
        return xr.load_dataset(path, engine=ENGINE)
