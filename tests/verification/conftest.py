"""The rows of the validation page, recorded by the tests that assert them.

A test hands its :mod:`crankfilm.validation` rows to ``validation_rows(section, rows)``;
at the end of the session they are checked against, and written to, the stored file the
docs render (``docs/_ext/validation_store.py``). A stored file that no longer matches what
the tests compute fails the session, naming the section.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "docs" / "_ext"))
import validation_store  # noqa: E402  (docs/_ext, beside the page's generator)

_RECORDER = validation_store.Recorder()
_DURATIONS: dict[str, float] = {}
_STALE: list[str] = []


@pytest.fixture
def validation_rows(request):
    """``record(section_key, rows)``: keep the rows for the validation page."""

    def record(key: str, rows) -> None:
        _RECORDER.add(key, rows, request.node.nodeid)

    return record


def pytest_runtest_logreport(report):
    if report.when == "call":
        _DURATIONS[report.nodeid] = report.duration


def pytest_sessionfinish(session):
    if not _RECORDER.rows:
        return
    path = validation_store.store_path()
    _STALE[:] = validation_store.finish(_RECORDER, _DURATIONS, path)
    if _STALE and session.exitstatus == 0:
        session.exitstatus = pytest.ExitCode.TESTS_FAILED


def pytest_terminal_summary(terminalreporter):
    if _STALE:
        terminalreporter.section("stale validation rows", red=True)
        for line in _STALE:
            terminalreporter.write_line(line)
        terminalreporter.write_line(
            f"The stored rows ({validation_store.store_path()}) differ from what the tests "
            "compute. Complete sections have been rewritten there: commit the regenerated "
            "file (for a section only partly run, run all of tests/verification first).")
