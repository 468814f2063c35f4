"""The cases of a sweep on a Dask cluster: rerun when a worker dies, stopped on a signal.

:class:`ClusterCases` is the ``concurrent.futures.Executor`` a sweep submits its cases to
on a ``distributed.Client``. Two things Dask alone does not do:

- **A case whose worker died is submitted again.** The scheduler reschedules a task whose
  worker died up to ``distributed.scheduler.allowed-failures`` times, then gives up with
  ``KilledWorker`` (at once where a cluster sets it to 0). A sweep then submits the case
  afresh, up to :data:`LOST_RESUBMITS` times (:meth:`ClusterCases.resubmit`); the client
  alone writes records, so a case is in the store once however often it ran.
- **A stopped sweep stops its running cases.** Cancelling a future releases the task on the
  scheduler, but a worker cannot stop the thread already running it: the case runs on,
  unseen. Each case therefore runs under :func:`run_stoppable`, whose watcher thread waits
  on a ``distributed.Event`` of the sweep; :meth:`ClusterCases.stop` sets it, and the
  watcher raises :class:`CaseStopped` in the case's thread (``PyThreadState_SetAsyncExc``,
  delivered at the next Python bytecode, so within a time step of the solvers; never in
  the middle of an import or a numba compilation, which would leave the worker broken),
  and again until the case has ended (:func:`watched`).
  This works on a cluster the sweep does not own, without restarting anyone's workers.
"""

from __future__ import annotations

import ctypes
import os
import sys
import threading
import time
import uuid
from collections.abc import Callable
from concurrent.futures import Executor, Future
from concurrent.futures import wait as wait_futures
from typing import Any

__all__ = ["LOST_RESUBMITS", "STOP_GRACE_S", "STOP_POLL_S", "STOPPED", "CaseStopped",
           "ClusterCases", "run_stoppable", "watched"]

#: How often a case submitted again after its worker died, at most.
LOST_RESUBMITS = 2
#: How long a watcher waits on the stop event per call [s] (a set event wakes it at once).
STOP_POLL_S = 1.0
#: How long :meth:`ClusterCases.stop` waits for the running cases to end [s].
STOP_GRACE_S = 15.0
#: How often a stop waiting for a case to leave an import or a compilation looks again [s].
_DEFER_S = 0.02
#: How long a stop waits for a case it raised in to end before it raises again [s].
_RETRY_S = 0.05
#: What a stopped case returns (the sweep, stopped, records it as interrupted).
STOPPED = {"status": "stopped"}


class CaseStopped(BaseException):
    """Raised in a case's thread when its sweep stops; not an ``Exception``, so that a
    job's or :func:`~crankfilm.studies.jobs.execute`'s ``except Exception`` lets it pass."""


#: Where a case is not stopped until it has left (checked by file name of each frame): an
#: import cut halfway leaves the worker's modules broken for the cases after (seen:
#: ``ImportError: numpy._core.multiarray failed to import``), so do a compilation.
_UNSAFE = ("<frozen importlib", f"{os.sep}importlib{os.sep}", f"{os.sep}numba{os.sep}",
           f"{os.sep}llvmlite{os.sep}")


def _stoppable_now(thread_id: int) -> bool:
    """Whether thread ``thread_id`` runs none of :data:`_UNSAFE` (importing, compiling)."""
    frame = sys._current_frames().get(thread_id)
    while frame is not None:
        if any(u in frame.f_code.co_filename for u in _UNSAFE):
            return False
        frame = frame.f_back
    return True


def _raise_in(thread_id: int) -> bool:
    """Raise :class:`CaseStopped` in thread ``thread_id`` at its next bytecode."""
    n = ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(thread_id),
                                                   ctypes.py_object(CaseStopped))
    return n == 1


def _clear_in(thread_id: int) -> None:
    """Drop a :class:`CaseStopped` still pending in thread ``thread_id`` (NULL clears)."""
    ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(thread_id), None)


class _Watch:
    """The watcher of one running case: raises in it, only while it runs, until it ends.

    Once is not enough: an exception delivered while the case's thread runs a garbage
    collector callback (distributed installs one) is printed and dropped ("Exception
    ignored in ... _gc_callback"), and the case ran on (seen). So the watcher raises
    again every :data:`_RETRY_S` until the case has ended.
    """

    def __init__(self, thread_id: int, frame: Any) -> None:
        self.thread_id = thread_id
        self.frame = frame  # :func:`watched`'s: the case runs in what it calls
        self.lock = threading.Lock()
        self.ended = False
        self.raised = False

    def in_case(self) -> bool:
        """Whether the case's thread runs the case: below :func:`watched`'s frame, in a
        call other than the watch's own start and end (an exception there, or in
        :func:`watched` itself, would escape the case's handler)."""
        frame = sys._current_frames().get(self.thread_id)
        child = None
        while frame is not None and frame is not self.frame:
            child, frame = frame, frame.f_back
        return frame is not None and child is not None and child.f_code not in _OWN

    def watch(self, event: Any) -> None:
        while True:
            try:
                hit = event.wait(timeout=STOP_POLL_S)
            except Exception:  # the scheduler is gone: nobody is left to stop the case
                return
            if hit:
                break
            with self.lock:
                if self.ended:
                    return
        while True:  # stop: whenever the case is out of any import or compilation
            with self.lock:  # the case ends, or is stopped, not both
                if self.ended:
                    return
                wait = _DEFER_S
                if (self.in_case() and _stoppable_now(self.thread_id)
                        and _raise_in(self.thread_id)):
                    self.raised, wait = True, _RETRY_S
            time.sleep(wait)

    def end(self) -> bool:
        """Mark the case ended; True if it was stopped (the exception is on its way)."""
        with self.lock:
            self.ended = True
            return self.raised


def run_stoppable(stop: str, fn: Callable[..., Any], *args: Any) -> Any:
    """Run ``fn(*args)`` on a Dask worker, unless or until the event ``stop`` is set.

    Returns
    -------
    The value of ``fn``, or :data:`STOPPED` if the sweep stopped before or while it ran.
    """
    from distributed import Event, get_client

    event = Event(stop, client=get_client())
    if event.is_set():  # queued when the sweep stopped
        return STOPPED
    return watched(event, fn, *args)


def watched(event: Any, fn: Callable[..., Any], *args: Any) -> Any:
    """``fn(*args)`` in this thread, stopped once ``event.wait(timeout)`` says so.

    Returns the value of ``fn``, or :data:`STOPPED` if the stop came while it ran; no
    :class:`CaseStopped` escapes, and none is left pending in this thread.
    """
    thread = threading.get_ident()
    w = _Watch(thread, sys._getframe())
    try:
        threading.Thread(target=w.watch, args=(event,), daemon=True,
                         name="crankfilm-stop-watch").start()
        value = fn(*args)
    except CaseStopped:
        value = STOPPED
    except BaseException:
        _settle(w, thread)  # a case that failed ends its watch too
        raise
    return STOPPED if _settle(w, thread) else value


def _settle(w: _Watch, thread: int) -> bool:
    """End the watch of this thread's case; True if a stop was raised in it.

    The watcher raises no more (the thread is out of the case), but one it raised as the
    case returned may still be pending: it comes at the next call, inside the try here,
    or is cleared.
    """
    while True:
        try:
            stopped = w.end()
            if stopped:
                _clear_in(thread)
            return stopped
        except CaseStopped:
            pass  # end() now says it was stopped


#: The calls of :func:`watched` that are not the case (the watcher does not raise there).
_OWN = (threading.Thread.start.__code__, _Watch.end.__code__, _clear_in.__code__,
        _settle.__code__)


class ClusterCases(Executor):
    """Submit cases to the cluster of ``client``, each under :func:`run_stoppable`.

    Parameters
    ----------
    client : distributed.Client
        Left open by :meth:`shutdown`; the caller closes it.
    """

    def __init__(self, client: Any) -> None:
        self._client = client
        self._executor = client.get_executor(pure=False)  # each case runs, never shared
        self.stop_name = f"crankfilm-sweep-stop-{uuid.uuid4().hex}"
        self._futures: dict[Future, str] = {}  # each case's future and its task's key

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future:
        """Run ``fn`` with the positional ``args`` on the cluster, stoppable by the sweep.

        Returns the case's future; keyword arguments are refused (the cluster's task
        takes the case's own key).
        """
        if kwargs:
            raise TypeError("ClusterCases.submit takes positional arguments only")
        key = f"crankfilm-case-{uuid.uuid4().hex}"
        fut = self._executor.submit(run_stoppable, self.stop_name, fn, *args, key=key)
        self._futures[fut] = key
        return fut

    @staticmethod
    def resubmit(exc: BaseException) -> bool:
        """Whether a case that raised ``exc`` was lost with its worker (to submit again)."""
        from distributed import KilledWorker

        return isinstance(exc, KilledWorker)

    def stop(self, grace_s: float = STOP_GRACE_S) -> bool:
        """Stop every case of this executor, the running ones included.

        Sets the stop event, cancels the cases no worker has taken, waits up to
        ``grace_s`` for the others to return, cancels what is left, and drops the event
        when every case has returned.

        Returns
        -------
        bool
            True if every running case returned within ``grace_s``.
        """
        from distributed import Event

        pending = [f for f in self._futures if not f.done()]
        try:
            event = Event(self.stop_name, client=self._client)
            event.set()
            taken = {k for keys in self._client.processing().values() for k in keys}
        except Exception:  # the scheduler is gone, and its cases with it
            taken, event = set(), None
        for f in pending:  # queued: released on the scheduler, never started
            if self._futures[f] not in taken:
                f.cancel()
        # A taken case returns at its next bytecode (or at once, if not yet started).
        _, left = wait_futures(pending, timeout=grace_s)
        for f in left:
            f.cancel()
        if event is not None and not left:  # no watcher still needs the event
            try:
                event.clear()
            except Exception:  # the scheduler went meanwhile: nothing to clear
                pass
        return event is not None and not left

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        if cancel_futures:
            for f in self._futures:
                f.cancel()
        self._executor.shutdown(wait=wait)
