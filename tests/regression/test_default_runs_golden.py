"""Regression: the three main jobs at the default numerics against their results before
the speed work (``golden_default_runs.json``, stored by commit 08523c8).

The speed work changes how an orbit is reached (the coarse levels' step tolerance, the
films' reused builds), not the orbit: each result must agree with the stored one within
the orbit tolerance (``numerics.orbit_tolerance``, 1e-4: a start within 1e-4 of a
clearance of the periodic orbit moves these results by about as much, relative). The
file is compared, never regenerated: a change that moves a result further is a change of
the answer, and needs its own issue.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from crankfilm.config import load_case
from crankfilm.runs import run_piston, simulate

GOLDEN = json.loads(Path(__file__).with_name("golden_default_runs.json").read_text())
FILMS = ("piston", "main_bearing", "sub_bearing")
KEYS = ("power_W", "leakage_cm3_per_h", "max_eccentricity_ratio", "min_film_um")
ORBIT_TOLERANCE = load_case(None, []).numerics.orbit_tolerance


def _close(now: dict, ref: dict) -> None:
    for key, value in ref.items():
        np.testing.assert_allclose(now[key], value, rtol=ORBIT_TOLERANCE,
                                   atol=ORBIT_TOLERANCE * np.abs(value).max() * 1e-3,
                                   err_msg=key)


@pytest.mark.slow
def test_piston_at_default_numerics_keeps_its_orbit_within_the_orbit_tolerance():
    run = run_piston(load_case(None, []))
    assert run.converged
    _close({"power_W": run.power, "leakage_m3_per_s": run.leakage,
            "max_eccentricity_ratio": run.max_eccentricity_ratio, "min_film_m": run.min_film,
            "max_multiplier": run.max_multiplier,
            "e_top_m": run.outputs["e_top"][::30], "e_bottom_m": run.outputs["e_bottom"][::30]},
           GOLDEN["piston"])


@pytest.mark.slow
@pytest.mark.parametrize("model", ["finite", "short"])
def test_coupled_run_at_default_numerics_keeps_its_orbits_within_the_orbit_tolerance(model):
    s = simulate(load_case(None, []), model).summary
    assert s["converged"]
    now = {f"{f}.{k}": s[f][k] for f in FILMS for k in KEYS}
    now.update({f"stability.{k}": s["stability"][k]
                for k in ("piston_max_multiplier", "shaft_max_multiplier")})
    _close(now, GOLDEN[f"run-{model}"])
