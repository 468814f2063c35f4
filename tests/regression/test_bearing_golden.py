"""Regression: film-solver outputs against stored results of our own (not a reference).

Regenerate after an intended change with ``CRANKFILM_UPDATE_GOLDEN=1 pytest tests/regression``
and say why in the commit.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

from crankfilm.film.bearing import solve_bearing
from crankfilm.film.journal import Grid, JournalBearing, JournalState
from crankfilm.film.steady import dimensionless

GOLDEN = Path(__file__).with_name("golden_bearing.json")
BEARING = JournalBearing(8e-3, 19.5e-3, 11e-6)
STATE = JournalState(x=4e-6, y=-3e-6, alpha=2e-4, beta=-1.5e-4, dx=2e-3, dy=-1e-3,
                     dalpha=0.05, dbeta=0.08)
CASES = [(m, c) for m in ("finite", "short") for c in ("reynolds", "gumbel")]


def _compute() -> dict:
    out = {}
    for model, cav in CASES:
        key = f"{model}-{cav}"
        out[f"steady-{key}"] = dimensionless(0.41, 0.7, model, cav, "none")
        ld = solve_bearing(BEARING, Grid(), STATE, 373.85, 5e-3, model, cav).loads
        out[f"tilted-{key}"] = {
            "force": ld.force.tolist(), "moment": ld.moment.tolist(),
            "jacobian": ld.jacobian.ravel().tolist(), "power": ld.power,
            "leakage": ld.leakage, "max_pressure": ld.max_pressure,
        }
    return out


def _flat(d, prefix=""):
    for k, v in d.items():
        if isinstance(v, dict):
            yield from _flat(v, f"{prefix}{k}.")
        elif isinstance(v, str):
            continue
        else:
            yield f"{prefix}{k}", np.atleast_1d(np.asarray(v, dtype=float))


def test_film_solvers_reproduce_stored_results():
    now = _compute()
    if os.environ.get("CRANKFILM_UPDATE_GOLDEN"):
        GOLDEN.write_text(json.dumps(now, indent=1))
    stored = dict(_flat(json.loads(GOLDEN.read_text())))
    got = dict(_flat(now))
    assert stored.keys() == got.keys()
    for k, v in stored.items():
        scale = np.abs(v).max() or 1.0
        np.testing.assert_allclose(got[k], v, rtol=1e-7, atol=1e-9 * scale, err_msg=k)


@pytest.mark.parametrize(("model", "cav"), CASES)
def test_golden_file_covers_every_model(model, cav):
    assert f"tilted-{model}-{cav}" in json.loads(GOLDEN.read_text())
