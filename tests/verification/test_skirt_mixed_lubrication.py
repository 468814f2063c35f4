"""Mixed lubrication on the piston skirt: the smooth limit of the rough film, the exact
derivatives of the rough film and of the asperity contact, the monodromy with contact,
and the asperities carrying a side load the film cannot."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from crankfilm import adapters
from crankfilm.config import load_case
from crankfilm.dynamics.piston import piston_cycle, piston_from_vector, piston_vector
from crankfilm.errors import SolverError
from crankfilm.film.journal import Grid
from crankfilm.film.rough import Roughness, SkirtProfile, composite_modulus
from crankfilm.film.skirt import skirt_film
from crankfilm.film.skirt_stiffness import with_stiffness
from crankfilm.film.skirt_tangent import step_derivatives

#: Two cast-iron surfaces (E = 110 GPa, ν = 0.26 each).
CAST_IRON = composite_modulus(110e9, 0.26, 110e9, 0.26)


@pytest.fixture(scope="module")
def baseline():
    return load_case(None, [])


def _params(case, grid=(12, 6), **kw):
    """The case's piston on ``grid``, smooth and straight unless ``kw`` says otherwise."""
    kw = {"surface": None, "profile": None, **kw}
    return dataclasses.replace(adapters.piston_params(case), grid=Grid(*grid), **kw)


def _window(inputs, a, b):
    return dataclasses.replace(inputs, **{f.name: getattr(inputs, f.name)[a:b]
                                          for f in dataclasses.fields(inputs)})


@pytest.mark.parametrize(("cavitation", "steps", "grid"),
                         [("reynolds", 72, (12, 6)), ("jfo", 180, (18, 10))])
def test_zero_roughness_is_the_smooth_skirt_bit_for_bit(baseline, cavitation, steps, grid):
    inputs = adapters.cycle_inputs(baseline, steps)
    x0 = np.array([0.3, -0.2, 0.0, 0.0])
    runs = [piston_cycle(_params(baseline, grid, cavitation=cavitation, surface=s), inputs,
                         piston_from_vector(_params(baseline), x0), tangent=True)[2]
            for s in (None, Roughness(sigma=0.0))]
    for name, a in runs[0].items():
        assert np.array_equal(a, runs[1][name], equal_nan=True), name
    assert np.isnan(runs[1]["min_film_parameter"]).all()
    assert "contact_pressure" not in runs[1]


@pytest.mark.parametrize("cavitation", ["reynolds", "jfo"])
def test_vanishing_roughness_equals_the_smooth_skirt_within_solver_tolerance(baseline,
                                                                             cavitation):
    # σ = 1 nm: H > 100 on the whole film, every flow and shear factor is 1 to rounding
    inputs = _window(adapters.cycle_inputs(baseline, 72), 0, 24)
    x0 = np.array([0.3, -0.2, 0.0, 0.0])
    smooth, rough = (piston_cycle(_params(baseline, cavitation=cavitation, surface=s), inputs,
                                  piston_from_vector(_params(baseline), x0), tangent=True)[2]
                     for s in (None, Roughness(sigma=1e-9, modulus=CAST_IRON)))
    assert rough["min_film_parameter"].min() > 100.0
    assert np.abs(rough["contact_force"]).max() == 0.0
    for name in ("e_top", "e_bottom", "force", "moment", "friction", "power", "q_top"):
        np.testing.assert_allclose(rough[name], smooth[name], rtol=1e-6,
                                   atol=1e-7 * np.abs(smooth[name]).max(), err_msg=name)
    np.testing.assert_allclose(rough["monodromy"], smooth["monodromy"], rtol=1e-5, atol=1e-8)


def _rough_case(base, cavitation):
    surface = Roughness(sigma=0.3e-6, modulus=CAST_IRON, pattern_ratio=3.0,
                        variance_ratio=0.3)
    profile = SkirtProfile(crown_height=1e-6, crown_position=0.4 * base.skirt_length,
                           taper=0.5e-6, skirt_length=base.skirt_length)
    return dataclasses.replace(base, cavitation=cavitation, surface=surface, profile=profile)


def _central(fun, x, step):
    return np.column_stack([(fun(x + e) - fun(x - e)) / (2 * step)
                            for e in np.eye(x.size) * step])


@pytest.mark.parametrize("cavitation", ["reynolds", "gumbel", "jfo"])
def test_rough_film_derivatives_with_contact_match_finite_differences(baseline, cavitation):
    par = _rough_case(_params(baseline), cavitation)
    C = par.clearance
    # the barrel opens the top by 0.44 µm: h_min = 0.14 µm, H ≈ 0.5 at the top edge
    q, v = np.array([C + 0.3e-6, -0.5 * C]), np.array([-2e-4, 1e-4])
    v_p, l_p, p_top, dt = 1.5, 0.8 * par.skirt_length, 2e5, 1e-4
    step = dt if cavitation == "jfo" else None
    film = skirt_film(par, q, v, v_p, l_p, p_top, dt=step)
    assert abs(film.contact.force) > 1e-2 * abs(film.force)  # the asperities carry a share
    assert 0.0 < film.contact.min_parameter < 1.0

    def loads(qq, vv):
        f = skirt_film(par, qq, vv, v_p, l_p, p_top, warm=film.solution, dt=step)
        return np.array([*f.lateral, f.friction])

    fd_q = _central(lambda x: loads(x, v), q, 1e-10)
    fd_v = _central(lambda x: loads(q, x), v, 1e-7)
    if cavitation == "jfo":  # the step's exact derivatives: end and start position
        d = step_derivatives(par, film, v_p, np.zeros((0,) + film.solution.theta.shape))
        d_q, d_v = d.loads_q + d.loads_q0, d.loads_v - dt * d.loads_q0
    else:
        f = with_stiffness(par, film, v_p)
        contact = np.array([*film.contact.stiffness, film.contact.friction_q])
        d_q = np.vstack([f.stiffness, f.friction_q])
        d_v = np.vstack([f.jacobian, f.friction_v])
        assert np.abs(contact).max() > 0.05 * np.abs(d_q).max()  # contact stiffness counts
    for exact, fd in ((d_q, fd_q), (d_v, fd_v)):
        err = np.abs(exact - fd).max(axis=1) / np.abs(fd).max(axis=1)
        assert err.max() < 1e-6, err


@pytest.fixture(scope="module")
def thin_oil():
    """The baseline at 0.3 mPa s (refrigerant-diluted oil at its worst), 12x6, 72 steps,
    started with the top near the anti-thrust wall: the film alone cannot hold it."""
    case = load_case(None, ["oil.viscosity=0.3 mPa*s"])
    return (_params(case), adapters.cycle_inputs(case, 72),
            np.array([-0.95, -0.3, 0.0, 0.0]))


def test_film_too_thin_for_the_side_load_is_carried_by_the_asperities(thin_oil):
    par, inputs, x0 = thin_oil
    with pytest.raises(SolverError, match="collapse"):
        piston_cycle(par, inputs, piston_from_vector(par, x0))
    rough = dataclasses.replace(par, surface=Roughness(sigma=0.3e-6, modulus=CAST_IRON))
    (_, _), _, out = piston_cycle(rough, inputs, piston_from_vector(rough, x0))
    fc, fh = np.abs(out["contact_force"]), np.abs(out["force"])
    share = np.mean(fc > 0.01 * (fh + fc))
    assert share > 0.05 and fc.max() > 10.0  # tens of newtons on the asperities
    assert 0.0 < out["min_film_parameter"].min() < 1.0
    # the boundary friction is part of the total and dissipates
    assert np.all(out["boundary_power"] >= 0.0) and out["boundary_power"].max() > 0.0
    np.testing.assert_allclose(out["power"], -out["friction"] * out["v_p"], rtol=1e-12)
    assert out["contact_pressure"].shape == (72,) + rough.grid.theta.shape + (7,)


def test_piston_monodromy_with_contact_matches_whole_cycle_differences(thin_oil):
    par, inputs, x0 = thin_oil
    par = dataclasses.replace(par, surface=Roughness(sigma=0.3e-6, modulus=CAST_IRON))

    def cycle(x, tangent=False):
        (st, _), _, out = piston_cycle(par, inputs, piston_from_vector(par, x),
                                       tangent=tangent)
        return piston_vector(par, st), out

    end, out = cycle(x0, True)
    assert np.abs(out["contact_force"]).max() > 10.0  # contact active over the cycle
    mono = out["monodromy"]
    # forward differences (the map's curvature over 1e-6 C is far below the tolerance)
    fd = np.column_stack([(cycle(x0 + e)[0] - end) / 1e-6 for e in np.eye(4) * 1e-6])
    assert np.abs(mono - fd).max() < 1e-4 * np.abs(mono).max()
