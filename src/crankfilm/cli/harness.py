"""Run the command line in-process, for the fuzz tests and ``benchmarks/bad_inputs.py``.

:func:`invoke` calls :func:`crankfilm.cli.main` with a list of arguments, captures what
it prints, stops it after a time limit, and records whether the real work started (a
solver, a sweep's computation), so that an error after that point can be told from one
raised by validation.
"""

from __future__ import annotations

import contextlib
import io
import signal
import time
import traceback
from collections.abc import Iterator
from dataclasses import dataclass

__all__ = ["Invocation", "invoke", "WORK_ENTRY_POINTS"]

#: Functions whose call means "the work started" (module, attribute).
WORK_ENTRY_POINTS = (
    ("crankfilm.runs", "run_piston"),
    ("crankfilm.runs", "simulate"),
    ("crankfilm.film.steady", "equilibrium"),
    ("crankfilm.film.steady", "dimensionless"),
    ("crankfilm.dynamics.orbit", "solve_orbit"),
    ("crankfilm.mechanism.loads", "mechanism_loads"),
    ("crankfilm.studies.sweeps", "_compute"),
    ("crankfilm.studies.reproduce", "reproduce"),
)


class _TimeLimit(BaseException):
    """Raised by the alarm; a BaseException so that the CLI's own guard lets it through."""


@dataclass(frozen=True)
class Invocation:
    """What one in-process run of the command line did.

    Attributes
    ----------
    code : int
        Exit status (None if it hung).
    out, err : str
        What it printed on stdout and stderr.
    seconds : float
        Wall time [s].
    hung : bool
        True if it ran past the time limit and was stopped.
    started : bool
        True if one of :data:`WORK_ENTRY_POINTS` was called.
    """

    code: int | None
    out: str
    err: str
    seconds: float
    hung: bool
    started: bool


@contextlib.contextmanager
def _watch_work(flag: list[bool]) -> Iterator[None]:
    import importlib

    saved = []
    for mod_name, attr in WORK_ENTRY_POINTS:
        mod = importlib.import_module(mod_name)
        fn = getattr(mod, attr)

        def wrapped(*a, _fn=fn, **k):
            flag[0] = True
            return _fn(*a, **k)

        saved.append((mod, attr, fn))
        setattr(mod, attr, wrapped)
    try:
        yield
    finally:
        for mod, attr, fn in saved:
            setattr(mod, attr, fn)


def invoke(args: list[str], timeout_s: float = 60.0, watch_work: bool = False) -> Invocation:
    """Run ``crankfilm ARGS`` in this process (main thread only: it uses SIGALRM).

    Parameters
    ----------
    args
        The arguments after ``crankfilm``.
    timeout_s
        Stop the command after this long [s]; the result then has ``hung`` set.
    watch_work
        Record whether the real work started (patches :data:`WORK_ENTRY_POINTS`).
    """
    from crankfilm.cli import main

    out, err = io.StringIO(), io.StringIO()
    started = [False]

    def alarm(signum, frame):
        raise _TimeLimit

    old = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, timeout_s)
    t0 = time.perf_counter()
    code: int | None = 0
    hung = False
    try:
        with (contextlib.redirect_stdout(out), contextlib.redirect_stderr(err),
              _watch_work(started) if watch_work else contextlib.nullcontext()):
            try:
                main(list(args))
            except SystemExit as exc:
                code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
            except Exception:  # what the user would see without the CLI's guard
                traceback.print_exc()
                code = 1
    except _TimeLimit:
        hung, code = True, None
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
    return Invocation(code, out.getvalue(), err.getvalue(), time.perf_counter() - t0, hung,
                      started[0])
