"""``result.nc`` of ``crankfilm run --bearing-model`` records the model that ran."""

from __future__ import annotations

import xarray as xr

from tests.cli import run_cli

TINY = ["--set", "numerics.piston_grid=12x6", "--set", "numerics.bearing_grid=24x8",
        "--set", "numerics.steps_per_cycle=36"]


def test_short_run_of_a_finite_case_records_the_short_model(tmp_path):
    # the baseline case file says numerics.bearing_model = "finite"; the override ran short
    r = run_cli("run", "--bearing-model", "short", *TINY, "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    with xr.open_dataset(tmp_path / "result.nc") as ds:
        assert ds.attrs["bearing_model"] == "short"
        assert ds.attrs["numerics.bearing_model"] == "short"
