"""The validation page's stored rows: a session's rows replace a complete section, a
change beyond round-off fails the session, the page names the sections it lacks."""

from __future__ import annotations

import dataclasses
import json
import sys
from pathlib import Path

import pytest

from crankfilm.validation import Comparison

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "docs" / "_ext"))
import gen_validation  # noqa: E402
import validation_store  # noqa: E402

PETROFF = [Comparison("Petroff", "main bearing", q, 1.0 + 1e-6 * i, 1.0, 1e-4, "rel", "P")
           for i, q in enumerate(("friction torque", "friction power"))]


def _finish(tmp_path: Path, rows, stored=None):
    path = tmp_path / "validation.json"
    if stored is not None:
        path.write_text(json.dumps(stored))
    rec = validation_store.Recorder()
    rec.add("petroff", rows, "tests/x.py::t")
    return validation_store.finish(rec, {"tests/x.py::t": 2.0}, path), path


def _stored(rows):
    return {"sections": {"petroff": {"title": "Petroff", "seconds": 1.0,
                                     "rows": [dataclasses.asdict(c) for c in rows]}}}


def test_a_complete_section_is_stored_with_its_tests_time_and_commit(tmp_path):
    messages, path = _finish(tmp_path, PETROFF)
    assert messages == []  # no file to compare with: nothing is stale
    entry = json.loads(path.read_text())["sections"]["petroff"]
    assert [r["quantity"] for r in entry["rows"]] == ["friction torque", "friction power"]
    assert entry["seconds"] == 2.0 and entry["tests"] == ["tests/x.py::t"]
    assert entry["commit"] and entry["recorded"]


def test_a_row_changed_beyond_round_off_fails_and_rewrites_the_section(tmp_path):
    changed = [dataclasses.replace(PETROFF[0], computed=1.00002), PETROFF[1]]
    messages, path = _finish(tmp_path, changed, _stored(PETROFF))
    assert len(messages) == 1 and messages[0].startswith("Petroff (petroff)")
    assert "friction torque" in messages[0]
    row = json.loads(path.read_text())["sections"]["petroff"]["rows"][0]
    assert row["computed"] == 1.00002


def test_a_round_off_change_passes_and_leaves_the_file_alone(tmp_path):
    nudged = [dataclasses.replace(c, computed=c.computed * (1 + 1e-12)) for c in PETROFF]
    before = json.dumps(_stored(PETROFF))
    messages, path = _finish(tmp_path, nudged, _stored(PETROFF))
    assert messages == [] and path.read_text() == before


def test_a_partly_run_section_is_checked_but_not_stored(tmp_path):
    changed = [dataclasses.replace(PETROFF[0], tolerance=1e-3)]
    messages, path = _finish(tmp_path, changed, _stored(PETROFF))
    assert len(messages) == 1 and "tolerance" in messages[0]
    assert json.loads(path.read_text()) == _stored(PETROFF)


def test_a_section_no_longer_computing_a_row_is_stale(tmp_path):
    extra = dataclasses.replace(PETROFF[0], quantity="old row")
    messages, _ = _finish(tmp_path, PETROFF, _stored([*PETROFF, extra]))
    assert len(messages) == 1 and "no longer computed" in messages[0]


def test_the_page_names_the_sections_with_no_stored_rows(tmp_path):
    page = gen_validation.render(_stored(PETROFF))
    assert "No stored rows for: Raimondi–Boyd (`raimondi_boyd`)" in page
    assert "Petroff (`petroff`)" not in page and "## Petroff" in page


def test_the_committed_rows_cover_every_section_in_full():
    stored = json.loads(gen_validation.STORE.read_text())["sections"]
    for s in gen_validation.SECTIONS:
        assert s.key in stored, s.key
        assert len(stored[s.key]["rows"]) == s.size(), s.key


def test_an_unknown_section_key_is_refused():
    with pytest.raises(KeyError):
        validation_store.Recorder().add("no_such_section", PETROFF, "t")
