"""One line on stderr when numba compiles crankfilm's kernels: the first run after an install.

Every kernel is compiled on its first call and kept in numba's on-disk cache
(``cache=True``: an index ``<module>.<kernel>-<line>.py311.nbi`` and its data files in the
``__pycache__`` beside the module, or numba's user-wide cache where that is read-only).
A later run reads them back in milliseconds; the first run after ``pip install`` (or after
a kernel's module changed) compiles them, about a minute with nothing else on screen. numba
fires its ``numba:compile`` event only when a kernel is really compiled, not when it is read
from the cache, so listening to it says exactly when compiling starts.
"""

from __future__ import annotations

import sys
from typing import Any

__all__ = ["MESSAGE", "announce_compiling", "stop_announcing"]

#: The line printed, once per process, when a kernel is compiled rather than read back.
MESSAGE = ("compiling crankfilm's numerical kernels once (about a minute); later runs "
           "reuse them")

#: The process's one listener, once :func:`announce_compiling` has installed it.
_listener: Any = None


def _is_ours(data: Any) -> bool:
    func = getattr((data or {}).get("dispatcher"), "py_func", None)
    return str(getattr(func, "__module__", "")).startswith("crankfilm.")


def announce_compiling() -> None:
    """From now on, print :data:`MESSAGE` on stderr when numba first compiles a kernel.

    Once per process, and only when a kernel of crankfilm misses numba's cache; on stderr,
    so that ``--json`` output on stdout stays clean (a progress bar on the terminal shows
    it above the bar). Call it where a command starts its computation: it imports numba.
    """
    global _listener
    if _listener is not None:
        return
    from numba.core import event

    class _FirstCompile(event.Listener):
        said = False

        def on_start(self, ev: event.Event) -> None:
            if not self.said and _is_ours(ev.data):
                self.said = True
                print(MESSAGE, file=sys.stderr, flush=True)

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
