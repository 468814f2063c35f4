"""The first ``crankfilm run`` after ``pip install .`` against the next one, and what it compiles.

Run: ``python benchmarks/bench_first_run.py [--no-deps] [--skip-kernels] [--source DIR]``.

1. Makes a fresh virtual environment in a temporary folder and ``pip install``\\ s this
   checkout into it (``--source``: another checkout, e.g. a worktree to compare with),
   its dependencies from the package index (``--no-deps``: a venv with
   ``--system-site-packages`` and ``pip install --no-deps``, when the index is slow or
   unreachable). The numba cache starts empty either way: it lives in the installed
   package's ``__pycache__``.
2. Times ``crankfilm run --out DIR`` from that venv twice: the first run (every kernel
   compiled by numba, on every core through the compile plan, and the package's bytecode
   written) and the warm run (all read back), the wall time of each command and their
   ratio. Issue #19's goal: a ratio of at most 2. Then once more into an empty
   ``NUMBA_CACHE_DIR`` with ``CRANKFILM_PRECOMPILE=0``: each kernel compiled at its first
   call, on one core, as before the plan.
3. Unless ``--skip-kernels``: runs the same command once more in the venv's Python with
   ``NUMBA_CACHE_DIR`` set to a fresh empty folder (so that every kernel compiles again)
   and ``numba``'s ``Dispatcher.compile`` timed, and prints, per crankfilm kernel, how many
   signatures it compiled and the CPU seconds of its compilation (its own, less the
   crankfilm kernels it calls, plus numba's library implementations it pulls in first).

The machine's load is stored with the times (``results/bench_first_run.json``); on a
shared machine compare only numbers measured close together.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _record import Record

ROOT = Path(__file__).resolve().parents[1]

#: Run inside the venv: ``crankfilm run`` with every compilation timed (CPU seconds).
PROBE = r"""
import json, sys, time
from numba.core import dispatcher
orig = dispatcher.Dispatcher.compile
stack, own, count = [], {}, {}
def compile(self, sig):
    f = self.py_func
    ours = f.__module__.startswith("crankfilm.")
    name = f.__module__.replace("crankfilm.", "") + "." + f.__qualname__
    before = len(self.overloads)
    stack.append([name if ours else None, 0.0])
    t = time.process_time()
    try:
        return orig(self, sig)
    finally:
        dt = time.process_time() - t
        frame = stack.pop()
        parent = next((s for s in reversed(stack) if s[0]), None)
        if ours:
            own[name] = own.get(name, 0.0) + dt - frame[1]
            if len(self.overloads) > before:
                count[name] = count.get(name, 0) + 1
            if parent is not None:  # numba's own implementations stay in the nearest
                parent[1] += dt     # crankfilm kernel: they are not subtracted
dispatcher.Dispatcher.compile = compile
from crankfilm.cli import main
t = time.process_time()
try:
    main(["run", "--out", sys.argv[1]])
except SystemExit as e:
    if e.code:
        raise
print(json.dumps({"cpu": time.process_time() - t, "own": own, "count": count}))
"""


def _venv(where: Path, no_deps: bool, source: Path) -> Path:
    """A fresh venv at ``where`` with the checkout ``source`` installed; returns its ``bin``."""
    cmd = [sys.executable, "-m", "venv", str(where)]
    subprocess.run(cmd + (["--system-site-packages"] if no_deps else []), check=True)
    pip = [str(where / "bin" / "python"), "-m", "pip", "install", "-q", str(source)]
    subprocess.run(pip + (["--no-deps"] if no_deps else []), check=True,
                   stdout=subprocess.DEVNULL)
    return where / "bin"


def _timed_run(binary: Path, out: Path, env: dict | None = None) -> tuple[float, str]:
    t = time.perf_counter()
    done = subprocess.run([str(binary / "crankfilm"), "run", "--out", str(out)],
                          capture_output=True, text=True, check=True, env=env)
    return time.perf_counter() - t, done.stderr


def _serial_env(cache: Path) -> dict:
    """An empty numba cache at ``cache`` and no compile plan: every kernel compiled at its
    first call, in the command's own process, on one core."""
    cache.mkdir()
    return {**os.environ, "NUMBA_CACHE_DIR": str(cache), "CRANKFILM_PRECOMPILE": "0"}


def _serial_first_run(binary: Path, tmp: Path) -> float:
    """A first run as before the compile plan."""
    return _timed_run(binary, tmp / "out-serial", _serial_env(tmp / "serial-cache"))[0]


def _kernels(binary: Path, tmp: Path) -> dict:
    env = _serial_env(tmp / "numba-cache")  # in one process, where the probe times it
    done = subprocess.run([str(binary / "python"), "-c", PROBE, str(tmp / "probe")], env=env,
                          capture_output=True, text=True, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--no-deps", action="store_true",
                    help="venv with --system-site-packages, pip install --no-deps")
    ap.add_argument("--skip-kernels", action="store_true",
                    help="no per-kernel compile table (saves one more first run)")
    ap.add_argument("--source", type=Path, default=ROOT,
                    help="the checkout to install (default: this one)")
    args = ap.parse_args()
    rec = Record("bench_first_run", "The first crankfilm run after pip install, and the next")
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        t = time.perf_counter()
        binary = _venv(tmp / "venv", args.no_deps, args.source.resolve())
        print(f"fresh venv{' (--no-deps)' if args.no_deps else ''} and pip install: "
              f"{time.perf_counter() - t:.0f} s")
        first, said = _timed_run(binary, tmp / "out")
        warm, _ = _timed_run(binary, tmp / "out")
        rec.add("first `crankfilm run` after pip install (kernels compiled)", [first], "s",
                no_deps=args.no_deps, source=str(args.source.resolve()),
                said_compiling="compiling crankfilm" in said)
        rec.add("warm `crankfilm run` (kernels from the cache)", [warm], "s")
        rec.add("first run / warm run", [first / warm], "-")
        print(f"first run {first:6.1f} s, warm run {warm:6.1f} s, ratio {first / warm:4.2f}")
        serial = _serial_first_run(binary, tmp)
        rec.add("first run, each kernel compiled at its first call on one core "
                "(CRANKFILM_PRECOMPILE=0)", [serial], "s")
        rec.add("serial first run / warm run", [serial / warm], "-")
        print(f"first run compiling on one core {serial:6.1f} s, ratio {serial / warm:4.2f}")
        if not args.skip_kernels:
            k = _kernels(binary, tmp)
            total = sum(k["own"].values())
            rec.add("compilation in a run, all crankfilm kernels (CPU)", [total], "s",
                    run_cpu_s=k["cpu"])
            print(f"compilation {total:5.1f} CPU s of the run's {k['cpu']:5.1f} CPU s; "
                  "per kernel (CPU s, signatures):")
            for name, own in sorted(k["own"].items(), key=lambda kv: -kv[1]):
                n = k["count"].get(name, 0)
                rec.add(f"compile {name}", [own], "s", signatures=n)
                print(f"  {own:6.2f}  {n}  {name}")
    rec.save()


if __name__ == "__main__":
    main()
