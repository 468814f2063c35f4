"""typer's usage errors as crankfilm's one line, ``--option = value: why``.

typer checks the typed options (a choice, a number within ``min``/``max``, a missing
option) before the command runs. Its own message differs between typer versions and
names neither the value nor, for a choice, the choices. :func:`usage_line` writes the
line from what is stable instead: the option (the error's parameter), the text given
(read back from the command line) and what is allowed (read from the command's own
declaration: the enum's members, the ``min``/``max`` of the option).
"""

from __future__ import annotations

import inspect
import typing
from enum import Enum
from typing import Any

import typer

__all__ = ["UsageError", "is_help_request", "usage_line"]

#: click's usage error (typer's copy of click, or click itself in older typers): the base of
#: every error about the command line itself. typer exports only its subclass BadParameter.
UsageError: type[Exception] = next(c for c in typer.BadParameter.__mro__
                                   if c.__name__ == "UsageError")


def is_help_request(exc: Exception) -> bool:
    """True for the "no arguments: show the help" error of a group (``crankfilm case``)."""
    return type(exc).__name__ == "NoArgsIsHelpError"


def usage_line(exc: Exception, args: list[str]) -> str:
    """One line ``field = value: why`` (without ``error: ``) for a usage error.

    Parameters
    ----------
    exc
        The :data:`UsageError` typer raised.
    args
        The command line it was raised for (after ``crankfilm``).
    """
    ctx = getattr(exc, "ctx", None)
    cmd = getattr(ctx, "command_path", None) or " ".join(
        ["crankfilm", *[a for a in args[:1] if not a.startswith("-")]])
    see = f"see {cmd} --help"
    kind = type(exc).__name__
    param = getattr(exc, "param", None)
    message = " ".join(str(getattr(exc, "message", exc)).split()).rstrip(".")
    if param is not None:
        field = _field(param)
        if kind == "MissingParameter":
            return f"{field} = missing: required; {see}"
        given = _given(args, getattr(param, "opts", []))
        why = _allowed(ctx, param) or message
        return f"{field} = {'(default)' if given is None else given}: {why}"
    option = getattr(exc, "option_name", None)
    if kind == "NoSuchOption" and option:
        near = ", ".join(p for p in getattr(exc, "possibilities", None) or [] if p != "--help")
        return (f"{cmd} option = {option}: no such option"
                f"{f' (did you mean {near}?)' if near else ''}; {see}")
    if option:
        given = _given(args, [option])
        if given is None:
            return f"{option} = missing: needs a value; {see}"
        return f"{option} = {given}: {message}; {see}"
    return f"{cmd}: {message}; {see}"


def _field(param: Any) -> str:
    """``--option`` for an option (its longest name), ``NAME`` for an argument."""
    opts = [o for o in getattr(param, "opts", []) if o.startswith("--")]
    if type(param).__name__.endswith("Argument") or not opts:
        return getattr(param, "metavar", None) or str(param.name).upper()
    return max(opts, key=len)


def _given(args: list[str], opts: list[str]) -> str | None:
    """The text last given to one of ``opts`` in ``args`` (``--opt VALUE`` or ``--opt=VALUE``)."""
    end = args.index("--") if "--" in args else len(args)
    found = None
    for i, a in enumerate(args[:end]):
        for o in opts:
            if a == o and i + 1 < len(args):
                found = args[i + 1]
            elif a.startswith(o + "="):
                found = a[len(o) + 1:]
    return found


def _allowed(ctx: Any, param: Any) -> str | None:
    """What the command's declaration of ``param`` allows, as ``must be ...`` (or None)."""
    try:
        fn = inspect.unwrap(ctx.command.callback)
        hint = typing.get_type_hints(fn, include_extras=True)[param.name]
    except Exception:  # not a function of ours: keep typer's own message
        return None
    info = next((m for m in getattr(hint, "__metadata__", ()) if hasattr(m, "min")), None)
    base = typing.get_args(hint)[0] if info is not None else hint
    kinds = [t for t in (typing.get_args(base) or (base,)) if t is not type(None)]
    if not kinds:
        return None
    kind = kinds[0]
    if isinstance(kind, type) and issubclass(kind, Enum):
        return f"must be one of {', '.join(str(m.value) for m in kind)}"
    if kind not in (int, float):
        return None
    what = "a whole number" if kind is int else "a number"
    lo, hi = getattr(info, "min", None), getattr(info, "max", None)
    shown = (lambda v: str(v)) if kind is int else (lambda v: f"{v:g}")
    if lo is not None and hi is not None:
        return f"must be {what} in [{shown(lo)}, {shown(hi)}]"
    if lo is not None:
        return f"must be {what}, at least {shown(lo)}"
    if hi is not None:
        return f"must be {what}, at most {shown(hi)}"
    return f"must be {what}"
