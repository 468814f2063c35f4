"""A list of oil feeds per bearing in a case: the ``[[main_bearing.feeds]]`` tables, the
one-line text of ``--set`` and sweep files, their checks, and the film's FeedSet they give.
The baseline (no list) resolves as before the lists."""

from __future__ import annotations

import math
import tomllib

import pytest

from crankfilm import adapters
from crankfilm.config import baseline_text, case_to_text, load_case
from crankfilm.config.feeds import FeedList, parse_feeds
from crankfilm.config.load import _from_raw
from crankfilm.errors import CaseError, InputError
from crankfilm.film.feed import AxialGroove, FeedSet, HmaxLine, JournalHole

DEG = math.pi / 180.0

TWO_GROOVES_AND_A_HOLE = """
[[main_bearing.feeds]]
type = "axial_groove"
angle = "90 deg"
width = "20 deg"
pressure = "0.05 MPa"

[[main_bearing.feeds]]
type = "axial_groove"
angle = "270 deg"
width = "0.2 rad"

[[main_bearing.feeds]]
type = "journal_hole"
angle = "0 deg"
position = "2 mm"
diameter = "3 mm"
"""


def _case_file(tmp_path, tables: str, sets: tuple[str, ...] = ()):
    """The baseline with ``tables`` at the end of its [main_bearing] section."""
    text = baseline_text().replace("\n[sub_bearing]", tables + "\n[sub_bearing]", 1)
    path = tmp_path / "fed.toml"
    path.write_text(text, encoding="utf-8")
    return path


def _problems(*sets: str, path=None) -> dict[str, str]:
    with pytest.raises(CaseError) as info:
        load_case(path, list(sets))
    return {p.field: f"{p.value}: {p.why}" for p in info.value.problems}


def test_case_file_with_two_axial_grooves_and_a_journal_hole_gives_that_feed_set_in_si(
        tmp_path):
    case = load_case(_case_file(tmp_path, TWO_GROOVES_AND_A_HOLE))
    expected = FeedSet((AxialGroove(90 * DEG, 20 * DEG, 5e4), AxialGroove(270 * DEG, 0.2, 0.0),
                        JournalHole(0.0, 2e-3, 3e-3, 3e-3, 0.0, round=True)))
    for cavitation in ("reynolds", "jfo"):  # a list is taken as given under every model
        got = adapters.feed(case.main_bearing, cavitation)
        assert len(got.items) == 3
        for a, b in zip(got.items, expected.items, strict=True):
            assert type(a) is type(b)
            assert vars(a) == pytest.approx(vars(b), rel=1e-12, abs=1e-15)
    # the sub bearing has no list: its feed is today's
    assert adapters.feed(case.sub_bearing, "reynolds") == FeedSet()


def test_a_journal_slot_and_a_circumferential_groove_reach_the_film_with_their_extents():
    case = load_case(None, ["sub_bearing.feeds=journal_slot 10deg -2mm 4mm 6mm 0.1MPa; "
                            "circumferential_groove position=1mm width=2mm; hmax 0.02 MPa"])
    slot, ring, line = adapters.feed(case.sub_bearing, "reynolds").items
    assert (slot.round, slot.width, slot.length, slot.position) == (False, 4e-3, 6e-3, -2e-3)
    assert slot.angle == pytest.approx(10 * DEG) and slot.pressure == pytest.approx(1e5)
    assert (ring.position, ring.width, ring.pressure) == (1e-3, 2e-3, 0.0)
    assert isinstance(line, HmaxLine) and line.pressure == pytest.approx(2e4)


@pytest.mark.parametrize(("sets", "bearing", "expected"), [
    ((), "main_bearing", FeedSet()),  # auto under reynolds: no feed
    (("numerics.cavitation=jfo",), "main_bearing", FeedSet((AxialGroove(75 * DEG, 10 * DEG),))),
    (("numerics.cavitation=jfo",), "sub_bearing", FeedSet((AxialGroove(259 * DEG, 10 * DEG),))),
    (("sub_bearing.feed=hmax", "sub_bearing.supply_pressure=0.1 MPa"), "sub_bearing",
     FeedSet((HmaxLine(1e5),))),
    (("main_bearing.feed=groove", "main_bearing.groove_angle=-45 deg",
      "main_bearing.groove_width=30 deg", "main_bearing.supply_pressure=0.2 MPa"),
     "main_bearing", FeedSet((AxialGroove(-45 * DEG, 30 * DEG, 2e5),))),
])
def test_single_feed_fields_give_the_feed_set_they_gave_before_the_lists(sets, bearing,
                                                                          expected):
    case = load_case(None, list(sets))
    b = getattr(case, bearing)
    assert b.feeds is None
    got = adapters.feed(b, case.numerics.cavitation)
    assert [type(x) for x in got.items] == [type(x) for x in expected.items]
    for a, e in zip(got.items, expected.items, strict=True):
        assert vars(a) == pytest.approx(vars(e), rel=1e-12)


def test_baseline_without_a_list_resolves_and_records_as_before():
    from crankfilm.results.datasets import case_attributes

    case = load_case(None)
    assert (case.main_bearing.feeds, case.sub_bearing.feeds) == (None, None)
    # nothing new in the case's attributes: its sweep keys and result files are unchanged
    assert not [k for k in case_attributes(case) if "feeds" in k]
    assert [b.feed for b in adapters.shaft_params(case).bearings] == [FeedSet(), FeedSet()]


def test_with_a_list_auto_adds_no_groove_under_jfo():
    case = load_case(None, ["numerics.cavitation=jfo",
                            "main_bearing.feeds=journal_hole 0deg 0mm 3mm"])
    (hole,) = adapters.feed(case.main_bearing, "jfo").items
    assert isinstance(hole, JournalHole)
    main, sub = adapters.shaft_params(case).bearings
    assert main.feed.turns and not sub.feed.turns  # the sub bearing keeps its auto groove


@pytest.mark.parametrize(("item", "field", "shown"), [
    ("main_bearing.feeds=axial_groove 90deg 400deg", "main_bearing.feeds[0].width",
     "400deg: must be below 360 deg"),
    ("main_bearing.feeds=hmax; axial_groove 90deg -5deg", "main_bearing.feeds[1].width",
     "-5deg: must not be negative"),
    ("main_bearing.feeds=axial_groove 400deg 20deg", "main_bearing.feeds[0].angle",
     "400deg: must be in [-360, 360] deg (physical range)"),
    ("main_bearing.feeds=axial_groove 90deg 20mm", "main_bearing.feeds[0].width",
     "20mm: wrong dimension: needs a pure number"),
    ("main_bearing.feeds=axial_groove 90 20deg", "main_bearing.feeds[0].angle",
     "90: needs an angular unit, e.g. deg or rpm (Hz, 1/s and bare numbers are ambiguous)"),
    ("main_bearing.feeds=axial_groove 90deg nan deg", "main_bearing.feeds[0].width",
     "nan: not a finite number"),
    ("main_bearing.feeds=journal_hole 0deg 0mm 3mm -1MPa", "main_bearing.feeds[0].pressure",
     "-1MPa: must not be negative"),
    ("sub_bearing.feeds=hmax; slit 3mm", "sub_bearing.feeds[1]",
     "slit 3mm: unknown feed type 'slit'; expected axial_groove, circumferential_groove, "
     "journal_hole, journal_slot, hmax"),
    ("main_bearing.feeds=axial_groove 90deg", "main_bearing.feeds[0].width",
     "<missing>: required for an axial groove: width around the bearing [deg]"),
    ("main_bearing.feeds=axial_groove 90deg 20deg 0.1MPa 3mm", "main_bearing.feeds[0]",
     "axial_groove 90deg 20deg 0.1MPa 3mm: too many values: an axial groove takes angle, "
     "width, pressure"),
    ("main_bearing.feeds=axial_groove 90deg 20deg diameter=3mm",
     "main_bearing.feeds[0].diameter",
     "3mm: not a field of an axial groove; it takes angle, width, pressure"),
    ("main_bearing.feeds=axial_groove 90deg width=20deg angle=10deg",
     "main_bearing.feeds[0].angle", "10deg: given twice"),
    ("main_bearing.feeds=hmax;;hmax", "main_bearing.feeds[1]",
     "hmax;;hmax: an empty feed between ';'"),
    ("main_bearing.feeds=", "main_bearing.feeds",
     ': no feed given: write "none" for no feed, or feeds such as "axial_groove 90deg 20deg; '
     'journal_hole 0deg 0mm 3mm"'),
    ("main_bearing.feeds=journal_hole 0deg 12mm 3mm", "main_bearing.feeds[0].position",
     "12 mm: must lie inside the bearing: |position| < L/2 = 9.75 mm"),
    ("main_bearing.feeds=circumferential_groove 0mm 19.5mm", "main_bearing.feeds[0].width",
     "19.5 mm: must be below the bearing length L = 19.5 mm (the feed leaves some of the "
     "film)"),
    ("main_bearing.feeds=journal_slot 0deg 0mm 51mm 3mm", "main_bearing.feeds[0].width",
     "51 mm: must be below the journal's circumference 2πR = 50.27 mm"),
])
def test_each_bad_feed_is_refused_naming_its_place_in_the_list(item, field, shown):
    assert _problems(item) == {field: shown}


def test_bad_table_in_a_case_file_is_named_by_its_index_and_field(tmp_path):
    bad = TWO_GROOVES_AND_A_HOLE.replace('"0.2 rad"', '"400 deg"').replace(
        'diameter = "3 mm"', 'diameter = "3 mm"\ndepth = "1 mm"')
    found = _problems(path=_case_file(tmp_path, bad))
    # one problem per field: the first, in list order
    assert found == {"main_bearing.feeds[1].width": "400 deg: must be below 360 deg"}
    found = _problems(path=_case_file(tmp_path, TWO_GROOVES_AND_A_HOLE.replace(
        'position = "2 mm"', 'position = "10 mm"')))
    assert found == {"main_bearing.feeds[2].position":
                     "10 mm: must lie inside the bearing: |position| < L/2 = 9.75 mm"}
    found = _problems(path=_case_file(tmp_path, '\n[[main_bearing.feeds]]\nangle = "0 deg"\n'))
    assert list(found) == ["main_bearing.feeds[0].type"]


def test_a_list_with_the_single_feed_fields_is_refused_naming_both():
    found = _problems("main_bearing.feeds=hmax", "main_bearing.feed=groove",
                      "main_bearing.supply_pressure=0.1 MPa")
    assert set(found) == {"main_bearing.feed", "main_bearing.supply_pressure"}
    assert "not both" in found["main_bearing.feed"]
    assert "each feed has its own pressure" in found["main_bearing.supply_pressure"]
    # the baseline's groove_angle and groove_width (the auto groove's) do not conflict
    load_case(None, ["main_bearing.feeds=hmax", "main_bearing.groove_angle=30 deg"])


def test_an_empty_list_under_jfo_is_refused_as_feed_none_is(tmp_path):
    found = _problems("numerics.cavitation=jfo", "sub_bearing.feeds=none")
    assert list(found) == ["sub_bearing.feeds"]
    assert "needs an oil feed: list at least one" in found["sub_bearing.feeds"]
    text = baseline_text().replace("\n[sub_bearing]", "\nfeeds = []\n\n[sub_bearing]", 1)
    (tmp_path / "empty.toml").write_text(text, encoding="utf-8")
    assert list(_problems("numerics.cavitation=jfo", path=tmp_path / "empty.toml")) == [
        "main_bearing.feeds"]
    # without jfo no feed is a film fed at its edges, as today's feed = none
    assert load_case(None, ["sub_bearing.feeds=none"]).sub_bearing.feeds == FeedList()


def test_short_model_takes_from_a_list_only_the_hmax_line_at_crankcase_pressure():
    found = _problems("numerics.bearing_model=short",
                      "main_bearing.feeds=hmax; journal_hole 0deg 0mm 3mm")
    assert list(found) == ["main_bearing.feeds[1]"]
    assert "short bearing model takes no groove, hole" in found["main_bearing.feeds[1]"]
    assert list(_problems("numerics.bearing_model=short", "sub_bearing.feeds=hmax 0.1MPa")) == [
        "sub_bearing.feeds[0]"]
    load_case(None, ["numerics.bearing_model=short", "main_bearing.feeds=hmax"])
    from crankfilm.runs import simulate

    case = load_case(None, ["main_bearing.feeds=axial_groove 75deg 10deg"])
    with pytest.raises(InputError, match=r"main_bearing\.feeds\[0\] = axial_groove .*takes "
                                         "no groove"):
        simulate(case, "short")  # refused before any work


@pytest.mark.parametrize("text", [
    "axial_groove 90deg 20deg; journal_hole 0deg 0mm 3mm",
    "axial_groove angle=90 deg, width=20 deg, pressure=0.05 MPa; hmax",
    "circumferential_groove -3.5mm 1.25mm 0.3MPa; journal_slot 33.3deg 1mm 2mm 4mm",
    "none",
])
def test_one_line_text_round_trips_through_set_and_case_show(text):
    fl = parse_feeds(text)
    assert parse_feeds(fl.text()).text() == fl.text()  # the text is a fixed point
    assert parse_feeds(fl.raw()) == fl  # exact SI tables
    case = load_case(None, [f"main_bearing.feeds={text}"])
    assert case.main_bearing.feeds == fl
    again = load_case(None, [f"main_bearing.feeds={fl.text()}"]).main_bearing.feeds
    for a, b in zip(again, fl, strict=True):
        assert vars(a) == pytest.approx(vars(b), rel=1e-10)
    shown = case_to_text(case)
    back = _from_raw(tomllib.loads(shown), (), case.name, None)
    assert back.main_bearing.feeds.text() == fl.text()


def test_case_show_writes_the_feeds_as_tables_in_readable_units():
    from crankfilm.cli.harness import invoke

    r = invoke(["case", "show", "--set", "main_bearing.feeds=axial_groove 90deg 20deg "
                "0.05MPa; journal_hole 0deg 2mm 3mm"])
    assert r.code == 0, r.err
    text = r.out
    block = text[text.index("[[main_bearing.feeds]]"):text.index("[sub_bearing]")]
    assert block.count("[[main_bearing.feeds]]") == 2
    for line in ('type = "axial_groove"', 'angle = "90 deg"', 'width = "20 deg"',
                 'pressure = "0.05 MPa"', 'type = "journal_hole"', 'position = "2 mm"',
                 'diameter = "3 mm"'):
        assert line in block, line
    assert "from the bearing's +X axis in the direction of rotation" in block
    assert "on the journal at crank angle 0" in block
    assert "# feeds = (not set)" in text[text.index("[sub_bearing]"):]


def test_case_new_template_carries_a_commented_feeds_example_that_loads(tmp_path):
    from crankfilm.cli.harness import invoke

    r = invoke(["case", "new", str(tmp_path / "new.toml")])
    assert r.code == 0, r.err
    text = (tmp_path / "new.toml").read_text(encoding="utf-8")
    assert "\n# [[main_bearing.feeds]]\n" in text
    assert load_case(tmp_path / "new.toml").main_bearing.feeds is None  # commented out
    assert "\n[[" not in text.split("[sub_bearing]")[0].replace("[[eccentric", "")
    # uncommented, the example is a case with that list
    lines = text.split("\n[sub_bearing]")[0].splitlines()
    start = lines.index("# [[main_bearing.feeds]]")
    own = [ln[2:] if i >= start and ln.startswith("# ") else ln for i, ln in enumerate(lines)]
    path = tmp_path / "fed.toml"
    path.write_text("\n".join(own) + "\n[sub_bearing]" + text.split("\n[sub_bearing]")[1],
                    encoding="utf-8")
    fl = load_case(path).main_bearing.feeds
    assert [it.type for it in fl] == ["axial_groove", "journal_hole"]


def test_sweep_varying_the_number_of_grooves_plans_one_case_per_list(tmp_path):
    from crankfilm.studies.spec import load_sweep, parse_sweep

    lists = ["axial_groove 75deg 10deg", "axial_groove 75deg 10deg; axial_groove 255deg 10deg",
             "axial_groove 75deg 10deg; axial_groove 195deg 10deg; axial_groove 315deg 10deg"]
    raw = {"bearing_models": ["finite"], "vary": {"main_bearing.feeds": lists},
           "set": {"sub_bearing.feeds": "journal_hole 0deg 0mm 3mm",
                   "numerics.cavitation": "jfo"}}
    spec = parse_sweep(raw)
    assert [c.case_id for c in spec.cases] == ["c000-finite", "c001-finite", "c002-finite"]
    assert [len(c.case.main_bearing.feeds) for c in spec.cases] == [1, 2, 3]
    assert all(c.case.sub_bearing.feeds == parse_feeds(raw["set"]["sub_bearing.feeds"])
               for c in spec.cases)
    # the varied value as recorded: the list's one-line text (JSON and netCDF take it)
    assert spec.cases[1].varied == (("main_bearing.feeds", "axial_groove angle=75deg "
                                     "width=10deg; axial_groove angle=255deg width=10deg"),)
    grooves = [it.angle for it in spec.cases[2].case.main_bearing.feeds]
    assert grooves == pytest.approx([75 * DEG, 195 * DEG, 315 * DEG])
    # a bad list is named by the entry and its place in the list
    raw["vary"]["main_bearing.feeds"] = [lists[0], "axial_groove 75deg 400deg"]
    with pytest.raises(InputError) as info:
        parse_sweep(raw)
    assert info.value.field == "vary.main_bearing.feeds[0].width"
    assert "must be below 360 deg" in info.value.why and "400deg" in info.value.why
    # two spellings of one list would run one case twice
    raw["vary"]["main_bearing.feeds"] = [lists[0], "axial_groove angle=75 deg width=10 deg"]
    with pytest.raises(InputError, match="same value"):
        parse_sweep(raw)
    path = tmp_path / "grooves.toml"
    path.write_text('[vary]\n"main_bearing.feeds" = ["hmax", "hmax; axial_groove 75deg 10deg"]\n',
                    encoding="utf-8")
    assert [len(c.case.main_bearing.feeds) for c in load_sweep(path).cases] == [1, 2]
