"""Piston secondary motion: closed forms, symmetry, the skirt window and the paper's trends."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from crankfilm import adapters, validation
from crankfilm.config import load_case
from crankfilm.dynamics.piston import PistonState, piston_cycle, skirt_film
from crankfilm.errors import SolverError
from crankfilm.film.journal import Grid
from crankfilm.mechanism import kinematics
from crankfilm.runs import run_piston

COARSE = ["numerics.piston_grid=24x10", "numerics.steps_per_cycle=180"]


@pytest.fixture(scope="module")
def baseline():
    return load_case(None, [])


def _params(case, grid=None, cavitation="reynolds"):
    # Smooth-film physics (closed forms, the collapse of a smooth film): the case's default
    # surfaces are rough, so ask for smooth ones (surface=None) explicitly.
    return dataclasses.replace(adapters.piston_params(case), grid=grid or Grid(48, 24),
                               cavitation=cavitation, surface=None)


def test_centred_piston_without_side_load_stays_centred(baseline):
    par = _params(baseline, Grid(24, 10))
    inp = adapters.cycle_inputs(baseline, 180)
    # No lateral pin force: the axisymmetric film has no reason to move the piston.
    zero = np.zeros_like(inp.T0)
    inp = dataclasses.replace(inp, T0=np.stack([inp.T0[:, 0], zero[:, 1]], -1), dT=zero)
    (state, _), orbit, out = piston_cycle(par, inp, PistonState.at_rest())
    assert np.abs(orbit).max() < 1e-12
    assert np.abs(out["force"]).max() < 1e-9


def _sleeve_squeeze(par, edot):
    return validation.sleeve_squeeze_force(par, edot)


def test_squeeze_film_of_concentric_sleeve_matches_closed_form(baseline, validation_rows):
    # Half-Sommerfeld keeps the positive half of p = P cos θ: half the full-film force
    # (the row of the validation page).
    c = validation.squeeze_film_half()
    validation_rows("sleeve_films", [c])
    assert (c.tolerance, c.kind) == (0.01, "rel") and c.holds, c
    par = _params(baseline, Grid(96, 48), "gumbel")
    L, edot = par.skirt_length, 1e-4
    film = skirt_film(par, np.zeros(2), np.array([edot, edot]), 0.0, L, 0.0)
    assert film.force == c.computed
    # the damping fields give the same force per unit velocity
    assert film.jacobian[0].sum() * edot == pytest.approx(film.force, rel=1e-9)
    # symmetric about mid-skirt: no moment about the middle
    mid = dataclasses.replace(par, com=L / 2)
    assert abs(skirt_film(mid, np.zeros(2), np.array([edot, edot]), 0.0, L, 0.0).moment) < (
        1e-6 * abs(film.force) * L)


@pytest.mark.parametrize("cavitation", ["reynolds", "gumbel"])
def test_uncavitated_squeeze_film_matches_the_full_film_closed_form(cavitation,
                                                                   validation_rows):
    # A top pressure far above the squeeze pressures keeps the whole film positive; the
    # problem is linear, so the lateral force is the full-film squeeze force.
    c = validation.squeeze_film_full(cavitation)  # raises if the film cavitated
    validation_rows("sleeve_films", [c])
    assert (c.tolerance, c.kind) == (0.01, "rel") and c.holds, c


def test_reynolds_squeeze_film_carries_more_than_half_sommerfeld(baseline):
    # Swift-Stieber: the film extends until dp/dn = 0, beyond the half-Sommerfeld edge.
    edot = 1e-4
    forces = {}
    for cav in ("gumbel", "reynolds"):
        par = _params(baseline, Grid(96, 48), cav)
        forces[cav] = skirt_film(par, np.zeros(2), np.array([edot, edot]), 0.0,
                                 par.skirt_length, 0.0).force
    full = _sleeve_squeeze(_params(baseline), edot)
    assert abs(forces["gumbel"]) < abs(forces["reynolds"]) < abs(full)


@pytest.mark.parametrize("p_top", [0.0, 1.2e6])
def test_concentric_piston_friction_is_couette_plus_pressure_shear(p_top, validation_rows):
    """τ = μ V_p / C - (C/2) ∂p/∂x′ with p falling linearly from p_top to 0 over l_p:
    F_f = -(μ V_p A / C + π R C p_top), A = 2 π R l_p; the flow past the top is Couette
    drag plus Poiseuille, h³ Δp / (12 μ l_p) per unit width."""
    rows = validation.concentric_sliding_film(p_top)
    validation_rows("sleeve_films", rows)
    assert [c.quantity for c in rows] == ["friction force", "flow past the top"]
    assert {(c.tolerance, c.kind) for c in rows} == {(1e-9, "rel")}
    for c in rows:
        assert c.holds, c


@pytest.mark.slow
def test_skirt_boundary_branches_off_the_bottom_inside_the_exit_window(baseline):
    run = run_piston(load_case(None, COARSE))
    deg = np.degrees(run.phi)
    out_, in_ = np.degrees(kinematics.skirt_exit_angles(*adapters.skirt(baseline)))
    o = run.outputs
    inside = (deg < out_ - 0.5) | (deg > in_ + 0.5)
    outside = (deg > out_ + 2) & (deg < in_ - 2)
    np.testing.assert_array_equal(o["e_boundary"][inside], o["e_bottom"][inside])
    assert np.all(o["l_p"][outside] < baseline.piston.skirt_length)
    assert np.all(np.abs(o["e_boundary"][outside] - o["e_bottom"][outside]) > 0)


@pytest.fixture(scope="module")
def clearance_study():
    return {c: run_piston(load_case(None, [*COARSE, f"piston.clearance={c} um"]))
            for c in (3, 4, 5)}


@pytest.mark.slow
def test_larger_piston_clearance_lowers_power_and_raises_leakage(clearance_study):
    p = [clearance_study[c].power for c in (3, 4, 5)]
    q = [clearance_study[c].leakage for c in (3, 4, 5)]
    assert p[0] > p[1] > p[2] > 0
    assert 0 < q[0] < q[1] < q[2]


@pytest.mark.slow
def test_smaller_piston_clearance_gives_a_smaller_orbit(clearance_study):
    size = []
    for c in (3, 4, 5):
        o = clearance_study[c].outputs
        size.append(max(np.ptp(o["e_top"]), np.ptp(o["e_bottom"])))
    assert size[0] < size[1] < size[2]


@pytest.mark.slow
def test_viscosity_raises_power_lowers_leakage_and_centres_the_piston():
    """On a fixed orbit the shear scales with μ; on the attracting orbits it does not.

    Doubling μ stiffens the squeeze film against the side force, so the piston rides
    nearer the axis: the power rises, but by less than the factor 2 of a fixed orbit (the
    shear falls as the film evens out), and the leakage falls, by more than the factor 2.
    """
    runs = {mu: run_piston(load_case(None, [*COARSE, f"oil.viscosity={mu} mPa*s"]))
            for mu in (5, 10)}
    assert all(r.converged and r.max_multiplier < 1.0 for r in runs.values())
    assert runs[10].max_eccentricity_ratio < runs[5].max_eccentricity_ratio
    assert 1.0 < runs[10].power / runs[5].power < 2.0
    assert runs[10].leakage / runs[5].leakage < 0.5


def test_largest_eccentricity_counts_only_the_skirt_in_the_bore(baseline):
    """e is linear along the skirt: over the engaged length 0 <= x' <= l_p its largest is
    at the top or at the boundary x' = l_p; the bottom, while outside the bore (l_p < L),
    meets no wall and has no film (a rough skirt tilts far out there at low viscosity)."""
    from crankfilm.dynamics.piston import PistonRun

    par = _params(baseline, Grid(24, 10))
    c, L = par.clearance, par.skirt_length
    out = {"e_top": np.array([0.5, -0.6]) * c, "e_boundary": np.array([0.7, -0.8]) * c,
           "e_bottom": np.array([1.5, -0.8]) * c,  # step 0: the bottom is out of the bore
           "l_p": np.array([0.8 * L, L])}
    run = PistonRun(phi=np.zeros(2), outputs=out, history=np.zeros((2, 2)), cycles=1,
                    converged=True, change=0.0, params=par)
    assert run.max_eccentricity_ratio == pytest.approx(0.8, rel=1e-12)


def test_film_collapse_names_the_crank_angle_and_the_place(baseline):
    par = _params(baseline, Grid(24, 10))
    with pytest.raises(SolverError, match=r"crank angle 12\.0 deg.*collapse.*x' ="):
        skirt_film(par, np.array([0.99 * par.clearance, 0.0]), np.zeros(2), 1.0,
                   par.skirt_length, 0.0, where="piston at crank angle 12.0 deg")
