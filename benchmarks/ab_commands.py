"""The main commands of two checkouts timed in turn, on the same machine in one session.

Run: ``python benchmarks/ab_commands.py BEFORE_SRC [--repeat 3] [--only NAME ...]``,
``BEFORE_SRC`` the ``src`` folder of another checkout (e.g. a worktree at an older
commit: ``git worktree add --detach /tmp/before 08523c8``, then ``/tmp/before/src``);
this checkout's ``src`` is the other.

On a shared or virtual machine the same command scatters by 10-20 % from one run to the
next, and a median stored at another hour is no baseline. So each command runs once per
checkout to fill its numba cache, then ``--repeat`` times for each, alternating before and
after in fresh processes; the medians and their ratio are printed and stored
(``results/ab_commands.json``), with the fastest run of each: a burst of load on the
machine lengthens a run and never shortens one, so the fastest is the cost least
disturbed.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _record import Record
from bench_speed import COMMANDS

ROOT = Path(__file__).resolve().parents[1]


def _time(args: list[str], src: str) -> float:
    env = {**os.environ, "PYTHONPATH": src}
    t = time.perf_counter()
    subprocess.run([sys.executable, "-m", "crankfilm", *args], env=env, check=True,
                   capture_output=True)
    return time.perf_counter() - t


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("before", help="src folder of the checkout to compare against")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--only", nargs="*", choices=list(COMMANDS), default=list(COMMANDS))
    a = ap.parse_args()
    trees = {"before": str(Path(a.before).resolve()), "after": str(ROOT / "src")}
    rec = Record("ab_commands", f"The main commands, {trees['before']} against this checkout")
    with tempfile.TemporaryDirectory() as tmp:
        for name in a.only:
            args = COMMANDS[name] + (["--out", tmp] if COMMANDS[name][0] == "run" else [])
            for src in trees.values():
                _time(args, src)  # each checkout's kernels into its cache
            samples: dict[str, list[float]] = {k: [] for k in trees}
            for _ in range(a.repeat):
                for tag, src in trees.items():
                    samples[tag].append(_time(args, src))
            med = {tag: rec.add(f"{name}, {tag}", s, "s", minimum=min(s))
                   for tag, s in samples.items()}
            low = {tag: min(s) for tag, s in samples.items()}
            print(f"{name:45s} before {med['before']:6.2f} s  after {med['after']:6.2f} s  "
                  f"ratio {med['after'] / med['before']:.2f}   (fastest: {low['before']:.2f}, "
                  f"{low['after']:.2f}, ratio {low['after'] / low['before']:.2f})", flush=True)
    rec.save()


if __name__ == "__main__":
    main()
