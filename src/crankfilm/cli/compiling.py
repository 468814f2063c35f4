"""One line on stderr when numba compiles crankfilm's kernels: the first run after an install.

Every kernel is compiled on its first call and kept in numba's on-disk cache
(``cache=True``: an index ``<module>.<kernel>-<line>.py311.nbi`` and its data files in the
``__pycache__`` beside the module, or numba's user-wide cache where that is read-only).
A later run reads them back in milliseconds; the first run after ``pip install`` (or after
a kernel's module changed) compiles them, about a minute of one core's time. numba
fires its ``numba:compile`` event only when a kernel is really compiled, not when it is read
from the cache, so listening to it says exactly when compiling starts.

A command that names itself (:func:`announce_compiling`'s ``command``) has the kernels it
will call compiled before it computes, on every core at once
(:mod:`crankfilm.film.precompile`): a first run then waits for the slowest share of the
compilation, not for all of it.
"""

from __future__ import annotations

import os
import sys
from typing import Any

__all__ = ["MESSAGE", "PRECOMPILE_ENV", "announce_compiling", "stop_announcing"]

#: The line printed, once per process, when a kernel is compiled rather than read back.
MESSAGE = ("compiling crankfilm's numerical kernels once (about a minute); later runs "
           "reuse them")

#: Set to ``0``, a command compiles each kernel at its first call, on one core.
PRECOMPILE_ENV = "CRANKFILM_PRECOMPILE"

#: The process's one listener, once :func:`announce_compiling` has installed it.
_listener: Any = None


def _is_ours(data: Any) -> bool:
    func = getattr((data or {}).get("dispatcher"), "py_func", None)
    return str(getattr(func, "__module__", "")).startswith("crankfilm.")


def announce_compiling(command: str | tuple[str, ...] | None = None) -> None:
    """From now on, print :data:`MESSAGE` on stderr when numba first compiles a kernel.

    Once per process, and only when a kernel of crankfilm misses numba's cache; on stderr,
    so that ``--json`` output on stdout stays clean (a progress bar on the terminal shows
    it above the bar). Call it where a command starts its computation: it imports numba.

    With ``command`` (a tag of :mod:`crankfilm.film._compile_plan`: ``piston``,
    ``run-finite``, ``run-short``, or several), the kernels that command calls and the
    cache lacks are compiled first, on every core
    (:func:`crankfilm.film.precompile.compile_plan`). ``reproduce`` names the commands
    its studies run: its worker processes then read the kernels back instead of each
    compiling all of them at once. Telling whether anything is missing costs a process
    that has not imported the kernels about 0.7 s (numba and the kernels' modules), so a
    sweep, often short and on a warm cache, does not ask.
    """
    _listen()
    if command is None or os.environ.get(PRECOMPILE_ENV, "1") == "0":
        return
    from crankfilm.film import precompile

    todo = precompile.to_compile(command)
    if todo:
        _listener.say()
        precompile.compile_plan(todo)


def _listen() -> None:
    global _listener
    if _listener is not None:
        return
    from numba.core import event

    class _FirstCompile(event.Listener):
        said = False

        def say(self) -> None:
            if not self.said:
                self.said = True
                print(MESSAGE, file=sys.stderr, flush=True)

        def on_start(self, ev: event.Event) -> None:
            if _is_ours(ev.data):
                self.say()

        def on_end(self, ev: event.Event) -> None:
            pass

    _listener = _FirstCompile()
    event.register("numba:compile", _listener)


def stop_announcing() -> None:
    """Remove the listener :func:`announce_compiling` installed, if any.

    The next :func:`announce_compiling` starts afresh and speaks again at the next compile
    (a test's clean slate; a command never needs it).
    """
    global _listener
    if _listener is None:
        return
    from numba.core import event

    event.unregister("numba:compile", _listener)
    _listener = None
