"""The per-case jobs of a sweep, and the wrapper that runs one in a worker.

A job is ``job(case, bearing_model) -> (summary, dataset)``, a picklable top-level
function: :func:`piston_job` here, or the coupled run :func:`crankfilm.runs.run_case`.
:func:`execute` runs it in a worker process and never raises for the job's own errors: an
exception is returned as a failed result, with ``error = "<ExceptionType>: <message>"``
and the traceback, and the sweep goes on. A run that does not converge is not a failure:
it is ``ok`` with ``converged = false``.
"""

from __future__ import annotations

import multiprocessing
import time
import traceback
from collections.abc import Callable
from functools import cache
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import xarray as xr

    from crankfilm.config import Case

__all__ = ["Job", "error_text", "execute", "job_name", "piston_job"]

#: ``job(case, bearing_model) -> (summary, dataset)``; must be a picklable top-level function.
Job = Callable[["Case", str], "tuple[dict, xr.Dataset]"]


def piston_job(case: Case, bearing_model: str) -> tuple[dict, xr.Dataset]:
    """The piston alone (:func:`crankfilm.runs.run_piston`) as a sweep job.

    The piston model holds the crankshaft fixed and has no journal bearings, so the
    ``main_bearing`` and ``sub_bearing`` sections of the summary are NaN and the result
    does not depend on ``bearing_model`` (it is recorded only).

    Returns
    -------
    summary : dict
        Shaped like ``crankfilm run``'s summary.json
        (:func:`crankfilm.results.summaries.run_summary` without a shaft).
    dataset : xarray.Dataset
        :func:`crankfilm.results.datasets.piston_dataset`.

    Raises
    ------
    SolverError
        If the piston film collapses.
    """
    from crankfilm.results.datasets import piston_dataset
    from crankfilm.results.summaries import run_summary
    from crankfilm.runs import run_piston

    t0 = time.perf_counter()
    run = run_piston(case)
    summary = run_summary(case, bearing_model, run, None, time.perf_counter() - t0)
    return summary, piston_dataset(run, case)


def job_name(job: Callable) -> str:
    """``module:qualified name`` of a job (recorded with each case, part of its key)."""
    return f"{getattr(job, '__module__', '?')}:{getattr(job, '__qualname__', repr(job))}"


def error_text(exc: BaseException) -> str:
    """``"<ExceptionType>: <message>"``, the ``error`` of a failed case."""
    text = str(exc).strip() or "(no message)"
    return f"{type(exc).__name__}: {text}"


@cache
def _one_thread_per_worker() -> None:
    """Limit the BLAS and OpenMP pools of this worker process to one thread, once.

    So that N workers use N cores, and the numbers match a Dask run (whose nanny sets the
    same limit) to the last bit. The libraries are loaded first: threadpoolctl limits the
    pools it finds.
    """
    import numpy  # noqa: F401
    import scipy.linalg  # noqa: F401
    from threadpoolctl import threadpool_limits

    threadpool_limits(limits=1)


def execute(job: Job, case: Case, bearing_model: str) -> dict[str, Any]:
    """Run ``job`` in a worker: ``{"status": "ok", "summary", "dataset"}`` or
    ``{"status": "failed", "error", "traceback"}``.

    In a worker process (not the sweep's own, where the executor may be a thread pool)
    the thread pools are first limited to one thread.
    """
    import xarray as xr

    from crankfilm.results.diagnose import check_summary, explained

    if multiprocessing.parent_process() is not None:
        _one_thread_per_worker()
    try:
        with explained(case):
            summary, ds = job(case, bearing_model)
        if not isinstance(summary, dict) or not isinstance(ds, xr.Dataset):
            raise TypeError(f"the job {job_name(job)} must return (dict, xarray.Dataset), "
                            f"got ({type(summary).__name__}, {type(ds).__name__})")
        check_summary(summary)  # no eccentricity >= 1, no stray NaN or inf
    except Exception as exc:  # every job failure is recorded, the sweep goes on
        return {"status": "failed", "error": error_text(exc),
                "traceback": traceback.format_exc()}
    return {"status": "ok", "summary": summary, "dataset": ds}
