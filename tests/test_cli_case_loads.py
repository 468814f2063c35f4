"""`crankfilm loads` and `crankfilm case show|new` through the command line.

In-process (typer's CliRunner) but for one smoke test of each command as a process."""

from __future__ import annotations

import csv
import subprocess
import sys

import numpy as np
import pytest
from typer.testing import CliRunner

from crankfilm import adapters
from crankfilm.cli import app, main
from crankfilm.config import load_case
from crankfilm.mechanism.loads import mechanism_loads
from tests.cli import run_process

runner = CliRunner()


def test_loads_writes_one_row_per_degree_of_the_mechanism_loads(tmp_path):
    res = runner.invoke(app, ["loads", "--out", str(tmp_path / "o"),
                              "--set", "piston.clearance=5 um"])
    assert res.exit_code == 0, res.output
    with (tmp_path / "o" / "loads.csv").open() as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["crank_angle_deg", "p_cyl_Pa", "T_x_N", "T_y_N", "S_x_N", "S_y_N"]
    data = np.array(rows[1:], dtype=float)
    assert data.shape == (360, 6)
    np.testing.assert_array_equal(data[:, 0], np.arange(360))
    # The file holds the model's numbers (10 significant digits).
    case = load_case(None)
    phi = np.radians(data[:, 0])
    p = adapters.cylinder_pressure(case).p(phi)
    f = mechanism_loads(phi, p, adapters.mechanism(case))
    np.testing.assert_allclose(data[:, 1:], np.column_stack([p, f.T_x, f.T_y, f.S_x, f.S_y]),
                               rtol=1e-9, atol=1e-9)
    png = (tmp_path / "o" / "loads.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20_000


def test_loads_follows_set_overrides(tmp_path):
    runner.invoke(app, ["loads", "--out", str(tmp_path / "a")])
    res = runner.invoke(app, ["loads", "--out", str(tmp_path / "b"),
                              "--set", "operating.discharge_pressure=2 MPa"])
    assert res.exit_code == 0, res.output
    a = np.loadtxt(tmp_path / "a" / "loads.csv", delimiter=",", skiprows=1)
    b = np.loadtxt(tmp_path / "b" / "loads.csv", delimiter=",", skiprows=1)
    assert a[:, 1].max() == pytest.approx(1.352e6) and b[:, 1].max() == pytest.approx(2e6)


def test_case_show_prints_resolved_values_with_units():
    res = runner.invoke(app, ["case", "show", "--set", "main_bearing.clearance=13 um",
                              "--set", "numerics.bearing_model=short"])
    assert res.exit_code == 0, res.output
    section = res.output.split("[main_bearing]")[1].split("[sub_bearing]")[0]
    assert 'clearance = "13 um"' in section
    assert 'speed = "3570 rpm"' in res.output
    assert 'bearing_model = "short"' in res.output


def test_case_new_writes_a_commented_baseline_copy(tmp_path):
    path = tmp_path / "mine.toml"
    res = runner.invoke(app, ["case", "new", str(path)])
    assert res.exit_code == 0, res.output
    text = path.read_text()
    assert "# paper" in text and "representative" in text
    mine = load_case(path)
    assert mine.name == "mine"
    assert mine.piston == load_case(None).piston
    # It will not overwrite by accident.
    again = runner.invoke(app, ["case", "new", str(path)])
    assert again.exit_code != 0 and "already exists" in again.stderr


@pytest.mark.slow
def test_case_new_then_show_as_processes(tmp_path):
    path = tmp_path / "mine.toml"
    new = run_process("case", "new", str(path), timeout=120)
    assert new.returncode == 0, new.stderr
    assert new.stdout.startswith(f"wrote {path}")
    show = run_process("case", "show", str(path), "--set", "oil.viscosity=6 mPa*s", timeout=120)
    assert show.returncode == 0, show.stderr
    assert 'name = "mine"' in show.stdout and 'viscosity = "6 mPa*s"' in show.stdout


@pytest.mark.slow
def test_bad_case_exits_nonzero_with_every_problem_and_no_traceback(tmp_path):
    bad = tmp_path / "bad.toml"
    runner.invoke(app, ["case", "new", str(bad)])
    text = bad.read_text().replace('clearance = "4 um"', 'clearance = "4 kg"')
    bad.write_text(text.replace('bore_length = "28.52 mm"', 'bore_length = "17 mm"'))
    proc = subprocess.run(
        [sys.executable, "-c", "from crankfilm.cli import main; main()", "loads", str(bad),
         "--out", str(tmp_path / "o"), "--set", "oil.viscosity=-5 mPa*s"],
        capture_output=True, text=True, timeout=120,
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr + proc.stdout
    lines = proc.stderr.splitlines()
    assert lines[0] == "error: case 'bad' has 3 problems:"
    assert any(ln.startswith("  piston.clearance = 4 kg: wrong dimension") for ln in lines)
    assert any(ln.startswith("  piston.bore_length = 17 mm: must be longer than the stroke")
               for ln in lines)
    assert "  oil.viscosity = -5 mPa*s: must be positive" in lines
    assert not (tmp_path / "o").exists()  # validation comes before any work


def test_missing_case_file_is_one_clear_line(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(sys, "argv", ["crankfilm", "case", "show", str(tmp_path / "x.toml")])
    with pytest.raises(SystemExit) as info:
        main()
    assert info.value.code == 2
    err = capsys.readouterr().err.strip()
    assert err == f"error: CASE = {tmp_path / 'x.toml'}: no such case file"
