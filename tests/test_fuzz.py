"""Fuzzing the inputs (hypothesis, derandomized: the same examples every CI run).

Five strategies, 670 examples in all: case-file values of every field (any TOML type),
``--set`` on the command line, the ``bearing`` and ``orbit`` options, load tables, and
sweep files. Each example must end in one of two ways:

- a refusal: no traceback, exit status 2 (or an InputError / CaseError), every problem
  naming its field;
- a success with finite outputs only, for an input an independent check also accepts
  (nothing accepted that validation should refuse).
"""

from __future__ import annotations

import json
import math
import re
import tomllib
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from crankfilm.cli.harness import invoke
from crankfilm.config import SECTIONS, baseline_text, load_case
from crankfilm.config.quantity import MAX_LENGTH
from crankfilm.errors import CaseError, InputError

FUZZ = settings(derandomize=True, database=None, deadline=None, print_blob=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                       HealthCheck.function_scoped_fixture,
                                       HealthCheck.filter_too_much])

UNITS = ["mm", "um", "µm", "m", "g", "kg", "mPa*s", "Pa*s", "Pa s", "rpm", "rev/s", "rad/s",
         "Hz", "1/s", "deg", "rad", "°", "MPa", "bar", "degC", "K", "kg*m^2", "kg*m**2",
         "kg*m", "N", "s", "furlong", "", "mm*10**400", "(mm", "mm)", "__class__", "um um"]
NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(-10**30, 10**30).map(str),
    st.sampled_from(["nan", "inf", "-inf", "∞", "1e400", "1e-400", "0", "-0", "1e300",
                     "1e-300", ".5", "5.", "0x10", "1_000", "5,5", "{'a': 1}", "(19.5",
                     "2**8", "1e5" * 30, "٧٢"]),
)
QUANTITY = st.one_of(
    st.builds(lambda n, s, u: f"{n}{s}{u}", NUMBERS, st.sampled_from(["", " ", "  ", "\t"]),
              st.sampled_from(UNITS)),
    st.builds(lambda q, k: q * k, st.sampled_from(["5 um", "1 mm"]), st.integers(1, 3000)),
    st.text(max_size=30),
)
#: Every case field as (dotted path for --set, section in the file, field name, kind).
FIELDS = [(("eccentric_masses.balancer." if s == "eccentric_masses" else f"{s}.") + f.name,
           s, f.name, f.metadata["kind"])
          for s, cls in SECTIONS.items() for f in cls.__dataclass_fields__.values()]
FIELD_NAMES = {p for p, *_ in FIELDS} | {f"eccentric_masses.crank.{n}" for _, s, n, _ in FIELDS
                                        if s == "eccentric_masses"} | set(SECTIONS)
# What a strict quantity text looks like, written independently of crankfilm.config.quantity.
STRICT = re.compile(r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*([A-Za-zµ°][\w*/^ °µ]*)?\s*$")


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf") if math.isinf(v) \
            else repr(v)
    if isinstance(v, int | str):
        return json.dumps(v) if isinstance(v, str) else str(v)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return "{" + ", ".join(f"k{i} = {_toml_value(x)}" for i, x in enumerate(v.values())) + "}"


TOML_VALUES = st.one_of(
    QUANTITY, st.integers(-10**20, 10**20), st.floats(), st.booleans(),
    st.lists(st.integers(0, 9), max_size=3), st.dictionaries(st.text("ab", min_size=1,
                                                                     max_size=2),
                                                             st.integers(), max_size=2),
)


def _problem_names_a_field(p: InputError) -> bool:
    head = p.field.split(".")[0]
    return head in SECTIONS or p.field in ("name", "CASE")


def _assert_case_sound(case) -> None:
    for section in SECTIONS:
        objs = getattr(case, section)
        for o in objs if section == "eccentric_masses" else [objs]:
            for f in o.__dataclass_fields__.values():
                v = getattr(o, f.name)
                if isinstance(v, float):
                    assert math.isfinite(v), (section, f.name, v)
                    check = f.metadata.get("check")
                    assert check is None or check(v) is None, (section, f.name, v)
    n = case.numerics
    for g in (n.piston_grid, n.bearing_grid):
        assert g[0] % 2 == 0 and g[0] >= 8 and g[1] >= 4
    assert case.piston.skirt_length <= case.piston.bore_length
    for film in (case.piston, case.main_bearing, case.sub_bearing):
        assert 0.0 <= film.roughness < film.clearance
    p = case.piston
    assert p.crown_position is None or 0.0 <= p.crown_position <= p.skirt_length
    assert max(p.crown_height, abs(p.taper), p.ovality) <= 5.0 * p.clearance * (1 + 1e-12)


# --------------------------------------------------------------------------------------
# 1. the case schema: any TOML value in any field (200)


@settings(FUZZ, max_examples=200)
@given(field=st.sampled_from(FIELDS), value=TOML_VALUES)
def test_fuzz_case_file_values_are_refused_by_field_or_accepted_sound(tmp_path, field, value):
    _, section, name, kind = field
    text = baseline_text()
    line = f"{name} = {_toml_value(value)}"
    header = "[[eccentric_masses]]" if section == "eccentric_masses" else f"[{section}]"
    start = text.index(header)
    end = text.find("\n[", start + len(header))
    end = end if end > 0 else len(text)
    body = text[start:end]
    old = re.search(rf"^{name} = .*$", body, flags=re.MULTILINE)
    body = body.replace(old.group(0), line, 1) if old else body.rstrip() + f"\n{line}\n"
    path = tmp_path / "fuzz.toml"
    path.write_text(text[:start] + body + text[end:], encoding="utf-8")
    try:
        case = load_case(path)
    except CaseError as exc:
        assert exc.problems and all(_problem_names_a_field(p) for p in exc.problems), exc
        assert all("\n" not in str(p) for p in exc.problems)
        return
    except InputError as exc:  # the file as a whole (a TOML error)
        assert exc.field == "CASE"
        return
    if kind == "quantity" and isinstance(value, str):
        assert STRICT.match(value) and len(value) <= MAX_LENGTH, value
        assert not re.search(r"nan|inf|∞", value, flags=re.IGNORECASE)
    if kind == "quantity":
        assert not isinstance(value, bool | list | dict)
    _assert_case_sound(case)


# --------------------------------------------------------------------------------------
# 2. --set on the command line (150)


@settings(FUZZ, max_examples=150)
@given(key=st.one_of(st.sampled_from([p for p, *_ in FIELDS]), st.text(max_size=20)),
       value=QUANTITY, sep=st.sampled_from(["=", "==", " = ", ":"]))
def test_fuzz_set_option_never_crashes_and_names_the_field(key, value, sep):
    r = invoke(["case", "show", "--set", f"{key}{sep}{value}"], timeout_s=60)
    assert not r.hung and "Traceback" not in r.err and "failed unexpectedly" not in r.err
    if r.code == 0:
        raw = tomllib.loads(r.out)
        _assert_case_sound(load_case(None, [f"{key}{sep}{value}"]))
        assert raw["name"]
        return
    assert r.code == 2, (r.code, r.err)
    lines = [ln.strip() for ln in r.err.splitlines()[1:]] or [r.err[len("error: "):]]
    for ln in lines:
        assert re.match(r"^(--set|[\w.]+(\[\d+\][\w.]*)?) = ", ln), ln  # feeds[1].width


# --------------------------------------------------------------------------------------
# 3. the bearing and orbit options (100 + 40)

BEARING_OPTS = {"--radius": ["8mm", "1e300 mm", "nan mm", "0.1 mm", "8"],
                "--length": ["19.5mm", "1e-300 mm", "0 mm", "19.5 s"],
                "--clearance": ["11um", "0.2 mm", "-1 um", "inf um"],
                "--viscosity": ["5 mPa*s", "1e300 mPa*s", "5", "1e-300 Pa*s"],
                "--speed": ["3570rpm", "60 Hz", "3570", "0 rpm"],
                "--load": ["800N", "1e300 N", "nan N", "0 N", "5e4 N"]}


def _json_finite(text: str) -> None:
    out = json.loads(text)
    for v in out.values():
        if isinstance(v, float):
            assert math.isfinite(v), out


@settings(FUZZ, max_examples=100)
@given(dimensional=st.booleans(), picks=st.fixed_dictionaries(
    {k: st.one_of(st.sampled_from(v), QUANTITY) for k, v in BEARING_OPTS.items()}),
       l_over_d=st.one_of(st.floats(), st.sampled_from([0.5, 1.0, 1e-9, 4.0])).map(repr),
       eps=st.one_of(st.floats(), st.sampled_from([0.5, 0.9, 1e-300, 0.999])).map(repr),
       grid=st.sampled_from(["24x8", "6x4", "100000x100000", "24by8", "٢٤x8"]))
def test_fuzz_bearing_options(dimensional, picks, l_over_d, eps, grid):
    if dimensional:
        args = ["bearing", *[x for kv in picks.items() for x in kv]]
    else:
        args = ["bearing", "--l-over-d", l_over_d, "--eccentricity", eps]
    r = invoke([*args, "--grid", grid, "--json"], timeout_s=120)
    assert not r.hung and "Traceback" not in r.err and "failed unexpectedly" not in r.err
    if r.code == 0:
        _json_finite(r.out)
        assert grid == "24x8"
        return
    assert r.code == 2, r.err
    assert re.match(r"^error: --[\w-]+ = ", r.err), r.err


@pytest.fixture(scope="module")
def load_table(tmp_path_factory) -> Path:
    p = tmp_path_factory.mktemp("orbit") / "loads.csv"
    p.write_text("crank_angle_deg,F_x_N,F_y_N\n" + "".join(f"{a},100,-300\n"
                                                           for a in range(0, 360, 45)))
    return p


@settings(FUZZ, max_examples=40)
@given(opt=st.sampled_from(["--steps", "--max-cycles", "--tolerance", "--mass", "--grid",
                            "--speed", "--feed"]),
       value=st.one_of(QUANTITY, st.sampled_from(["36", "2", "0.5", "1e9", "0.2kg"])))
def test_fuzz_orbit_options(load_table, opt, value):
    opts = {"--radius": "8mm", "--length": "19.5mm", "--clearance": "11um",
            "--viscosity": "5 mPa*s", "--speed": "3570rpm", "--grid": "16x4",
            "--steps": "36", "--max-cycles": "3", "--tolerance": "0.5"}
    opts[opt] = value
    r = invoke(["orbit", str(load_table), *[x for kv in opts.items() for x in kv], "--json"],
               timeout_s=120)
    assert not r.hung and "Traceback" not in r.err and "failed unexpectedly" not in r.err
    if r.code == 0:
        _json_finite(r.out)
        return
    assert r.code == 2, r.err
    assert re.match(r"^error: (--[\w-]+|F_x_N, F_y_N) = ", r.err), r.err


# --------------------------------------------------------------------------------------
# 4. load tables (100)

CELL = st.one_of(st.floats().map(repr), st.integers(-400, 800).map(str),
                 st.sampled_from(["", "nan", "inf", "x", "1e400", " 5 "]))


@settings(FUZZ, max_examples=100)
@given(header=st.sampled_from(["crank_angle_deg,F_x_N,F_y_N", "F_y_N,crank_angle_deg,F_x_N",
                               "crank_angle_deg,F_x_N", "", "a,b,c"]),
       rows=st.lists(st.lists(CELL, min_size=0, max_size=4), max_size=12),
       sorted_angles=st.booleans())
def test_fuzz_load_tables(tmp_path, header, rows, sorted_angles):
    from crankfilm.config.tables import LOAD_COLUMNS, read_load_table
    from crankfilm.dynamics.orbit import LoadTable

    if sorted_angles:
        rows = [[str(10 * i), *r[1:]] for i, r in enumerate(rows)]
    path = tmp_path / "t.csv"
    path.write_text("\n".join([header, *(",".join(r) for r in rows)]) + "\n",
                    encoding="utf-8")
    try:
        t = LoadTable(*read_load_table(path))
    except InputError as exc:
        assert exc.field in ("LOADS", *LOAD_COLUMNS, "F_x_N, F_y_N"), exc
        return
    assert t.force.shape[0] >= 2 and t.force.shape[0] == t.crank_angle_deg.shape[0]
    assert all(math.isfinite(v) for v in t.force.ravel())
    assert all(b > a for a, b in zip(t.crank_angle_deg, t.crank_angle_deg[1:], strict=False))
    assert t.crank_angle_deg[-1] - t.crank_angle_deg[0] < 360.0


# --------------------------------------------------------------------------------------
# 5. sweep files (80)

SWEEP_FIELDS = ["piston.clearance", "oil.viscosity", "numerics.piston_grid", "rod.length",
                "eccentric_masses.balancer.angle", "numerics.bearing_model", "piston.nope",
                "nope.x", "piston.skirt_length", "piston.roughness"]
VALUES = st.one_of(QUANTITY, st.integers(-5, 400), st.floats(),
                   st.sampled_from(["4 um", "5 mPa*s", "24x8", "36 mm", "180 deg", "200 mm",
                                    "0.3 um", "0 um"]))


@settings(FUZZ, max_examples=80)
@given(raw=st.fixed_dictionaries({}, optional={
    "base": st.one_of(st.just("baseline"), st.text(max_size=8), st.integers()),
    "bearing_models": st.one_of(st.lists(st.sampled_from(["finite", "short", "long"]),
                                         max_size=3), st.integers()),
    "vary": st.one_of(st.dictionaries(st.sampled_from(SWEEP_FIELDS),
                                      st.lists(VALUES, max_size=3), max_size=2),
                      st.integers()),
    "set": st.dictionaries(st.sampled_from(SWEEP_FIELDS), VALUES, max_size=2),
    "junk": st.integers()}))
def test_fuzz_sweep_files(tmp_path, raw):
    from crankfilm.config import validate
    from crankfilm.studies.sweeps import SweepError, parse_sweep

    raw = dict(raw)
    try:
        spec = parse_sweep(raw, tmp_path, "fuzz")
    except SweepError as exc:
        assert exc.problems and all(p.field for p in exc.problems)
        return
    except InputError as exc:
        assert re.match(r"^[\w.\- :]+$", exc.field), exc.field
        return
    assert "junk" not in raw
    for sc in spec.cases:
        validate(sc.case)
        _assert_case_sound(sc.case)
