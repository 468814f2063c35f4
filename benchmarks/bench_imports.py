"""What starting crankfilm costs: import time and the heavy libraries loaded, per entry point.

Run: ``python benchmarks/bench_imports.py [--repeat 5]``. Each statement runs in a fresh
process; the time is measured inside it (interpreter start-up not counted), the median of
the repeats is printed with the heavy libraries it left in ``sys.modules``. The process
wall time of ``crankfilm --help`` is printed too (start-up included).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time

from _record import Record

HEAVY = ("pydantic", "pint", "pandas", "dask", "numba", "scipy.sparse", "xarray",
         "matplotlib", "CoolProp")
STATEMENTS = {
    "import crankfilm": "import crankfilm",
    "import crankfilm.cli": "import crankfilm.cli",
    "crankfilm --help": "from crankfilm.cli import main\ntry:\n    main(['--help'])\n"
                        "except SystemExit:\n    pass",
    "load_case(None)": "import crankfilm\ncrankfilm.load_case(None)",
}


def _probe(code: str) -> tuple[float, list[str]]:
    src = (f"import time\nt = time.perf_counter()\n{code}\nt = time.perf_counter() - t\n"
           f"import json, sys\nprint(json.dumps([t, [m for m in {HEAVY!r} if m in sys.modules]]))")
    out = subprocess.run([sys.executable, "-c", src], capture_output=True, text=True,
                         check=True).stdout
    t, loaded = json.loads(out.strip().splitlines()[-1])
    return t, loaded


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    rec = Record("bench_imports", "Starting crankfilm: import time per entry point")
    for name, code in STATEMENTS.items():
        runs = [_probe(code) for _ in range(args.repeat)]
        t = rec.add(name, [r[0] for r in runs], "s", loads=runs[-1][1])
        print(f"{name:22s} {t:7.3f} s   loads: {', '.join(runs[-1][1]) or '-'}")
    walls = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "crankfilm", "--help"], check=True,
                       capture_output=True)
        walls.append(time.perf_counter() - t0)
    t = rec.add("process wall time of crankfilm --help (start-up included)", walls, "s")
    print(f"{'process --help':22s} {t:7.3f} s   (start-up included)")
    rec.save()


if __name__ == "__main__":
    main()
