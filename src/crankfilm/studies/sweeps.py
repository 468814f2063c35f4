"""Parameter sweeps: a grid of cases run in parallel, every finished case kept on disk.

The parts, each in its module:

- :mod:`~crankfilm.studies.spec`: the sweep file, validated whole before any work
  (:func:`load_sweep`, :func:`parse_sweep`; its shape in :mod:`~crankfilm.studies.schema`);
- :mod:`~crankfilm.studies.jobs`: what each case runs (:func:`piston_job`,
  ``crankfilm.runs.run_case``) and the wrapper that records a job's failure;
- :mod:`~crankfilm.studies.executors`: local worker processes or a Dask cluster
  (:mod:`~crankfilm.studies.cluster`);
- :mod:`~crankfilm.studies.store`: the per-case records on disk, and resume;
- :mod:`~crankfilm.studies.joins`: ``sweep.csv`` and ``sweep.nc``;
- :mod:`~crankfilm.studies.faults`: one sweep per directory, signals, lost workers.

This module runs them: :func:`run_sweep` skips the cases already done, runs a job per
remaining case on an executor, writes each case as soon as it finishes, then joins.

Faults: one sweep at a time per directory (:func:`crankfilm.studies.faults.sweep_lock`).
SIGINT and SIGTERM stop the local workers, or the cases running on a Dask cluster
(:mod:`~crankfilm.studies.cluster`), and mark each unfinished case with
``interrupted.json``; workers whose parent died (SIGKILL) end themselves within a second.
On a Dask cluster a case whose worker died is submitted again (up to
:data:`~crankfilm.studies.cluster.LOST_RESUBMITS` times) before it counts as lost.
An exception raised by the job is caught in the worker; the case is recorded with
``status = "failed"`` and ``error = "<ExceptionType>: <message>"`` (plus the traceback in
``summary.json``), and the sweep goes on.
"""

from __future__ import annotations

import traceback
from collections import Counter
from collections.abc import Callable
from concurrent.futures import Future, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from crankfilm.studies.executors import open_executor
from crankfilm.studies.jobs import Job, error_text, execute, job_name, piston_job
from crankfilm.studies.joins import SUMMARY_COLUMNS, flatten_summary, join_sweep
from crankfilm.studies.spec import SweepCase, SweepError, SweepSpec, load_sweep, parse_sweep
from crankfilm.studies.store import (
    CaseOutcome,
    read_record,
    reusable,
    sweep_key,
    write_interrupted,
    write_record,
)

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "SUMMARY_COLUMNS",
    "CaseOutcome",
    "Job",
    "ProgressFn",
    "SweepCase",
    "SweepError",
    "SweepResult",
    "SweepSpec",
    "flatten_summary",
    "join_sweep",
    "load_sweep",
    "parse_sweep",
    "piston_job",
    "run_sweep",
]

#: ``progress(done, total, outcome)``: see :func:`run_sweep`.
ProgressFn = Callable[[int, int, "CaseOutcome | None"], None]


@dataclass(frozen=True)
class SweepResult:
    """What :func:`run_sweep` did and wrote.

    Attributes
    ----------
    out_dir, csv_path, nc_path : Path
        The output directory, ``sweep.csv`` and ``sweep.nc``.
    outcomes : tuple of CaseOutcome
        One per case, in the sweep's order.
    table : pandas.DataFrame
        The contents of ``sweep.csv``.
    """

    out_dir: Path
    csv_path: Path
    nc_path: Path
    outcomes: tuple[CaseOutcome, ...]
    table: pd.DataFrame

    @property
    def n_ok(self) -> int:
        """Cases that ran (now or before) without error."""
        return sum(o.status == "ok" for o in self.outcomes)

    @property
    def n_failed(self) -> int:
        """Cases whose job failed (now or before)."""
        return sum(o.status == "failed" for o in self.outcomes)

    @property
    def n_computed(self) -> int:
        """Cases computed in this run."""
        return sum(o.computed for o in self.outcomes)

    @property
    def n_skipped(self) -> int:
        """Cases whose earlier record was reused."""
        return sum(not o.computed for o in self.outcomes)


def run_sweep(spec: SweepSpec, out_dir: str | Path, job: Job, *,
              executor: Any = None, workers: int | None = None,
              progress: ProgressFn | None = None, retry_failed: bool = False) -> SweepResult:
    """Run every case of ``spec`` not already done, then write ``sweep.csv`` and ``sweep.nc``.

    Parameters
    ----------
    spec
        From :func:`load_sweep`.
    out_dir
        Output directory (created); see :mod:`crankfilm.studies.store` for the layout.
    job
        ``job(case, bearing_model) -> (summary, dataset)``, a picklable top-level function
        (:func:`piston_job`, ``crankfilm.runs.run_case``).
    executor
        None or ``"processes"``: local worker processes; a scheduler address
        (``"tcp://host:port"``): a Dask cluster, through a new ``distributed.Client``
        closed at the end; a ``distributed.Client`` (its ``get_executor()``) or any
        ``concurrent.futures.Executor``, used as given and left open.
    workers
        Worker processes for local runs (default: the usable cores); capped at the
        number of cases to compute. Ignored for other executors.
    progress
        ``progress(done, total, outcome)``: once as ``(0, total, None)`` before the first
        case, then after each computed case. ``total`` counts the cases to compute.
    retry_failed
        Recompute cases recorded as failed by their job (default: keep them).

    Raises
    ------
    KeyboardInterrupt
        Passed on after cancelling what had not started; finished cases stay on disk and
        a rerun resumes from them.
    """
    from crankfilm.studies.faults import stop_on_signals, sweep_lock

    out = Path(out_dir)
    (out / "cases").mkdir(parents=True, exist_ok=True)
    name = job_name(job)
    keys = {sc.case_id: sweep_key(sc, name) for sc in spec.cases}
    outcomes: dict[str, CaseOutcome] = {}
    with sweep_lock(out), stop_on_signals():
        todo: list[SweepCase] = []
        for sc in spec.cases:
            rec = read_record(out, sc)
            if rec is not None and reusable(rec, keys[sc.case_id], out, sc, retry_failed):
                outcomes[sc.case_id] = CaseOutcome(sc.case_id, sc.bearing_model,
                                                   rec["status"], rec.get("error") or "", False)
            else:
                todo.append(sc)
        report = progress or (lambda done, total, outcome: None)
        report(0, len(todo), None)
        if todo:
            _compute(todo, out, job, keys, outcomes, report, executor, workers)
        csv_path, nc_path, table = join_sweep(spec, out)
    return SweepResult(out, csv_path, nc_path,
                       tuple(outcomes[sc.case_id] for sc in spec.cases), table)


def _lost(exc: BaseException) -> dict[str, Any]:
    """The result of a case the machinery lost (not the job's failure: retried)."""
    return {"status": "failed", "transient": True,
            "error": f"worker lost the case ({error_text(exc)})",
            "traceback": "".join(traceback.format_exception(exc))}


def _compute(todo: list[SweepCase], out: Path, job: Job, keys: dict[str, str],
             outcomes: dict[str, CaseOutcome], report: ProgressFn, executor: Any,
             workers: int | None) -> None:
    """Run the ``todo`` cases, writing each record as it finishes (into ``outcomes``).

    A case lost with its worker is submitted again where the executor says it can be
    (``resubmit(exc)``: a Dask cluster, up to
    :data:`~crankfilm.studies.cluster.LOST_RESUBMITS` times), else recorded as lost. On an
    interrupt (SIGINT, SIGTERM) the workers, or the cases running on the cluster, are
    stopped, every unfinished case is recorded as ``interrupted`` (transient: a rerun
    computes it) and the interrupt is passed on.
    """
    from crankfilm.studies.cluster import LOST_RESUBMITS
    from crankfilm.studies.faults import signals_live

    name = job_name(job)
    ex, close = open_executor(executor, job, workers, len(todo))
    resubmit = getattr(ex, "resubmit", lambda exc: False)
    submitted: list[Future] = []

    def submit(sc: SweepCase) -> Future:
        submitted.append(ex.submit(execute, job, sc.case, sc.bearing_model))
        return submitted[-1]

    pending = {submit(sc): sc for sc in todo}
    lost: Counter[str] = Counter()
    done, finished = 0, False
    try:
        while pending:  # rounds: the cases, then those submitted again
            waiting, again = as_completed(pending), {}
            for _ in range(len(pending)):
                with signals_live():  # the only place a signal stops the sweep
                    fut = next(waiting)
                sc = pending[fut]
                try:
                    res = fut.result()
                except Exception as exc:  # the machinery, not the job
                    if resubmit(exc) and lost[sc.case_id] < LOST_RESUBMITS:
                        lost[sc.case_id] += 1
                        again[submit(sc)] = sc
                        continue
                    res = _lost(exc)
                outcomes[sc.case_id] = write_record(out, sc, keys[sc.case_id], name, res)
                done += 1
                report(done, len(todo), outcomes[sc.case_id])
            pending = again
        finished = True
    finally:
        close(finished)  # interrupted: first, as a cluster stops its cases through the futures
        if not finished:
            for f in submitted:
                f.cancel()
            for sc in todo:
                if sc.case_id not in outcomes:
                    write_interrupted(out, sc, keys[sc.case_id], name)
