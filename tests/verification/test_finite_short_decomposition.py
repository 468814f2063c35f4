"""Finite against short: the film factor (two films on one motion) and the orbit factor
(one film on two motions), and the evaluator of a film along a given orbit behind them."""

from __future__ import annotations

import numpy as np
import pytest

from crankfilm import adapters
from crankfilm.config import load_case
from crankfilm.dynamics import shaft_orbit as so
from crankfilm.dynamics.orbit_films import body_positions, films_along
from crankfilm.runs import run_piston, simulate
from crankfilm.studies.decomposition import (
    Decomposition,
    Factors,
    decompose,
    explain,
    from_dataset,
    from_simulation,
)

TINY = ["numerics.bearing_grid=24x8", "numerics.piston_grid=12x6",
        "numerics.steps_per_cycle=72"]


def _factors(rng) -> Factors:
    return Factors(*(rng.uniform(0.5, 2.0, 2) for _ in range(4)))


def test_net_ratio_is_film_factor_times_orbit_factor_on_either_orbit():
    rng = np.random.default_rng(7)
    for _ in range(20):
        f = _factors(rng)
        np.testing.assert_allclose(f.net, f.film_on_finite_orbit * f.orbit_of_short_film,
                                   rtol=1e-15)
        np.testing.assert_allclose(f.net, f.film_on_short_orbit * f.orbit_of_finite_film,
                                   rtol=1e-15)


def _issue_numbers() -> Decomposition:
    """The baseline's leakage as measured in issue #20: the finite film leaks 19 % less on
    either orbit, the short film 1.37x / 1.66x more on the finite orbit than on its own."""
    sos = np.array([1.0, 1.0])
    sof = np.array([1.37, 1.66])
    fof = 0.81 * sof
    fos = np.array([0.81, 0.85]) * sos
    leak = Factors(fof, sof, fos, sos)
    power = Factors(*(np.array([4.0, 3.0]) for _ in range(4)))
    size = np.array([[0.6, 0.5], [0.4, 0.3]])
    return Decomposition(leak, power, np.array([1.22, 1.66]), size, ("reynolds", "reynolds"),
                         0.0)


def test_explanation_says_the_film_factor_holds_and_the_orbit_factor_decides():
    text = explain(_issue_numbers(), "leakage", "lower", argument=True)
    assert "same journal motion, 0.81/0.81 on the finite orbit, 0.81/0.85 on the short" in text
    assert ("the finite film gives lower leakage on the same motion on both bearings and "
            "orbits (the paper's argument holds)") in text
    assert "orbit factor, one film on the finite over the short orbit" in text
    assert "short film 1.37/1.66, finite film 1.37/1.58" in text
    assert "main 1.11 = 0.81 × 1.37 (the orbit factor decides)" in text
    assert "sub 1.34 = 0.81 × 1.66 (the orbit factor decides)" in text
    # the other way round: a short film that leaks less on the same motion
    flipped = explain(_issue_numbers(), "leakage", "higher", argument=True)
    assert "does not give higher leakage on the same motion on every bearing" in flipped
    assert "(the paper's argument does not hold)" in flipped


def _own_orbit_ratio(case, model: str) -> tuple[np.ndarray, np.ndarray]:
    """(evaluated / reported) cycle-mean leakage and power of a shaft run of ``case``
    on its own orbit, Newton converged far below the default tolerance."""
    piston = run_piston(case)
    pins = np.stack([piston.outputs["S_x"], piston.outputs["S_y"]], axis=-1)
    sp = adapters.shaft_params(case, model=model, newton_tol=1e-9)
    n = case.numerics.steps_per_cycle
    run = so.run_crankshaft(sp, pins, steps=n, tol=1e-8, max_cycles=40)
    assert run.converged
    ev = films_along(sp, body_positions(sp, run.cycle.eccentricity))
    return ev.mean_leakage / run.cycle.mean_leakage, ev.mean_power / run.cycle.mean_power


def test_finite_film_along_its_own_orbit_reproduces_the_runs_leakage_and_power():
    leak, power = _own_orbit_ratio(load_case(None, TINY), "finite")
    np.testing.assert_allclose(leak, 1.0, rtol=1e-6)
    np.testing.assert_allclose(power, 1.0, rtol=1e-6)


@pytest.mark.slow
def test_jfo_film_marched_along_its_own_orbit_reproduces_the_runs_leakage_and_power():
    case = load_case(None, [*TINY, "numerics.cavitation=jfo",
                            "numerics.piston_cavitation=reynolds"])
    leak, power = _own_orbit_ratio(case, "finite")
    np.testing.assert_allclose(leak, 1.0, rtol=1e-5)
    np.testing.assert_allclose(power, 1.0, rtol=1e-5)


@pytest.fixture(scope="module")
def baseline_pair():
    case = load_case(None, [])
    sims = {m: simulate(case, m) for m in ("finite", "short")}
    return case, sims


@pytest.mark.slow
def test_baseline_films_reproduce_each_run_on_its_own_orbit(baseline_pair):
    case, sims = baseline_pair
    for model, sim in sims.items():
        run = from_dataset(case, sim.dataset)  # the path reproduce takes, via result.nc
        np.testing.assert_allclose(run.positions, from_simulation(case, sim).positions,
                                   rtol=1e-12, atol=1e-15)
        ev = films_along(run.params, run.positions)
        # the run reports its last Newton iterate's film: the default Newton tolerance
        np.testing.assert_allclose(ev.mean_leakage, run.leakage, rtol=2e-3, err_msg=model)
        np.testing.assert_allclose(ev.mean_power, run.power, rtol=1e-4, err_msg=model)


@pytest.mark.slow
def test_baseline_finite_film_leaks_less_than_short_on_the_same_motion(baseline_pair):
    case, sims = baseline_pair
    dec = decompose(from_simulation(case, sims["finite"]), from_simulation(case, sims["short"]))
    leak = dec.leakage
    # the paper's argument: on either orbit, on both bearings, the finite film leaks less
    assert np.all(leak.film_on_finite_orbit < 1.0), leak.film_on_finite_orbit
    assert np.all(leak.film_on_short_orbit < 1.0), leak.film_on_short_orbit
    for f in (dec.leakage, dec.power):
        np.testing.assert_allclose(f.net, f.film_on_finite_orbit * f.orbit_of_short_film,
                                   rtol=1e-15)
        np.testing.assert_allclose(f.net, f.film_on_short_orbit * f.orbit_of_finite_film,
                                   rtol=1e-15)
    ratio = sims["finite"].shaft.cycle.mean_leakage / sims["short"].shaft.cycle.mean_leakage
    np.testing.assert_allclose(leak.net, ratio, rtol=1e-12)  # the net is what the runs report
