"""The case schema (crankfilm.config.schema): every field's metadata, its source in the
paper or not, and the frozen SI objects the rest of crankfilm uses."""

from __future__ import annotations

import dataclasses
import pickle
import re

import pytest

from crankfilm.config import (
    SECTIONS,
    Bearing,
    baseline_text,
    field_check,
    field_table,
    load_case,
    validate,
)
from crankfilm.errors import CaseError

BASE = load_case(None)


def test_field_table_lists_every_field_with_its_metadata():
    rows = field_table()
    expected = [(s, f.name) for s, cls in SECTIONS.items() for f in dataclasses.fields(cls)]
    assert [(r["section"], r["field"]) for r in rows] == expected
    for r in rows:
        assert set(r) == {"section", "field", "unit", "show", "default", "range",
                          "description", "source"}
        assert r["description"] and r["range"], r
        assert r["source"] in ("paper", "representative") or r["field"] == "table", r
    by = {(r["section"], r["field"]): r for r in rows}
    assert by["piston", "clearance"] == {
        "section": "piston", "field": "clearance", "unit": "m", "show": "um", "default": "",
        "range": "[0.1, 5000] um", "description": "radial clearance C_p", "source": "paper"}
    assert by["crank", "pin_offset"]["default"] == '"0 mm"'
    assert by["operating", "case_pressure"]["default"] == "suction_pressure"
    assert by["numerics", "bearing_grid"]["default"] == '"72x24"'
    assert by["numerics", "cavitation"]["range"] == "reynolds, gumbel, jfo"


def test_sources_are_those_the_baseline_file_states():
    physical = baseline_text().split("[numerics]")[0]
    section, stated = None, []
    for line in physical.splitlines():
        if m := re.match(r"^\[+(\w+)\]+$", line):
            section = m.group(1)
        elif (m := re.match(r"^([a-z_]+) = .*#\s*(paper|representative)\b", line)) and section:
            stated.append(((section, m.group(1)), m.group(2)))
    # every physical field of the baseline, names aside: 50, and the rough surfaces and
    # skirt profile (12 on the piston, 9 in each bearing; the optional ones left out)
    assert len(stated) == 80
    sources = {(r["section"], r["field"]): r["source"] for r in field_table()}
    assert [(k, sources[k]) for k, _ in stated] == stated
    assert {k for k, v in stated if v == "paper"} == {
        ("operating", "speed"), ("operating", "suction_pressure"),
        ("operating", "discharge_pressure"), ("oil", "viscosity"), ("piston", "clearance"),
        ("main_bearing", "clearance"), ("sub_bearing", "clearance")}


def test_cases_are_frozen_hashable_and_picklable_by_value():
    again = load_case(None)
    assert again == BASE and hash(again) == hash(BASE) and again is not BASE
    assert pickle.loads(pickle.dumps(BASE)) == BASE
    assert len({BASE, again, load_case(None, ["oil.viscosity=6 mPa*s"])}) == 2
    with pytest.raises(dataclasses.FrozenInstanceError):
        BASE.piston.clearance = 1e-6  # type: ignore[misc]
    assert not hasattr(Bearing, "span")


def test_a_case_built_in_code_is_checked_by_validate_not_on_construction():
    light = dataclasses.replace(BASE, piston=dataclasses.replace(BASE.piston, mass=0.0))
    assert light.piston.mass == 0.0
    with pytest.raises(CaseError, match=r"piston\.mass = 0\.0 kg: must be positive"):
        validate(light)


def test_field_checks_speak_as_the_case_files_do():
    unit, check = field_check("main_bearing", "radius")
    assert unit == "m" and check(8e-3) is None
    assert check(0.1e-3) == "must be in [0.5, 500] mm (physical range)"
    assert check(-1.0) == "must be positive"
    assert field_check("crank", "pin_offset")[1](-1e-3) is None
    assert field_check("piston", "com_below_top")[1](-1e-3) == "must not be negative"
    assert field_check("numerics", "steps_per_cycle")[1](10**13) == \
        "must be a whole number below 10^12"
    assert field_check("numerics", "piston_grid")[1]((6, 20)) == \
        "needs an even number of circumferential nodes, at least 8"
