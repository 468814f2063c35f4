"""Case files: the shipped baseline holds BASELINE.md's values, overrides and the
resolved text round-trip, and every baseline value says where it comes from."""

from __future__ import annotations

import math
import re
from dataclasses import fields, replace

import pytest

from crankfilm.config import (
    Case,
    apply_overrides,
    baseline_text,
    case_to_text,
    load_case,
    validate,
)
from crankfilm.errors import CaseError

BASE = load_case(None)


def test_baseline_holds_the_values_of_baseline_md():
    c = BASE
    assert c.name == "baseline"
    assert c.operating.speed == pytest.approx(3570 * 2 * math.pi / 60, rel=1e-12)
    assert (c.operating.suction_pressure, c.operating.discharge_pressure) == (132e3, 1352e3)
    assert c.operating.case_pressure == c.operating.suction_pressure
    assert (c.gas.model, c.gas.refrigerant) == ("polytropic", "R134a")
    assert c.gas.suction_temperature == pytest.approx(305.35, abs=1e-9)
    assert (c.gas.polytropic_exponent, c.gas.clearance_volume_ratio) == (1.10, 0.025)
    assert c.oil.viscosity == pytest.approx(5e-3, rel=1e-12)
    expected = {
        c.piston: dict(diameter=22e-3, skirt_length=20e-3, clearance=4e-6, bore_length=28.52e-3,
                       mass=35e-3, com_below_top=9e-3, pin_below_top=10e-3, inertia=2.2e-6),
        c.rod: dict(length=36e-3, mass=30e-3, com_from_crank_pin=12e-3, inertia=5e-6),
        c.crank: dict(radius=9e-3, pin_offset=0.0),
        c.crankshaft: dict(mass=0.8, transverse_inertia=6e-4, polar_inertia=1.9e-4,
                           pin_height=72e-3),
        c.main_bearing: dict(radius=8e-3, length=19.5e-3, clearance=11e-6, height=54e-3),
        c.sub_bearing: dict(radius=7e-3, length=23.3e-3, clearance=11e-6, height=30e-3),
    }
    for obj, values in expected.items():
        for name, value in values.items():
            assert getattr(obj, name) == pytest.approx(value, rel=1e-12, abs=1e-15), name
    # Bearing D/L ratios stated in the paper.
    assert 2 * c.main_bearing.radius / c.main_bearing.length == pytest.approx(0.82, abs=0.005)
    assert 2 * c.sub_bearing.radius / c.sub_bearing.length == pytest.approx(0.60, abs=0.005)
    crank, balancer = c.eccentric_masses
    assert crank.name == "crank" and crank.mass_radius == pytest.approx(1e-4)
    assert crank.angle == 0.0 and crank.height == pytest.approx(72e-3)
    assert balancer.name == "balancer" and balancer.mass_radius == pytest.approx(5e-4)
    assert balancer.angle == pytest.approx(math.pi) and balancer.height == pytest.approx(64e-3)
    n = c.numerics
    assert (n.bearing_model, n.cavitation, n.bearing_grid, n.piston_grid) == (
        "finite", "reynolds", (72, 24), (36, 20))
    assert (n.steps_per_cycle, n.max_cycles, n.orbit_tolerance, n.collapse_fraction) == (
        360, 30, 1e-4, 0.02)


def test_every_baseline_value_says_paper_or_representative():
    physical = baseline_text().split("[numerics]")[0]
    values = [ln for ln in physical.splitlines() if re.match(r"^(?!name =)[a-z_]+ = ", ln)]
    # every physical field, names of eccentric masses aside: 50, and the rough surfaces
    # and skirt profile (12 on the piston, 9 in each bearing)
    assert len(values) == 80
    unsourced = [ln for ln in values if not re.search(r"#.*\b(paper|representative)\b", ln)]
    assert unsourced == []


def test_overrides_change_only_their_field():
    c = load_case(None, ["piston.clearance=5 um", "eccentric_masses.balancer.angle=170 deg",
                         "oil.viscosity=8 mPa*s"])
    assert c.piston.clearance == pytest.approx(5e-6)
    assert c.eccentric_masses[1].angle == pytest.approx(math.radians(170))
    assert c.oil.viscosity == pytest.approx(8e-3)
    assert replace(c, piston=BASE.piston, oil=BASE.oil,
                   eccentric_masses=BASE.eccentric_masses) == BASE


def test_case_pressure_defaults_to_suction_pressure(tmp_path):
    text = re.sub(r"^case_pressure = .*$", "", baseline_text(), flags=re.MULTILINE)
    (tmp_path / "c.toml").write_text(text)
    c = load_case(tmp_path / "c.toml", ["operating.suction_pressure=0.2 MPa"])
    assert c.operating.case_pressure == pytest.approx(0.2e6)


def test_resolved_text_loads_back_to_the_same_case(tmp_path):
    c = load_case(None, ["piston.clearance=3.3 um", "gas.model=real-gas"])
    path = tmp_path / "resolved.toml"
    path.write_text(case_to_text(c))
    back = load_case(path)
    for section in ("operating", "gas", "oil", "piston", "rod", "crank", "crankshaft",
                    "main_bearing", "sub_bearing", "numerics"):
        a, b = getattr(c, section), getattr(back, section)
        for f in fields(a):
            va, vb = getattr(a, f.name), getattr(b, f.name)
            if isinstance(va, float):
                assert vb == pytest.approx(va, rel=1e-9, abs=1e-15), (section, f.name)
            else:
                assert vb == va, (section, f.name)
    assert len(back.eccentric_masses) == 2


def test_apply_overrides_to_a_case_in_code():
    c = apply_overrides(BASE, ["main_bearing.clearance=7 um"])
    assert c.main_bearing.clearance == pytest.approx(7e-6)
    assert replace(c, main_bearing=BASE.main_bearing) == BASE  # exact SI round trip
    with pytest.raises(CaseError, match="main_bearing.clearance = 7 mm"):
        apply_overrides(BASE, ["main_bearing.clearance=7 mm"])


def test_validate_checks_a_case_built_in_code():
    validate(BASE)
    bad: Case = replace(BASE, rod=replace(BASE.rod, length=5e-3, com_from_crank_pin=1e-3))
    with pytest.raises(CaseError, match=r"rod\.length = 0\.005 m: must exceed"):
        validate(bad)


def test_numerics_choices_are_the_solvers_choices():
    from crankfilm.config import Numerics
    from crankfilm.constants import BEARING_MODELS, CAVITATION_MODELS

    spec = {f.name: f.metadata["check"] for f in fields(Numerics)}
    assert all(spec["bearing_model"](m) is None for m in BEARING_MODELS)
    assert all(spec["cavitation"](m) is None for m in CAVITATION_MODELS)
    assert spec["bearing_model"]("long") and spec["cavitation"]("elrod")


def test_rendered_case_with_a_non_bmp_character_is_valid_toml():
    """Found by the fuzz suite: a JSON surrogate-pair escape is not a TOML escape."""
    import tomllib

    from crankfilm.config import case_to_text

    text = case_to_text(load_case(None, ["gas.table=\U00010000é.csv"]))
    raw = tomllib.loads(text)
    assert raw["gas"]["table"].endswith("\U00010000é.csv")
