"""The ``crankfilm run`` command: summary.json shape, result.nc units, figures.

The full run is the command's one smoke test as a process (slow); the rest in-process."""

from __future__ import annotations

import json

import pytest
import xarray as xr

from tests.cli import run_cli, run_process

COARSE = ["--set", "numerics.piston_grid=24x10", "--set", "numerics.bearing_grid=36x12",
          "--set", "numerics.steps_per_cycle=120"]
#: The mixed-lubrication numbers of every film section.
CONTACT_KEYS = {"contact_power_W", "max_contact_force_N", "contact_fraction",
                "min_film_parameter"}
PISTON_KEYS = {"power_W", "leakage_cm3_per_h", "max_eccentricity_ratio", "min_film_um",
               *CONTACT_KEYS}
BEARING_KEYS = {"power_W", "leakage_cm3_per_h", "max_eccentricity_ratio", "min_film_um",
                "max_pressure_MPa", "supply_cm3_per_h", "leakage_edge_gradient_cm3_per_h",
                "cavitated_fraction", *CONTACT_KEYS}
SIGMA_UM = 0.3  # the case's default roughness of every film


def check_contact_numbers(sec: dict, ds: xr.Dataset, bearing: str | None = None) -> None:
    """The mixed-lubrication numbers of a rough film section agree with its smallest film
    (h/σ, σ = 0.3 µm) and with the per-step series of the dataset."""
    if bearing is None:
        boundary, contact = ds["piston_boundary_power"], ds["piston_contact_force"]
        # the skirt's smallest film is its smallest nominal gap on the grid: h/σ exactly
        assert sec["min_film_parameter"] == pytest.approx(sec["min_film_um"] / SIGMA_UM,
                                                          rel=1e-9)
    else:
        boundary = ds["bearing_boundary_power"].sel(bearing=bearing)
        contact = ds["bearing_contact_force"].sel(bearing=bearing)
        # h/σ on the grid nodes, the smallest film found between them (finite) or in
        # closed form (short): equal to the grid's resolution
        assert sec["min_film_parameter"] == pytest.approx(sec["min_film_um"] / SIGMA_UM,
                                                          rel=1e-3)
    assert 0.0 <= sec["contact_power_W"] < sec["power_W"]
    assert float(boundary.mean()) == pytest.approx(sec["contact_power_W"], rel=1e-9, abs=1e-15)
    assert float(abs(contact).max()) == pytest.approx(sec["max_contact_force_N"], rel=1e-9,
                                                      abs=1e-15)
    assert 0.0 <= sec["contact_fraction"] <= 1.0


@pytest.mark.slow
def test_run_writes_summary_dataset_and_figures(tmp_path):
    r = run_process("run", "--bearing-model", "short", *COARSE, "--out", str(tmp_path),
                    timeout=600)
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "summary.json").read_text())
    assert set(s) == {"case", "bearing_model", "converged", "cycles", "wall_time_s", "piston",
                      "main_bearing", "sub_bearing", "stability", "orbit_search"}
    assert set(s["stability"]) == {"piston_max_multiplier", "shaft_max_multiplier",
                                   "piston_max_multiplier_of", "shaft_max_multiplier_of"}
    assert s["orbit_search"]["piston_converged"] and s["orbit_search"]["shaft_converged"]
    assert 0.0 < s["stability"]["piston_max_multiplier"] < 1.0
    assert 0.0 < s["stability"]["shaft_max_multiplier"] < 1.0
    assert set(s["piston"]) == PISTON_KEYS
    assert set(s["main_bearing"]) == BEARING_KEYS == set(s["sub_bearing"])
    assert s["case"] == "baseline" and s["bearing_model"] == "short"
    ds = xr.open_dataset(tmp_path / "result.nc")
    assert ds.sizes["crank_angle"] == 120
    assert all("units" in ds[v].attrs for v in ds.data_vars)
    assert ds.attrs["main_bearing.clearance"] == 11e-6
    assert float(ds["shaft_multiplier_abs"].max()) == s["stability"]["shaft_max_multiplier"]
    assert ds["shaft_monodromy"].shape == (16, 16)
    assert list(ds["bearing"].values) == ["main", "sub"]
    assert ds["eccentricity"].dims == ("crank_angle", "bearing", "location", "axis")
    assert float(ds["bearing_power"].sel(bearing="main").mean()) == __import__("pytest").approx(
        s["main_bearing"]["power_W"], rel=1e-9)
    check_contact_numbers(s["piston"], ds)
    for b in ("main", "sub"):
        check_contact_numbers(s[f"{b}_bearing"], ds, b)
    for f in ("piston_orbits.png", "bearing_orbits.png", "loads.png"):
        assert (tmp_path / f).stat().st_size > 10_000


def test_run_rejects_an_unknown_bearing_model():
    r = run_cli("run", "--bearing-model", "long")
    assert r.returncode != 0 and "Traceback" not in r.stderr
    assert "--bearing-model" in r.stderr


def test_tiny_run_reports_the_feed_flow_and_cavitated_share_of_each_bearing(tmp_path):
    tiny = ["--set", "numerics.piston_grid=12x6", "--set", "numerics.bearing_grid=24x8",
            "--set", "numerics.steps_per_cycle=36"]
    r = run_cli("run", *tiny, "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "summary.json").read_text())
    assert set(s["main_bearing"]) == BEARING_KEYS == set(s["sub_bearing"])
    # unfed under reynolds (feed auto): no flow through a feed, part of the film cavitated
    assert s["main_bearing"]["supply_cm3_per_h"] == 0.0
    assert 0.0 < s["sub_bearing"]["cavitated_fraction"] < 1.0
    assert "main bearing: oil in through the feed" in r.stdout
    assert "sub bearing: cavitated share of the film" in r.stdout
    ds = xr.open_dataset(tmp_path / "result.nc")
    assert ds.attrs["cavitation"] == "reynolds" and ds.attrs["feed.sub"] == "none"
    check_contact_numbers(s["piston"], ds)
    for b in ("main", "sub"):
        check_contact_numbers(s[f"{b}_bearing"], ds, b)
    ds.close()
