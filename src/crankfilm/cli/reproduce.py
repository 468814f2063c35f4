"""``crankfilm reproduce``: every study of Kim & Han (2004), its figures and a report."""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path
from typing import Annotated

import typer

from crankfilm.cli.compiling import announce_compiling
from crankfilm.cli.display import runs_progress


def reproduce(
    out: Annotated[Path, typer.Option("--out", help="Output directory.")] = Path("reproduce"),
    quick: Annotated[bool, typer.Option(
        "--quick", help="Coarse grids and fewer points: the whole report in a few minutes.")
    ] = False,
    full_check: Annotated[bool, typer.Option(
        "--full-check", help="Every study point on the coarse grids of --quick: a check, in "
        "minutes, that every point converges, not numbers to conclude from.")] = False,
    workers: Annotated[int, typer.Option(min=1, help="Worker processes.")] = max(
        1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else 2),
) -> None:
    """Run the paper's studies and write fig03.png … fig12.png, table2.csv,
    decomposition.csv, report.html and findings.json/.csv, with each of the paper's
    findings marked holds / does not hold, the bearing findings under every cavitation
    model."""
    from crankfilm.results.files import prepare_out_dir
    from crankfilm.studies.reproduce import reproduce as run

    if quick and full_check:
        raise typer.BadParameter("--full-check runs every point: leave out --quick",
                                 param_hint="--full-check")
    prepare_out_dir(out)
    announce_compiling(("run-finite", "run-short"))  # for the workers, on every core
    t0 = time.perf_counter()
    with runs_progress(enabled=sys.stderr.isatty()) as progress:
        res = run(out, quick=quick, workers=workers, progress=progress,
                  full_check=full_check)
    held = sum(f.holds for f in res["findings"])
    typer.echo(f"{len(res['figures'])} figures, table2.csv, decomposition.csv, findings.csv and "
               f"report.html in {out} "
               f"({time.perf_counter() - t0:.0f} s)")
    typer.echo(f"paper findings that hold: {held} of {len(res['findings'])}")
    for f in res["findings"]:
        mark = "holds        " if f.holds else "does not hold"
        typer.echo(f"  [{mark}] {f.text}")
    comp = res["cavitation"]
    parts = []
    for m in comp.models:
        h, n = comp.held(m)
        parts.append(f"{m} {h} of {n}" if n else f"{m} not judged ({comp.missing[m]})")
    typer.echo(f"bearing findings that hold, by cavitation model: {'; '.join(parts)}")
    _say_runs(res["runs"], full_check)


def _say_runs(runs, full_check: bool) -> None:
    """How the runs ended; under ``--full-check``, exit 1 unless every run attracts or is
    a collapsed film (a finding of the model)."""
    typer.echo(f"runs: {runs.total}, on an attracting periodic orbit: {runs.attracting}, "
               f"no lubricated orbit (the film collapses): {len(runs.collapsed)}")
    for word, names in (("film collapses", runs.collapsed), ("failed", runs.failed),
                        ("no periodic orbit", runs.lost), ("not shown to attract", runs.loose)):
        for name in names:
            typer.echo(f"  [{word}] {name}")
    if full_check and not runs.answered:
        raise typer.Exit(1)
