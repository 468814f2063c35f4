"""Record the kernels each command compiles on a cold cache into the compile plan.

Run: ``python benchmarks/record_compile_plan.py`` (about three minutes: three first runs).

Runs ``crankfilm piston``, ``crankfilm run`` and ``crankfilm run --bearing-model short``
on the default case, each in a fresh process with an empty ``NUMBA_CACHE_DIR``, listening
to numba's ``numba:compile`` event, and writes every crankfilm kernel compiled, with its
argument types, its callees and the commands that compiled it, to
``src/crankfilm/film/_compile_plan.py`` in the order numba finished them (callees before
callers). :func:`crankfilm.film.precompile.compile_plan` compiles that plan on all
cores before a command computes, when the cache is cold; the test
``tests/test_compile_plan.py`` fails when the plan no longer covers a command's kernels
(after a kernel's signature changed: run this again).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET = ROOT / "src" / "crankfilm" / "film" / "_compile_plan.py"

#: Plan tag -> the command's arguments (after ``crankfilm``); ``{out}`` an empty folder.
COMMANDS = {
    "piston": ["piston"],
    "run-finite": ["run", "--out", "{out}"],
    "run-short": ["run", "--bearing-model", "short", "--out", "{out}"],
}

PROBE = r"""
import json, sys
from numba.core import event
from crankfilm.film.precompile import type_text
stack, done = [], []
class L(event.Listener):
    def on_start(self, ev):
        stack.append([ev.data["dispatcher"], tuple(ev.data["args"]), []])
    def on_end(self, ev):
        d, args, callees = stack.pop()
        f = d.py_func
        key = None
        if f.__module__.startswith("crankfilm."):
            try:
                key = [f.__module__, f.__name__, [type_text(a) for a in args]]
            except ValueError:  # typed on a constant: compiled within its caller
                pass
            else:
                done.append([key, callees])
        if stack and key is not None:
            stack[-1][2].append(key)
        elif stack:  # numba's own or a constant-typed kernel: its callees go to the caller
            stack[-1][2].extend(callees)
event.register("numba:compile", L())
from crankfilm.cli import main
try:
    main(sys.argv[1:])
except SystemExit as e:
    if e.code:
        raise
print("PLAN" + json.dumps(done))
"""


def _record(args: list[str], tmp: Path) -> list:
    cache = Path(tempfile.mkdtemp(dir=tmp))
    out = Path(tempfile.mkdtemp(dir=tmp))
    # Each kernel compiled at its first call: what the command itself compiles, in order.
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache), "CRANKFILM_PRECOMPILE": "0"}
    argv = [a.replace("{out}", str(out / "o")) for a in args]
    done = subprocess.run([sys.executable, "-c", PROBE, *argv], env=env,
                          capture_output=True, text=True)
    if done.returncode:
        raise SystemExit(f"crankfilm {' '.join(argv)} failed:\n{done.stderr}")
    line = next(x for x in done.stdout.splitlines() if x.startswith("PLAN"))
    return json.loads(line[4:])


def _wrapped(args: tuple[str, ...], width: int = 99) -> list[str]:
    """The tuple ``args`` as source lines of at most ``width`` characters, broken between
    items."""
    lines, line = [], "     ("
    for i, a in enumerate(args):
        item = repr(a) + ("," if i < len(args) - 1 or len(args) == 1 else "")
        if len(line) + len(item) + 1 > width - 2 and line.strip() != "(":
            lines.append(line.rstrip())
            line = "      "
        line += item + " "
    return lines + [line.rstrip() + "),"]


def main() -> None:
    order: list[tuple] = []
    callees: dict[tuple, set] = {}
    tags: dict[tuple, set] = {}
    with tempfile.TemporaryDirectory() as name:
        for tag, args in COMMANDS.items():
            for key, calls in _record(args, Path(name)):
                k = (key[0], key[1], tuple(key[2]))
                if k not in tags:
                    order.append(k)
                    tags[k], callees[k] = set(), set()
                tags[k].add(tag)
                callees[k] |= {(c[0], c[1], tuple(c[2])) for c in calls}
            print(f"{tag}: {sum(tag in t for t in tags.values())} kernels")
    index = {k: i for i, k in enumerate(order)}
    lines = [
        '"""The kernels each command compiles on a cold cache (written by',
        "``benchmarks/record_compile_plan.py``: do not edit).",
        "",
        "Each entry: module, function, argument types, indices of its callees here, and",
        "the commands that call it (:mod:`crankfilm.film.precompile`).",
        '"""',
        "",
        "PLAN = (",
    ]
    for k in order:
        deps = tuple(sorted(index[c] for c in callees[k]))
        lines.append(f"    ({k[0]!r}, {k[1]!r},")
        lines += _wrapped(k[2])
        lines.append(f"     {deps!r}, frozenset({sorted(tags[k])!r})),")
    lines.append(")")
    TARGET.write_text("\n".join(lines) + "\n")
    print(f"{len(order)} kernels written to {TARGET.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
