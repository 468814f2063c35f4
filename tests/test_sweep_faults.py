"""Sweep faults: the parent stopped by SIGTERM or SIGINT, or killed by SIGKILL, leaves no
workers, and the rerun computes only the unfinished cases; one sweep at a time per
directory; a damaged record is recomputed; the resume key follows the package version and
gas.table."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import psutil
import pytest

from crankfilm.cli.harness import invoke
from crankfilm.studies.faults import sweep_lock
from crankfilm.studies.sweeps import load_sweep, piston_job, run_sweep
from tests.cli import run_cli

N_CASES = 6
# Each case runs all 12 cycles (the tolerance is out of reach): ~1.5 s on one core.
SLOW = """
[vary]
"oil.viscosity" = ["4 mPa*s", "4.5 mPa*s", "5 mPa*s", "5.5 mPa*s", "6 mPa*s", "6.5 mPa*s"]
[set]
"numerics.piston_grid" = "24x10"
"numerics.steps_per_cycle" = 120
"numerics.max_cycles" = 12
"numerics.orbit_tolerance" = 1e-12
"""
FAST = """
[vary]
"oil.viscosity" = ["4 mPa*s", "5 mPa*s", "6 mPa*s"]
[set]
"numerics.piston_grid" = "16x4"
"numerics.steps_per_cycle" = 36
"numerics.max_cycles" = 2
"""


def _args(sweep: Path, out: Path) -> list[str]:
    return ["sweep", str(sweep), "--out", str(out), "--job", "piston", "--workers", "2"]


def _command(sweep: Path, out: Path) -> list[str]:
    """The sweep as a process (what the signals are sent to)."""
    return [sys.executable, "-m", "crankfilm", *_args(sweep, out)]


def _done(out: Path) -> dict[str, int]:
    """case id -> mtime of its summary.json, for the finished cases."""
    return {p.parent.name: p.stat().st_mtime_ns for p in out.glob("cases/*/summary.json")}


def _start_and_wait_for_a_finished_case(tmp_path: Path):
    sweep = tmp_path / "slow.toml"
    sweep.write_text(SLOW)
    out = tmp_path / "out"
    proc = subprocess.Popen(_command(sweep, out), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while not _done(out):
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "no case finished in 120 s"
        time.sleep(0.2)
    children = psutil.Process(proc.pid).children(recursive=True)
    assert len(children) >= 2  # the workers (and multiprocessing's resource tracker)
    return sweep, out, proc, children


def _rerun_computes_only(sweep: Path, out: Path, before: dict[str, int]) -> None:
    r = run_cli(*_args(sweep, out))  # in-process: the rerun needs no process of its own
    assert r.returncode == 0, r.stderr
    computed = int(re.search(r"computed now\W+(\d+)", r.stdout).group(1))
    assert computed == N_CASES - len(before)
    after = _done(out)
    assert len(after) == N_CASES
    assert all(after[k] == v for k, v in before.items())  # the finished ones untouched
    assert not list(out.glob("cases/*/interrupted.json"))


@pytest.mark.slow
@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT])
def test_signal_stops_the_workers_marks_unfinished_cases_and_the_rerun_resumes(tmp_path,
                                                                               signum):
    sweep, out, proc, children = _start_and_wait_for_a_finished_case(tmp_path)
    proc.send_signal(signum)
    try:
        _, err = proc.communicate(timeout=60)
    finally:  # a sweep that did not stop must not outlive the test
        if proc.poll() is None:
            proc.kill()
            for c in children:
                if c.is_running():
                    c.kill()
    assert proc.returncode == 128 + signum
    assert "interrupted" in err and "Traceback" not in err
    gone, alive = psutil.wait_procs(children, timeout=5)
    assert not alive, f"workers still running 5 s after the signal: {alive}"
    before = _done(out)
    assert 0 < len(before) < N_CASES
    marked = {p.parent.name for p in out.glob("cases/*/interrupted.json")}
    assert marked == {f"c{i:03d}-finite" for i in range(N_CASES)} - set(before)
    rec = json.loads(next(iter(out.glob("cases/*/interrupted.json"))).read_text())
    assert rec["status"] == "interrupted"
    _rerun_computes_only(sweep, out, before)


@pytest.mark.slow
def test_sigkilled_parent_leaves_no_workers_and_the_rerun_resumes(tmp_path):
    sweep, out, proc, children = _start_and_wait_for_a_finished_case(tmp_path)
    proc.kill()
    proc.communicate(timeout=30)
    gone, alive = psutil.wait_procs(children, timeout=5)
    assert not alive, f"workers still running 5 s after the parent's SIGKILL: {alive}"
    before = _done(out)
    assert len(before) < N_CASES
    _rerun_computes_only(sweep, out, before)  # the lock died with its holder


def test_signal_during_a_record_write_is_held_until_the_write_is_done(tmp_path, monkeypatch):
    # Raised inside to_netcdf, the interrupt would leave HDF5's lock taken: a hang at exit.
    from crankfilm.results import netcdf
    from crankfilm.studies.faults import SweepInterrupted

    real, sent = netcdf.write_atomic, []

    def signalled_while_writing(path, write):
        if not sent and path.name == "result.nc":
            sent.append(path)
            os.kill(os.getpid(), signal.SIGTERM)
        return real(path, write)

    monkeypatch.setattr(netcdf, "write_atomic", signalled_while_writing)
    sweep = tmp_path / "s.toml"
    sweep.write_text(FAST)
    out = tmp_path / "out"
    with ThreadPoolExecutor(1) as pool, pytest.raises(SweepInterrupted) as info:
        run_sweep(load_sweep(sweep), out, piston_job, executor=pool)
    assert info.value.signum == signal.SIGTERM
    written = sent[0].parent
    assert (written / "result.nc").is_file() and (written / "summary.json").is_file()
    assert len(list(out.glob("cases/*/interrupted.json"))) == 2


def test_second_sweep_into_the_same_directory_is_refused(tmp_path):
    sweep = tmp_path / "s.toml"
    sweep.write_text(FAST)
    out = tmp_path / "out"
    out.mkdir()
    with sweep_lock(out):
        r = invoke(["sweep", str(sweep), "--out", str(out), "--job", "piston"])
    assert r.code == 2, r.err
    assert r.err.startswith(f"error: --out = {out}: another sweep (process {os.getpid()})")
    assert not list(out.glob("cases/*"))


def test_damaged_records_are_detected_on_resume_and_recomputed(tmp_path):
    sweep = tmp_path / "s.toml"
    sweep.write_text(FAST)
    spec = load_sweep(sweep)
    out = tmp_path / "out"
    with ThreadPoolExecutor(1) as pool:
        first = run_sweep(spec, out, piston_job, executor=pool)
        assert first.n_computed == 3
        nc = out / "cases" / "c001-finite" / "result.nc"
        nc.write_bytes(nc.read_bytes()[: nc.stat().st_size // 2])  # truncated netCDF
        js = out / "cases" / "c002-finite" / "summary.json"
        js.write_text(js.read_text()[:40])  # truncated JSON
        again = run_sweep(spec, out, piston_job, executor=pool)
    assert again.n_computed == 2 and again.n_skipped == 1
    assert {o.case_id for o in again.outcomes if o.computed} == {"c001-finite", "c002-finite"}
    assert again.table["piston.power_W"].notna().all()


def test_resume_key_follows_the_package_version_and_the_pressure_table(tmp_path, monkeypatch):
    import importlib.metadata

    from crankfilm.studies.store import sweep_key

    table = tmp_path / "p.csv"
    table.write_text("crank_angle_deg,p_cyl_Pa\n0,1e6\n90,5e5\n180,1.3e5\n270,5e5\n")
    sweep = tmp_path / "s.toml"
    sweep.write_text('[vary]\n"oil.viscosity" = ["5 mPa*s"]\n[set]\n"gas.model" = "table"\n'
                     '"gas.table" = "p.csv"\n')
    sc = load_sweep(sweep).cases[0]
    key = sweep_key(sc, "job")
    assert sweep_key(sc, "job") == key
    table.write_text("crank_angle_deg,p_cyl_Pa\n0,1.1e6\n90,5e5\n180,1.3e5\n270,5e5\n")
    edited = sweep_key(sc, "job")
    assert edited != key
    monkeypatch.setattr(importlib.metadata, "version", lambda name: "99.0")
    assert sweep_key(sc, "job") != edited


@pytest.mark.parametrize("address", ["ucx://host:8786", "nonsense", "tcp://host:99999"])
def test_scheduler_address_is_checked_before_connecting(address):
    from crankfilm.errors import InputError
    from crankfilm.studies.faults import check_scheduler_address

    with pytest.raises(InputError, match="--scheduler"):
        check_scheduler_address(address)
