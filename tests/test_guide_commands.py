"""The user guide against the program: its result-variable page lists every variable of a
real run's ``result.nc`` with that variable's units, and its sweep page every key a sweep
file takes."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from crankfilm.results.netcdf import open_dataset
from crankfilm.studies.schema import TOP_KEYS

GUIDE = Path(__file__).resolve().parents[1] / "docs" / "guide"
TINY = ["numerics.bearing_grid=24x8", "numerics.piston_grid=12x6",
        "numerics.steps_per_cycle=36"]
#: How the page writes the units the datasets spell in ASCII.
PAGE_UNITS = {"m^3/s": "m³/s", "N*m": "N·m"}


def _table_rows(text: str) -> dict[str, str]:
    """Variable name -> units cell, for every table row whose first cell names variables
    in backticks and whose second cell is a unit."""
    rows = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 3 or not cells[0].startswith("`"):
            continue
        for name in re.findall(r"`([A-Za-z_0-9.]+)`", cells[0]):
            rows[name] = cells[1]
    return rows


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    """The dataset of ``crankfilm run`` on tiny numerics, as the guide runs it."""
    out = tmp_path_factory.mktemp("guide-run")
    sets = [a for s in TINY for a in ("--set", s)]
    r = subprocess.run([sys.executable, "-m", "crankfilm", "run", *sets, "--out", str(out)],
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr[-3000:]
    return open_dataset(out / "result.nc")


@pytest.mark.slow
def test_results_page_lists_every_variable_of_a_run_with_its_units(result):
    rows = _table_rows((GUIDE / "results-and-conventions.md").read_text(encoding="utf-8"))
    missing = [v for v in result.data_vars if v not in rows]
    assert not missing, f"result.nc variables the guide does not list: {missing}"
    wrong = {v: (rows[v], result[v].attrs["units"]) for v in result.data_vars
             if rows[v] != PAGE_UNITS.get(result[v].attrs["units"], result[v].attrs["units"])}
    assert not wrong, f"units on the page against the dataset's: {wrong}"


@pytest.mark.slow
def test_results_page_lists_every_dimension_of_a_run(result):
    text = (GUIDE / "results-and-conventions.md").read_text(encoding="utf-8")
    missing = [d for d in result.dims if f"`{d}`" not in text]
    assert not missing, f"result.nc dimensions the guide does not list: {missing}"


def test_design_study_page_names_every_sweep_file_key():
    text = (GUIDE / "design-study.md").read_text(encoding="utf-8")
    missing = [k for k in TOP_KEYS if k not in text]
    assert not missing, f"sweep-file keys the guide does not explain: {missing}"
