"""Sweep faults on a Dask cluster: a worker killed in the middle of a case, and a signal to
the sweep (the cluster's client) while cases run there.

One local cluster of two single-threaded worker processes serves the module. Its scheduler
gives up on a task at the first death of its worker (``allowed_failures=0``, as a cluster
may be configured to fail fast): the sweep, not Dask's own rescheduling, must rerun the
case.
"""

from __future__ import annotations

import os
import signal
import threading
import time
import uuid
from pathlib import Path

import pytest

from crankfilm.studies.cluster import STOPPED, CaseStopped, watched
from crankfilm.studies.faults import SweepInterrupted
from crankfilm.studies.sweeps import load_sweep, piston_job, run_sweep
from tests.test_sweep_faults import FAST

MARKS_ENV = "CRANKFILM_TEST_CLUSTER_MARKS"
# Coarse numerics: a case is 0.01-0.2 s of piston once compiled (the local fault tests').
SWEEP = FAST
CASES = {"c000-finite", "c001-finite", "c002-finite"}
#: How long a held case runs round after round of piston [s]: far beyond the test's span,
#: and a bound on how long a case that is never stopped holds the test. A bound in time,
#: not in rounds: a round's length follows the solvers' speed (150 rounds once held the
#: test for 30 s; after the speed work they took 1.5 s, less than the stop itself).
HOLD_S = 60.0


# --------------------------------------------------------------------------------------
# jobs (top level: pickled by reference into the workers)


def _marks() -> Path:
    return Path(os.environ[MARKS_ENV])


def _mu(case) -> str:
    return f"{case.oil.viscosity * 1e3:g}"


def killing_job(case, model):
    """piston_job, noting its worker's pid; the 5 mPa s case kills its worker, once."""
    marks = _marks()
    (marks / f"start-{_mu(case)}-{os.getpid()}-{uuid.uuid4().hex}").write_text("")
    if _mu(case) == "5":
        try:  # O_EXCL: exactly one attempt kills, however the attempts interleave
            with open(marks / "killed", "x") as fh:
                fh.write(str(os.getpid()))
        except FileExistsError:
            pass
        else:
            time.sleep(0.5)  # mid-case: the task has been running a while
            os.kill(os.getpid(), signal.SIGKILL)
    return piston_job(case, model)


def heartbeat_job(case, model):
    """piston_job; while ``$MARKS/hold`` exists, the 5 and 6 mPa s cases run it round after
    round, writing a heartbeat before each."""
    marks = _marks()
    beat = marks / f"{_mu(case)}-{uuid.uuid4().hex}.beat"
    held = _mu(case) != "4" and (marks / "hold").exists()
    deadline = time.monotonic() + (HOLD_S if held else 0.0)
    i = 0
    while True:
        beat.write_text(f"{i} {time.time_ns()}")
        out = piston_job(case, model)
        i += 1
        if not (marks / "hold").exists() or time.monotonic() > deadline:
            break
    (marks / f"{_mu(case)}-{uuid.uuid4().hex}.done").write_text("")
    return out


# --------------------------------------------------------------------------------------
# fixtures and helpers


@pytest.fixture(scope="module")
def marks(tmp_path_factory):
    # Set before the workers start: they copy the environment at their start.
    d = tmp_path_factory.mktemp("cluster-marks")
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv(MARKS_ENV, str(d))
        yield d


@pytest.fixture(scope="module")
def client(marks):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None,
                                  scheduler_kwargs={"allowed_failures": 0}) as cluster, \
            distributed.Client(cluster) as c:
        yield c


def _sweep(tmp_path: Path):
    path = tmp_path / "s.toml"
    path.write_text(SWEEP)
    return load_sweep(path)


def _records(out: Path) -> dict[str, int]:
    """case id -> mtime of its summary.json."""
    return {p.parent.name: p.stat().st_mtime_ns for p in out.glob("cases/*/summary.json")}


def _beats(marks: Path) -> dict[str, str]:
    return {p.name: p.read_text() for p in marks.glob("*.beat")}


def _wait_for(cond, what: str, timeout_s: float = 45) -> None:
    deadline = time.monotonic() + timeout_s
    while not cond():
        assert time.monotonic() < deadline, f"{what}: not within {timeout_s} s"
        time.sleep(0.05)


# --------------------------------------------------------------------------------------
# tests


@pytest.mark.slow
def test_a_worker_killed_mid_case_reruns_the_case_elsewhere_once(tmp_path, marks, client):
    spec = _sweep(tmp_path)
    out = tmp_path / "out"
    res = run_sweep(spec, out, killing_job, executor=client)
    assert res.n_ok == 3 and res.n_computed == 3, [o.error for o in res.outcomes]
    killed = int((marks / "killed").read_text())
    # the killed case started twice: in the worker it killed, then in another process
    pids = [int(p.name.split("-")[2]) for p in marks.glob("start-5-*")]
    assert len(pids) == 2 and pids[0] != pids[1] and killed in pids
    # one record per case, none interrupted, one row each in sweep.csv
    assert {p.name for p in (out / "cases").iterdir()} == CASES
    assert set(_records(out)) == CASES and not list(out.glob("cases/*/interrupted.json"))
    assert sorted(res.table["case_id"]) == sorted(CASES) and res.table["status"].eq("ok").all()


@pytest.mark.slow
def test_a_signal_to_the_client_stops_the_tasks_running_on_the_cluster(tmp_path, marks,
                                                                       client):
    client.wait_for_workers(2, timeout=30)  # a worker the last test killed is back
    for p in marks.iterdir():
        p.unlink()
    spec = _sweep(tmp_path)
    out = tmp_path / "out"
    (marks / "hold").write_text("")

    def signal_once_a_held_case_runs() -> None:
        _wait_for(lambda: any(n[0] in "56" for n in _beats(marks))
                  and "c000-finite" in _records(out),
                  "a held case running and a finished one")
        os.kill(os.getpid(), signal.SIGTERM)

    sender = threading.Thread(target=signal_once_a_held_case_runs, daemon=True)
    sender.start()
    with pytest.raises(SweepInterrupted):  # by address: the sweep's own client, as the CLI's
        run_sweep(spec, out, heartbeat_job, executor=client.scheduler.address)
    sender.join(1)
    # stopped within the sweep's stop: no held case ran to its end, none beats on
    assert not list(marks.glob("[56]-*.done"))
    beats = _beats(marks)
    time.sleep(2.0)  # many rounds of a case that ran on (0.01-0.2 s each)
    assert _beats(marks) == beats, "a case still runs on the cluster after the signal"

    before = _records(out)
    assert set(before) == {"c000-finite"}
    assert {p.parent.name for p in out.glob("cases/*/interrupted.json")} == CASES - {
        "c000-finite"}
    (marks / "hold").unlink()
    again = run_sweep(spec, out, heartbeat_job, executor=client)
    assert again.n_ok == 3 and again.n_computed == 2 and again.n_skipped == 1, [
        o.error for o in again.outcomes]
    after = _records(out)
    assert set(after) == CASES and after["c000-finite"] == before["c000-finite"]
    assert not list(out.glob("cases/*/interrupted.json"))


# --------------------------------------------------------------------------------------
# the stop within one worker, without a cluster


def _stop_soon(after_s: float = 0.1) -> threading.Event:
    event = threading.Event()
    threading.Timer(after_s, event.set).start()
    return event


def test_a_stop_the_case_swallowed_once_is_raised_again_until_the_case_ends():
    # A CaseStopped delivered in a garbage-collector callback is dropped (seen on a
    # cluster): the case, as here, runs on; the watcher must raise again.
    swallowed = []

    def case() -> str:
        deadline = time.monotonic() + 20.0
        while time.monotonic() < deadline:
            try:
                while time.monotonic() < deadline:
                    sum(range(100))
            except CaseStopped:
                if swallowed:
                    raise
                swallowed.append(time.monotonic())
        return "ran to its end"

    t = time.monotonic()
    assert watched(_stop_soon(), case) == STOPPED
    assert len(swallowed) == 1 and time.monotonic() - t < 5.0


def _short_case() -> str:
    time.sleep(0.01)
    return "done"


def test_a_case_that_ends_as_it_is_stopped_leaves_nothing_pending_in_its_thread():
    for after_s in (0.0, 0.005, 0.01, 0.015) * 5:  # the stop before, at, after the end
        assert watched(_stop_soon(after_s), _short_case) in ("done", STOPPED)
        t = time.monotonic()
        while time.monotonic() - t < 0.2:  # a pending CaseStopped would be raised here
            sum(range(100))
    assert watched(threading.Event(), lambda: 7) == 7  # never stopped: its value


def test_a_case_that_fails_raises_its_error_and_ends_its_watch():
    def failing() -> None:
        raise ValueError("the case's own error")

    with pytest.raises(ValueError, match="own error"):
        watched(threading.Event(), failing)
    deadline = time.monotonic() + 5.0  # the watcher looks at its case once a second
    while any(t.name == "crankfilm-stop-watch" for t in threading.enumerate()):
        assert time.monotonic() < deadline, "the watch of a failed case runs on"
        time.sleep(0.05)
