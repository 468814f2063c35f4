"""The oil feed of each bearing and the bore's wall film in a case: defaults, the rules
that tie them to the cavitation model, and what the adapters hand the dynamics."""

from __future__ import annotations

import math

import pytest

from crankfilm import adapters
from crankfilm.config import case_to_text, feed_kind, field_table, load_case
from crankfilm.errors import CaseError

BEARINGS = ("main_bearing", "sub_bearing")


def _problems(*sets: str) -> dict[str, str]:
    with pytest.raises(CaseError) as info:
        load_case(None, list(sets))
    return {p.field: f"{p.value}: {p.why}" for p in info.value.problems}


def test_baseline_feeds_nothing_under_reynolds_so_todays_films_are_unchanged():
    case = load_case(None)
    for name, angle in zip(BEARINGS, (75.0, 259.0), strict=True):
        b = getattr(case, name)
        assert (b.feed, b.supply_pressure) == ("auto", 0.0)
        assert b.groove_angle == pytest.approx(math.radians(angle))
        assert b.groove_width == pytest.approx(math.radians(10.0))
    assert case.piston.wall_oil_film is None  # a fully flooded bore
    sp = adapters.shaft_params(case)
    assert [b.feed.kind for b in sp.bearings] == ["none", "none"]


@pytest.mark.parametrize(("cavitation", "kind"), [("reynolds", "none"), ("gumbel", "none"),
                                                  ("jfo", "groove")])
def test_auto_feed_is_the_groove_only_for_the_mass_conserving_film(cavitation, kind):
    assert feed_kind("auto", cavitation) == kind
    case = load_case(None, [f"numerics.cavitation={cavitation}"])
    assert [b.feed.kind for b in adapters.shaft_params(case).bearings] == [kind, kind]
    # an explicit feed is taken as written under every model
    assert feed_kind("groove", cavitation) == "groove"


def test_groove_reaches_the_dynamics_in_si_at_its_angle_width_and_pressure():
    case = load_case(None, ["sub_bearing.feed=groove", "sub_bearing.groove_angle=90 deg",
                            "sub_bearing.groove_width=30 deg",
                            "sub_bearing.supply_pressure=0.2 MPa"])
    main, sub = adapters.shaft_params(case).bearings
    assert main.feed.kind == "none"
    assert sub.feed.kind == "groove"
    (groove,) = sub.feed.items
    assert groove.angle == pytest.approx(math.pi / 2)
    assert groove.width == pytest.approx(math.pi / 6)
    assert groove.pressure == pytest.approx(2e5)


def test_mass_conserving_film_without_a_feed_is_refused_naming_the_field():
    found = _problems("numerics.cavitation=jfo", "main_bearing.feed=none")
    assert list(found) == ["main_bearing.feed"]
    assert "needs an oil feed: hmax or groove" in found["main_bearing.feed"]


def test_supply_pressure_without_a_feed_is_refused():
    found = _problems("sub_bearing.supply_pressure=0.1 MPa")  # auto = none under reynolds
    assert list(found) == ["sub_bearing.supply_pressure"]
    assert found["sub_bearing.supply_pressure"].startswith("0.1 MPa: needs an oil feed")
    assert "sub_bearing.feed" in _problems("sub_bearing.feed=none", "numerics.cavitation=jfo")
    # fed, it is accepted
    load_case(None, ["sub_bearing.supply_pressure=0.1 MPa", "sub_bearing.feed=hmax"])


def test_jfo_needs_the_finite_bearing_model():
    found = _problems("numerics.cavitation=jfo", "numerics.bearing_model=short")
    assert "needs numerics.bearing_model = finite" in found["numerics.cavitation"]


@pytest.mark.parametrize(("item", "field", "why"), [
    ("main_bearing.feed=slot", "main_bearing.feed", "must be one of auto, none, hmax, groove"),
    ("main_bearing.supply_pressure=-1 MPa", "main_bearing.supply_pressure",
     "must not be negative"),
    ("main_bearing.supply_pressure=80 MPa", "main_bearing.supply_pressure",
     "must be in [0, 50] MPa (physical range)"),
    ("main_bearing.groove_angle=400 deg", "main_bearing.groove_angle",
     "must be in [-360, 360] deg (physical range)"),
    ("piston.wall_oil_film=-2 um", "piston.wall_oil_film", "must be positive"),
    ("piston.wall_oil_film=6 mm", "piston.wall_oil_film",
     "must be in [0.001, 5000] um (physical range)"),
])
def test_feed_and_wall_film_values_out_of_range_name_field_value_and_range(item, field, why):
    found = _problems(item)
    assert found[field] == f"{item.split('=')[1]}: {why}"


def test_full_circle_groove_is_refused():
    found = _problems("main_bearing.feed=groove", "main_bearing.groove_width=360 deg")
    assert "must be below 360 deg" in found["main_bearing.groove_width"]


def test_new_fields_render_and_load_back_through_case_show():
    case = load_case(None, ["main_bearing.feed=groove", "main_bearing.groove_angle=-45 deg",
                            "piston.wall_oil_film=3 um", "numerics.cavitation=jfo"])
    text = case_to_text(case)
    assert 'feed = "groove"' in text and 'wall_oil_film = "3 um"' in text
    import tomllib

    from crankfilm.config.load import _from_raw

    again = _from_raw(tomllib.loads(text), (), case.name, None)
    assert again.main_bearing == case.main_bearing
    assert again.piston.wall_oil_film == pytest.approx(3e-6)
    rows = {(r["section"], r["field"]): r for r in field_table()}
    assert rows["piston", "wall_oil_film"]["default"] == "flooded"
    assert rows["sub_bearing", "feed"]["default"] == '"auto"'
    assert rows["main_bearing", "groove_width"]["default"] == '"20 deg"'


def test_wall_film_reaches_the_skirt_where_it_takes_one():
    import dataclasses

    from crankfilm.film.skirt import PistonParams

    par = adapters.piston_params(load_case(None, ["piston.wall_oil_film=2 um"]))
    if "wall_film" in {f.name for f in dataclasses.fields(PistonParams)}:
        assert par.wall_film == pytest.approx(2e-6)
    else:  # before the mass-conserving skirt: the skirt runs flooded as before
        assert par == adapters.piston_params(load_case(None))


def test_short_model_refuses_a_groove_or_a_supply_pressure_it_would_ignore():
    found = _problems("numerics.bearing_model=short", "main_bearing.feed=groove")
    assert "short bearing model takes no groove" in found["main_bearing.feed"]
    found = _problems("numerics.bearing_model=short", "sub_bearing.feed=hmax",
                      "sub_bearing.supply_pressure=0.1 MPa")
    assert list(found) == ["sub_bearing.supply_pressure"]
    # the line at h_max at the crankcase pressure is what the short film has anyway
    load_case(None, ["numerics.bearing_model=short", "sub_bearing.feed=hmax"])


def test_short_model_on_the_command_line_refuses_a_groove_case():
    from crankfilm.errors import InputError
    from crankfilm.runs import simulate

    case = load_case(None, ["main_bearing.feed=groove"])
    with pytest.raises(InputError, match="takes no groove or supply pressure"):
        simulate(case, "short")
