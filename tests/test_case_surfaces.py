"""Rough surfaces and the skirt profile in the case (issue 18): the fields, their ranges and
cross-field rules, and the adapters that make them the films' Roughness and SkirtProfile.

Until the films use them these parameters change no result; the tests check the case side
only: every bad value refused naming field, value and range before any work, σ = 0 the
smooth film (``surface=None``), E′ from the moduli or the override, and the round trips
through ``case new`` / ``case show`` and sweep files.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib

import pytest

from crankfilm import adapters
from crankfilm.cli.harness import invoke
from crankfilm.config import baseline_text, field_table, load_case
from crankfilm.constants import PATTERN_RATIO_RANGE
from crankfilm.errors import CaseError, InputError
from crankfilm.film.rough import Roughness, SkirtProfile, composite_modulus

BASE = load_case(None)
#: The surface fields every film has; the moduli are named after the film's two parts.
SURFACE = ("roughness", "asperity_density_radius", "asperity_ratio", "pattern_ratio",
           "composite_modulus", "boundary_friction")
PISTON_ONLY = ("skirt_modulus", "skirt_poisson_ratio", "bore_modulus", "bore_poisson_ratio",
               "crown_height", "crown_position", "taper", "ovality")
BEARING_ONLY = ("journal_modulus", "journal_poisson_ratio", "bushing_modulus",
                "bushing_poisson_ratio")


def problems(*overrides: str) -> dict[str, tuple[str, str]]:
    """``field -> (value as written, why)`` of every problem; fails if there is none."""
    with pytest.raises(CaseError) as info:
        load_case(None, list(overrides))
    return {p.field: (str(p.value), p.why) for p in info.value.problems}


# --- the fields and their defaults ------------------------------------------------------


def test_every_film_has_its_surface_fields_with_representative_defaults():
    rows = {(r["section"], r["field"]): r for r in field_table()}
    for film, own in (("piston", PISTON_ONLY), ("main_bearing", BEARING_ONLY),
                      ("sub_bearing", BEARING_ONLY)):
        for name in SURFACE + own:
            r = rows[film, name]
            assert r["source"] == "representative" and r["default"] and r["range"], r
    assert rows["piston", "roughness"]["default"] == '"0.3 um"'
    assert rows["piston", "roughness"]["range"] == "[0, 5] um"
    assert rows["piston", "pattern_ratio"]["range"] == "[1/9, 9]"
    assert rows["piston", "skirt_poisson_ratio"]["range"] == "[0, 0.5)"
    assert rows["piston", "boundary_friction"]["range"] == "[0, 1)"
    assert rows["piston", "composite_modulus"]["default"] == "from the moduli"
    assert rows["piston", "crown_position"]["default"] == "mid-skirt"
    assert rows["piston", "taper"]["range"] == "[-1000, 1000] um"
    assert rows["main_bearing", "journal_modulus"]["default"] == '"170 GPa"'


def test_baseline_surfaces_are_the_representative_values():
    p, b = BASE.piston, BASE.main_bearing
    assert (p.roughness, p.asperity_density_radius, p.asperity_ratio, p.pattern_ratio) == \
        pytest.approx((0.3e-6, 0.04, 1e-3, 1.0), rel=1e-12)
    assert (p.skirt_modulus, p.skirt_poisson_ratio, p.bore_modulus, p.bore_poisson_ratio) == \
        pytest.approx((110e9, 0.26, 110e9, 0.26), rel=1e-12)
    assert p.composite_modulus is None and p.boundary_friction == 0.1
    assert (p.crown_height, p.crown_position, p.taper, p.ovality) == (0.0, None, 0.0, 0.0)
    for b in (BASE.main_bearing, BASE.sub_bearing):
        assert (b.roughness, b.asperity_density_radius, b.asperity_ratio, b.pattern_ratio) == \
            pytest.approx((0.3e-6, 0.04, 1e-3, 1.0), rel=1e-12)
        assert (b.journal_modulus, b.journal_poisson_ratio, b.bushing_modulus,
                b.bushing_poisson_ratio) == pytest.approx((170e9, 0.28, 110e9, 0.26), rel=1e-12)
        assert b.composite_modulus is None and b.boundary_friction == 0.1


# --- bad values: field, value and range ---------------------------------------------------

BAD = [
    # (override, field, words of the reason)
    ("piston.roughness=-0.1 um", "must not be negative"),
    ("piston.roughness=6 um", "[0, 5] um"),
    ("piston.roughness=0.3 mm", "[0, 5] um"),
    ("piston.roughness=0.3 GPa", "wrong dimension"),
    ("piston.roughness=0.3", "needs a unit"),
    ("piston.asperity_density_radius=0", "[0.001, 0.5]"),
    ("piston.asperity_density_radius=2", "[0.001, 0.5]"),
    ("piston.asperity_density_radius=0.04 um", "wrong dimension"),
    ("piston.asperity_ratio=0", "[1e-05, 0.1]"),
    ("piston.asperity_ratio=0.5", "[1e-05, 0.1]"),
    ("piston.pattern_ratio=0.1", "[1/9, 9]"),
    ("piston.pattern_ratio=10", "[1/9, 9]"),
    ("piston.skirt_modulus=0 GPa", "must be positive"),
    ("piston.skirt_modulus=110 MPa", "[1, 1000] GPa"),
    ("piston.bore_modulus=2000 GPa", "[1, 1000] GPa"),
    ("piston.bore_modulus=110 mm", "wrong dimension"),
    ("piston.skirt_poisson_ratio=0.5", "[0, 0.5)"),
    ("piston.bore_poisson_ratio=-0.1", "[0, 0.5)"),
    ("piston.composite_modulus=-60 GPa", "must be positive"),
    ("piston.composite_modulus=0.5 GPa", "[1, 1000] GPa"),
    ("piston.boundary_friction=1", "[0, 1)"),
    ("piston.boundary_friction=-0.1", "[0, 1)"),
    ("piston.crown_height=-1 um", "must not be negative"),
    ("piston.crown_height=2 mm", "[0, 1000] um"),
    ("piston.crown_position=-1 mm", "must not be negative"),
    ("piston.crown_position=1 m", "[0, 500] mm"),
    ("piston.taper=-2 mm", "[-1000, 1000] um"),
    ("piston.ovality=-1 um", "must not be negative"),
    ("piston.ovality=nan um", "not a finite number"),
    ("main_bearing.roughness=-1 um", "must not be negative"),
    ("main_bearing.asperity_ratio=1", "[1e-05, 0.1]"),
    ("main_bearing.journal_modulus=1e4 GPa", "[1, 1000] GPa"),
    ("main_bearing.journal_poisson_ratio=0.7", "[0, 0.5)"),
    ("sub_bearing.bushing_modulus=0.1 GPa", "[1, 1000] GPa"),
    ("sub_bearing.bushing_poisson_ratio=0.5", "[0, 0.5)"),
    ("sub_bearing.pattern_ratio=9.5", "[1/9, 9]"),
    ("sub_bearing.composite_modulus=inf GPa", "not a finite number"),
    ("sub_bearing.boundary_friction=1.5", "[0, 1)"),
]


@pytest.mark.parametrize(("override", "words"), BAD, ids=[o for o, _ in BAD])
def test_bad_surface_value_is_refused_naming_field_value_and_range(override, words):
    field, value = override.split("=")
    found = problems(override)
    assert list(found) == [field], found
    shown, why = found[field]
    assert shown == value and words in why, (shown, why)


def test_bad_surface_value_on_the_command_line_is_one_line_before_any_work():
    r = invoke(["piston", "--set", "piston.asperity_ratio=0.5"], timeout_s=60, watch_work=True)
    assert r.code == 2 and not r.started, r.err
    assert "piston.asperity_ratio = 0.5: must be in [1e-05, 0.1]" in r.err
    assert "Traceback" not in r.err


@pytest.mark.parametrize("film", ["piston", "main_bearing", "sub_bearing"])
def test_roughness_must_be_below_the_clearance(film):
    found = problems(f"{film}.clearance=4 um", f"{film}.roughness=4 um")
    assert list(found) == [f"{film}.roughness"], found
    assert found[f"{film}.roughness"] == ("4 um", f"must be below the clearance: {film}."
                                          "clearance = 4 um (at σ >= C the surfaces touch "
                                          "all round even when centred)")
    # just below: a (very) rough film
    load_case(None, [f"{film}.clearance=4 um", f"{film}.roughness=3.9 um"])


@pytest.mark.parametrize(("name", "value"), [("crown_height", "21 um"), ("taper", "-21 um"),
                                             ("ovality", "0.021 mm")])
def test_skirt_profile_is_at_most_five_clearances_deep(name, value):
    found = problems(f"piston.{name}={value}")
    assert list(found) == [f"piston.{name}"], found
    assert found[f"piston.{name}"] == (value, found[f"piston.{name}"][1])
    assert "5 x piston.clearance = 20 um" in found[f"piston.{name}"][1]
    load_case(None, [f"piston.{name}={value.replace('21', '20')}"])
    # the limit follows the clearance
    load_case(None, ["piston.clearance=5 um", f"piston.{name}={value}"])


def test_crown_must_lie_on_the_skirt():
    found = problems("piston.crown_position=21 mm")
    assert found == {"piston.crown_position": (
        "21 mm", "must lie on the skirt, within skirt_length = 20 mm")}
    assert load_case(None, ["piston.crown_position=20 mm"]).piston.crown_position == 0.02
    assert load_case(None, ["piston.crown_position=0 mm"]).piston.crown_position == 0.0


def test_every_surface_problem_is_listed_at_once():
    found = problems("piston.roughness=5 um", "piston.pattern_ratio=20",
                     "main_bearing.journal_poisson_ratio=0.5", "piston.crown_position=25 mm")
    assert set(found) == {"piston.roughness", "piston.pattern_ratio",
                          "main_bearing.journal_poisson_ratio", "piston.crown_position"}


# --- the adapters -------------------------------------------------------------------------


def test_zero_roughness_is_the_smooth_film_exactly():
    case = load_case(None, ["piston.roughness=0 um", "main_bearing.roughness=0 um",
                            "sub_bearing.roughness=0 um"])
    assert adapters.piston_surface(case) is None
    assert adapters.piston_params(case).surface is None
    assert adapters.piston_params(case).profile is None
    shaft = adapters.shaft_params(case)
    assert [b.bearing.surface for b in shaft.bearings] == [None, None]
    # the other surface fields are then ignored
    again = load_case(None, ["piston.roughness=0 um", "piston.boundary_friction=0.5"])
    assert adapters.piston_params(again) == adapters.piston_params(case)


def test_piston_surface_takes_e_prime_from_the_moduli():
    case = load_case(None, ["piston.roughness=0.2 um", "piston.skirt_modulus=70 GPa",
                            "piston.skirt_poisson_ratio=0.33", "piston.asperity_ratio=0.002",
                            "piston.asperity_density_radius=0.05", "piston.pattern_ratio=6",
                            "piston.boundary_friction=0.12"])
    s = adapters.piston_params(case).surface
    e = 1.0 / ((1 - 0.33**2) / 70e9 + (1 - 0.26**2) / 110e9)
    assert s.modulus == pytest.approx(e, rel=1e-12)
    assert s == Roughness(sigma=s.sigma, density_radius=0.05, asperity_ratio=0.002,
                          pattern_ratio=6.0, modulus=s.modulus, boundary_friction=0.12)
    assert s.sigma == pytest.approx(0.2e-6, rel=1e-12) and s.variance_ratio == 0.0
    # the baseline's cast iron pair: E' = E / (2 (1 - nu^2)) = 59.4 GPa
    base = adapters.piston_surface(BASE)
    assert base.modulus == pytest.approx(110e9 / (2 * (1 - 0.26**2)), rel=1e-12)


def test_composite_modulus_overrides_the_moduli():
    case = load_case(None, ["piston.composite_modulus=80 GPa",
                            "main_bearing.composite_modulus=95 GPa"])
    assert adapters.piston_surface(case).modulus == pytest.approx(80e9, rel=1e-12)
    main, sub = (b.bearing.surface for b in adapters.shaft_params(case).bearings)
    assert main.modulus == pytest.approx(95e9, rel=1e-12)
    assert sub.modulus == pytest.approx(composite_modulus(170e9, 0.28, 110e9, 0.26), rel=1e-12)


def test_each_bearing_gets_its_own_surfaces():
    case = load_case(None, ["main_bearing.roughness=0.5 um", "sub_bearing.roughness=0 um",
                            "main_bearing.boundary_friction=0.15"])
    main, sub = adapters.shaft_params(case).bearings
    assert main.bearing == adapters.journal_bearing(case.main_bearing)
    assert (main.bearing.radius, main.bearing.length, main.bearing.clearance) == (
        case.main_bearing.radius, case.main_bearing.length, case.main_bearing.clearance)
    assert main.bearing.surface.sigma == pytest.approx(0.5e-6, rel=1e-12)
    assert main.bearing.surface.boundary_friction == 0.15
    assert main.bearing.surface.modulus == pytest.approx(
        composite_modulus(170e9, 0.28, 110e9, 0.26), rel=1e-12)
    assert sub.bearing.surface is None
    # the steady-bearing hint of a collapse builds the same bearing
    assert adapters.bearing_surface(case.sub_bearing) is None


def test_pattern_ratio_written_to_ten_digits_stays_in_the_tables():
    case = load_case(None, ["piston.pattern_ratio=0.1111111111"])
    assert adapters.piston_surface(case).pattern_ratio == PATTERN_RATIO_RANGE[0]
    assert adapters.piston_surface(load_case(None, ["piston.pattern_ratio=9"])
                                   ).pattern_ratio == 9.0


def test_straight_skirt_has_no_profile_and_a_barrel_is_centred_by_default():
    assert adapters.piston_params(BASE).profile is None
    barrel = load_case(None, ["piston.crown_height=3 um"])
    assert adapters.piston_params(barrel).profile == SkirtProfile(
        crown_height=3e-6, crown_position=0.01, taper=0.0, ovality=0.0, skirt_length=0.02)
    full = load_case(None, ["piston.crown_height=2 um", "piston.crown_position=6 mm",
                            "piston.taper=-1.5 um", "piston.ovality=4 um"])
    prof = adapters.skirt_profile(full)
    assert (prof.crown_height, prof.crown_position, prof.taper, prof.ovality,
            prof.skirt_length) == pytest.approx((2e-6, 6e-3, -1.5e-6, 4e-6, 0.02), rel=1e-12)
    assert not prof.straight
    # a crown position alone is no profile
    assert adapters.skirt_profile(load_case(None, ["piston.crown_position=5 mm"])) is None


# --- round trips: case new, case show, sweep files ---------------------------------------


def test_case_new_and_case_show_carry_the_surface_fields(tmp_path):
    path = tmp_path / "rough.toml"
    r = invoke(["case", "new", str(path)])
    assert r.code == 0, r.err
    text = path.read_text()
    for line in ('roughness = "0.3 um"', "asperity_density_radius = 0.04",
                 'skirt_modulus = "110 GPa"', 'journal_modulus = "170 GPa"',
                 'crown_height = "0 um"', "# composite_modulus = ", "# crown_position = "):
        assert line in text, line
    assert load_case(path) == dataclasses.replace(BASE, name="rough")
    sets = ["piston.roughness=0.25 um", "piston.composite_modulus=75 GPa",
            "piston.crown_height=2 um", "piston.crown_position=7 mm", "piston.taper=-1 um",
            "sub_bearing.pattern_ratio=0.5", "main_bearing.bushing_poisson_ratio=0.3"]
    r = invoke(["case", "show", str(path), *[x for s in sets for x in ("--set", s)]])
    assert r.code == 0, r.err
    raw = tomllib.loads(r.out)
    assert raw["piston"]["roughness"] == "0.25 um"
    assert raw["piston"]["composite_modulus"] == "75 GPa"
    assert raw["piston"]["crown_position"] == "7 mm"
    assert raw["piston"]["taper"] == "-1 um"
    assert raw["sub_bearing"]["pattern_ratio"] == 0.5
    shown = tmp_path / "shown.toml"
    shown.write_text(r.out)
    back, want = load_case(shown), load_case(path, sets)
    for film in ("piston", "main_bearing", "sub_bearing"):
        for name in SURFACE + (PISTON_ONLY if film == "piston" else BEARING_ONLY):
            a, b = getattr(getattr(back, film), name), getattr(getattr(want, film), name)
            assert (a is None and b is None) or a == pytest.approx(b, rel=1e-9), (film, name)


def test_case_show_lists_unset_optional_surface_fields():
    r = invoke(["case", "show"])
    assert r.code == 0, r.err
    assert "# composite_modulus = (not set)" in r.out
    assert "# crown_position = (not set)" in r.out
    assert r.out.count('roughness = "0.3 um"') == 3
    assert r.out.count('bushing_modulus = "110 GPa"') == 2


def test_baseline_file_states_every_surface_field_or_its_default():
    raw = tomllib.loads(baseline_text())
    for film, own in (("piston", PISTON_ONLY), ("main_bearing", BEARING_ONLY),
                      ("sub_bearing", BEARING_ONLY)):
        optional = {"composite_modulus", "crown_position"}
        assert set(SURFACE + own) - optional <= set(raw[film]), film
        assert not optional & set(raw[film])


def test_sweep_varies_the_roughness():
    from crankfilm.studies.sweeps import parse_sweep

    spec = parse_sweep({"bearing_models": ["finite"],
                        "vary": {"piston.roughness": ["0 um", "0.2 um", "0.5 um"]},
                        "set": {"main_bearing.roughness": "0 um"}})
    assert [c.case.piston.roughness for c in spec.cases] == pytest.approx([0.0, 0.2e-6, 0.5e-6])
    assert spec.varied_fields == ("piston.roughness",)
    surfaces = [adapters.piston_surface(c.case) for c in spec.cases]
    assert surfaces[0] is None and [s.sigma for s in surfaces[1:]] == pytest.approx(
        [0.2e-6, 0.5e-6])
    assert all(c.case.main_bearing.roughness == 0.0 for c in spec.cases)


@pytest.mark.parametrize(("vary", "words"), [
    (["0.3 um", "-1 um"], ("vary.piston.roughness = -1 um", "must not be negative")),
    (["0.3 um", "4 um"], ("vary.piston.roughness = 4 um", "below the clearance")),
])
def test_sweep_refuses_a_bad_roughness_naming_the_field(vary, words):
    from crankfilm.studies.sweeps import parse_sweep

    with pytest.raises(InputError) as err:
        parse_sweep({"bearing_models": ["finite"], "vary": {"piston.roughness": vary}})
    for w in words:
        assert w in str(err.value), str(err.value)


def test_surface_defaults_are_finite_and_in_the_physics_ranges():
    s = adapters.piston_surface(BASE)
    assert s.active and math.isfinite(s.contact_scale) and s.contact_scale > 0.0
    assert PATTERN_RATIO_RANGE[0] <= s.pattern_ratio <= PATTERN_RATIO_RANGE[1]


def test_collapse_hint_solves_the_case_bearing_with_its_surfaces(monkeypatch):
    import crankfilm.film.bearing as film_bearing
    from crankfilm.errors import SolverError
    from crankfilm.results.diagnose import explain

    solved = []
    solve = film_bearing.solve_bearing

    def recording(bearing, *args, **kwargs):
        solved.append(bearing)
        return solve(bearing, *args, **kwargs)

    monkeypatch.setattr(film_bearing, "solve_bearing", recording)
    case = load_case(None, ["numerics.bearing_grid=24x8", "sub_bearing.roughness=0.4 um"])
    exc = SolverError("sub bearing film collapse at crank angle 10 deg")
    exc.bearing = "sub bearing"
    text = str(explain(case, exc))
    assert "the load on the sub bearing exceeds its film's capacity" in text
    assert "carries at most about" in text  # the steady solve on the case's bearing ran
    assert solved == [adapters.journal_bearing(case.sub_bearing)]
    assert solved[0].surface.sigma == pytest.approx(0.4e-6, rel=1e-12)
