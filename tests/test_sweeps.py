"""Sweeps: validation of sweep files, parallel runs (processes, Dask), resume, failures.

The jobs run the real piston model on a coarse grid (well under a second a case). The
jobs defined here are top-level functions so that worker processes can unpickle them
(``tests`` is a package); they leave a marker file per call in ``$MARKS`` so that the
tests can count which cases were really computed.
"""

from __future__ import annotations

import json
import math
import multiprocessing
import os
import uuid
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import pandas as pd
import pytest
import xarray as xr

from crankfilm.errors import CaseError, InputError
from crankfilm.studies.joins import EMPTY_COLUMN, TEXT_COLUMNS
from crankfilm.studies.sweeps import (
    SUMMARY_COLUMNS,
    SweepError,
    load_sweep,
    piston_job,
    run_sweep,
)
from tests.cli import run_cli, run_process

MARKS_ENV = "CRANKFILM_TEST_SWEEP_MARKS"

COARSE = """
[set]
"numerics.piston_grid" = "24x10"
"numerics.steps_per_cycle" = 90
"numerics.max_cycles" = 30
"""


# --------------------------------------------------------------------------------------
# jobs (top level: pickled by reference into the workers)


def _mark(case, model: str) -> None:
    marks = Path(os.environ[MARKS_ENV])
    text = f"{case.piston.clearance * 1e6:.6g} {case.oil.viscosity * 1e3:.6g} {model}"
    (marks / f"{uuid.uuid4().hex}.mark").write_text(text)


def counting_job(case, model):
    """piston_job, leaving a marker per call."""
    _mark(case, model)
    return piston_job(case, model)


def flaky_job(case, model):
    """Kills its worker process on the 4 um case while ``$MARKS/crash`` exists."""
    crash = (Path(os.environ[MARKS_ENV]) / "crash").exists()
    if crash and abs(case.piston.clearance - 4e-6) < 1e-12:
        os._exit(3)
    return counting_job(case, model)


# --------------------------------------------------------------------------------------
# fixtures and helpers


@pytest.fixture(scope="module")
def marks(tmp_path_factory):
    # Set before any worker starts: spawned workers copy the environment at their start.
    d = tmp_path_factory.mktemp("marks")
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv(MARKS_ENV, str(d))
        yield d


@pytest.fixture(scope="module")
def pool(marks):
    """Two spawned workers shared by the tests (spares a start-up per sweep)."""
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as ex:
        yield ex


def computed(marks: Path) -> list[tuple[float, float, str]]:
    """(C_p [µm], μ [mPa s], model) of every job call since the last look; clears them."""
    out = []
    for m in sorted(marks.glob("*.mark")):
        c, mu, model = m.read_text().split()
        out.append((float(c), float(mu), model))
        m.unlink()
    return sorted(out)


def write_sweep(path: Path, vary: str, models: str = '["short"]', extra: str = "") -> Path:
    path.write_text(f'base = "baseline"\nbearing_models = {models}\n[vary]\n{vary}\n'
                    f"{COARSE}{extra}")
    return path


def read_csv(out: Path) -> pd.DataFrame:
    return pd.read_csv(out / "sweep.csv", keep_default_na=True)


# --------------------------------------------------------------------------------------
# executors


@pytest.mark.slow
def test_dask_local_cluster_matches_local_processes(tmp_path):
    import distributed  # a test dependency: the Dask path must be shown, not skipped
    spec = load_sweep(write_sweep(tmp_path / "four.toml", '"piston.clearance" = ["3 um", "5 um"]',
                                  models='["finite", "short"]'))
    assert [c.case_id for c in spec.cases] == ["c000-finite", "c000-short", "c001-finite",
                                               "c001-short"]
    local = run_sweep(spec, tmp_path / "local", piston_job, workers=2)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        dask = run_sweep(spec, tmp_path / "dask", piston_job, executor=client)
    assert local.n_ok == dask.n_ok == 4 and local.n_computed == dask.n_computed == 4

    a, b = read_csv(tmp_path / "local"), read_csv(tmp_path / "dask")
    assert list(a.columns) == ["case_id", "bearing_model", "status", "error",
                               "piston.clearance", *SUMMARY_COLUMNS, *TEXT_COLUMNS,
                               EMPTY_COLUMN]
    # Identical to the last bit (wall time aside): the computation is deterministic.
    pd.testing.assert_frame_equal(a.drop(columns="wall_time_s"),
                                  b.drop(columns="wall_time_s"), check_exact=True)
    assert list(a["piston.clearance"]) == pytest.approx([3e-6, 3e-6, 5e-6, 5e-6], rel=1e-12)
    assert (a["status"] == "ok").all() and a["converged"].all()
    p = a["piston.power_W"]
    assert p.gt(0).all() and p[0] != p[2]  # the clearance changes the friction
    assert p[0] == p[1]  # the piston alone does not depend on the bearing model
    assert a["main_bearing.power_W"].isna().all() and a["sub_bearing.min_film_um"].isna().all()

    with xr.open_dataset(tmp_path / "local" / "sweep.nc") as x, \
            xr.open_dataset(tmp_path / "dask" / "sweep.nc") as y:
        xr.testing.assert_identical(x.drop_vars("wall_time_s"), y.drop_vars("wall_time_s"))
        assert list(x["case"].values) == list(a["case_id"])
        assert list(x["bearing_model"].values) == ["finite", "short"] * 2
        assert list(x["piston.clearance"].values) == list(a["piston.clearance"])
        assert x["piston.clearance"].attrs["units"] == "m"
        power = float(x["piston_power"].sel(case="c001-short").mean())
        assert power == pytest.approx(p[3], rel=1e-12)
        assert "piston.clearance" not in x.attrs and x.attrs["oil.viscosity"] == pytest.approx(5e-3)
    rec = json.loads((tmp_path / "dask" / "cases" / "c001-short" / "summary.json").read_text())
    assert rec["status"] == "ok" and rec["piston"]["power_W"] == p[3]
    assert rec["varied"] == {"piston.clearance": a["piston.clearance"][3]}
    assert "piston.clearance=5 um" in rec["overrides"]
    assert rec["main_bearing"]["power_W"] is None  # NaN as JSON null


# --------------------------------------------------------------------------------------
# nothing lost


@pytest.mark.slow
def test_resume_skips_finished_cases(tmp_path, marks, pool):
    spec = load_sweep(write_sweep(tmp_path / "s.toml",
                                  '"piston.clearance" = ["3 um", "4 um", "5 um"]'))
    out = tmp_path / "out"
    first = run_sweep(spec, out, counting_job, executor=pool)
    assert first.n_computed == 3 and len(computed(marks)) == 3
    table = read_csv(out)

    again = run_sweep(spec, out, counting_job, executor=pool)
    assert again.n_skipped == 3 and again.n_computed == 0 and computed(marks) == []
    pd.testing.assert_frame_equal(read_csv(out), table)  # reused as they were

    kept = (out / "cases" / "c000-short" / "summary.json").stat().st_mtime_ns
    for f in (out / "cases" / "c001-short").iterdir():
        f.unlink()
    (out / "cases" / "c001-short").rmdir()
    third = run_sweep(spec, out, counting_job, executor=pool)
    assert computed(marks) == [(4.0, 5.0, "short")]
    assert third.n_computed == 1 and third.n_skipped == 2
    assert (out / "cases" / "c000-short" / "summary.json").stat().st_mtime_ns == kept
    pd.testing.assert_frame_equal(read_csv(out).drop(columns="wall_time_s"),
                                  table.drop(columns="wall_time_s"))


@pytest.mark.slow
def test_interrupted_sweep_resumes_without_recomputing(tmp_path, marks, pool):
    spec = load_sweep(write_sweep(tmp_path / "s.toml",
                                  '"piston.clearance" = ["3 um", "3.5 um", "4 um", "5 um"]'))
    out = tmp_path / "out"

    def interrupt_after_two(done, total, outcome):
        if done == 2:
            raise KeyboardInterrupt  # as Ctrl-C in the middle of the sweep

    own = ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn"))
    with pytest.raises(KeyboardInterrupt):
        run_sweep(spec, out, counting_job, executor=own, progress=interrupt_after_two)
    own.shutdown(wait=True)  # let the cases still in flight finish (their results are lost)
    done = sorted(p.parent.name for p in out.glob("cases/*/summary.json"))
    assert len(done) == 2 and not (out / "sweep.csv").exists()
    computed(marks)

    result = run_sweep(spec, out, counting_job, executor=pool)
    rest = {c.case_id: c for c in spec.cases if c.case_id not in done}
    assert computed(marks) == sorted((float(f"{c.case.piston.clearance * 1e6:.6g}"), 5.0,
                                      "short") for c in rest.values())
    assert result.n_skipped == 2 and result.n_computed == 2 and result.n_ok == 4
    assert read_csv(out)["piston.power_W"].notna().all()


@pytest.mark.slow
def test_failing_case_is_recorded_and_the_others_complete(tmp_path, marks, pool):
    # At 0.05 mPa*s the film cannot carry the side force: the piston hits the bore. A film
    # collapse is smooth physics: the case's default skirt is rough, and its asperities
    # would carry the load, so the sweep asks for a smooth skirt.
    spec = load_sweep(write_sweep(tmp_path / "s.toml",
                                  '"oil.viscosity" = ["5 mPa*s", "0.05 mPa*s", "8 mPa*s"]',
                                  extra='"piston.roughness" = "0 um"\n'))
    out = tmp_path / "out"
    result = run_sweep(spec, out, counting_job, executor=pool)
    assert (result.n_ok, result.n_failed) == (2, 1)
    assert len(computed(marks)) == 3
    t = read_csv(out)
    assert list(t["status"]) == ["ok", "failed", "ok"]
    bad = t.iloc[1]
    assert bad["case_id"] == "c001-short" and bad["oil.viscosity"] == pytest.approx(5e-5)
    assert bad["error"].startswith("SolverError:") and "film collapse" in bad["error"]
    assert math.isnan(bad["piston.power_W"])
    ok = t[t["status"] == "ok"]
    assert ok["error"].isna().all() and ok["piston.power_W"].gt(0).all()
    assert ok["piston.power_W"].iloc[1] > ok["piston.power_W"].iloc[0]  # more viscous oil
    rec = json.loads((out / "cases" / "c001-short" / "summary.json").read_text())
    assert rec["status"] == "failed" and rec["transient"] is False
    assert "film collapse" in rec["error"] and "Traceback" in rec["traceback"]
    assert not (out / "cases" / "c001-short" / "result.nc").exists()
    with xr.open_dataset(out / "sweep.nc") as ds:
        assert ds.sizes["case"] == 3
        assert list(ds["status"].values) == ["ok", "failed", "ok"]
        assert ds["piston_power"].sel(case="c001-short").isnull().all()
        assert ds["piston_power"].sel(case="c002-short").notnull().all()
        assert "film collapse" in str(ds["error"].sel(case="c001-short").values)

    # A failure of the job is kept on a rerun, and recomputed on request.
    again = run_sweep(spec, out, counting_job, executor=pool)
    assert again.n_computed == 0 and again.n_failed == 1 and computed(marks) == []
    retried = run_sweep(spec, out, counting_job, executor=pool, retry_failed=True)
    assert computed(marks) == [(4.0, 0.05, "short")] and retried.n_failed == 1


@pytest.mark.slow
def test_lost_worker_is_recorded_and_retried(tmp_path, marks):
    # A worker that dies (segfault, out of memory) is not the case's fault: the cases it
    # took down are recorded as failed but transient, and a rerun computes them again.
    spec = load_sweep(write_sweep(tmp_path / "s.toml",
                                  '"piston.clearance" = ["3 um", "4 um", "5 um"]'))
    out = tmp_path / "out"
    (marks / "crash").write_text("")
    try:
        first = run_sweep(spec, out, flaky_job, workers=2)
    finally:
        (marks / "crash").unlink()
    t = read_csv(out)
    lost = t.loc[t["status"] == "failed", "case_id"].tolist()
    assert "c001-short" in lost and first.n_failed == len(lost)
    assert all("worker lost the case" in e for e in t.loc[t["status"] == "failed", "error"])
    rec = json.loads((out / "cases" / "c001-short" / "summary.json").read_text())
    assert rec["transient"] is True
    computed(marks)

    second = run_sweep(spec, out, flaky_job, workers=2)
    assert second.n_ok == 3 and second.n_computed == len(lost)
    assert len(computed(marks)) == len(lost)


@pytest.mark.slow
def test_edited_sweep_recomputes_only_what_changed(tmp_path, marks, pool):
    path = write_sweep(tmp_path / "s.toml", '"piston.clearance" = ["3 um", "5 um"]')
    out = tmp_path / "out"
    run_sweep(load_sweep(path), out, counting_job, executor=pool)
    computed(marks)
    # c001 was 5 um and now is 4 um: same id, different case; its record must not be reused.
    write_sweep(path, '"piston.clearance" = ["3 um", "4 um", "5 um"]')
    result = run_sweep(load_sweep(path), out, counting_job, executor=pool)
    assert computed(marks) == [(4.0, 5.0, "short"), (5.0, 5.0, "short")]
    assert result.n_skipped == 1
    assert list(read_csv(out)["piston.clearance"]) == pytest.approx([3e-6, 4e-6, 5e-6])
    # A changed fixed override changes every case.
    write_sweep(path, '"piston.clearance" = ["3 um", "4 um", "5 um"]',
                extra='"oil.viscosity" = "6 mPa*s"\n')
    assert run_sweep(load_sweep(path), out, counting_job, executor=pool).n_computed == 3
    assert len(computed(marks)) == 3


# --------------------------------------------------------------------------------------
# bad sweep files: one clear error each, before any work

GOOD_VARY = '[vary]\n"main_bearing.clearance" = ["7 um", "11 um"]\n'

BAD = {
    "unknown top-level key": (
        'bas = "baseline"\n' + GOOD_VARY, ["bas", "unknown sweep key", "base, bearing_models"]),
    "not TOML": ('base = "baseline\n', ["not valid TOML"]),
    "missing base file": (
        'base = "nope.toml"\n' + GOOD_VARY, ["base = nope.toml", "no such case file"]),
    "vary field not a case field": (
        '[vary]\n"main_bearing.clearence" = ["7 um"]\n',
        ["vary.main_bearing.clearence", "not a case field", "radius, length, clearance, height"]),
    "vary unknown section": (
        '[vary]\n"bearings.clearance" = ["7 um"]\n',
        ["vary.bearings.clearance", "unknown section 'bearings'", "main_bearing"]),
    "vary value of the wrong dimension": (
        '[vary]\n"main_bearing.clearance" = ["7 um", "7 kg"]\n',
        ["vary.main_bearing.clearance = 7 kg", "wrong dimension"]),
    "vary value not a quantity": (
        '[vary]\n"oil.viscosity" = ["5 mPa*s", "thick"]\n',
        ["vary.oil.viscosity = thick", "not a quantity"]),
    "vary value out of range": (
        '[vary]\n"piston.clearance" = ["4 um", "-1 um"]\n',
        ["vary.piston.clearance = -1 um", "must be positive"]),
    "vary value that breaks a rule with the base": (
        '[vary]\n"piston.clearance" = ["4 um", "200 um"]\n',
        ["vary.piston.clearance = 200 um", "small against the radius"]),
    "empty vary list": (
        '[vary]\n"main_bearing.clearance" = []\n',
        ["vary.main_bearing.clearance", "at least one value"]),
    "vary not a list": (
        '[vary]\n"main_bearing.clearance" = "7 um"\n',
        ["vary.main_bearing.clearance = 7 um", "must be a list"]),
    "vary the same value twice": (
        '[vary]\n"main_bearing.clearance" = ["11 um", "0.011 mm"]\n',
        ["vary.main_bearing.clearance = 0.011 mm", "same value as '11 um'"]),
    "bearing model in vary": (
        '[vary]\n"numerics.bearing_model" = ["finite"]\n',
        ["vary.numerics.bearing_model", "bearing_models"]),
    "unknown bearing model": (
        'bearing_models = ["finite", "long"]\n' + GOOD_VARY,
        ["bearing_models = long", "unknown bearing model", "finite, short"]),
    "empty bearing models": (
        "bearing_models = []\n" + GOOD_VARY, ["bearing_models", "at least one value"]),
    "set field not a case field": (
        GOOD_VARY + '[set]\n"piston.clearence" = "4 um"\n',
        ["set.piston.clearence", "not a case field"]),
    "set value unparsable": (
        GOOD_VARY + '[set]\n"piston.clearance" = "4 s"\n',
        ["set.piston.clearance = 4 s", "wrong dimension"]),
    "field both varied and set": (
        GOOD_VARY + '[set]\n"main_bearing.clearance" = "9 um"\n',
        ["set.main_bearing.clearance", "also in [vary]"]),
    "a fixed override every case breaks on": (
        GOOD_VARY + '[set]\n"gas.model" = "table"\n',
        ["every case: gas.table = <missing>", "required by the table model"]),
    "a grid point that breaks a rule": (
        # each value is fine alone; a 13 mm rod on a 13 mm crank is not (l > r)
        '[vary]\n"rod.length" = ["36 mm", "13 mm"]\n"crank.radius" = ["9 mm", "13 mm"]\n',
        ["case c003-finite (rod.length = 13 mm, crank.radius = 13 mm): rod.length",
         "must exceed crank radius"]),
}


@pytest.mark.parametrize("kind", list(BAD))
def test_bad_sweep_file_is_one_clear_error(tmp_path, kind):
    text, expected = BAD[kind]
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(InputError) as err:
        load_sweep(path)
    message = str(err.value)
    assert "\n" not in message  # one problem, one line
    for part in expected:
        assert part in message


def test_several_problems_are_listed_together(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('bearing_models = ["long"]\nextra = 1\n[vary]\n"oil.viscosity" = []\n'
                    '"piston.clearance" = ["4 um", "4 kg"]\n')
    with pytest.raises(SweepError) as err:
        load_sweep(path)
    assert isinstance(err.value, CaseError)
    lines = str(err.value).splitlines()
    assert lines[0] == "sweep 'bad' has 4 problems:"
    for field in ("extra", "bearing_models", "vary.oil.viscosity", "vary.piston.clearance"):
        assert any(line.strip().startswith(field) for line in lines[1:]), field


def test_example_sweep_file_loads():
    spec = load_sweep(Path(__file__).parents[1] / "examples" / "clearance_sweep.toml")
    assert len(spec.cases) == 12 and spec.bearing_models == ("finite", "short")
    assert spec.varied_fields == ("main_bearing.clearance", "oil.viscosity")
    first = spec.cases[0]
    assert first.case_id == "c000-finite"
    assert first.case.piston.clearance == pytest.approx(4e-6, rel=1e-12)
    assert first.case.main_bearing.clearance == pytest.approx(7e-6, rel=1e-12)
    assert first.case.oil.viscosity == pytest.approx(3e-3, rel=1e-12)
    assert spec.cases[-1].case_id == "c005-short"
    assert spec.cases[-1].case.numerics.bearing_model == "short"


def test_paths_are_relative_to_the_sweep_file(tmp_path, monkeypatch):
    from crankfilm.config import baseline_text

    d = tmp_path / "study"
    d.mkdir()
    (d / "my_case.toml").write_text(baseline_text().replace('"5 mPa*s"', '"7 mPa*s"'))
    rows = "\n".join(f"{a},{2e5 + 1e5 * (a % 180)}" for a in range(0, 360, 30))
    for name in ("p1.csv", "p2.csv"):
        (d / name).write_text("crank_angle_deg,p_cyl_Pa\n" + rows + "\n")
    (d / "s.toml").write_text('base = "my_case.toml"\n[vary]\n"gas.table" = ["p1.csv", "p2.csv"]'
                              '\n[set]\n"gas.model" = "table"\n')
    monkeypatch.chdir(tmp_path)  # not the sweep file's directory
    spec = load_sweep("study/s.toml")
    assert spec.base_path == (d / "my_case.toml").resolve()
    assert [c.case.gas.table for c in spec.cases] == [(d / "p1.csv").resolve(),
                                                      (d / "p2.csv").resolve()]
    assert spec.cases[0].case.oil.viscosity == pytest.approx(7e-3)
    assert dict(spec.cases[1].varied) == {"gas.table": str((d / "p2.csv").resolve())}


# --------------------------------------------------------------------------------------
# the command (the first run is its one smoke test as a process)


@pytest.mark.slow
def test_cli_sweep_piston_writes_the_files_and_resumes(tmp_path):
    path = write_sweep(tmp_path / "two.toml", '"piston.clearance" = ["3 um", "5 um"]')
    out = tmp_path / "out"
    r = run_process("sweep", str(path), "--job", "piston", "--workers", "2", "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert "cases ok" in r.stdout and "sweep.csv" in r.stdout
    t = read_csv(out)
    assert list(t["case_id"]) == ["c000-short", "c001-short"]
    assert list(t.columns[:5]) == ["case_id", "bearing_model", "status", "error",
                                   "piston.clearance"]
    assert (t["status"] == "ok").all() and t["piston.leakage_cm3_per_h"].gt(0).all()
    for cid in t["case_id"]:
        assert (out / "cases" / cid / "result.nc").is_file()
        rec = json.loads((out / "cases" / cid / "summary.json").read_text())
        assert rec["job"] == "crankfilm.studies.jobs:piston_job"
    with xr.open_dataset(out / "sweep.nc") as ds:
        assert ds.sizes["case"] == 2 and ds.sizes["crank_angle"] == 90

    again = run_cli("sweep", str(path), "--job", "piston", "--out", str(out))
    assert again.returncode == 0, again.stderr
    assert "skipped" in again.stdout
    assert (read_csv(out)["wall_time_s"] == t["wall_time_s"]).all()  # nothing recomputed


def test_cli_bad_sweep_file_is_one_line(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('[vary]\n"main_bearing.clearance" = ["7 um", "7 kg"]\n')
    r = run_cli("sweep", str(path), "--job", "piston", "--out", str(tmp_path / "out"))
    assert r.returncode != 0
    assert "Traceback" not in r.stderr
    assert r.stderr.strip().splitlines() == [
        "error: vary.main_bearing.clearance = 7 kg: wrong dimension: needs a unit "
        "convertible to m"]
    assert not (tmp_path / "out").exists()  # nothing done


def test_a_job_worker_processes_cannot_receive_is_refused_up_front(tmp_path):
    spec = load_sweep(write_sweep(tmp_path / "s.toml", '"piston.clearance" = ["4 um"]'))
    with pytest.raises(TypeError, match="top-level function"):
        run_sweep(spec, tmp_path / "out", lambda case, model: piston_job(case, model))
    assert not list((tmp_path / "out" / "cases").iterdir())


def test_vary_together_steps_fields_in_lock_step_within_the_factorial_grid():
    from crankfilm.studies.sweeps import parse_sweep

    spec = parse_sweep({
        "bearing_models": ["short"],
        "vary": {"oil.viscosity": ["3 mPa*s", "5 mPa*s"]},
        "vary_together": {"main_bearing.clearance": ["7 um", "13 um"],
                          "sub_bearing.clearance": ["8 um", "12 um"]},
    })
    assert len(spec.cases) == 4
    pairs = {(c.case.oil.viscosity, c.case.main_bearing.clearance, c.case.sub_bearing.clearance)
             for c in spec.cases}
    assert pairs == {(3e-3, 7e-6, 8e-6), (3e-3, 13e-6, 12e-6), (5e-3, 7e-6, 8e-6),
                     (5e-3, 13e-6, 12e-6)}
    assert spec.varied_fields == ("oil.viscosity", "main_bearing.clearance",
                                  "sub_bearing.clearance")


def test_vary_together_lists_of_unequal_length_are_refused():
    from crankfilm.errors import InputError
    from crankfilm.studies.sweeps import parse_sweep

    with pytest.raises(InputError, match="same length"):
        parse_sweep({"vary_together": {"main_bearing.clearance": ["7 um", "13 um"],
                                       "sub_bearing.clearance": ["8 um"]}})
