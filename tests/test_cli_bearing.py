"""The ``crankfilm bearing`` command: JSON shape, round trip, and clear errors on bad input.

In-process (:func:`tests.cli.run_cli`) but for one smoke test as a process."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from crankfilm.film.steady import dimensionless
from tests.cli import run_cli, run_process

DIMLESS_KEYS = {"model", "l_over_d", "eccentricity", "sommerfeld", "attitude_deg",
                "friction_variable", "flow_variable", "side_flow_ratio", "p_over_pmax",
                "min_film_ratio"}
DIMLESS_KEYS |= {f"{m}_{p}" for m in ("K", "B") for p in ("xx", "xy", "yx", "yy")}
DIM_KEYS = {"eccentricity", "attitude_deg", "min_film_um", "max_pressure_MPa", "power_W",
            "leakage_cm3_per_h", "supply_cm3_per_h", "cavitated_fraction", "stiffness_N_per_m",
            "damping_Ns_per_m", "friction_coefficient", "contact_load_N", "hydrodynamic_load_N"}


@pytest.mark.slow
def test_dimensionless_json_has_exactly_the_raimondi_boyd_keys():
    r = run_process("bearing", "--l-over-d", "0.5", "--eccentricity", "0.6", "--json",
                    timeout=120)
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


def test_dimensional_coefficients_scale_to_the_dimensionless_ones():
    """k C/W and c C ω/W of the equilibrium equal K and B at its eccentricity."""
    R, L, C, rpm, load = 8e-3, 19.5e-3, 11e-6, 3570.0, 800.0
    r = run_cli("bearing", "--radius", "8mm", "--length", "19.5mm", "--clearance", "11um",
                "--viscosity", "5 mPa*s", "--speed", f"{rpm}rpm", "--load", f"{load}N", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    from crankfilm.film.coefficients import dimensionless_coefficients

    d = dimensionless_coefficients(L / (2 * R), out["eccentricity"], "finite", "reynolds", "hmax")
    k = np.array(out["stiffness_N_per_m"])
    c = np.array(out["damping_Ns_per_m"])
    omega = rpm * 2 * np.pi / 60
    for i, p in enumerate(("xx", "xy", "yx", "yy")):
        assert k.flat[i] * C / load == pytest.approx(d[f"K_{p}"], rel=1e-6, abs=1e-6)
        assert c.flat[i] * C * omega / load == pytest.approx(d[f"B_{p}"], rel=1e-6, abs=1e-6)
    assert 0.0 < out["cavitated_fraction"] < 1.0


def test_speed_range_writes_a_coefficient_table(tmp_path):
    path = tmp_path / "k.csv"
    r = run_cli("bearing", "--radius", "8mm", "--length", "19.5mm", "--clearance", "11um",
                "--viscosity", "5 mPa*s", "--speed", "3570rpm", "--load", "800N",
                "--speed-range", "1000rpm:6000rpm:3", "--table", str(path))
    assert r.returncode == 0, r.stderr
    lines = path.read_text().splitlines()
    assert lines[0] == "frequency,kxx,kxy,kyx,kyy,cxx,cxy,cyx,cyy"
    assert len(lines) == 4
    assert float(lines[1].split(",")[0]) == pytest.approx(1000 * 2 * np.pi / 60)


@pytest.mark.parametrize(
    ("args", "option"),
    [
        (["--l-over-d", "0.5", "--eccentricity", "1.0"], "--eccentricity"),
        (["--l-over-d", "0.5", "--eccentricity", "-0.1"], "--eccentricity"),
        (["--l-over-d", "0", "--eccentricity", "0.5"], "--l-over-d"),
        (["--l-over-d", "0.5"], "--eccentricity"),
        (["--l-over-d", "0.5", "--eccentricity", "0.5", "--model", "long"], "--model"),
        (["--l-over-d", "0.5", "--eccentricity", "0.5", "--model", "short", "--cavitation",
          "jfo"], "--cavitation"),
        (["--l-over-d", "0.5", "--eccentricity", "0.5", "--feed", "groove"], "--feed"),
        (["--l-over-d", "0.5", "--eccentricity", "0.5", "--feed", "none",
          "--supply-pressure", "1bar"], "--supply-pressure"),
        (["--l-over-d", "0.5", "--eccentricity", "0.5", "--groove-width", "-3deg"],
         "--groove-width"),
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
        (["--radius", "8mm", "--length", "19.5mm", "--clearance", "11um", "--viscosity",
          "5 mPa*s", "--speed", "3570rpm", "--load", "800N", "--table", "x.csv"],
         "--speed-range"),
        (["--radius", "8mm", "--length", "19.5mm", "--clearance", "11um", "--viscosity",
          "5 mPa*s", "--speed", "3570rpm", "--load", "800N", "--table", "x.csv",
          "--speed-range", "1000rpm:6000rpm"], "--speed-range"),
    ],
)
def test_bad_input_gives_one_line_naming_the_option(args, option):
    r = run_cli("bearing", *args)
    assert r.returncode != 0
    assert "Traceback" not in r.stderr
    lines = [ln for ln in r.stderr.strip().splitlines() if ln.strip()]
    assert len(lines) == 1, r.stderr
    assert option in lines[0]


def test_a_speed_range_of_the_wrong_dimension_is_refused_before_the_equilibrium(monkeypatch):
    from crankfilm.film import steady

    def no_work(*args, **kwargs):
        raise AssertionError("the equilibrium was solved before the options were checked")

    monkeypatch.setattr(steady, "equilibrium", no_work)
    r = run_cli("bearing", "--radius", "8mm", "--length", "19.5mm", "--clearance", "11um",
                "--viscosity", "5 mPa*s", "--speed", "3570rpm", "--load", "800N", "--table",
                "x.csv", "--speed-range", "1000rpm*deg:6000rpm:3")
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert r.stderr.strip().startswith("error: --speed-range = 1000rpm*deg: not a speed"), r.stderr


def test_jfo_in_dimensional_mode_reports_a_positive_supply_and_the_same_keys():
    args = ["bearing", "--radius", "8mm", "--length", "19.5mm", "--clearance", "11um",
            "--viscosity", "5 mPa*s", "--speed", "3570rpm", "--load", "800N", "--json"]
    jfo = json.loads(run_cli(*args, "--cavitation", "jfo").stdout)
    rey = json.loads(run_cli(*args).stdout)
    assert set(jfo) == DIM_KEYS
    # fed on the line of maximum film, the steady film is Swift–Stieber's (same position);
    # under JFO the feed passes on what leaks, under Reynolds the cavity's full-gap
    # Couette flow returns more than that to the feed (its supply is negative)
    assert jfo["eccentricity"] == pytest.approx(rey["eccentricity"], rel=1e-9)
    assert jfo["supply_cm3_per_h"] > 0.0 > rey["supply_cm3_per_h"]
    assert jfo["supply_cm3_per_h"] == pytest.approx(jfo["leakage_cm3_per_h"], rel=0.1)
    # the cavitated region shears only its oil: less friction
    assert jfo["power_W"] < rey["power_W"]


def test_groove_feed_starves_the_film_under_jfo_but_not_under_reynolds():
    """A groove 90° ahead of the load: JFO carries only the oil the groove gives."""
    args = ["bearing", "--radius", "8mm", "--length", "19.5mm", "--clearance", "11um",
            "--viscosity", "5 mPa*s", "--speed", "3570rpm", "--load", "800N", "--json",
            "--feed", "groove", "--groove-angle", "90deg", "--groove-width", "20deg"]
    rey = json.loads(run_cli(*args).stdout)
    jfo = json.loads(run_cli(*args, "--cavitation", "jfo").stdout)
    assert jfo["supply_cm3_per_h"] > 0.0 and rey["supply_cm3_per_h"] > 0.0
    assert jfo["leakage_cm3_per_h"] < 0.5 * rey["leakage_cm3_per_h"]
    assert jfo["cavitated_fraction"] > rey["cavitated_fraction"]


def test_unfed_steady_mass_conserving_film_is_refused_in_one_line():
    """Found at this stop: a steady JFO film with no feed drains (its content is not
    determined) and the command divided by its zero load."""
    r = run_cli("bearing", "--cavitation", "jfo", "--feed", "none", "--l-over-d", "1",
                "--eccentricity", "0.5", "--json")
    assert r.returncode != 0
    assert r.stderr.strip() == ("error: feed = none: a steady mass-conserving (jfo) film "
                                "needs an oil feed: hmax or groove")


LOW_SPEED = ["bearing", "--radius", "10mm", "--length", "15mm", "--clearance", "10um",
             "--viscosity", "1 mPa*s", "--speed", "10rpm", "--load", "150N", "--grid", "36x12"]


def test_rough_bearing_carries_an_over_capacity_load_on_its_asperities_and_says_so():
    smooth = run_cli(*LOW_SPEED)
    assert smooth.returncode != 0 and "cannot carry" in smooth.stderr
    r = run_cli(*LOW_SPEED, "--roughness", "0.3um", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert set(out) == DIM_KEYS | {"boundary_power_W", "min_film_parameter"}
    assert out["contact_load_N"] > 0.5 * 150.0 and out["min_film_parameter"] < 1.0
    table = run_cli(*LOW_SPEED, "--roughness", "0.3um").stdout
    assert "load on the asperities" in table and "boundary friction power" in table


@pytest.mark.parametrize(("extra", "option"), [
    (["--roughness", "-1um"], "--roughness"), (["--roughness", "2 kg"], "--roughness"),
    (["--roughness", "0.3um", "--pattern-ratio", "20"], "--pattern-ratio"),
    (["--roughness", "0.3um", "--composite-modulus", "5 Pa"], "--composite-modulus"),
    (["--roughness", "0.3um", "--boundary-friction", "1.5"], "--boundary-friction"),
    (["--roughness", "0.3um", "--asperity-ratio", "0"], "--asperity-ratio"),
])
def test_bad_roughness_option_gives_one_line_naming_it(extra, option):
    r = run_cli(*LOW_SPEED, *extra)
    assert r.returncode != 0 and "Traceback" not in r.stderr
    lines = [ln for ln in r.stderr.strip().splitlines() if ln.strip()]
    assert len(lines) == 1 and option in lines[0], r.stderr


DIMENSIONAL = ["--radius", "8mm", "--length", "19.5mm", "--clearance", "11um", "--viscosity",
               "5 mPa*s", "--speed", "3570rpm", "--load", "800N"]
#: Two 20° grooves at the horizontal split under the (downward) load, one fed at 0.1 MPa.
TWO_GROOVES = ["--groove", "90deg:20deg", "--groove", "-90deg:20deg:0.1MPa"]


def _two_grooves_in_the_library():
    """The same two grooves as film feeds: θ = 3π/2 + angle from +X."""
    from crankfilm.film.feed import AxialGroove

    w = np.radians(20.0)
    return [AxialGroove(0.0, w), AxialGroove(np.pi, w, 0.1e6)]


def test_two_grooves_through_the_command_give_the_library_coefficients():
    from crankfilm.film.coefficients import film_coefficients
    from crankfilm.film.journal import Grid, JournalBearing
    from crankfilm.film.steady import equilibrium

    r = run_cli("bearing", *DIMENSIONAL, *TWO_GROOVES, "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert set(out) == DIM_KEYS
    jb, omega, g = JournalBearing(8e-3, 19.5e-3, 11e-6), 3570 * np.pi / 30, Grid()
    feed = _two_grooves_in_the_library()
    eq = equilibrium(jb, omega, 5e-3, 800.0, "finite", "reynolds", feed, g)
    co = film_coefficients(jb, g, eq.film_frame_state(jb.clearance), omega, 5e-3, eq.film,
                           "finite", "reynolds", feed)
    assert out["eccentricity"] == pytest.approx(eq.eccentricity, rel=1e-9)
    assert out["attitude_deg"] == pytest.approx(eq.attitude_deg, rel=1e-9)
    np.testing.assert_allclose(out["stiffness_N_per_m"], co.stiffness, rtol=1e-9)
    np.testing.assert_allclose(out["damping_Ns_per_m"], co.damping, rtol=1e-9)
    # The second groove matters: one groove alone puts the journal elsewhere.
    one = json.loads(run_cli("bearing", *DIMENSIONAL, *TWO_GROOVES[:2], "--json").stdout)
    assert abs(one["attitude_deg"] - out["attitude_deg"]) > 0.5


def test_two_grooves_tabulate_their_coefficients_in_rotor_axes(tmp_path):
    path = tmp_path / "k.csv"
    r = run_cli("bearing", *DIMENSIONAL, *TWO_GROOVES, "--json", "--speed-range",
                "3570rpm:3570rpm:1", "--table", str(path))
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    k, c = np.array(out["stiffness_N_per_m"]), np.array(out["damping_Ns_per_m"])
    head, row = path.read_text().splitlines()
    t = dict(zip(head.split(","), map(float, row.split(",")), strict=True))
    # rotor x = load y, rotor y = -load x
    for m, name in ((k, "k"), (c, "c")):
        assert [t[f"{name}{p}"] for p in ("xx", "xy", "yx", "yy")] == pytest.approx(
            [m[1, 1], -m[1, 0], -m[0, 1], m[0, 0]], rel=1e-9)


def test_a_single_groove_option_is_the_feed_groove_options():
    legacy = run_cli("bearing", *DIMENSIONAL, "--feed", "groove", "--groove-angle", "90deg",
                     "--groove-width", "20deg", "--supply-pressure", "0.1MPa", "--json")
    new = run_cli("bearing", *DIMENSIONAL, "--groove", "90deg:20deg", "--supply-pressure",
                  "0.1MPa", "--json")
    assert legacy.returncode == 0 and new.returncode == 0, legacy.stderr + new.stderr
    assert json.loads(new.stdout) == json.loads(legacy.stdout)


@pytest.mark.parametrize(("value", "why"), [
    ("90deg", "must read ANGLE:WIDTH[:PRESSURE]"),           # no width
    ("90deg:", "must read ANGLE:WIDTH[:PRESSURE]"),
    ("90deg:20deg:0.1MPa:1", "must read ANGLE:WIDTH[:PRESSURE]"),
    ("90kg:20deg", "ANGLE 90kg: not an angle"),               # a bad unit
    ("90:20deg", "ANGLE 90: needs an angular unit"),
    ("90deg:20mm", "WIDTH 20mm: not an angle"),
    ("90deg:20deg:1kg", "PRESSURE 1kg: wrong dimension"),
    ("400deg:20deg", "ANGLE must be in [-360 deg, 360 deg]"),
    ("90deg:360deg", "WIDTH must be in [0 deg, 360 deg)"),    # the whole circle
    ("90deg:-2deg", "WIDTH must be in [0 deg, 360 deg)"),
    ("90deg:20deg:-1bar", "PRESSURE must be in [0, 50 MPa]"),
    ("90deg:20deg:60MPa", "PRESSURE must be in [0, 50 MPa]"),
])
def test_bad_groove_is_refused_in_one_line_before_any_solve(monkeypatch, value, why):
    from crankfilm.film import steady

    def no_work(*args, **kwargs):
        raise AssertionError("the equilibrium was solved before the options were checked")

    monkeypatch.setattr(steady, "equilibrium", no_work)
    r = run_cli("bearing", *DIMENSIONAL, "--groove", "90deg:20deg", "--groove", value)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    lines = [ln for ln in r.stderr.strip().splitlines() if ln.strip()]
    assert len(lines) == 1, r.stderr
    assert lines[0].startswith(f"error: --groove = {value}: {why}"), lines[0]


@pytest.mark.parametrize(("extra", "option"), [
    (["--feed", "groove"], "--feed"), (["--feed", "hmax"], "--feed"),
    (["--groove-angle", "90deg"], "--groove-angle"), (["--groove-width", "20deg"],
                                                      "--groove-width"),
])
def test_groove_option_with_the_single_feed_options_is_refused(extra, option):
    r = run_cli("bearing", *DIMENSIONAL, "--groove", "90deg:20deg", *extra)
    assert r.returncode == 2
    assert r.stderr.strip().startswith(f"error: {option} = "), r.stderr
    assert "cannot be given with --groove" in r.stderr


def test_groove_option_needs_the_dimensional_mode():
    r = run_cli("bearing", "--l-over-d", "1", "--eccentricity", "0.5", "--groove",
                "90deg:20deg")
    assert r.returncode == 2
    assert r.stderr.strip().startswith("error: --groove = 90deg:20deg: needs the dimensional")


_PART = st.one_of(st.sampled_from(["90deg", "-90deg", "20deg", "0.1MPa", "1e400deg", "nan deg",
                                   "360deg", "-1bar", "2 kg", "deg", "", " ", "1e-300 rad"]),
                  st.text(max_size=12))


@settings(derandomize=True, database=None, deadline=None, max_examples=60)
@given(parts=st.lists(_PART, min_size=1, max_size=4))
def test_any_groove_text_is_one_error_line_naming_the_groove(parts):
    """Dimensionless mode refuses any groove after reading it: whatever the text, one
    ``error: --groove = ...`` line, never a traceback."""
    value = ":".join(parts)
    r = run_cli("bearing", "--l-over-d", "1", "--eccentricity", "0.5", "--groove", value)
    assert r.returncode == 2
    lines = [ln for ln in r.stderr.strip().splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: --groove = "), r.stderr
