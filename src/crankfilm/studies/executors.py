"""Where the cases of a sweep run: local worker processes, or a Dask cluster.

Every executor is a ``concurrent.futures.Executor``: a local ``ProcessPoolExecutor``
(:func:`local_pool`), a Dask cluster through
:class:`~crankfilm.studies.cluster.ClusterCases` (a case lost with its worker is submitted
again; a stopped sweep stops the cases running on the cluster), or one the caller passes.
Each worker limits its thread pools to one thread (:func:`crankfilm.studies.jobs.execute`,
with threadpoolctl), as Dask's nanny does, so that N workers use N cores and both give the
same numbers to the last bit.

Local workers are spawned (fresh interpreters; forking a parent that holds threads, from
numba, dask or rich, can deadlock) and each watches the sweep's process: killed outright
(SIGKILL), the sweep runs no cleanup, and the workers end themselves within a second
(:func:`crankfilm.studies.faults.watch_parent`).
"""

from __future__ import annotations

import multiprocessing
import os
import pickle
from collections.abc import Callable
from concurrent.futures import Executor, ProcessPoolExecutor
from typing import Any

from crankfilm.errors import InputError
from crankfilm.studies.jobs import Job, job_name

__all__ = ["Close", "cores", "local_pool", "open_executor"]

#: ``close(wait)``: releases what :func:`open_executor` opened (``wait=False``: interrupted).
Close = Callable[[bool], None]


def cores() -> int:
    """The cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def local_pool(workers: int) -> ProcessPoolExecutor:
    """``workers`` spawned worker processes, each watching this process."""
    from crankfilm.studies.faults import watch_parent

    return ProcessPoolExecutor(max_workers=workers,
                               mp_context=multiprocessing.get_context("spawn"),
                               initializer=watch_parent, initargs=(os.getpid(),))


def _processes(job: Job, workers: int | None, n_jobs: int) -> tuple[Executor, Close]:
    try:  # fail here, not once per case in the pool's feeder thread
        pickle.dumps(job)
    except (pickle.PicklingError, AttributeError, TypeError) as exc:
        raise TypeError(f"the job {job_name(job)} cannot be sent to worker processes "
                        f"({exc}); it must be a top-level function of a module") from None
    n = workers if workers is not None else cores()
    if n < 1:
        raise InputError("--workers", n, "must be at least 1")
    from crankfilm.studies.faults import stop_workers

    pool = local_pool(min(n, n_jobs))

    def close(wait: bool) -> None:
        if not wait:  # interrupted: running cases must stop, not finish unseen
            stop_workers(pool)
        # With the workers gone the pool's manager thread ends at once; joining it keeps
        # it from closing its wake-up pipe while the interpreter's exit handler writes to
        # that pipe (a race of Python 3.11's concurrent.futures: "Bad file descriptor").
        pool.shutdown(wait=True, cancel_futures=True)

    return pool, close


def _dask(address: str) -> tuple[Executor, Close]:
    try:
        from distributed import Client
    except ImportError:
        raise InputError("--scheduler", address, "needs Dask's distributed package "
                         "(a crankfilm dependency): reinstall crankfilm") from None

    from crankfilm.studies.faults import SCHEDULER_TIMEOUT_S, check_scheduler_address

    check_scheduler_address(address)
    try:
        client = Client(address, timeout=SCHEDULER_TIMEOUT_S)
    except Exception as exc:  # every way of not connecting is the address's problem
        raise InputError("--scheduler", address, f"cannot connect to a Dask scheduler "
                         f"({type(exc).__name__}: {' '.join(str(exc).split())[:160]})"
                         ) from None
    cases, stop = _client(client)

    def close(wait: bool) -> None:
        try:
            stop(wait)
        finally:
            client.close()

    return cases, close


def _client(client: Any) -> tuple[Executor, Close]:
    """The caller's ``distributed.Client``: stopped cases stop, the client stays open."""
    from crankfilm.studies.cluster import ClusterCases

    cases = ClusterCases(client)

    def close(wait: bool) -> None:
        if not wait:  # interrupted: the cases running on the cluster must stop too
            cases.stop()

    return cases, close


def open_executor(executor: Any, job: Job, workers: int | None,
                  n_jobs: int) -> tuple[Executor, Close]:
    """The executor to run ``n_jobs`` cases of ``job`` on, and its ``close``.

    Parameters
    ----------
    executor
        None or ``"processes"``: local worker processes (``workers`` of them, default
        the usable cores, at most ``n_jobs``); a scheduler address: a new Dask client,
        closed by ``close``; a ``distributed.Client`` or any ``Executor``: used as given
        and left open.
    """
    if executor is None or executor == "processes":
        return _processes(job, workers, n_jobs)
    if isinstance(executor, str):
        return _dask(executor)
    if hasattr(executor, "get_executor"):  # a distributed.Client: the caller owns it
        return _client(executor)
    if isinstance(executor, Executor):
        return executor, lambda wait: None
    raise TypeError(f"executor must be None, 'processes', a scheduler address, a "
                    f"distributed.Client or a concurrent.futures.Executor, not {executor!r}")
