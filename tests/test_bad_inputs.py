"""Issue 11's examples, one regression test each: every bad input is one clear error line
naming the field, before any work; no traceback; nothing meaningless accepted.

The commands run in-process (:func:`crankfilm.cli.harness.invoke`), which also records
whether the real work (a solver, a sweep's computation) started.
"""

from __future__ import annotations

import os

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from crankfilm.cli.harness import invoke
from crankfilm.config import baseline_text, load_case
from crankfilm.errors import CaseError, InputError, SolverError

COARSE = ["--set", "numerics.piston_grid=16x4", "--set", "numerics.bearing_grid=16x4",
          "--set", "numerics.steps_per_cycle=36", "--set", "numerics.max_cycles=2"]
SIZES = ["--radius", "8mm", "--length", "19.5mm", "--clearance", "11um",
         "--viscosity", "5 mPa*s", "--speed", "3570rpm"]
FAST = ["--grid", "36x12", "--steps", "90"]


def refused(args: list[str], *words: str, code: int = 2) -> str:
    """Run ``crankfilm ARGS``; assert a clean refusal before any work; return stderr."""
    r = invoke(args, timeout_s=60, watch_work=True)
    assert not r.hung
    assert r.code == code, (r.code, r.out, r.err)
    assert "Traceback" not in r.err and "failed unexpectedly" not in r.err, r.err
    assert r.err.startswith("error: "), r.err
    assert not r.started, f"work started before the error: {r.err}"
    for w in words:
        assert w in r.err, (w, r.err)
    return r.err


def problem(*overrides: str) -> dict[str, str]:
    with pytest.raises(CaseError) as info:
        load_case(None, list(overrides))
    return {p.field: p.why for p in info.value.problems}


@pytest.fixture
def table(tmp_path):
    p = tmp_path / "loads.csv"
    p.write_text("crank_angle_deg,F_x_N,F_y_N\n" + "".join(f"{a},100,-500\n"
                                                           for a in range(0, 360, 30)))
    return p


# --- checkable before the work: refused before it -------------------------------------


def test_piston_grid_too_coarse_for_the_film_solver_is_refused_by_validation():
    refused(["piston", "--set", "numerics.piston_grid=6x4"], "numerics.piston_grid = 6x4",
            "even number of circumferential nodes")


def test_infinite_crankshaft_mass_is_refused_by_validation():
    refused(["run", "--set", "crankshaft.mass=inf kg"], "crankshaft.mass = inf kg",
            "not a finite number")


# --- accepted although meaningless ------------------------------------------------------


@pytest.mark.parametrize("value", ["∞ um", "{'a': 1} um"])
def test_clearance_that_is_no_number_is_refused(value):
    assert "piston.clearance" in problem(f"piston.clearance={value}")


def test_speed_in_hertz_is_refused_by_case_files_and_both_journal_commands(tmp_path, table):
    assert "angular unit" in problem("operating.speed=60 Hz")["operating.speed"]
    dims = [*SIZES[:-1], "60 Hz"]
    refused(["bearing", *dims, "--load", "800N"], "--speed = 60 Hz", "angular unit")
    refused(["orbit", str(table), *dims, *FAST], "--speed = 60 Hz", "angular unit")


def test_tiny_length_to_diameter_ratio_is_refused():
    refused(["bearing", "--l-over-d", "1e-9", "--eccentricity", "0.5"], "--l-over-d",
            "[0.05, 4]")


def test_skirt_longer_than_the_bore_is_refused():
    refused(["piston", "--set", "piston.skirt_length=200 mm"], "piston.skirt_length",
            "must fit in the bore")


def test_eccentricity_ratio_of_one_or_more_is_a_collapse_not_a_result():
    from crankfilm.results.diagnose import check_summary

    with pytest.raises(SolverError, match="piston.max_eccentricity_ratio = 1.99.*collapse"):
        check_summary({"converged": True, "piston": {"max_eccentricity_ratio": 1.99}})
    check_summary({"piston": {"max_eccentricity_ratio": 0.9},
                   "main_bearing": {"power_W": float("nan")},  # not computed: all NaN
                   "stability": {"piston": 0.5, "shaft": float("nan")}})  # NaN: n/a
    with pytest.raises(SolverError, match="piston.power_W = nan"):
        check_summary({"piston": {"max_eccentricity_ratio": 0.9, "power_W": float("nan")}})


def test_rough_film_beyond_unit_eccentricity_is_asperity_contact_not_a_collapse():
    """A rough film (its section has a film parameter) may close its nominal gap: an
    eccentricity ratio above 1 is the asperities carrying the load; its limit is
    h/σ > MIN_FILM_PARAMETER (-3), not |e|/C < 1."""
    from crankfilm.constants import MIN_FILM_PARAMETER
    from crankfilm.results.diagnose import check_summary

    check_summary({"piston": {"max_eccentricity_ratio": 1.2, "min_film_parameter": -0.8}})
    with pytest.raises(SolverError, match="piston.min_film_parameter = -3.*collapse"):
        check_summary({"piston": {"max_eccentricity_ratio": 1.4,
                                  "min_film_parameter": MIN_FILM_PARAMETER}})
    # smooth: the film parameter is None (null) and |e|/C >= 1 stays a collapse
    with pytest.raises(SolverError, match="main_bearing.max_eccentricity_ratio = 1.01"):
        check_summary({"main_bearing": {"max_eccentricity_ratio": 1.01,
                                        "min_film_parameter": None}})


# --- errors that name the input ---------------------------------------------------------


def test_huge_viscosity_names_the_viscosity():
    refused(["bearing", *SIZES[:6], "--viscosity", "1e300 mPa*s", "--speed", "3570rpm",
             "--load", "800N"], "--viscosity = 1e300 mPa*s", "physical range")


def test_piston_collapse_names_the_input_most_likely_responsible():
    # The film collapse is smooth physics: the case's default skirt is rough, and there
    # the asperities carry the side load at this viscosity (h/σ about 1, no collapse).
    r = invoke(["piston", *COARSE, "--set", "oil.viscosity=0.05 mPa*s", "--set",
                "numerics.max_cycles=4", "--set", "piston.roughness=0 um"], timeout_s=120)
    assert r.code == 2 and "Traceback" not in r.err
    assert "crank angle" in r.err and "collapse" in r.err
    assert "oil.viscosity = 0.05 mPa*s" in r.err and "piston.clearance" in r.err


def test_bearing_collapse_hint_gives_the_capacity_in_newtons():
    from crankfilm.dynamics.journal import FilmCollapseError
    from crankfilm.results.diagnose import explain

    case = load_case(None, ["numerics.bearing_grid=36x12"])
    exc = explain(case, FilmCollapseError("main_bearing", 123.0, 1e-7, 2.2e-7, 11e-6))
    text = str(exc)
    assert "crank angle 123.0 deg" in text
    assert "at oil.viscosity = 5 mPa*s" in text and "at most about" in text and " N " in text


# --- a sweep too large to start ---------------------------------------------------------


def test_million_case_sweep_is_refused_at_once(tmp_path):
    values = ", ".join(f'"{1 + i / 100:.2f} mPa*s"' for i in range(100))
    masses = ", ".join(f'"{20 + i / 10:.1f} g"' for i in range(100))
    rods = ", ".join(f'"{20 + i / 10:.1f} g"' for i in range(100))
    p = tmp_path / "big.toml"
    p.write_text(f'[vary]\n"oil.viscosity" = [{values}]\n"piston.mass" = [{masses}]\n'
                 f'"rod.mass" = [{rods}]\n')
    refused(["sweep", str(p), "--out", str(tmp_path / "o")], "1000000 cases",
            "too many cases")


def test_million_case_sweep_is_refused_before_any_case_is_built(monkeypatch):
    """"At once" means on the count alone, not after validating a million cases (which
    would take hours): each of the 300 values is checked on its own, no combination."""
    from crankfilm.studies import spec

    built = []
    monkeypatch.setattr(spec, "_probe", lambda *a: built.append(a) or (None, []))
    values = [f"{1 + i / 100:.2f} mPa*s" for i in range(100)]
    masses = [f"{20 + i / 10:.1f} g" for i in range(100)]
    raw = {"vary": {"oil.viscosity": values, "piston.mass": masses, "rod.mass": masses}}
    with pytest.raises(InputError, match="too many cases"):
        spec.parse_sweep(raw)
    assert len(built) < 400  # the 300 values (and the base case), not 10^6 combinations


# --- the tracebacks, by cause -----------------------------------------------------------


@pytest.mark.parametrize("field", [
    "crankshaft.pin_height", "main_bearing.height", "sub_bearing.height", "crank.pin_offset",
    "eccentric_masses.crank.height", "piston.mass", "oil.viscosity"])
def test_nan_is_refused_in_every_field(field):
    unit = {"piston.mass": "g", "oil.viscosity": "mPa*s"}.get(field, "mm")
    assert problem(f"{field}=nan {unit}")[field] == "not a finite number"


def test_infinite_piston_mass_is_refused():
    assert problem("piston.mass=inf g") == {"piston.mass": "not a finite number"}


def test_nan_angle_of_an_eccentric_mass_is_refused():
    assert problem("eccentric_masses.balancer.angle=nan deg") == {
        "eccentric_masses.balancer.angle": "not a finite number"}


@pytest.mark.parametrize("text", ["5 um" * 2000, "um*10**400", "(19.5 mm"])
def test_quantity_text_that_once_crashed_the_parser_is_refused(text):
    found = problem(f"piston.clearance={text}")
    assert "not a quantity" in found["piston.clearance"]


@pytest.mark.parametrize(("option", "value"), [("--radius", "1e300 mm"),
                                               ("--length", "1e-300 mm")])
def test_extreme_journal_sizes_are_refused(option, value):
    dims = dict(zip(SIZES[::2], SIZES[1::2], strict=True)) | {"--load": "800N", option: value}
    refused(["bearing", *[x for kv in dims.items() for x in kv]], f"{option} = {value}",
            "physical range")


def test_tiny_eccentricity_is_refused():
    refused(["bearing", "--l-over-d", "0.5", "--eccentricity", "1e-300"], "--eccentricity")


@pytest.mark.parametrize("encoding", ["utf-16", "latin-1", "binary"])
def test_case_file_that_is_not_utf8_names_the_file(tmp_path, encoding):
    p = tmp_path / f"{encoding}.toml"
    text = "# café\n" + baseline_text()
    p.write_bytes(bytes(range(256)) * 8 if encoding == "binary" else text.encode(encoding))
    refused(["case", "show", str(p)], f"CASE = {p}")


def test_binary_sweep_file_and_base_name_the_file(tmp_path):
    garbage = bytes(range(256)) * 8
    (tmp_path / "sweep.toml").write_bytes(garbage)
    refused(["sweep", str(tmp_path / "sweep.toml")], "SWEEP", "not a text file")
    (tmp_path / "base.toml").write_bytes(garbage)
    s = tmp_path / "s.toml"
    s.write_text('base = "base.toml"\n[vary]\n"oil.viscosity" = ["5 mPa*s"]\n')
    refused(["sweep", str(s)], "base = ", "not a text file")


def test_deeply_nested_toml_is_a_clean_error(tmp_path):
    # tomllib recurses once per level: 5000 nested arrays exceed Python's recursion limit.
    (tmp_path / "deep.toml").write_text("a = " + "[" * 5000 + "]" * 5000 + "\n")
    refused(["case", "show", str(tmp_path / "deep.toml")], "CASE", "nested too deeply")
    (tmp_path / "s.toml").write_text("vary = " + "[" * 5000 + "]" * 5000 + "\n")
    refused(["sweep", str(tmp_path / "s.toml")], "SWEEP", "nested too deeply")


def test_very_long_file_name_is_a_clean_error(tmp_path):
    refused(["case", "show", str(tmp_path / ("x" * 300 + ".toml"))], "CASE", "too long")


def _bad_outs(tmp_path) -> list[tuple[str, str]]:
    f = tmp_path / "file"
    f.write_text("x")
    outs = [(str(f), "not a directory"), (str(f / "sub"), "which is a file"),
            ("/dev/null", "not a directory"), (str(tmp_path / ("z" * 300)), "longer than"),
            ("/proc/crankfilm-out", "/proc/crankfilm-out")]  # read-only: no room, no write
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    if os.geteuid() != 0:  # root writes into read-only directories
        outs.append((str(ro / "out"), "permission denied"))
    return outs


@pytest.mark.parametrize("command", ["piston", "loads", "run", "sweep", "reproduce"])
def test_bad_output_directory_is_refused_before_any_work(tmp_path, command):
    sweep = tmp_path / "s.toml"
    sweep.write_text('[vary]\n"oil.viscosity" = ["5 mPa*s"]\n')
    pre = {"piston": ["piston", *COARSE], "loads": ["loads"], "run": ["run", *COARSE],
           "sweep": ["sweep", str(sweep), "--job", "piston"],
           "reproduce": ["reproduce", "--quick"]}[command]
    for out, why in _bad_outs(tmp_path):
        refused([*pre, "--out", out], "--out", why)


def test_grid_of_ten_billion_nodes_is_refused_before_allocating():
    refused(["bearing", "--l-over-d", "0.5", "--eccentricity", "0.5", "--grid",
             "100000x100000"], "--grid", "too large", "of memory")


def test_billion_steps_per_cycle_are_refused_before_allocating():
    why = problem("numerics.steps_per_cycle=1000000000")["numerics.steps_per_cycle"]
    assert "too large" in why and "of memory" in why


def test_a_run_too_large_names_the_field_whose_cost_term_dominates():
    """The field named is the one that makes the run too large (its cost term grew most
    over the baseline run's), with its value as written: a long piston grid once read
    ``numerics.bearing_grid = 72x24``."""
    table = {("numerics.piston_grid=100000x4",): ("numerics.piston_grid", "100000x4"),
             ("numerics.bearing_grid=400x100",): ("numerics.bearing_grid", "400x100"),
             ("numerics.steps_per_cycle=200000",): ("numerics.steps_per_cycle", "200000"),
             ("numerics.max_cycles=100000",): ("numerics.max_cycles", "100000"),
             # combinations: the dominant term is blamed, not the first field
             ("numerics.piston_grid=400x80", "numerics.steps_per_cycle=2000"):
                 ("numerics.piston_grid", "400x80"),
             ("numerics.bearing_grid=300x80", "numerics.max_cycles=200"):
                 ("numerics.bearing_grid", "300x80"),
             ("numerics.steps_per_cycle=20000", "numerics.max_cycles=300"):
                 ("numerics.steps_per_cycle", "20000"),
             ("numerics.steps_per_cycle=2000", "numerics.max_cycles=3000"):
                 ("numerics.max_cycles", "3000"),
             # memory (the history of steps x cycles): the factor that grew more
             ("numerics.steps_per_cycle=1000000000",): ("numerics.steps_per_cycle",
                                                        "1000000000"),
             ("numerics.max_cycles=100000000",): ("numerics.max_cycles", "100000000")}
    wrong = {}
    for overrides, culprit in table.items():
        with pytest.raises(CaseError) as info:
            load_case(None, list(overrides))
        found = [(p.field, str(p.value)) for p in info.value.problems if "too large" in p.why]
        if found != [culprit]:
            wrong[overrides] = found
    assert not wrong, wrong


@settings(derandomize=True, database=None, deadline=None, max_examples=60)
@given(st.one_of(
    st.tuples(st.just("piston_grid"), st.integers(5000, 50000).map(lambda n: f"{2 * n}x8")),
    st.tuples(st.just("bearing_grid"), st.integers(150, 1000).map(lambda n: f"{2 * n}x120")),
    st.tuples(st.just("steps_per_cycle"), st.integers(200_000, 10**10).map(str)),
    st.tuples(st.just("max_cycles"), st.integers(100_000, 10**9).map(str))))
def test_a_run_made_too_large_by_one_field_names_that_field(grown):
    name, value = grown
    with pytest.raises(CaseError) as info:
        load_case(None, [f"numerics.{name}={value}"])
    assert [(p.field, p.value) for p in info.value.problems] == [(f"numerics.{name}", value)]
    assert "too large" in info.value.problems[0].why


def test_quantities_of_the_wrong_dimension_are_refused_by_every_path(tmp_path, table):
    """Issue 21: pint takes radians for pure numbers, so ``35 g*rad`` was a mass."""
    refused(["case", "show", "--set", "piston.mass=35 g*rad"],
            "piston.mass = 35 g*rad: not a mass: g*rad is angle·mass")
    case = tmp_path / "c.toml"
    case.write_text(baseline_text().replace('length = "36.0 mm"', 'length = "36.0 mm/deg"', 1))
    refused(["loads", str(case), "--out", str(tmp_path / "o")],
            "rod.length = 36.0 mm/deg: not a length")
    sweep = tmp_path / "s.toml"
    sweep.write_text('[vary]\n"piston.clearance" = ["4 um", "4 um*rev"]\n')
    refused(["sweep", str(sweep), "--out", str(tmp_path / "so")],
            "vary.piston.clearance = 4 um*rev: not a length")
    refused(["orbit", str(table), *SIZES[:6], "--viscosity", "5 mPa*s*deg", *SIZES[8:],
             *FAST], "--viscosity = 5 mPa*s*deg: not a viscosity")


def test_allow_large_lifts_the_time_limit_but_not_the_memory_limit():
    refused(["case", "show", "--set", "numerics.steps_per_cycle=200000"], "--allow-large")
    r = invoke(["case", "show", "--set", "numerics.steps_per_cycle=200000", "--allow-large"])
    assert r.code == 0 and "steps_per_cycle = 200000" in r.out
    refused(["--allow-large", "case", "show", "--set",
             "numerics.steps_per_cycle=1000000000"], "of memory")


def test_sweep_case_too_large_for_memory_is_refused_before_any_worker_runs(tmp_path):
    p = tmp_path / "s.toml"
    p.write_text('[vary]\n"numerics.piston_grid" = ["36x20", "100000x100000"]\n')
    refused(["sweep", str(p), "--out", str(tmp_path / "o")], "numerics.piston_grid",
            "too large")


def test_unsupported_scheduler_protocol_is_a_clean_error(tmp_path):
    p = tmp_path / "s.toml"
    p.write_text('[vary]\n"oil.viscosity" = ["5 mPa*s"]\n')
    refused(["sweep", str(p), "--scheduler", "ucx://host:8786"], "--scheduler",
            "not supported")


def test_case_new_on_a_directory_is_refused(tmp_path):
    (tmp_path / "d.toml").mkdir()
    refused(["case", "new", str(tmp_path / "d.toml"), "--force"], "NAME", "is a directory")


def test_run_checks_its_output_directory_before_simulating(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    refused(["run", "--out", str(f)], "--out", "not a directory")  # before the simulation


def test_one_clearance_limit_for_case_files_and_the_command_line(table):
    from crankfilm.config import MAX_CLEARANCE_RATIO

    # 0.2 mm on an 8 mm journal: C/R = 0.025, over the one limit of 0.01.
    assert MAX_CLEARANCE_RATIO == 0.01
    assert "small against the radius" in problem(
        "main_bearing.clearance=0.2 mm")["main_bearing.clearance"]
    dims = [*SIZES[:4], "--clearance", "0.2 mm", *SIZES[6:]]
    refused(["bearing", *dims, "--load", "800N"], "--clearance", "small against the radius")
    refused(["orbit", str(table), *dims, *FAST], "--clearance", "small against the radius")


def test_strict_quantity_errors_name_the_option():
    with pytest.raises(InputError, match=r"^--mass = 1e999 kg: not a finite"):
        from crankfilm.config.quantity import parse_quantity

        parse_quantity("1e999 kg", "kg", "--mass")
