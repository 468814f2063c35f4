"""Wall time and revolutions of ``crankfilm run`` on the baseline, per bearing model.

Run: ``python benchmarks/bench_run.py [--repeat 3] [--profile]``. Times the whole command
(imports, the run, writing the outputs) and prints the revolutions and the largest
Floquet multipliers. ``--profile`` prints where the time of the finite run goes
(cProfile, top functions by own time).
"""

from __future__ import annotations

import argparse
import cProfile
import json
import pstats
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _record import Record


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--profile", action="store_true")
    args = ap.parse_args()
    rec = Record("bench_run", "crankfilm run on the baseline, per bearing model")
    from crankfilm.config import load_case

    case = load_case(None, [])
    b = case.numerics.bearing_grid
    p = case.numerics.piston_grid
    print(f"crankfilm run, baseline: bearing grid {b[0]}x{b[1]}, piston grid {p[0]}x{p[1]}, "
          f"{case.numerics.steps_per_cycle} steps/cycle")
    with tempfile.TemporaryDirectory() as tmp:
        for model in ("finite", "short"):
            cmd = [sys.executable, "-m", "crankfilm", "run", "--bearing-model", model,
                   "--out", tmp]
            subprocess.run(cmd, check=True, capture_output=True)  # compile caches
            walls = []
            for _ in range(args.repeat):
                t = time.perf_counter()
                subprocess.run(cmd, check=True, capture_output=True)
                walls.append(time.perf_counter() - t)
            s = json.loads((Path(tmp) / "summary.json").read_text())
            st = s["stability"]
            rec.add(f"`crankfilm run --bearing-model {model}`, the command's wall time",
                    walls, "s", revolutions=s["cycles"], converged=s["converged"],
                    run_alone_s=s["wall_time_s"])
            print(f"  {model:6s}: command median {statistics.median(walls):6.2f} s over "
                  f"{args.repeat} (run alone {s['wall_time_s']:.2f} s), {s['cycles']} "
                  f"revolutions, converged {s['converged']}, |λ|max piston "
                  f"{st['piston_max_multiplier']:.4f}, shaft {st['shaft_max_multiplier']:.4f}")
    rec.save()
    if args.profile:
        from crankfilm.runs import simulate

        prof = cProfile.Profile()
        prof.runcall(simulate, case, "finite")
        pstats.Stats(prof).sort_stats("tottime").print_stats(12)


if __name__ == "__main__":
    main()
