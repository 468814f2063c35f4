"""Bad inputs as a new user would type them, from a seeded generator: issue 11's table.

Run: ``python benchmarks/bad_inputs.py [--seed 11] [--n 633] [--timeout 60] [--show]
[--only CATEGORY]``.

Every example is an input that validation can (and must) refuse: case-file fields and
structure, ``--set``, both bearing modes, orbit load tables and options, sweep files and
options, output directories, and quantities of the wrong dimension by every path (issue
21: ``3570 rpm*deg`` is no speed). Each is run in-process through :func:`crankfilm.cli.main`
(:mod:`crankfilm.cli.harness`) and classified:

clean error
    non-zero exit, an ``error:`` line naming the field (or file, or option) at fault, no
    traceback, before any work started;
traceback
    a Python traceback on stderr, or an unexpected exception caught by the CLI's last
    guard (``failed unexpectedly``): a crash either way;
hang
    still running after ``--timeout`` seconds;
late error
    refused only after the real work started (a solver, a sweep's computation); examples
    marked physical (a load beyond the film's capacity) may fail there;
non-finite output
    exit status 0 with ``nan`` or ``inf`` in the output: a wrong input that produced a
    meaningless number;
meaningless success
    exit status 0 for an input that is wrong (any other output);
names no field
    a clean, early error whose message does not name the field at fault.

``--show`` lists every example that is not a clean error; ``--only dimension`` runs the
categories whose name contains the text (all their examples, no sampling).
"""

from __future__ import annotations

import argparse
import os
import random
import re
import tempfile
from collections import Counter
from pathlib import Path

from bad_input_dimensions import dimension_examples
from bad_input_dimensions import set_examples as dimension_set_examples
from bad_input_examples import (
    Example,
    bearing_examples,
    case_field_examples,
    case_file_examples,
    orbit_examples,
    out_dir_examples,
    set_syntax_examples,
    sweep_examples,
)

from crankfilm.cli.harness import invoke

# --------------------------------------------------------------------------------------
# running and classifying


#: A non-finite number in a command's output (JSON, tables, CSV).
NON_FINITE = re.compile(r"(?<![A-Za-z_])[-+]?(nan|inf|infinity)(?![A-Za-z_])", re.IGNORECASE)


def classify(e: Example, timeout: float) -> tuple[str, str]:
    """(outcome, first line of stderr) of one example."""
    r = invoke(e.args, timeout_s=timeout, watch_work=True)
    first = next((ln for ln in r.err.splitlines() if ln.strip()), "")
    if r.hung:
        return "hang", first
    if "Traceback" in r.err or "failed unexpectedly" in r.err:
        return "traceback", first
    if r.code == 0:
        if NON_FINITE.search(r.out):
            return "non-finite output", first
        return "meaningless success", first
    if r.started and not e.physical:
        return "late error", first
    if not any(x in r.err for x in e.expect):
        return "names no field", first
    return "clean error", first


def generate(seed: int, n: int, tmp: Path, only: str = "") -> list[Example]:
    """``n`` examples drawn (seeded) from every category, each category at least once;
    with ``only``, every example of the categories whose name contains it."""
    rng = random.Random(seed)
    # The many case fields (and their wrong dimensions) are sampled; every example of the
    # small categories is run.
    pools = [case_field_examples() + dimension_set_examples(), set_syntax_examples(),
             case_file_examples(tmp, rng), bearing_examples(), orbit_examples(tmp, rng),
             sweep_examples(tmp, rng), out_dir_examples(tmp), dimension_examples(tmp)]
    if only:
        return [e for pool in pools for e in pool if only in e.category]
    fixed = [e for pool in pools[1:] for e in pool]
    rest = max(0, n - len(fixed))
    chosen = fixed + rng.sample(pools[0], min(rest, len(pools[0])))
    rng.shuffle(chosen)
    return chosen[:n] if len(chosen) >= n else chosen


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--n", type=int, default=633)
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("--show", action="store_true", help="list the examples not clean")
    ap.add_argument("--only", default="", metavar="CATEGORY",
                    help="run every example of the categories whose name contains this")
    args = ap.parse_args()
    os.environ.setdefault("MPLBACKEND", "Agg")
    with tempfile.TemporaryDirectory(prefix="bad_inputs_") as td:
        tmp = Path(td)
        examples = generate(args.seed, args.n, tmp, args.only)
        counts: Counter[str] = Counter()
        by_cat: dict[str, Counter[str]] = {}
        bad = []
        for e in examples:
            outcome, line = classify(e, args.timeout)
            counts[outcome] += 1
            by_cat.setdefault(e.category, Counter())[outcome] += 1
            if outcome != "clean error":
                bad.append((outcome, e, line))
    kinds = ["clean error", "traceback", "hang", "late error", "non-finite output",
             "meaningless success", "names no field"]
    print(f"seed {args.seed}: {len(examples)} bad inputs tried\n")
    print("| outcome | count |\n|---|---|")
    print(f"| tried | {len(examples)} |")
    for k in kinds:
        print(f"| {k} | {counts[k]} |")
    print("\n| category | tried | " + " | ".join(kinds) + " |")
    print("|---|---|" + "---|" * len(kinds))
    for cat, c in sorted(by_cat.items()):
        print(f"| {cat} | {sum(c.values())} | " + " | ".join(str(c[k]) for k in kinds) + " |")
    if args.show:
        for outcome, e, line in bad:
            shown = " ".join(a if len(a) < 80 else a[:77] + "..." for a in e.args)
            print(f"\n[{outcome}] {e.category}: crankfilm {shown}\n    {line[:300]}")


if __name__ == "__main__":
    main()
