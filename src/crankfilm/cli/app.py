"""The ``crankfilm`` typer app: its commands, registered here and only here, and its guard.

The guard (:class:`GuardedGroup`) is part of the app, so that every way of running it
(the console script, ``python -m crankfilm``, :class:`typer.testing.CliRunner`) shows
what a user sees: a :class:`~crankfilm.errors.CrankfilmError` (bad input, a solver
failure) or a usage error typer finds is one ``error:`` line and exit status 2; any
other exception is one line saying what failed and how to see the detail
(``--traceback``), exit status 3. The two global flags ``--traceback`` and
``--allow-large`` may stand anywhere on the line.
"""

from __future__ import annotations

import shlex
import sys
import traceback
from collections.abc import Callable
from typing import Annotated, Any

import typer
from typer.core import TyperGroup

from crankfilm.cli import bearing, case, loads, orbit, piston, reproduce, run, sweep
from crankfilm.cli.usage import UsageError, is_help_request, usage_line
from crankfilm.errors import CrankfilmError

__all__ = ["EXIT_BUG", "EXIT_ERROR", "GLOBAL_FLAGS", "GuardedGroup", "app", "main"]

#: Flags read by the guard wherever they stand on the command line.
GLOBAL_FLAGS = ("--traceback", "--allow-large")
#: Exit status of a bad input or a solver failure, and of an unexpected error.
EXIT_ERROR, EXIT_BUG = 2, 3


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


def guarded(call: Callable[[], Any], args: list[str], show: bool) -> int:
    """Run ``call``; its every failure becomes one line on stderr. Returns the exit status.

    Parameters
    ----------
    call
        Runs the command (typer in non-standalone mode: it returns an exit status, or
        None, and raises what went wrong).
    args
        The command line, for the messages.
    show
        Print the full traceback too (``--traceback``).
    """
    try:
        code = call()
    except UsageError as exc:
        if is_help_request(exc):
            typer.echo(exc.ctx.get_help())
        else:
            print(f"error: {usage_line(exc, args)}", file=sys.stderr)
        return EXIT_ERROR
    except typer.Abort:
        print("error: aborted", file=sys.stderr)
        return 1
    except CrankfilmError as exc:
        if show:
            traceback.print_exc()
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_ERROR
    except OSError as exc:
        # A file system failure mid-run (disk full, a file removed under the run): the
        # file and the reason are the message.
        if show:
            traceback.print_exc()
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"error: {where}{exc.strerror or exc}", file=sys.stderr)
        return EXIT_ERROR
    except Exception as exc:  # the last guard: never a bare traceback
        if show:
            traceback.print_exc()
        print(_unexpected(exc, args), file=sys.stderr)
        return EXIT_BUG
    return code if isinstance(code, int) else 0


class GuardedGroup(TyperGroup):
    """The root command group; run standalone, it is guarded by :func:`guarded`."""

    def main(self, args=None, prog_name=None, complete_var=None, standalone_mode=True,
             **extra):
        if not standalone_mode:  # the caller handles the exceptions
            return super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        from crankfilm.config.limits import set_allow_large

        rest, flags = _split_flags(list(sys.argv[1:] if args is None else args))
        set_allow_large("--allow-large" in flags)

        def call():
            return super(GuardedGroup, self).main(rest, prog_name or "crankfilm", complete_var,
                                                  standalone_mode=False, **extra)

        sys.exit(guarded(call, rest, "--traceback" in flags))


app = typer.Typer(
    name="crankfilm",
    cls=GuardedGroup,
    help="Lubricated piston and crankshaft of small reciprocating compressors.",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    add_completion=False,
)


@app.callback()
def _root(
    show_traceback: Annotated[bool, typer.Option(
        "--traceback", help="On an unexpected error, print the full Python traceback.")] = False,
    allow_large: Annotated[bool, typer.Option(
        "--allow-large", help="Lift the limits on grid, step and sweep sizes (estimated "
        "memory and time); memory beyond what is free stays refused.")] = False,
) -> None:
    """Lubricated piston and crankshaft of small reciprocating compressors."""
    # The guard reads both flags wherever they stand, before typer parses the line; they
    # reach here only when the app runs unguarded (standalone_mode=False).
    if allow_large:
        from crankfilm.config.limits import set_allow_large

        set_allow_large(True)


# The commands, in the order --help lists them.
app.command()(bearing.bearing)
app.command()(orbit.orbit)
app.command()(piston.piston)
app.command()(run.run)
app.command()(loads.loads)
case_app = typer.Typer(
    help="Compressor case files: show the resolved parameters, start a new case.",
    no_args_is_help=True,
)
case_app.command("show")(case.show)
case_app.command("new")(case.new)
app.add_typer(case_app, name="case")
app.command()(sweep.sweep)
app.command()(reproduce.reproduce)


def main(argv: list[str] | None = None) -> None:
    """Console entry point: every failure becomes one line on stderr and a non-zero exit.

    Parameters
    ----------
    argv
        The arguments (default: ``sys.argv[1:]``).
    """
    app(args=argv, prog_name="crankfilm")
