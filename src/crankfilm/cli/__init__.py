"""The ``crankfilm`` command line: one typer app, one module per command group."""

from __future__ import annotations

import sys

import typer

from crankfilm.errors import CrankfilmError

app = typer.Typer(
    name="crankfilm",
    help="Lubricated piston and crankshaft of small reciprocating compressors.",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    add_completion=False,
)



@app.callback()
def _root() -> None:
    """Lubricated piston and crankshaft of small reciprocating compressors."""


# Command modules register themselves on ``app`` when imported.
from crankfilm.cli import bearing as _bearing  # noqa: E402,F401
from crankfilm.cli import case as _case  # noqa: E402,F401
from crankfilm.cli import loads as _loads  # noqa: E402,F401
from crankfilm.cli import orbit as _orbit  # noqa: E402,F401
from crankfilm.cli import piston as _piston  # noqa: E402,F401
from crankfilm.cli import reproduce as _reproduce  # noqa: E402,F401
from crankfilm.cli import run as _run  # noqa: E402,F401
from crankfilm.cli import sweep as _sweep  # noqa: E402,F401


def main() -> None:
    """Console entry point: user errors become one line on stderr and a non-zero exit."""
    try:
        app()
    except CrankfilmError as exc:
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(2)
