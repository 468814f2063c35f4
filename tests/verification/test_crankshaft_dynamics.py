"""Crankshaft whirl: rigid-body signs, gyroscopics, balance, and finite vs short bearings."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from crankfilm import adapters, validation
from crankfilm.config import load_case
from crankfilm.dynamics import crankshaft as cs
from crankfilm.dynamics import shaft_orbit as so
from crankfilm.dynamics.journal import FilmOptions
from crankfilm.film.journal import Grid

GRID = Grid(36, 12)
STEPS = 180


@pytest.fixture(scope="module")
def baseline():
    return load_case()


def free_rotor(polar_inertia: float, omega: float = 373.85) -> cs.CrankshaftParams:
    """The baseline's shaft and rotor with no bearings and no eccentric masses."""
    return cs.CrankshaftParams(mass=0.8, transverse_inertia=6e-4, polar_inertia=polar_inertia,
                               pin_height=0.072, omega=omega, bearings=(), unbalances=(),
                               films=FilmOptions(viscosity=5e-3))


def test_spinning_rotor_given_a_tilt_rate_precesses_forward_at_omega_ip_over_it(
        validation_rows):
    """Free gyroscopic rotor: the tilt rate turns with the spin at Ω = ω I_p / I_t."""
    c = validation.gyroscopic_precession()  # the row of the validation page
    validation_rows("gyroscopic", [c])
    assert c.computed > 0.0  # forward: the same sense as the spin about +Z
    assert (c.tolerance, c.kind) == (2e-3, "rel") and c.holds, c
    par = free_rotor(1.9e-4)
    dt = 2 * np.pi / (par.omega * 360)
    state = dataclasses.replace(cs.at_rest(par), v=np.array([0.0, 0.0, 0.05, 0.0]))
    rate = []
    for _ in range(720):
        state, _, _ = cs.step_crankshaft(par, state, dt, (0.0, 0.0))
        rate.append(np.hypot(*state.v[2:]))
    assert np.ptp(rate) < 1e-3 * rate[0]  # a free rotor keeps its nutation amplitude
    np.testing.assert_array_equal(state.q[:2], 0.0)  # tilting does not translate O


def test_without_spin_inertia_a_tilt_rate_does_not_turn():
    par = free_rotor(0.0)
    dt = 2 * np.pi / (par.omega * 360)
    state = dataclasses.replace(cs.at_rest(par), v=np.array([0.0, 0.0, 0.05, 0.0]))
    for _ in range(100):
        state, _, _ = cs.step_crankshaft(par, state, dt, (0.0, 0.0))
    np.testing.assert_allclose(state.v, [0.0, 0.0, 0.05, 0.0], atol=1e-15)
    assert state.q[2] == pytest.approx(0.05 * 100 * dt, rel=1e-12)


@pytest.mark.parametrize("direction", [0, 1])
def test_pin_force_above_the_centre_of_mass_accelerates_and_tilts_the_free_shaft(direction):
    """M Ẍ0 = F; a force at height z adds M_X = -z F_Y, M_Y = z F_X (Theory, "Crankshaft whirl")."""
    par = free_rotor(0.0)
    force = np.zeros(2)
    force[direction] = 50.0
    dt, n = 1e-5, 200
    state = cs.at_rest(par)
    for _ in range(n):
        state, _, _ = cs.step_crankshaft(par, state, dt, force)
    t = n * dt
    z = par.pin_height
    trans = force * t**2 / (2 * par.mass)
    tilt = z * t**2 / (2 * par.transverse_inertia)
    expected = np.array([trans[0], trans[1], -tilt * force[1], tilt * force[0]])
    np.testing.assert_allclose(state.q, expected, rtol=2e-2, atol=1e-3 * np.abs(expected).max())


def test_eccentric_mass_load_rotates_with_the_crank(baseline):
    par = adapters.shaft_params(baseline, grid=GRID)
    par = dataclasses.replace(par, unbalances=(cs.Unbalance("w", 2e-4, np.radians(30), 0.05),))
    w2 = 2e-4 * par.omega**2
    for phi in (0.0, 1.0, 4.0):
        f = w2 * np.array([np.cos(phi + np.radians(30)), np.sin(phi + np.radians(30))])
        np.testing.assert_allclose(par.unbalance_load(phi),
                                   [f[0], f[1], -0.05 * f[1], 0.05 * f[0]], rtol=1e-12,
                                   atol=1e-12 * w2)


def _three_masses(low_height: float) -> tuple[cs.Unbalance, ...]:
    # 4 at 40 mm against 2 at 70 mm and 2 at low_height: forces cancel; moments too at 10 mm.
    return (cs.Unbalance("a", 4e-4, 0.0, 0.040), cs.Unbalance("b", 2e-4, np.pi, 0.070),
            cs.Unbalance("c", 2e-4, np.pi, low_height))


def test_balanced_shaft_without_pin_load_stays_centred_on_a_whirl_unstable_orbit(baseline):
    """Balanced masses, no pin load: concentric is periodic, and it repels (oil whirl).

    An unloaded rigid rotor in plain journal bearings is past its whirl threshold, so the
    concentric orbit has a multiplier outside the unit circle: the solver must say so.
    """
    par = dataclasses.replace(adapters.shaft_params(baseline, grid=GRID),
                              unbalances=_three_masses(0.010))
    pins = np.zeros((72, 2))
    carry, orbit, cyc, mono = cs.shaft_cycle(par, pins, (cs.at_rest(par), None), tangent=True)
    assert np.abs(cyc.eccentricity).max() < 1e-12
    assert np.abs(np.linalg.eigvals(mono)).max() > 1.0
    # Control: the same masses with the moments no longer cancelling make the shaft whirl.
    par = dataclasses.replace(par, unbalances=_three_masses(0.020))
    carry = (cs.at_rest(par), None)
    for _ in range(3):
        carry, orbit, cyc, _ = cs.shaft_cycle(par, pins, carry)
    assert np.abs(cyc.eccentricity).max() > 1e-3


@pytest.fixture(scope="module")
def periodic_runs(baseline):
    pin = adapters.pin_force(baseline)
    return {m: so.run_crankshaft(adapters.shaft_params(baseline, model=m, grid=GRID), pin,
                                 steps=STEPS)
            for m in ("finite", "short")}


def _orbit_radius(run: so.CrankshaftRun) -> np.ndarray:
    e = run.cycle.eccentricity[:, :, 0, :]  # bearing centres
    return np.hypot(e[..., 0], e[..., 1]).max(axis=0)


def test_finite_bearings_give_a_larger_orbit_and_more_friction_than_short_ones(periodic_runs):
    """The paper's finding: the short-bearing model over-predicts the film's load capacity."""
    fin, sho = periodic_runs["finite"], periodic_runs["short"]
    assert fin.converged and sho.converged
    assert np.all(_orbit_radius(fin) > 1.1 * _orbit_radius(sho))
    assert fin.cycle.mean_power.sum() > sho.cycle.mean_power.sum()
    assert np.all(fin.cycle.min_film.min(axis=0) < sho.cycle.min_film.min(axis=0))


@pytest.mark.parametrize("model", ["finite", "short"])
def test_mean_bearing_loads_balance_the_mean_pin_load_over_a_periodic_cycle(periodic_runs, model):
    """Periodic motion: cycle means of M Ẍ0, I_t α̈ and the gyroscopic terms vanish.

    The eccentric masses' loads average to zero over the revolution, so the films carry the
    mean pin force and its moment about O.
    """
    run = periodic_runs[model]
    par, cyc = run.params, run.cycle
    z = np.array([b.height for b in par.bearings])
    force = cyc.force.mean(axis=0)  # (n_b, 2)
    moment = cyc.moment.mean(axis=0) + np.stack([-z * force[:, 1], z * force[:, 0]], axis=-1)
    pin = cyc.pin_force.mean(axis=0)
    pin_moment = par.pin_height * np.array([-pin[1], pin[0]])
    assert np.hypot(*(force.sum(axis=0) + pin)) <= 0.01 * np.hypot(*pin)
    assert np.hypot(*(moment.sum(axis=0) + pin_moment)) <= 0.01 * np.hypot(*pin_moment)


def test_newton_needs_few_iterations_per_step_on_the_crankshaft(periodic_runs):
    for run in periodic_runs.values():
        it = run.cycle.iterations
        assert it.max() <= 5
        assert it.mean() < 2.0


def test_film_collapse_names_the_bearing_the_crank_angle_and_h_min():
    # The film collapse is smooth physics (rough surfaces fail as pressed through each
    # other instead): the case's default bearings are rough, so ask for smooth ones.
    smooth = load_case(None, ["main_bearing.roughness=0 um", "sub_bearing.roughness=0 um"])
    par = adapters.shaft_params(smooth, grid=GRID)
    with pytest.raises(cs.FilmCollapseError,
                       match=r"^(main|sub) bearing: film collapse at crank angle [0-9.]+ deg: "
                             r"h_min = [0-9.e-]+ um <= 0\.22 um"):
        so.run_crankshaft(par, lambda phi: np.stack([-2e5 * np.ones_like(phi), 0 * phi], -1),
                          steps=72)
