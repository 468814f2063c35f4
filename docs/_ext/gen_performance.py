"""The performance page's tables, from the stored benchmark runs.

Each script of ``benchmarks/`` writes ``benchmarks/results/<name>.json`` (through
``benchmarks/_record.py``): its rows (median, samples, unit), the command, the date and
the machine. :func:`markdown` renders one such file; a benchmark with no stored run says
so and how to produce it. Run alone to print every table:
``python docs/_ext/gen_performance.py``.
"""

from __future__ import annotations

import json
from pathlib import Path

RESULTS = Path(__file__).resolve().parents[2] / "benchmarks" / "results"
#: The benchmarks the page shows, in page order.
BENCHMARKS = ("bench_imports", "bench_film_goals", "bench_bearing", "bench_short_film",
              "bench_piston", "bench_run", "bench_jfo_run", "bench_jfo_search", "bench_speed",
              "bench_speed_parts",
              "ab_commands", "ab_orbits", "ab_orbits_jfo", "bench_run_outputs",
              "bench_first_run", "bench_band", "bench_asperity")
_EXTRA = ("goal", "revolutions", "films_per_step", "converged", "loads", "minimum", "band",
          "largest_relative_difference", "share_below_12", "said_compiling", "signatures")


def _num(x: float) -> str:
    return f"{x:.3g}" if abs(x) < 1000 else f"{x:.0f}"


def _cell(x) -> str:
    if isinstance(x, list):
        x = ", ".join(map(str, x)) or "–"
    return " ".join(str(x).split()).replace("|", "\\|")


def _machine(r: dict) -> str:
    m, cf = r["machine"], r["crankfilm"]
    load = m.get("load_before") or []
    busy = (f", load average {load[0]:g} before and {m['load_after'][0]:g} after"
            if load and m.get("load_after") else "")
    return (f"{r['date'][:10]}, {m['cpu']} ({m['cores']} cores{busy}), Python "
            f"{m['python']}, numpy {m['numpy']}, numba {m['numba']}; crankfilm "
            f"{cf['version']}, commit {cf['commit'][:12]}")


def table(r: dict) -> str:
    """One stored run: its command, date and machine, then its rows."""
    extra = [k for k in _EXTRA if any(k in row for row in r["rows"])]
    head = ["what", "median", "samples", "range", *extra]
    out = [f"`{r['command']}` — {_machine(r)}.", "",
           "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for row in r["rows"]:
        s, u = row["samples"], row["unit"]
        cells = [row["what"], f"{_num(row['median'])} {u}", str(len(s)),
                 f"{_num(min(s))}–{_num(max(s))} {u}", *(row.get(k, "") for k in extra)]
        out.append("| " + " | ".join(_cell(c) for c in cells) + " |")
    return "\n".join(out) + "\n"


def markdown(name: str, results: Path = RESULTS) -> str:
    """The table of benchmark ``name``, or a note that it has no stored run."""
    path = results / f"{name}.json"
    if not path.exists():
        return (f"*No stored run of this benchmark: `python benchmarks/{name}.py` writes "
                f"`benchmarks/results/{name}.json`.*\n")
    return table(json.loads(path.read_text()))


if __name__ == "__main__":
    for n in BENCHMARKS:
        print(f"## {n}\n\n{markdown(n)}")
