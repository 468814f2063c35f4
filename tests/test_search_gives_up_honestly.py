"""Issue #21, "nothing half-true on screen": a search that runs out of revolutions says
"no attracting orbit within N revolutions" (its residual and the largest multiplier of
its last Newton matrix beside it), and no non-finite number reaches a JSON file, a table
or a netCDF file as if it were a result.

Cheap numerics: the piston on 12x6 nodes, 72 steps, 8 revolutions (it finds only a barely
repelling orbit in that budget).
"""

from __future__ import annotations

import json
import math

import netCDF4
import numpy as np
import pandas as pd
import pytest
import xarray as xr

from crankfilm.dynamics.shooting import CycleEval, attracting_orbit
from tests.cli import run_cli

CHEAP = ["--set", "numerics.piston_grid=12x6", "--set", "numerics.steps_per_cycle=72",
         "--set", "numerics.max_cycles=8"]


def strict_json(text: str):
    """``json.loads`` that refuses NaN and infinities, as most JSON readers do."""
    def refuse(token):
        raise ValueError(f"not JSON: {token}")

    return json.loads(text, parse_constant=refuse)


def test_a_search_out_of_revolutions_says_no_attracting_orbit_within_n_revolutions():
    r = run_cli("piston", "--json", *CHEAP)
    # A search that gives up is a failure, reported as the CLI reports every failure: one
    # error line, exit status 2; the numbers still printed, marked converged: false.
    assert r.returncode == 2, (r.stdout, r.stderr)
    assert r.stderr.startswith("error: piston: no attracting orbit within 8 revolutions")
    out = strict_json(r.stdout)
    assert out["converged"] is False and out["cycles"] == 8
    assert out["verdict"] == "no attracting orbit within 8 revolutions"
    assert 0.0 <= out["residual"] < 1.0  # its smallest residual, a number
    # the largest |λ| of its last Newton matrix, said to be that and not an orbit's
    assert math.isfinite(out["piston_max_multiplier"])
    assert "last Newton" in out["piston_max_multiplier_of"]
    assert "nan" not in r.stdout.lower()


def test_summary_json_is_strict_json_when_a_search_gives_up(tmp_path, monkeypatch):
    monkeypatch.setenv("COLUMNS", "200")  # the table's rows unwrapped
    r = run_cli("run", *CHEAP, "--out", tmp_path)
    assert r.returncode == 2, (r.stdout, r.stderr)
    assert "no attracting orbit within 8 revolutions" in r.stdout  # the table's line
    assert "nan" not in r.stdout
    assert r.stderr.startswith("error: piston: no attracting orbit within 8 revolutions")
    s = strict_json((tmp_path / "summary.json").read_text())
    assert s["converged"] is False
    search = s["orbit_search"]
    assert search["piston_converged"] is False and search["piston_revolutions"] == 8
    assert search["piston_verdict"] == "no attracting orbit within 8 revolutions"
    assert math.isfinite(search["piston_residual"])
    assert math.isfinite(s["stability"]["piston_max_multiplier"])
    assert "last Newton" in s["stability"]["piston_max_multiplier_of"]
    # result.nc says the same: its multipliers are the last Newton matrix's
    ds = xr.open_dataset(tmp_path / "result.nc")
    assert "last Newton" in ds["piston_multiplier_abs"].attrs["long_name"]
    assert ds.attrs["piston_verdict"] == "no attracting orbit within 8 revolutions"


def _repelling_line(x: np.ndarray, tangent: bool) -> CycleEval:
    """The cycle map P(x) = 2 x + 1: one periodic orbit (x = -1), repelling (λ = 2)."""
    return CycleEval(x, 2.0 * x + 1.0, np.zeros((1, 1)), 2.0 * np.eye(1) if tangent else None)


def test_a_search_that_gives_up_keeps_its_last_newton_matrix_and_smallest_residual():
    res = attracting_orbit(_repelling_line, np.array([0.3]), tol=1e-9, max_total=6,
                           leave_cycles=0)
    assert not res.converged and res.orbit is None
    assert res.max_multiplier == pytest.approx(2.0)  # its last Newton matrix's
    assert res.residual < 1e-9  # the smallest: at the repelling orbit it found
    # a search with no revolution at all has no Newton matrix: no multiplier, not NaN
    none = attracting_orbit(_repelling_line, np.array([0.3]), max_total=0)
    assert none.max_multiplier is None and none.multipliers is None


@pytest.fixture(scope="module")
def smooth_and_rough_sweep(tmp_path_factory):
    """A piston sweep, smooth and rough skirts at two viscosities (their searches take
    different numbers of revolutions)."""
    from crankfilm.studies.sweeps import load_sweep, piston_job, run_sweep

    out = tmp_path_factory.mktemp("sweep")
    path = out / "sweep.toml"
    path.write_text('base = "baseline"\nbearing_models = ["finite"]\n[vary]\n'
                    '"piston.roughness" = ["0 um", "0.3 um"]\n'
                    '"oil.viscosity" = ["3 mPa*s", "8 mPa*s"]\n[set]\n'
                    '"numerics.piston_grid" = "12x6"\n"numerics.steps_per_cycle" = 72\n'
                    '"numerics.max_cycles" = 20\n')
    res = run_sweep(load_sweep(path), out / "out", piston_job, workers=1)
    assert res.n_ok == 4
    return out / "out"


def _raw(path, name):
    """A variable's values as stored (no masking) and its attributes."""
    with netCDF4.Dataset(path) as d:
        v = d[name]
        v.set_auto_mask(False)
        return np.array(v[:]), {k: v.getncattr(k) for k in v.ncattrs()}


def test_sweep_netcdf_marks_smooth_film_parameter_as_missing(smooth_and_rough_sweep):
    nc = smooth_and_rough_sweep / "sweep.nc"
    for name in ("piston_min_film_parameter", "piston.min_film_parameter"):
        raw, attrs = _raw(nc, name)
        assert not np.isnan(raw).any(), f"{name}: a NaN stored as if it were a number"
        assert np.isfinite(attrs["_FillValue"]) and (raw == attrs["_FillValue"]).any()
        assert "smooth" in attrs["missing_reason"], attrs
    ds = xr.open_dataset(nc)  # a CF reader masks them
    smooth = ds["piston.roughness"].values == 0.0
    assert ds["piston.min_film_parameter"].isnull().values.tolist() == smooth.tolist()
    assert (ds["piston.min_film_parameter"].values[~smooth] > 0).all()
    # the table: an empty cell, and why, never "nan"
    text = (smooth_and_rough_sweep / "sweep.csv").read_text()
    assert "nan" not in text.lower()
    t = pd.read_csv(smooth_and_rough_sweep / "sweep.csv")
    for is_smooth, why in zip(smooth, t["empty_because"], strict=True):
        assert ("piston.min_film_parameter" in why) == bool(is_smooth)


def test_sweep_netcdf_marks_the_padded_history_as_missing(smooth_and_rough_sweep):
    nc = smooth_and_rough_sweep / "sweep.nc"
    t = pd.read_csv(smooth_and_rough_sweep / "sweep.csv")
    assert t["cycles"].nunique() > 1  # histories of different lengths were joined
    raw, attrs = _raw(nc, "history_piston_offset")
    assert not np.isnan(raw).any()
    assert "pads the shorter" in attrs["missing_reason"]
    ds = xr.open_dataset(nc)
    filled = ds["history_piston_offset"].notnull().all("skirt_end").sum("history_angle")
    assert filled.values.tolist() == (t["cycles"] * 72).tolist()


def test_the_netcdf_writer_refuses_a_nan_it_was_not_told_is_missing(tmp_path):
    from crankfilm.results.finite import NonFiniteResultError
    from crankfilm.results.netcdf import save_dataset

    bad = xr.Dataset({"power": ("t", [1.0, np.nan], {"units": "W"})})
    with pytest.raises(NonFiniteResultError, match="power"):
        save_dataset(bad, tmp_path / "bad.nc")
    assert not (tmp_path / "bad.nc").exists()
    with pytest.raises(NonFiniteResultError, match="gain"):
        save_dataset(xr.Dataset({"p": ("t", [1.0], {"units": "W"})},
                                attrs={"gain": math.inf}), tmp_path / "bad.nc")
    declared = bad.assign(power=bad.power.assign_attrs(missing_reason="no film at t = 1"))
    save_dataset(declared, tmp_path / "ok.nc")
    raw, attrs = _raw(tmp_path / "ok.nc", "power")
    assert raw.tolist() == [1.0, attrs["_FillValue"]]
    assert attrs["missing_reason"] == "no film at t = 1"


def test_json_writer_refuses_a_non_finite_number_naming_its_key(tmp_path):
    from crankfilm.results.finite import NonFiniteResultError, json_text, write_json

    with pytest.raises(NonFiniteResultError, match=r"stability\.piston_max_multiplier"):
        write_json(tmp_path / "s.json", {"stability": {"piston_max_multiplier": math.nan}})
    assert not (tmp_path / "s.json").exists()
    assert json_text({"a": None, "b": [1.0, 2]}) == '{"a": null, "b": [1.0, 2]}'
