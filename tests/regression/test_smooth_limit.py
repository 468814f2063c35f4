"""Regression: with smooth surfaces the coupled baseline run is the run of before the
mixed-lubrication model (``golden_smooth_run.json``, stored before rough films existed).

Roughness 0 switches every rough term off (the smooth code path). The piston's step
Newton has changed since the file was stored (it now accepts its last correction on the
residual's size, within 100 x its tolerance), which moves the results by up to 1.2e-6
relative (the piston leakage), far inside the orbit tolerance: compared at 1e-5. A
roughness of 1 nm puts every film above h/σ = 1000, where the Patir–Cheng factors and the
asperities change nothing beyond the solvers' tolerances (the shear factor's 1/H²
excess is 1e-6 there; at H = 10 it is still a real 1 %: rough surfaces do shear more).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from crankfilm.config import load_case
from crankfilm.runs import simulate

GOLDEN = json.loads(Path(__file__).with_name("golden_smooth_run.json").read_text())
FILMS = ("piston", "main_bearing", "sub_bearing")


def _run(sigma: str) -> dict:
    sets = [*GOLDEN["sets"], *(f"{f}.roughness={sigma}" for f in FILMS)]
    return simulate(load_case(None, sets)).summary


@pytest.mark.slow
@pytest.mark.parametrize(("sigma", "rtol"), [("0 um", 1e-5), ("1 nm", 1e-5)])
def test_smooth_surfaces_reproduce_the_run_before_contact(sigma, rtol):
    now = _run(sigma)
    for sec in FILMS:
        for key, ref in GOLDEN[sec].items():
            np.testing.assert_allclose(now[sec][key], ref, rtol=rtol, atol=1e-9,
                                       err_msg=f"{sec}.{key} at roughness {sigma}")
    for key, ref in GOLDEN["stability"].items():
        np.testing.assert_allclose(now["stability"][key], ref, rtol=rtol, err_msg=key)
    assert now["cycles"] <= GOLDEN["cycles"]  # the search takes no more revolutions
    if sigma == "0 um":  # smooth: h/σ is not defined, and nothing touches
        assert all(now[sec]["min_film_parameter"] is None for sec in FILMS)
        assert all(now[sec]["contact_power_W"] == 0.0 for sec in FILMS)
