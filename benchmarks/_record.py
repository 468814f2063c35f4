"""What a benchmark script stores besides what it prints: ``results/<name>.json``.

Each file holds the rows the script timed (median, every sample, unit), the command line,
the date, the machine (CPU model, cores, load before and after, Python and the numeric
libraries' versions) and the crankfilm version and commit, so the performance page
(``docs/_ext/gen_performance.py``) can show what was measured where.
"""

from __future__ import annotations

import datetime
import json
import os
import platform
import statistics
import subprocess
import sys
from pathlib import Path

RESULTS = Path(__file__).resolve().parent / "results"


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _version(module: str) -> str:
    try:
        return __import__(module).__version__
    except ImportError:
        return "absent"


def _commit() -> str:
    root = Path(__file__).resolve().parents[1]
    try:
        head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True,
                              text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no",
                                "src"], cwd=root, capture_output=True, text=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return head + ("+dirty" if dirty.strip() else "")


def _load() -> list[float]:
    return [round(x, 2) for x in os.getloadavg()] if hasattr(os, "getloadavg") else []


class Record:
    """The rows of one benchmark run; :meth:`save` writes them."""

    def __init__(self, name: str, title: str) -> None:
        self.name, self.title = name, title
        self.load_before = _load()
        self.started = datetime.datetime.now(datetime.UTC)
        self.rows: list[dict] = []

    def add(self, what: str, samples: list[float], unit: str, **extra) -> float:
        """Keep one timed quantity; returns its median."""
        median = statistics.median(samples)
        self.rows.append({"what": what, "median": median, "unit": unit,
                          "samples": list(samples), **extra})
        return median

    def save(self) -> Path:
        import crankfilm

        data = {
            "benchmark": self.name, "title": self.title,
            "command": "python " + " ".join(["benchmarks/" + Path(sys.argv[0]).name,
                                             *sys.argv[1:]]),
            "date": self.started.isoformat(timespec="seconds"),
            "seconds": (datetime.datetime.now(datetime.UTC) - self.started).total_seconds(),
            "machine": {"cpu": _cpu_model(), "cores": os.cpu_count(),
                        "system": f"{platform.system()} {platform.release()}",
                        "python": platform.python_version(), "numpy": _version("numpy"),
                        "numba": _version("numba"), "scipy": _version("scipy"),
                        "load_before": self.load_before, "load_after": _load()},
            "crankfilm": {"version": crankfilm.__version__, "commit": _commit()},
            "rows": self.rows,
        }
        RESULTS.mkdir(exist_ok=True)
        path = RESULTS / f"{self.name}.json"
        path.write_text(json.dumps(data, indent=1, ensure_ascii=False) + "\n")
        print(f"stored in {path}")
        return path
