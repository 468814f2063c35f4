"""The CLI's last guard: an unexpected exception is one line and a hint, never a bare
traceback; ``--traceback`` (anywhere on the line) shows the stack."""

from __future__ import annotations

import subprocess
import sys

import pytest

from crankfilm.cli.harness import invoke


def _boom(*args, **kwargs):
    raise ZeroDivisionError("float division by zero")


def test_unexpected_exception_is_one_line_with_the_rerun_hint(monkeypatch):
    import crankfilm.config

    monkeypatch.setattr(crankfilm.config, "case_to_text", _boom)
    r = invoke(["case", "show", "--set", "oil.viscosity=6 mPa*s"])
    assert r.code == 3
    lines = r.err.strip().splitlines()
    assert len(lines) == 1, r.err
    assert lines[0].startswith("error: case failed unexpectedly: ZeroDivisionError: float "
                               "division by zero.")
    assert lines[0].endswith("crankfilm case show --set 'oil.viscosity=6 mPa*s' --traceback")
    assert "Traceback" not in r.err


def test_traceback_flag_anywhere_shows_the_stack(monkeypatch):
    import crankfilm.config

    monkeypatch.setattr(crankfilm.config, "case_to_text", _boom)
    for args in (["--traceback", "case", "show"], ["case", "show", "--traceback"]):
        r = invoke(args)
        assert r.code == 3
        assert "Traceback (most recent call last)" in r.err and "_boom" in r.err
        assert r.err.strip().splitlines()[-1].startswith("error: case failed unexpectedly")


def test_input_errors_stay_one_line_with_exit_status_2():
    r = invoke(["case", "show", "--set", "oil.viscosity=thick"])
    assert r.code == 2
    assert r.err.splitlines()[1].strip().startswith("oil.viscosity = thick: not a quantity")


@pytest.mark.slow
def test_console_entry_point_guards_an_injected_exception():
    code = ("import crankfilm.config, sys\n"
            "def boom(*a, **k): raise KeyError('injected')\n"
            "crankfilm.config.case_to_text = boom\n"
            "from crankfilm.cli import main\n"
            "main(['case', 'show'])\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 3
    assert "Traceback" not in r.stderr
    assert r.stderr.startswith("error: case failed unexpectedly: KeyError: 'injected'")
