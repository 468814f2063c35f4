"""Joining cases of a sweep where only some carry a field on the film nodes (the asperity
pressure where the surfaces touched): the join keeps it, NaN for the others."""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from crankfilm.studies.joins import _common_coords


def test_a_field_only_some_cases_carry_joins_with_nan_elsewhere():
    angle = ("crank_angle", [1.0, 2.0])
    plain = xr.Dataset({"power": (("crank_angle",), [1.0, 2.0])}, coords={"crank_angle": angle})
    touched = plain.assign_coords(film_theta=("film_theta", [0.0, 180.0])).assign(
        contact_pressure=(("crank_angle", "film_theta"), np.ones((2, 2))))
    parts = _common_coords([plain, touched])
    ds = xr.concat(parts, dim=pd.Index(["c000", "c001"], name="case"), data_vars="all",
                   coords="different", compat="equals", join="outer")
    assert np.isnan(ds.contact_pressure.sel(case="c000")).all()
    assert (ds.contact_pressure.sel(case="c001") == 1.0).all()
    assert list(ds.film_theta.values) == [0.0, 180.0]
