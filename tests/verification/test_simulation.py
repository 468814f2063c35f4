"""The coupled piston–crankshaft run on the baseline: convergence, balances, paper directions."""

from __future__ import annotations

import numpy as np
import pytest

from crankfilm import adapters
from crankfilm.config import load_case
from crankfilm.runs import BEARINGS, simulate

#: Every test here reads the two coupled baseline runs at the shipped numerics (~20 s).
pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def baseline_runs():
    """Both bearing models on the baseline at the default numerics (the shipped case)."""
    case = load_case(None, [])
    return {m: simulate(case, m) for m in ("finite", "short")}


@pytest.mark.parametrize("model", ["finite", "short"])
def test_baseline_run_converges(baseline_runs, model):
    s = baseline_runs[model].summary
    assert s["converged"] is True
    assert 2 <= s["cycles"] < 30
    for sec in ("piston", *BEARINGS):
        assert s[sec]["power_W"] > 0
        assert 0 < s[sec]["max_eccentricity_ratio"] < 1


@pytest.mark.parametrize("model", ["finite", "short"])
def test_mean_bearing_forces_balance_the_mean_applied_loads(baseline_runs, model):
    """Over a periodic cycle the shaft's momentum returns: the films carry the mean pin
    force (the rotating unbalance averages out), in force and in moment about O."""
    ds = baseline_runs[model].dataset
    case = load_case(None, [])
    s = ds["piston_pin_force"].mean("crank_angle").values
    film = ds["film_force"].mean("crank_angle").sum("bearing").values
    np.testing.assert_allclose(film, -s, rtol=0.01, atol=0.01 * np.abs(s).max())
    # moments about O: a force at height z gives (-z F_Y, z F_X)
    z_pin = case.crankshaft.pin_height
    m_pin = z_pin * np.array([-s[1], s[0]])
    m_film = np.zeros(2)
    for b, bc in zip(("main", "sub"), (case.main_bearing, case.sub_bearing), strict=True):
        fx, fy = ds["film_force"].sel(bearing=b).mean("crank_angle").values
        mx, my = ds["film_moment"].sel(bearing=b).mean("crank_angle").values
        m_film += np.array([mx - bc.height * fy, my + bc.height * fx])
    np.testing.assert_allclose(m_film, -m_pin, rtol=0.01, atol=0.01 * np.abs(m_pin).max())


def test_finite_bearings_give_larger_orbits_and_more_friction_than_short(baseline_runs):
    """Kim & Han's Table 2 directions: the finite model's orbits are larger and its
    bearings dissipate more (the short model over-predicts the film's load capacity)."""
    fin, sho = baseline_runs["finite"].summary, baseline_runs["short"].summary
    for b in BEARINGS:
        assert fin[b]["max_eccentricity_ratio"] > sho[b]["max_eccentricity_ratio"]
        assert fin[b]["power_W"] > sho[b]["power_W"]
        assert fin[b]["min_film_um"] < sho[b]["min_film_um"]


def test_piston_results_do_not_depend_on_the_bearing_model(baseline_runs):
    # The shaft's micron motion does not act back on the piston (Theory, "Mechanism loads").
    a = baseline_runs["finite"].summary["piston"]
    b = baseline_runs["short"].summary["piston"]
    for k in ("power_W", "leakage_cm3_per_h", "max_eccentricity_ratio", "min_film_um"):
        assert a[k] == pytest.approx(b[k], rel=1e-3), k  # both within the orbit tolerance


def test_pin_force_carries_the_piston_friction(baseline_runs):
    ds = baseline_runs["short"].dataset
    case = load_case(None, [])
    from crankfilm.mechanism.loads import mechanism_loads

    phi = np.radians(ds["crank_angle"].values)
    dry = mechanism_loads(phi, adapters.cylinder_pressure(case).p(phi), adapters.mechanism(case))
    wet = mechanism_loads(phi, adapters.cylinder_pressure(case).p(phi), adapters.mechanism(case),
                          ds["piston_friction"].values)
    s_x = ds["piston_pin_force"].sel(axis="x").values
    np.testing.assert_allclose(s_x, wet.S_x, rtol=1e-9, atol=1e-9)
    assert np.abs(s_x - dry.S_x).max() > 1.0  # friction matters: > 1 N
