"""Issue 21: a quantity must have its field's dimension, the power of angle included.

pint counts radians as dimensionless, so to it ``3570 rpm*deg`` is a speed (62.3 rpm),
``30 deg^2`` an angle and ``4 um*rad`` a length. A speed takes exactly one power of angle
over time, an angle exactly one, every other field none: each path a quantity enters
(``--set``, case files, sweep files, the options of ``bearing`` and ``orbit``) refuses the
rest, naming the field, the value and what the field is.
"""

from __future__ import annotations

import math
import re

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from crankfilm.cli.harness import invoke
from crankfilm.config import SECTIONS, baseline_text, load_case
from crankfilm.config.quantity import parse_quantity
from crankfilm.errors import CaseError, InputError

COARSE = ["--set", "numerics.piston_grid=16x4", "--set", "numerics.bearing_grid=16x4",
          "--set", "numerics.steps_per_cycle=36", "--set", "numerics.max_cycles=2"]
SIZES = ["--radius", "8mm", "--length", "19.5mm", "--clearance", "11um",
         "--viscosity", "5 mPa*s", "--speed", "3570rpm"]
FUZZ = settings(derandomize=True, database=None, deadline=None, max_examples=300)


def problems(*overrides: str, path=None) -> dict[str, InputError]:
    """``field -> problem`` of a case that must be refused."""
    with pytest.raises(CaseError) as info:
        load_case(path, list(overrides))
    return {p.field: p for p in info.value.problems}


def refused(args: list[str], *words: str) -> str:
    """Run ``crankfilm ARGS``: a one-line refusal (exit 2) before any work; its stderr."""
    r = invoke(args, timeout_s=120, watch_work=True)
    assert r.code == 2, (r.code, r.out, r.err)
    assert "Traceback" not in r.err and not r.started, r.err
    for w in words:
        assert w in r.err, (w, r.err)
    return r.err


def angle_of(text: str) -> str | None:
    """Why ``text`` is refused as an angle, or None if it is one."""
    try:
        parse_quantity(text, "rad", "f")
    except InputError as exc:
        return exc.why
    return None


# --- the examples -----------------------------------------------------------------


def test_a_speed_in_rpm_times_degrees_is_refused_as_not_a_speed(tmp_path):
    found = problems("operating.speed=3570 rpm*deg")
    assert list(found) == ["operating.speed"]
    assert str(found["operating.speed"]) == (
        'operating.speed = 3570 rpm*deg: not a speed: rpm*deg is angle²/time; '
        'write e.g. "3570 rpm"')
    # the command: refused before the simulation (which once ran at 62.3 rpm)
    refused(["run", *COARSE, "--set", "operating.speed=3570 rpm*deg", "--out",
             str(tmp_path / "out")], "operating.speed = 3570 rpm*deg: not a speed")


def test_a_speed_takes_exactly_one_power_of_angle_over_time():
    for ok in ("3570 rpm", "60 deg/s", "374 rad/s", "59.5 rev/s", "3570 rev/min",
               "3570 rpm s/s", "374 mrad/ms"):
        assert math.isfinite(parse_quantity(ok, "rad/s", "operating.speed")), ok
    for bad, words in (("3570 rpm/deg", "rpm/deg is 1/time"),
                       ("3570 rpm*rev", "rpm*rev is angle²/time"),
                       ("374 rad^2/s", "rad^2/s is angle²/time"),
                       ("3570 rpm rev^-1", "rpm rev^-1 is 1/time")):
        with pytest.raises(InputError, match=re.escape(f"not a speed: {words}")):
            parse_quantity(bad, "rad/s", "operating.speed")


def test_squared_degrees_are_refused_as_not_an_angle():
    found = problems("eccentric_masses.balancer.angle=180 deg^2")
    assert found["eccentric_masses.balancer.angle"].why == (
        'not an angle: deg^2 is angle²; write e.g. "180 deg"')


def test_a_length_times_radians_is_refused_as_not_a_length():
    found = problems("piston.clearance=4 um*rad", "main_bearing.length=19.5 rad*mm")
    assert found["piston.clearance"].why == (
        'not a length: um*rad is angle·length; write e.g. "4 um"')
    assert found["main_bearing.length"].why.startswith("not a length: rad*mm is angle·length")


def test_a_pure_number_refuses_an_angle():
    found = problems("piston.skirt_poisson_ratio=0.26 deg", "gas.polytropic_exponent=1.1 rad")
    assert found["piston.skirt_poisson_ratio"].why == (
        'not a pure number: deg is angle; write e.g. "0.26"')
    assert found["gas.polytropic_exponent"].why.startswith("not a pure number: rad is angle")


def test_milliradians_and_gons_are_angles_and_steradians_are_not():
    # Every unit pint roots in radians counts, not only the names crankfilm lists.
    assert angle_of("30 mrad") is None and angle_of("100 gon") is None
    assert angle_of("3 sr") == 'not an angle: sr is angle²; write e.g. "3 deg"'


# --- every field ---------------------------------------------------------------------------


def _quantity_fields() -> list[tuple[str, str]]:
    """(dotted field, SI unit) of every quantity field (dimensionless ones: unit "")."""
    return [(("eccentric_masses.balancer." if s == "eccentric_masses" else f"{s}.") + f.name,
             f.metadata["unit"]) for s, cls in SECTIONS.items()
            for f in cls.__dataclass_fields__.values() if f.metadata.get("kind") == "quantity"]


@pytest.mark.parametrize(("field", "unit"), _quantity_fields())
def test_every_quantity_field_refuses_its_unit_times_an_angle(field, unit):
    # "K" for temperatures: an offset unit (degC) takes no factor at all.
    text = {"": "1 rad", "K": "300 K*rad"}.get(unit, f"1 {unit}*rad")
    found = problems(f"{field}={text}")
    assert list(found) == [field], found
    p = found[field]
    assert p.value == text and p.why.startswith("not "), p.why
    assert "angle" in p.why.split(":")[1], p.why  # the dimension written names the angle


# --- the count: every angle with its power, "/" and ^-1 negating --------------------------

TARGETS = [("rad/s", "rpm", 1), ("rad", "deg", 1), ("m", "um", 0), ("Pa*s", "mPa*s", 0),
           ("kg", "g", 0), ("kg*m^2", "kg*m^2", 0), ("kg*m", "kg*m", 0), ("Pa", "MPa", 0),
           ("K", "K", 0), ("N", "N", 0), ("", "", 0)]
ANGLES = ["rad", "deg", "rev", "turn", "cycle", "arcmin", "arcsec", "degree", "radian",
          "mrad", "gon"]
FACTOR = st.tuples(st.sampled_from(["*", "/", " "]), st.sampled_from(ANGLES),
                   st.sampled_from([1, 2, 3, -1, -2]), st.sampled_from(["^", "**"]))


def _text(base: str, factors) -> tuple[str, int]:
    """``"5 BASE"`` with the angle ``factors``, and the angle power they add, counted left
    to right: each factor's power, negated after a ``/`` (pint reads ``a/b*c`` as
    ``(a/b)*c``)."""
    unit, power = base, 0
    for op, name, n, caret in factors:
        written = name if n == 1 else f"{name}{caret}{n}"
        if not unit:  # a pure number: the first factor stands alone
            op = " " if op == " " else "*"
            unit, power = written, n
            continue
        unit += f"{op}{written}"
        power += -n if op == "/" else n
    return f"5 {unit}".strip(), power


@FUZZ
@given(target=st.sampled_from(TARGETS), factors=st.lists(FACTOR, min_size=1, max_size=4))
def test_any_angle_power_other_than_the_targets_is_refused(target, factors):
    unit, base, want = target
    text, extra = _text(base, factors)
    if len(text) > 64:
        return  # longer than the grammar takes
    try:
        value = parse_quantity(text, unit or "dimensionless", "f")
    except InputError as exc:
        refused_why = exc.why
    else:
        refused_why = None
    if extra == 0:  # the angles cancel: the target's power of angle, a valid quantity
        assert refused_why is None, (text, refused_why)
        assert math.isfinite(value) and value > 0.0
    else:
        assert refused_why is not None, (text, value)
        assert refused_why.startswith("not ") or "angular unit" in refused_why, refused_why
        if want == 0 or extra != -want:
            assert "angle" in refused_why, refused_why


# --- every path ----------------------------------------------------------------------------


def test_a_case_file_with_a_speed_in_rpm_times_degrees_is_refused(tmp_path):
    p = tmp_path / "c.toml"
    text = baseline_text()
    assert 'speed = "3570 rpm"' in text and 'clearance = "4 um"' in text
    p.write_text(text.replace('speed = "3570 rpm"', 'speed = "3570 rpm*deg"').replace(
        'clearance = "4 um"', 'clearance = "4 um/rad"'))
    found = problems(path=p)
    assert found["operating.speed"].why.startswith("not a speed: rpm*deg is angle²/time")
    assert found["piston.clearance"].why.startswith("not a length: um/rad is length/angle")
    refused(["case", "show", str(p)], "operating.speed = 3570 rpm*deg: not a speed")


def test_a_sweep_file_refuses_a_value_of_the_wrong_dimension_in_vary_and_set(tmp_path):
    p = tmp_path / "s.toml"
    p.write_text('[vary]\n"operating.speed" = ["3570 rpm", "3570 rpm*deg"]\n')
    refused(["sweep", str(p), "--job", "piston", "--out", str(tmp_path / "o")],
            "vary.operating.speed = 3570 rpm*deg: not a speed: rpm*deg is angle²/time")
    p.write_text('[vary]\n"oil.viscosity" = ["5 mPa*s"]\n[set]\n'
                 '"eccentric_masses.crank.angle" = "0 deg*rev"\n')
    refused(["sweep", str(p), "--job", "piston", "--out", str(tmp_path / "o")],
            "set.eccentric_masses.crank.angle = 0 deg*rev: not an angle")
    assert not (tmp_path / "o").exists()


def test_bearing_and_orbit_options_refuse_the_wrong_power_of_angle(tmp_path):
    dims = [*SIZES, "--load", "800N", "--grid", "36x12", "--json"]
    for opt, v, words in (("--speed", "3570 rpm*deg", "not a speed: rpm*deg is angle²/time"),
                          ("--clearance", "11 um*deg",
                           'not a length: um*deg is angle·length; write e.g. "11 um"'),
                          ("--groove-angle", "75 deg^2", "not an angle: deg^2 is angle²")):
        extra = ["--feed", "groove"] if opt == "--groove-angle" else []
        refused(["bearing", *dims, *extra, opt, v], f"{opt} = {v}: {words}")
    table = tmp_path / "loads.csv"
    table.write_text("crank_angle_deg,F_x_N,F_y_N\n" + "".join(f"{a},100,-500\n"
                                                               for a in range(0, 360, 30)))
    refused(["orbit", str(table), *SIZES, "--grid", "36x12", "--steps", "90", "--mass",
             "0.2 kg*rad"], "--mass = 0.2 kg*rad: not a mass: kg*rad is angle·mass")
