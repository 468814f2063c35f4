"""The ``crankfilm bearing`` command: JSON shape, round trip, and clear errors on bad input."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from crankfilm.steady import dimensionless

DIMLESS_KEYS = {"model", "l_over_d", "eccentricity", "sommerfeld", "attitude_deg",
                "friction_variable", "flow_variable", "side_flow_ratio", "p_over_pmax",
                "min_film_ratio"}
DIM_KEYS = {"eccentricity", "attitude_deg", "min_film_um", "max_pressure_MPa", "power_W",
            "leakage_cm3_per_h"}


def run_cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "crankfilm", *args], capture_output=True,
                          text=True, timeout=120)


def test_dimensionless_json_has_exactly_the_raimondi_boyd_keys():
    r = run_cli("bearing", "--l-over-d", "0.5", "--eccentricity", "0.6", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert set(out) == DIMLESS_KEYS
    assert out["model"] == "finite"
    assert out["sommerfeld"] == pytest.approx(0.319, rel=0.02)  # Raimondi & Boyd


@pytest.mark.parametrize("model", ["finite", "short"])
def test_dimensional_mode_inverts_the_dimensionless_mode(model):
    """Load from S at ε = 0.6, then Newton on the journal position must give back ε."""
    R, L, C, mu, rpm = 8e-3, 19.5e-3, 11e-6, 5e-3, 3570.0
    d = dimensionless(L / (2 * R), 0.6, model, "reynolds", "hmax")
    N = rpm / 60
    load = (R / C) ** 2 * mu * N * (2 * R * L) / d["sommerfeld"]
    r = run_cli("bearing", "--radius", "8mm", "--length", "19.5mm", "--clearance", "11um",
                "--viscosity", "5 mPa*s", "--speed", f"{rpm}rpm", "--load", f"{load}N",
                "--model", model, "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert set(out) == DIM_KEYS
    assert out["eccentricity"] == pytest.approx(0.6, rel=0.005)
    assert out["attitude_deg"] == pytest.approx(d["attitude_deg"], abs=0.1)
    assert out["min_film_um"] == pytest.approx(0.4 * C * 1e6, rel=0.01)
    # friction power from the friction variable: W = f W_load ω R
    power = d["friction_variable"] * C / R * load * 2 * np.pi * N * R
    assert out["power_W"] == pytest.approx(power, rel=0.005)


@pytest.mark.parametrize(
    ("args", "option"),
    [
        (["--l-over-d", "0.5", "--eccentricity", "1.0"], "--eccentricity"),
        (["--l-over-d", "0.5", "--eccentricity", "-0.1"], "--eccentricity"),
        (["--l-over-d", "0", "--eccentricity", "0.5"], "--l-over-d"),
        (["--l-over-d", "0.5"], "--eccentricity"),
        (["--l-over-d", "0.5", "--eccentricity", "0.5", "--model", "long"], "--model"),
        (["--l-over-d", "0.5", "--eccentricity", "0.5", "--grid", "72by24"], "--grid"),
        (["--radius", "-8mm", "--length", "19.5mm", "--clearance", "11um", "--viscosity",
          "5 mPa*s", "--speed", "3570rpm", "--load", "800N"], "--radius"),
        (["--radius", "8mm", "--length", "19.5mm", "--clearance", "11 kg", "--viscosity",
          "5 mPa*s", "--speed", "3570rpm", "--load", "800N"], "--clearance"),
        (["--radius", "8mm", "--length", "19.5mm", "--clearance", "11um", "--viscosity",
          "five", "--speed", "3570rpm", "--load", "800N"], "--viscosity"),
        (["--radius", "8mm", "--length", "19.5mm", "--clearance", "11um", "--viscosity",
          "5 mPa*s", "--speed", "3570rpm", "--load", "1e6N"], "--load"),
        (["--radius", "8mm", "--length", "19.5mm", "--clearance", "11um", "--viscosity",
          "5 mPa*s", "--speed", "3570rpm"], "--load"),
    ],
)
def test_bad_input_gives_one_line_naming_the_option(args, option):
    r = run_cli("bearing", *args)
    assert r.returncode != 0
    assert "Traceback" not in r.stderr
    lines = [ln for ln in r.stderr.strip().splitlines() if ln.strip()]
    assert len(lines) == 1, r.stderr
    assert option in lines[0]
