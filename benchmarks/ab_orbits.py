"""The orbit searches of two checkouts in turn, timed in CPU seconds inside the process.

Run: ``python benchmarks/ab_orbits.py BEFORE_SRC [--rounds 5] [--only NAME ...]
[--name RECORD]`` (``BEFORE_SRC`` as for ``ab_commands.py``: the ``src`` folder of another
checkout; the jfo run, about ten times as long as the others, only when named, stored
as ``--name ab_orbits_jfo`` on the performance page).

``ab_commands.py`` times whole commands by the wall clock, once per checkout and round.
On a virtual machine whose speed drifts by 10-20 % from minute to minute that hides a
change of a few per cent, and a command's imports and files blur what the solver's own
change did. Here each round starts one process per checkout, in turn; the process loads
its kernels with one search of its own, then times two more: ``runs.run_piston``
(``piston``) or ``runs.simulate`` (``finite``, ``short``, and ``jfo``: the finite run
with its bearings under JFO, the skirt under Reynolds as in ``bench_jfo_run.py``; the
piston, the shaft and the dataset), its piston orbit forgotten before each, by
``time.process_time`` (the CPU seconds of the process; a search runs on one thread and
waits for nothing, so they stay close to the wall time, which is stored beside them).
The medians over all rounds are stored with every sample and the revolutions each
checkout integrated (they must match unless the change moved the orbit search's path).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

from _record import Record

ROOT = Path(__file__).resolve().parents[1]

#: What a child process times: ``piston`` or the bearing model of a coupled run.
SEARCHES = ("piston", "finite", "short", "jfo")

_CHILD = """
import json, sys, time
from crankfilm import runs
from crankfilm.config import load_case
what = sys.argv[1]
jfo = ["numerics.cavitation=jfo", "numerics.piston_cavitation=reynolds"]
case = load_case(None, jfo if what == "jfo" else [])
def once():
    runs._PISTONS.clear()  # the piston's orbit is searched again every time
    cpu, wall = time.process_time(), time.perf_counter()
    if what == "piston":
        run = runs.run_piston(case)
        revs = {"piston": run.cycles}
    else:
        sim = runs.simulate(case, "finite" if what == "jfo" else what)
        revs = {"piston": sim.piston.cycles, "shaft": sim.shaft.revolutions}
    return time.process_time() - cpu, time.perf_counter() - wall, revs
once()
print(json.dumps([once() for _ in range(2)]))
"""


def _samples(what: str, src: str) -> list:
    env = {**os.environ, "PYTHONPATH": src}
    out = subprocess.run([sys.executable, "-c", _CHILD, what], env=env, check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("before", help="src folder of the checkout to compare against")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--only", nargs="*", choices=SEARCHES,
                    default=[s for s in SEARCHES if s != "jfo"],
                    help="searches to time (default: all but jfo, a run of its own)")
    ap.add_argument("--name", default="ab_orbits",
                    help="stored as benchmarks/results/NAME.json")
    a = ap.parse_args()
    trees = {"before": str(Path(a.before).resolve()), "after": str(ROOT / "src")}
    rec = Record(a.name, f"The orbit searches in CPU seconds, {trees['before']} against "
                 "this checkout")
    for what in a.only:
        got: dict[str, list] = {tag: [] for tag in trees}
        for _ in range(a.rounds):
            for tag, src in trees.items():
                got[tag] += _samples(what, src)
        med = {}
        for tag, rows in got.items():
            cpu = [r[0] for r in rows]
            med[tag] = rec.add(f"{what}, {tag}", cpu, "CPU s", minimum=min(cpu),
                               wall=[r[1] for r in rows], revolutions=rows[-1][2])
        revs = {tag: rows[-1][2] for tag, rows in got.items()}
        print(f"{what:8s} before {med['before']:6.3f} CPU s  after {med['after']:6.3f} CPU s  "
              f"ratio {med['after'] / med['before']:.3f}   revolutions {revs['before']} -> "
              f"{revs['after']}", flush=True)
    rec.save()


if __name__ == "__main__":
    main()
