"""The command line in tests: in-process (:func:`run_cli`, typer's CliRunner through the
app's guard) or, for each command's one smoke test, as a process (:func:`run_process`)."""

from __future__ import annotations

import subprocess
import sys


def run_cli(*args: str) -> subprocess.CompletedProcess:
    """``crankfilm ARGS`` in this process, through the app's guard (typer's CliRunner).

    Returns what :func:`run_process` would: the exit status, stdout and stderr.
    """
    from typer.testing import CliRunner

    from crankfilm.cli import app

    res = CliRunner().invoke(app, [str(a) for a in args])
    if res.exception is not None and not isinstance(res.exception, SystemExit):
        raise res.exception  # the guard lets nothing through: a bug in the test set-up
    return subprocess.CompletedProcess(["crankfilm", *args], res.exit_code, res.stdout,
                                       res.stderr)


def run_process(*args: str, timeout: float = 300, cwd=None) -> subprocess.CompletedProcess:
    """``python -m crankfilm ARGS`` as a real process: each command's one smoke test."""
    return subprocess.run([sys.executable, "-m", "crankfilm", *args], capture_output=True,
                          text=True, timeout=timeout, cwd=cwd)
