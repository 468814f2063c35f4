"""The ``crankfilm piston`` command: summary keys, output files, errors.

The full run is the command's one smoke test as a process (slow); the rest in-process."""

from __future__ import annotations

import json

import pytest
import xarray as xr

from tests.cli import run_cli, run_process

COARSE = ["--set", "numerics.piston_grid=24x10", "--set", "numerics.steps_per_cycle=180"]


@pytest.mark.slow
def test_piston_json_summary_and_files(tmp_path):
    r = run_process("piston", *COARSE, "--out", str(tmp_path), "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert set(out) == {"converged", "cycles", "residual", "verdict", "power_W",
                        "leakage_cm3_per_h", "max_eccentricity_ratio", "min_film_um",
                        "contact_power_W", "max_contact_force_N", "contact_fraction",
                        "min_film_parameter", "piston_max_multiplier",
                        "piston_max_multiplier_of"}
    assert out["converged"] is True and out["cycles"] >= 2
    assert out["verdict"] == f"attracting orbit found in {out['cycles']} revolutions"
    assert "attracting orbit" in out["piston_max_multiplier_of"]
    assert 0.0 < out["piston_max_multiplier"] < 1.0  # the orbit reported attracts
    assert out["power_W"] > 0 and out["leakage_cm3_per_h"] > 0
    assert 0 < out["min_film_um"] < 4.0
    ds = xr.open_dataset(tmp_path / "piston.nc")
    assert ds.sizes["crank_angle"] == 180
    assert all("units" in ds[v].attrs for v in ds.data_vars)
    assert ds.attrs["piston.clearance"] == 4e-6
    assert float(ds["piston_multiplier_abs"].max()) == out["piston_max_multiplier"]
    assert ds["piston_monodromy"].shape == (4, 4)
    assert float(ds["piston_power"].mean()) == __import__("pytest").approx(out["power_W"], rel=1e-9)
    # the default skirt is rough (σ = 0.3 µm): the film parameter is the smallest film
    # over σ, the boundary power a part of the total, both as the dataset holds them
    assert ds.attrs["piston.roughness"] == 3e-7
    assert out["min_film_parameter"] == pytest.approx(out["min_film_um"] / 0.3, rel=1e-9)
    assert float(ds["piston_min_film_parameter"].min()) == out["min_film_parameter"]
    assert 0.0 <= out["contact_power_W"] < out["power_W"]
    assert float(ds["piston_boundary_power"].mean()) == pytest.approx(
        out["contact_power_W"], rel=1e-9)
    assert float(abs(ds["piston_contact_force"]).max()) == out["max_contact_force_N"]
    assert 0.0 <= out["contact_fraction"] <= 1.0
    assert (tmp_path / "piston_orbits.png").stat().st_size > 10_000


def test_piston_bad_case_field_is_one_clear_error():
    r = run_cli("piston", "--set", "piston.clearance=-4 um")
    assert r.returncode != 0
    assert "Traceback" not in r.stderr
    assert "piston.clearance" in r.stderr
