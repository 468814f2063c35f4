"""Regression: the piston run on a coarse grid against stored results of our own.

Regenerate after an intended change with ``CRANKFILM_UPDATE_GOLDEN=1 pytest tests/regression``.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

from crankfilm.config import load_case
from crankfilm.runs import run_piston

GOLDEN = Path(__file__).with_name("golden_piston.json")


@pytest.mark.slow
def test_piston_run_reproduces_stored_results():
    # The golden is of the smooth skirt (stored before rough films existed): the case's
    # default skirt is rough now, so ask for a smooth one.
    run = run_piston(load_case(None, ["numerics.piston_grid=24x10",
                                      "numerics.steps_per_cycle=180",
                                      "piston.roughness=0 um"]))
    now = {"cycles": run.cycles, "power": run.power, "leakage": run.leakage,
           "max_eccentricity_ratio": run.max_eccentricity_ratio, "min_film": run.min_film,
           "e_top": run.outputs["e_top"][::15].tolist(),
           "e_bottom": run.outputs["e_bottom"][::15].tolist()}
    if os.environ.get("CRANKFILM_UPDATE_GOLDEN"):
        GOLDEN.write_text(json.dumps(now, indent=1))
    ref = json.loads(GOLDEN.read_text())
    assert now["cycles"] == ref["cycles"]
    for k in ("power", "leakage", "max_eccentricity_ratio", "min_film", "e_top", "e_bottom"):
        np.testing.assert_allclose(now[k], ref[k], rtol=1e-6, atol=1e-12, err_msg=k)
