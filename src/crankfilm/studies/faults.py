"""What keeps a sweep sound when things go wrong around it.

- :func:`sweep_lock`: one sweep at a time in an output directory (``fcntl.flock`` on
  ``DIR/.sweep.lock``; the kernel drops the lock when the holder dies, even by SIGKILL).
- :func:`stop_on_signals`, :func:`signals_live`: SIGINT and SIGTERM raised as
  :class:`SweepInterrupted` (a ``KeyboardInterrupt``) in the main thread while the sweep
  waits for its workers, so both take one path: the workers are stopped and the
  unfinished cases recorded as interrupted.
- :func:`watch_parent`: the initializer of local worker processes; a thread polls
  :func:`os.getppid` and ends the worker within :data:`PARENT_POLL_S` of its parent's
  death (SIGKILL included, when no cleanup of the parent runs).
- :func:`stop_workers`: terminate (then kill) the processes of a process pool.
- :func:`file_digest`, :func:`result_intact`: SHA-256 of a file, for resume keys and to
  tell a damaged ``result.nc`` on resume.
- :func:`check_scheduler_address`: a ``--scheduler`` address checked before connecting.
"""

from __future__ import annotations

import fcntl
import hashlib
import os
import signal
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from crankfilm.errors import InputError

__all__ = ["LOCK_NAME", "PARENT_POLL_S", "SCHEDULER_PROTOCOLS", "SweepInterrupted",
           "check_scheduler_address", "file_digest", "result_intact", "signals_live",
           "stop_on_signals", "stop_workers", "sweep_lock", "watch_parent"]

#: Lock file of a sweep's output directory.
LOCK_NAME = ".sweep.lock"
#: How often a worker checks that its parent is alive [s].
PARENT_POLL_S = 0.5


class SweepInterrupted(KeyboardInterrupt):
    """The sweep was stopped by a signal (SIGTERM; SIGINT arrives as KeyboardInterrupt).

    Attributes
    ----------
    signum : int
        The signal number.
    """

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


@contextmanager
def sweep_lock(out_dir: Path, field: str = "--out") -> Iterator[Path]:
    """Hold the lock of ``out_dir`` for the duration of the block.

    Raises
    ------
    InputError
        If another sweep holds it (naming its process id when known).
    """
    path = Path(out_dir) / LOCK_NAME
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 64, 0).decode("ascii", "replace").strip()
            who = f" (process {holder})" if holder.isdigit() else ""
            raise InputError(field, str(out_dir), f"another sweep{who} is running into this "
                             "directory; wait for it to end or choose another --out") from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        yield path
    finally:
        os.close(fd)  # releases the lock


class _Signals:
    """Where the sweep stands: signals are acted on only while it waits for results."""

    live = False
    pending: int | None = None


@contextmanager
def stop_on_signals() -> Iterator[None]:
    """Within the block, SIGINT and SIGTERM raise :class:`SweepInterrupted` (main thread).

    They are acted on only inside :func:`signals_live` (while the sweep waits for its
    workers). Elsewhere they are held until the next such wait: an exception raised in the
    middle of writing a netCDF file leaves the HDF5 library's lock taken, and the process
    then hangs at exit. Outside the main thread signals cannot be caught; the block then
    runs unchanged.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum: int, frame: Any) -> None:
        if _Signals.live:
            raise SweepInterrupted(signum)
        _Signals.pending = signum

    old = {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}
    _Signals.live, _Signals.pending = False, None
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)
        held, _Signals.live, _Signals.pending = _Signals.pending, False, None
    if held is not None:  # arrived after the last wait: the work is done, the stop honoured
        raise SweepInterrupted(held)


@contextmanager
def signals_live() -> Iterator[None]:
    """Within the block, a signal held or arriving raises :class:`SweepInterrupted`."""
    if _Signals.pending is not None:
        signum, _Signals.pending = _Signals.pending, None
        raise SweepInterrupted(signum)
    _Signals.live = True
    try:
        yield
    finally:
        _Signals.live = False


def _watch(parent: int) -> None:
    while True:
        time.sleep(PARENT_POLL_S)
        if os.getppid() != parent:  # re-parented: the sweep that started us is gone
            os._exit(70)


def watch_parent(parent: int) -> None:
    """Worker initializer: exit this process soon after process ``parent`` dies.

    Also lets SIGINT pass to the parent alone (a Ctrl-C in the terminal reaches the whole
    process group; the parent decides what the workers do).
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    threading.Thread(target=_watch, args=(parent,), daemon=True,
                     name="crankfilm-parent-watch").start()


def stop_workers(pool: Any, grace_s: float = 2.0) -> None:
    """Terminate the worker processes of a ``ProcessPoolExecutor``, then kill stragglers.

    ``ProcessPoolExecutor.shutdown`` waits for running tasks (or leaves them running with
    ``wait=False``); an interrupted sweep must not leave computing workers behind.
    """
    # The pool's processes: a private attribute, stable since Python 3.2 (Python 3.14
    # adds terminate_workers() for this).
    procs = list((getattr(pool, "_processes", None) or {}).values())
    for p in procs:
        if p.is_alive():
            p.terminate()
    deadline = time.monotonic() + grace_s
    for p in procs:
        p.join(max(0.0, deadline - time.monotonic()))
        if p.is_alive():
            p.kill()
            p.join(1.0)


def file_digest(path: str | os.PathLike) -> str:
    """SHA-256 of the file at ``path`` (hex), or ``"missing"`` if it cannot be read."""
    h = hashlib.sha256()
    try:
        with open(path, "rb") as fh:
            for block in iter(lambda: fh.read(1 << 20), b""):
                h.update(block)
    except OSError:
        return "missing"
    return h.hexdigest()


def result_intact(nc: Path, digest: str | None, lock: Any) -> bool:
    """Whether ``nc`` is the result.nc its record describes (a truncated one is not).

    ``digest`` is the SHA-256 the record kept; without one (older records) the file must
    at least open. ``lock`` guards netCDF access (the HDF5 library is not thread-safe).
    """

    if not nc.is_file():
        return False
    if digest:
        return file_digest(nc) == digest
    try:  # a record written before digests were kept: the file must at least open
        import xarray as xr

        with lock:
            xr.open_dataset(nc, engine="netcdf4").close()
    except Exception:  # any failure to open is a damaged file
        return False
    return True


#: Protocols a ``--scheduler`` address may name (others need extra packages, e.g. UCX).
SCHEDULER_PROTOCOLS = ("tcp", "tls", "inproc")
#: How long to wait for a Dask scheduler to answer [s].
SCHEDULER_TIMEOUT_S = 10


def check_scheduler_address(address: str) -> None:
    """Refuse a ``--scheduler`` address that is malformed or names an unsupported protocol.

    Raises
    ------
    InputError
        Naming ``--scheduler``.
    """
    import re

    m = re.fullmatch(r"([a-z]+)://([\w.\-\[\]:]+?)(?::(\d{1,5}))?/?", address.strip())
    if m is None:
        raise InputError("--scheduler", address, "must be a scheduler address "
                         "PROTOCOL://HOST:PORT, e.g. tcp://host:8786")
    if m.group(1) not in SCHEDULER_PROTOCOLS:
        raise InputError("--scheduler", address, f"protocol {m.group(1)!r} is not supported; "
                         f"use {', '.join(p + '://' for p in SCHEDULER_PROTOCOLS)}")
    if m.group(3) is not None and not 0 < int(m.group(3)) < 65536:
        raise InputError("--scheduler", address, "the port must be in [1, 65535]")
