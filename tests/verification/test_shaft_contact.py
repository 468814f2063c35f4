"""The crankshaft on rough journal bearings: asperity contact in the step and its tangent.

The baseline shaft (coarse: 24x8, 48 steps) with rough bearings: σ so small that H > 100
everywhere gives today's smooth orbit to solver tolerance; with σ = 1.5 µm on oil
thinned to 1.5 mPa s the journals touch on part of the revolution, and the monodromy
matrix (every step's tangent with the exact contact stiffness) matches central
differences of whole revolutions.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from crankfilm import adapters
from crankfilm.config import load_case
from crankfilm.dynamics import crankshaft as cs
from crankfilm.dynamics import shaft_orbit as so
from crankfilm.film.journal import Grid
from crankfilm.film.rough import Roughness, composite_modulus

STEPS = 48
E_PRIME = composite_modulus(170e9, 0.28, 110e9, 0.26)


def _shaft(sigma: float, viscosity: float | None = None, cavitation: str = "reynolds"):
    case = load_case(None, [f"numerics.steps_per_cycle={STEPS}"])
    par = adapters.shaft_params(case, model="finite", grid=Grid(24, 8), newton_tol=1e-10,
                                cavitation=cavitation)
    if viscosity is not None:
        par = dataclasses.replace(par, films=dataclasses.replace(par.films, viscosity=viscosity))
    s = Roughness(sigma, 0.04, 0.001, 1.0, E_PRIME, 0.1) if sigma else None
    return dataclasses.replace(par, bearings=tuple(
        dataclasses.replace(b, bearing=dataclasses.replace(b.bearing, surface=s))
        for b in par.bearings)), adapters.pin_force(case)(
            2 * np.pi * np.arange(1, STEPS + 1) / STEPS)


def test_vanishing_roughness_gives_the_smooth_shaft_steps_to_solver_tolerance():
    (smooth, pins), (rough, _) = _shaft(0.0), _shaft(1e-9)
    out = []
    for par in (smooth, rough):
        state, warm, f = cs.at_rest(par), None, []
        for i in range(6):
            state, o, warm = cs.step_crankshaft(par, state, 2 * np.pi / (par.omega * STEPS),
                                                pins[i], warm)
            f.append(o.force)
        out.append((state.q, np.array(f), o))
    assert np.abs(out[0][0] - out[1][0]).max() <= 1e-8 * np.abs(out[0][0]).max()
    assert np.abs(out[0][1] - out[1][1]).max() <= 1e-6 * np.abs(out[0][1]).max()
    assert np.all(out[1][2].min_film_parameter > 100.0)
    assert np.all(out[1][2].contact_force == 0.0) and np.all(np.isnan(
        out[0][2].min_film_parameter))


def _fd(cycle, x0, h):
    return np.column_stack([(cycle(x0 + e, False).end - cycle(x0 - e, False).end) / (2 * h)
                            for e in h * np.eye(x0.size)])


@pytest.fixture(scope="module")
def touching():
    par, pins = _shaft(1.5e-6, viscosity=1.5e-3)
    return par, pins, so.run_crankshaft(par, pins, steps=STEPS, coarsen=False)


def test_shaft_with_asperity_contact_reaches_an_attracting_orbit_and_reports_it(touching):
    par, _, run = touching
    assert run.converged, run.result.message
    assert run.max_multiplier < 1.0
    assert run.max_contact_force[0] > 1.0 and run.contact_fraction[0] > 0.0
    c = run.cycle
    assert np.all(c.boundary_power <= c.power) and run.contact_power[0] > 0.0
    assert c.contact_pressure.shape == (STEPS, 2, 24, 9)
    assert all(m is not None and m < 3.0 for m in run.min_film_parameter[:1])


def test_shaft_monodromy_with_contact_equals_central_differences_of_whole_revolutions(
        touching):
    par, pins, run = touching

    def one(carry, tangent):
        return cs.shaft_cycle(par, pins, carry, tangent)

    cyc, _ = so.shaft_cycle_map(par, pins, one)
    x0 = run.result.orbit.state
    m = cyc(x0, True).monodromy
    err = np.abs(m - _fd(cyc, x0, 1e-5)).max() / np.abs(m).max()
    assert err <= 1e-4, err
