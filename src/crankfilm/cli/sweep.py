"""``crankfilm sweep``: a grid of cases in parallel, each kept on disk as it finishes."""

from __future__ import annotations

import sys
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from crankfilm.cli.display import print_table, sweep_progress
from crankfilm.errors import InputError


class JobName(StrEnum):
    """What each case of a sweep runs."""

    run = "run"
    piston = "piston"


def _job(name: JobName):
    if name is JobName.piston:
        from crankfilm.studies.sweeps import piston_job

        return piston_job
    try:  # imported here: the coupled model is heavy and only `--job run` needs it
        from crankfilm.runs import run_case
    except ImportError as exc:
        raise InputError("--job", name.value, f"the coupled run is not available ({exc}); "
                         "use --job piston") from None
    return run_case


def sweep(
    sweep_file: Annotated[Path, typer.Argument(
        metavar="SWEEP.toml", help="Sweep file: base case, \\[vary] grid, bearing_models, \\[set].",
        show_default=False)],
    out: Annotated[Path | None, typer.Option(
        "--out", help="Output directory (default: ./<sweep file name>). Rerunning into the "
        "same directory skips the cases already done.", show_default=False)] = None,
    workers: Annotated[int | None, typer.Option(
        "--workers", min=1, help="Local worker processes (default: the number of cores).",
        show_default=False)] = None,
    scheduler: Annotated[str | None, typer.Option(
        "--scheduler", metavar="ADDRESS",
        help="Run on a Dask cluster instead, e.g. tcp://host:8786 (its workers need "
        "crankfilm installed).", show_default=False)] = None,
    job: Annotated[JobName, typer.Option(
        "--job", help="What each case runs: the coupled simulation (run) or the piston "
        "alone (piston; bearing columns are NaN).")] = JobName.run,
    retry_failed: Annotated[bool, typer.Option(
        "--retry-failed", help="Recompute the cases an earlier run recorded as failed.")
    ] = False,
) -> None:
    """Run every case of a sweep file in parallel; write DIR/cases/*, sweep.csv, sweep.nc.

    Each finished case is written at once. A case that fails is recorded with its error
    and the sweep goes on; the exit status is 0 when the sweep ran, failed cases and all.
    """
    from crankfilm.results.files import prepare_out_dir
    from crankfilm.studies.faults import SweepInterrupted, check_scheduler_address
    from crankfilm.studies.sweeps import load_sweep, run_sweep

    if workers is not None and scheduler is not None:
        raise InputError("--workers", workers, "applies to local processes; with --scheduler "
                         "the cluster's workers run the cases")
    if scheduler is not None:
        check_scheduler_address(scheduler)
    spec = load_sweep(sweep_file)  # every case validated before any work
    fn = _job(job)
    out_dir = prepare_out_dir(out if out is not None else Path(sweep_file.stem))
    try:
        with sweep_progress(f"sweep {spec.name}", enabled=sys.stderr.isatty()) as progress:
            result = run_sweep(spec, out_dir, fn, executor=scheduler, workers=workers,
                               progress=progress, retry_failed=retry_failed)
    except KeyboardInterrupt as exc:
        # SIGINT (Ctrl-C) or SIGTERM: the workers are stopped, the unfinished cases recorded
        # as interrupted; exit 128 + the signal number, as a shell reports it.
        signum = exc.signum if isinstance(exc, SweepInterrupted) else 2
        typer.echo(f"interrupted: the finished cases are kept in {out_dir / 'cases'}, the "
                   "unfinished ones recorded as interrupted; run the same command again to "
                   "resume", err=True)
        raise typer.Exit(128 + signum) from None
    print_table(f"sweep {spec.name}", [
        ("cases", str(len(spec.cases))),
        ("job", job.value),
        ("ran on", f"Dask cluster {scheduler}" if scheduler else "local processes"),
        ("cases ok", str(result.n_ok)),
        ("cases failed", str(result.n_failed)),
        ("computed now", str(result.n_computed)),
        ("skipped (done before)", str(result.n_skipped)),
    ], header=None)
    # Paths as plain lines: a table would cut long ones.
    typer.echo(f"wrote {result.csv_path} (one row per case)")
    typer.echo(f"wrote {result.nc_path} (all cases along `case`)")
    typer.echo(f"each case in {result.out_dir / 'cases'}/<case_id>/")
    for o in result.outcomes:
        if o.status == "failed":
            typer.echo(f"failed: {o.case_id}: {o.error.splitlines()[0] if o.error else ''}",
                       err=True)
