"""Regression: journal orbit and crankshaft whirl against stored results of our own.

Not a reference: the verification tests check the physics. Regenerate after an intended
change with ``CRANKFILM_UPDATE_GOLDEN=1 pytest tests/regression`` and say why in the commit.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

from crankfilm import adapters
from crankfilm.config import load_case
from crankfilm.dynamics import shaft_orbit as so
from crankfilm.dynamics.orbit import LoadTable, solve_orbit
from crankfilm.film.journal import Grid, JournalBearing

GOLDEN = Path(__file__).with_name("golden_dynamics.json")
GRID = Grid(36, 12)


def _compute() -> dict:
    out = {}
    deg = np.arange(0.0, 360.0, 5.0)
    ph = np.radians(deg)
    table = LoadTable(deg, np.stack([600 * np.cos(ph) + 200 * np.cos(2 * ph),
                                     -800 * np.sin(ph) - 300], axis=-1))
    bearing = JournalBearing(8e-3, 19.5e-3, 11e-6)
    for model in ("finite", "short"):
        r = solve_orbit(bearing, 373.85, 5e-3, table, model, grid=GRID, steps=90)
        out[f"orbit-{model}"] = {**r.summary(), "cycles": r.periodic.cycles,
                                 "x_over_C": (r.position[::9, 0] / 11e-6).tolist(),
                                 "y_over_C": (r.position[::9, 1] / 11e-6).tolist()}
    # The golden is of the smooth bearings (stored before rough films existed): the case's
    # default surfaces are rough now, so ask for smooth ones.
    case = load_case(None, ["main_bearing.roughness=0 um", "sub_bearing.roughness=0 um"])
    run = so.run_crankshaft(adapters.shaft_params(case, grid=GRID), adapters.pin_force(case),
                            steps=90)
    cyc = run.cycle
    centre = cyc.eccentricity[:, :, 0, :]
    out["crankshaft-finite"] = {
        "cycles": run.cycles,
        "max_eccentricity": np.hypot(centre[..., 0], centre[..., 1]).max(axis=0).tolist(),
        "min_film": cyc.min_film.min(axis=0).tolist(),
        "mean_power": cyc.mean_power.tolist(),
        "mean_leakage": cyc.mean_leakage.tolist(),
        "max_pressure": cyc.max_pressure.max(axis=0).tolist(),
    }
    return out


@pytest.mark.slow
def test_dynamics_reproduce_stored_results():
    now = _compute()
    if os.environ.get("CRANKFILM_UPDATE_GOLDEN"):
        GOLDEN.write_text(json.dumps(now, indent=1))
    stored = json.loads(GOLDEN.read_text())
    assert stored.keys() == now.keys()
    for case, values in stored.items():
        assert values.keys() == now[case].keys(), case
        for k, v in values.items():
            v = np.atleast_1d(np.asarray(v, dtype=float))
            got = np.atleast_1d(np.asarray(now[case][k], dtype=float))
            # Path-dependent results: a Newton iteration more or less moves them ~1e-7.
            np.testing.assert_allclose(got, v, rtol=1e-5, atol=1e-7 * (np.abs(v).max() or 1),
                                       err_msg=f"{case}.{k}")
