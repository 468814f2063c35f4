"""A cold numba cache compiled on every core: the first run after an install.

Each kernel is compiled on its first call, one after another: a first ``crankfilm run``
spends about 30 CPU seconds compiling, on one core, while a second core waits.
:func:`compile_plan` compiles the kernels a command will call (recorded with their
signatures in :mod:`crankfilm.film._compile_plan`) before the command computes, in this
process and in helper processes at once, into numba's on-disk cache; the command then
reads each back at its first call as on any later run.

The plan is a graph: a kernel calls others (its *callees*), and numba compiles a callee
on the way to its caller unless the callee is in the cache already. Every process takes
the next kernel whose callees are all done and that no process has taken, marking it by
creating a file exclusively (``<n>.taken``, then ``<n>.done``) in a folder the processes
share; this process works through the plan from its first kernel, the helpers from the
last, so that they meet in the middle. A kernel a helper took and left unfinished (it
died) is compiled here. Nothing here is needed for correctness: a kernel the plan lacks,
or one it fails to compile, is compiled at its first call as before.
"""

from __future__ import annotations

import importlib
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

__all__ = ["PLAN_MODULE", "compile_kernel", "compile_plan", "kernels_for", "missing",
           "parse_type", "to_compile", "type_text", "work"]

#: How often a process that has nothing to take looks again [s].
POLL_S = 0.02
#: The helper processes (beside this one) at most: one per further core.
MAX_HELPERS = 3

#: One plan entry: module, function, argument types (:func:`type_text`), the indices of
#: its callees in the plan, and the commands that call it.
_Kernel = tuple[str, str, tuple[str, ...], tuple[int, ...], frozenset[str]]


def type_text(t: Any) -> str:
    """The text of a numba argument type that :func:`parse_type` reads back.

    Arrays as ``float64[:, ::1]`` (C order), ``readonly`` before a read-only one;
    scalars by name. Raises ``ValueError`` for any other type, a literal constant among
    them (a kernel typed on a constant is compiled within its caller, not in the plan).
    """
    from numba.core import types

    if isinstance(t, types.Array):
        if t.layout != "C" or not t.aligned:
            raise ValueError(f"array type {t} is not C-ordered and aligned")
        dims = ", ".join([":"] * (t.ndim - 1) + ["::1"])
        return f"{'readonly ' if not t.mutable else ''}{t.dtype}[{dims}]"
    if isinstance(t, types.Boolean | types.Integer | types.Float) and not isinstance(
            t, types.Literal):
        return str(t)
    raise ValueError(f"argument type {t} has no text in the compile plan")


def parse_type(text: str) -> Any:
    """The numba type of :func:`type_text`'s ``text``."""
    from numba.core import types

    readonly = text.startswith("readonly ")
    name = text.removeprefix("readonly ")
    if "[" not in name:
        return types.boolean if name == "bool" else getattr(types, name)
    dtype, dims = name[:-1].split("[")
    scalar = types.boolean if dtype == "bool" else getattr(types, dtype)
    return types.Array(scalar, len(dims.split(",")), "C", readonly=readonly)


def _dispatcher(module: str, name: str) -> Any:
    return getattr(importlib.import_module(module), name)


#: The module whose ``PLAN`` the processes compile.
PLAN_MODULE = "crankfilm.film._compile_plan"


def _plan(module: str = PLAN_MODULE) -> tuple[_Kernel, ...]:
    return importlib.import_module(module).PLAN


def kernels_for(command: str | Iterable[str], plan: str = PLAN_MODULE) -> list[int]:
    """Indices in the plan of the kernels ``command`` (a plan tag, or several) calls."""
    tags = {command} if isinstance(command, str) else set(command)
    return [i for i, k in enumerate(_plan(plan)) if tags & k[4]]


def _cached(dispatcher: Any, sig: tuple) -> bool | None:
    """Whether numba's cache holds ``dispatcher`` for ``sig``; None if that cannot be told
    (numba's cache API is internal: a version that changed it turns the plan off)."""
    try:
        cache = dispatcher._cache
        if not getattr(cache, "_enabled", False):
            return None
        key = cache._index_key(sig, dispatcher.targetctx.codegen())
        return key in cache._cache_file._load_index()
    except Exception:
        return None


def missing(indices: Iterable[int], plan: str = PLAN_MODULE) -> list[int] | None:
    """The kernels of ``indices`` that calls would compile (not in memory, not cached);
    None where numba's cache cannot be read (caching off, or an unknown numba)."""
    kernels = _plan(plan)
    out = []
    for i in indices:
        module, name, args, _, _ = kernels[i]
        d = _dispatcher(module, name)
        if not hasattr(d, "overloads"):  # NUMBA_DISABLE_JIT: plain Python
            return None
        sig = tuple(parse_type(a) for a in args)
        if sig in d.overloads:
            continue
        hit = _cached(d, sig)
        if hit is None:
            return None
        if not hit:
            out.append(i)
    return out


def to_compile(command: str | Iterable[str], plan: str = PLAN_MODULE) -> list[int] | None:
    """The plan entries a first run of ``command`` would compile: each kernel it calls
    from Python that the cache lacks, with those of its callees the cache lacks (a
    callee is only compiled on the way to a caller). None: the cache cannot be read."""
    kernels = _plan(plan)
    idx = kernels_for(command, plan)
    gone = missing(idx, plan)
    if gone is None:
        return None
    gone_set, called = set(gone), {c for i in idx for c in kernels[i][3]}
    stack = [i for i in idx if i not in called and i in gone_set]
    need: set[int] = set()
    while stack:
        i = stack.pop()
        if i not in need:
            need.add(i)
            stack.extend(c for c in kernels[i][3] if c in gone_set)
    return sorted(need)


def _take(folder: Path, i: int) -> bool:
    try:
        with open(folder / f"{i}.taken", "x"):
            return True
    except FileExistsError:
        return False


def _done(folder: Path, i: int) -> bool:
    return (folder / f"{i}.done").exists()


def compile_kernel(kernel: _Kernel) -> None:
    """Compile (or read back from the cache) one plan entry; a stale entry is passed by."""
    module, name, args, _, _ = kernel
    try:
        _dispatcher(module, name).compile(tuple(parse_type(a) for a in args))
    except Exception:  # a stale plan entry: the command compiles the kernel as before
        pass


def work(folder: Path, order: Sequence[int], plan: Sequence[_Kernel], peers: Any = None,
         stop: Any = None, compile_one: Any = compile_kernel) -> None:
    """Compile the kernels of ``order`` (indices in ``plan``, in this process's order of
    preference) that no process has taken, each once its callees in ``order`` are done.

    ``peers()`` says whether the other processes still run: once it is false, the kernels
    they took and left are compiled here. ``stop()``, if given, ends the work early.
    ``compile_one(kernel)`` compiles one entry.
    """
    wanted = set(order)
    todo = list(order)
    while True:
        todo = [i for i in todo if not _done(folder, i)]
        if not todo or (stop is not None and stop()):
            return
        if peers is not None and not peers():
            pick = todo[0]  # whatever is left, taken or not
        else:
            pick = next((i for i in todo if all(c not in wanted or _done(folder, c)
                                                for c in plan[i][3]) and _take(folder, i)),
                        None)
        if pick is None:
            time.sleep(POLL_S)
            continue
        compile_one(plan[pick])
        (folder / f"{pick}.done").touch()


def _helpers(cores: int | None = None) -> int:
    if cores is None:
        affinity = getattr(os, "sched_getaffinity", None)  # not on macOS or Windows
        cores = len(affinity(0)) if affinity is not None else (os.cpu_count() or 1)
    return max(0, min(MAX_HELPERS, cores - 1))


def compile_plan(indices: Sequence[int], helpers: int | None = None,
                 plan: str = PLAN_MODULE) -> None:
    """Compile the plan's kernels ``indices`` into numba's cache, here and in ``helpers``
    helper processes (default: one per further core), and return when all are done.

    A kernel already cached is read back, not compiled. A helper that fails or dies
    leaves its kernels to this process.
    """
    n_help = _helpers() if helpers is None else helpers
    with tempfile.TemporaryDirectory(prefix="crankfilm-compile-") as name:
        folder = Path(name)
        order = list(indices)
        procs = [subprocess.Popen(
            [sys.executable, "-m", "crankfilm.film.precompile", name, str(os.getpid()), plan,
             *map(str, order[::-1])],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            for _ in range(n_help)]
        finished = False
        try:
            work(folder, order, _plan(plan),
                 peers=lambda: any(p.poll() is None for p in procs))
            finished = True
        finally:
            for p in procs:
                try:  # all done: nothing is left for a helper to take, it ends
                    p.wait(timeout=5.0 if finished else 0.0)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()


def _main(argv: list[str]) -> None:
    """A helper: ``python -m crankfilm.film.precompile FOLDER PARENT_PID PLAN I...``."""
    folder, parent, plan = Path(argv[0]), int(argv[1]), argv[2]
    work(folder, [int(a) for a in argv[3:]], _plan(plan),
         stop=lambda: os.getppid() != parent or not folder.exists())


if __name__ == "__main__":
    _main(sys.argv[1:])
