"""The speed of the main jobs: the commands' wall times, their revolutions, and where the
time of each goes.

Run: ``python benchmarks/bench_speed.py [--repeat 3] [--skip-commands]``.

1. Wall time of each command as a user runs it (a fresh process, warm numba cache),
   median of ``--repeat``: ``crankfilm piston``, ``crankfilm run`` (finite),
   ``crankfilm run --bearing-model short``, the JFO shaft run
   (``--set numerics.cavitation=jfo --set numerics.piston_cavitation=reynolds``), and
   ``python -c "import crankfilm.cli"``.
2. In this process, one coupled run per bearing model split into its parts: every
   revolution of the piston and of the shaft is timed and counted per level (grid and
   steps), with the film solves per step (each bearing's film counts once per solve: a
   count the machine's load does not change); the rest (start-up, outputs, the
   dataset) is what remains; the CLI's files and figures are in the command's time
   only. Stored as ``results/bench_speed_parts.json``.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from collections import defaultdict

from _record import Record

COMMANDS = {
    "crankfilm piston": ["piston"],
    "crankfilm run": ["run"],
    "crankfilm run --bearing-model short": ["run", "--bearing-model", "short"],
    "crankfilm run (jfo shaft, reynolds piston)": [
        "run", "--set", "numerics.cavitation=jfo", "--set", "numerics.piston_cavitation=reynolds"],
}


def _wall(cmd: list[str], repeat: int) -> list[float]:
    subprocess.run(cmd, check=True, capture_output=True)  # numba caches
    walls = []
    for _ in range(repeat):
        t = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        walls.append(time.perf_counter() - t)
    return walls


def commands(repeat: int) -> None:
    """Median wall time of each command, in fresh processes."""
    rec = Record("bench_speed", "The commands' wall times")
    print(f"{'command':48s} median of {repeat} [s]")
    with tempfile.TemporaryDirectory() as tmp:
        for name, args in COMMANDS.items():
            out = ["--out", tmp] if args[0] == "run" else []
            cmd = [sys.executable, "-m", "crankfilm", *args, *out]
            print(f"{name:48s} {rec.add(name, _wall(cmd, repeat), 's'):8.2f}", flush=True)
    cmd = [sys.executable, "-c", "import crankfilm.cli"]
    name = 'python -c "import crankfilm.cli"'
    print(f"{name:48s} {rec.add(name, _wall(cmd, repeat), 's'):8.2f}", flush=True)
    rec.save()


def parts(model: str, overrides: list[str], rec: Record | None = None) -> None:
    """One coupled run, its revolutions timed per body and level, with the film solves
    per step (a count that does not depend on the machine's load: each bearing's film
    counts once per solve)."""
    from crankfilm import runs
    from crankfilm.config import load_case
    from crankfilm.dynamics import crankshaft, piston, piston_newton, step
    from crankfilm.runs import simulate

    runs._PISTONS.clear()  # each run solves its piston, as a command does

    spent: dict[tuple, list[float]] = defaultdict(list)
    solves: dict[tuple, int] = defaultdict(int)
    steps: dict[tuple, int] = defaultdict(int)
    now: list[tuple] = [()]

    def timed(fn, body):
        def wrapper(par, *args, **kwargs):
            g = par.grid if body == "piston" else par.films.grid
            n = len(args[0].phi) if body == "piston" else len(args[0])
            i = 3 if body == "piston" else 2  # position of ``tangent``
            tangent = args[i] if len(args) > i else kwargs.get("tangent", False)
            key = (body, f"{g.n_theta}x{g.n_axial}/{n}", "tangent" if tangent else "plain")
            now[0], t = key, time.perf_counter()
            try:
                return fn(par, *args, **kwargs)
            finally:
                spent[key].append(time.perf_counter() - t)
                steps[key] += n
        return wrapper

    def counted(fn):
        def wrapper(*args, **kwargs):
            solves[now[0]] += 1
            return fn(*args, **kwargs)
        return wrapper

    piston.piston_cycle, pc = timed(piston.piston_cycle, "piston"), piston.piston_cycle
    crankshaft.shaft_cycle, sc = timed(crankshaft.shaft_cycle, "shaft"), crankshaft.shaft_cycle
    piston_newton.skirt_film, sf = counted(piston_newton.skirt_film), piston_newton.skirt_film
    step.solve_bearing, sb = counted(step.solve_bearing), step.solve_bearing
    import crankfilm.dynamics.piston_orbit as po
    po.piston_cycle = piston.piston_cycle
    try:
        case = load_case(None, overrides)
        t = time.perf_counter()
        simulate(case, model)
        total = time.perf_counter() - t
    finally:
        piston.piston_cycle = po.piston_cycle = pc
        crankshaft.shaft_cycle = sc
        piston_newton.skirt_film, step.solve_bearing = sf, sb
    print(f"\n{model} run {' '.join(overrides)}: {total:.2f} s in this process")
    print(f"  {'body':7s} {'level':12s} {'kind':8s} {'revs':>4s} {'s':>7s} {'s/rev':>7s} "
          f"{'films/step':>10s}")
    run = f"{model} run" + (f" ({', '.join(overrides)})" if overrides else "")
    for (body, level, kind), ts in spent.items():
        per = solves[(body, level, kind)] / steps[(body, level, kind)]
        print(f"  {body:7s} {level:12s} {kind:8s} {len(ts):4d} {sum(ts):7.2f} "
              f"{sum(ts) / len(ts):7.2f} {per:10.2f}")
        if rec is not None:
            rec.add(f"{run}: {body} {level} {kind}, per revolution", ts, "s",
                    revolutions=len(ts), films_per_step=round(per, 2))
    rest = total - sum(sum(ts) for ts in spent.values())
    print(f"  {'rest (start-up, outputs, dataset)':37s} {rest:7.2f}")
    if rec is not None:
        rec.add(f"{run}: in one process", [total], "s")
        rec.add(f"{run}: the rest (start-up, outputs, dataset)", [rest], "s")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--skip-commands", action="store_true")
    ap.add_argument("--commands-only", action="store_true",
                    help="only the commands (e.g. of another checkout: PYTHONPATH=its/src)")
    args = ap.parse_args()
    if not args.skip_commands:
        commands(args.repeat)
    if args.commands_only:
        return
    rec = Record("bench_speed_parts", "Where one run's time goes, level by level")
    parts("finite", [], rec)
    parts("short", [], rec)
    parts("finite", ["numerics.cavitation=jfo", "numerics.piston_cavitation=reynolds"], rec)
    rec.save()


if __name__ == "__main__":
    main()
