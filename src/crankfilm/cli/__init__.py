"""The ``crankfilm`` command line: one typer app, one module per command group.

:func:`main` is the last guard: a :class:`~crankfilm.errors.CrankfilmError` (bad input, a
solver failure) is one ``error:`` line and exit status 2; any other exception is one line
saying what failed and how to see the detail (``--traceback``), exit status 3. The two
global flags ``--traceback`` and ``--allow-large`` may stand anywhere on the line.
"""

from __future__ import annotations

import shlex
import sys
import traceback
from typing import Annotated

import typer

from crankfilm.errors import CrankfilmError

app = typer.Typer(
    name="crankfilm",
    help="Lubricated piston and crankshaft of small reciprocating compressors.",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    add_completion=False,
)

#: Flags read by :func:`main` wherever they stand on the command line.
GLOBAL_FLAGS = ("--traceback", "--allow-large")
#: Exit status of a bad input or a solver failure, and of an unexpected error.
EXIT_ERROR, EXIT_BUG = 2, 3


@app.callback()
def _root(
    show_traceback: Annotated[bool, typer.Option(
        "--traceback", help="On an unexpected error, print the full Python traceback.")] = False,
    allow_large: Annotated[bool, typer.Option(
        "--allow-large", help="Lift the limits on grid, step and sweep sizes (estimated "
        "memory and time); memory beyond what is free stays refused.")] = False,
) -> None:
    """Lubricated piston and crankshaft of small reciprocating compressors."""
    from crankfilm.config.limits import set_allow_large

    if allow_large:
        set_allow_large(True)


# Command modules register themselves on ``app`` when imported.
from crankfilm.cli import bearing as _bearing  # noqa: E402,F401
from crankfilm.cli import case as _case  # noqa: E402,F401
from crankfilm.cli import loads as _loads  # noqa: E402,F401
from crankfilm.cli import orbit as _orbit  # noqa: E402,F401
from crankfilm.cli import piston as _piston  # noqa: E402,F401
from crankfilm.cli import reproduce as _reproduce  # noqa: E402,F401
from crankfilm.cli import run as _run  # noqa: E402,F401
from crankfilm.cli import sweep as _sweep  # noqa: E402,F401


def _split_flags(args: list[str]) -> tuple[list[str], set[str]]:
    """``args`` without the global flags (before a ``--``), and the flags found."""
    end = args.index("--") if "--" in args else len(args)
    found = {a for a in args[:end] if a in GLOBAL_FLAGS}
    rest = [a for a in args[:end] if a not in GLOBAL_FLAGS] + args[end:]
    return rest, found


def _unexpected(exc: BaseException, args: list[str]) -> str:
    what = " ".join(a for a in args[:1] if not a.startswith("-")) or "the command"
    text = " ".join(str(exc).split())[:200] or "(no message)"
    rerun = shlex.join(["crankfilm", *args, "--traceback"])
    return (f"error: {what} failed unexpectedly: {type(exc).__name__}: {text}. This is a bug "
            f"or an input crankfilm does not check yet; to see the detail run: {rerun}")


def main(argv: list[str] | None = None) -> None:
    """Console entry point: every failure becomes one line on stderr and a non-zero exit.

    Parameters
    ----------
    argv
        The arguments (default: ``sys.argv[1:]``).
    """
    from crankfilm.config.limits import set_allow_large

    args, flags = _split_flags(list(sys.argv[1:] if argv is None else argv))
    show = "--traceback" in flags
    set_allow_large("--allow-large" in flags)
    try:
        app(args=args, prog_name="crankfilm")
    except CrankfilmError as exc:
        if show:
            traceback.print_exc()
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(EXIT_ERROR)
    except OSError as exc:
        # A file system failure mid-run (disk full, a file removed under the run): the
        # file and the reason are the message.
        if show:
            traceback.print_exc()
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"error: {where}{exc.strerror or exc}", file=sys.stderr)
        sys.exit(EXIT_ERROR)
    except Exception as exc:  # the last guard: never a bare traceback
        if show:
            traceback.print_exc()
        print(_unexpected(exc, args), file=sys.stderr)
        sys.exit(EXIT_BUG)
