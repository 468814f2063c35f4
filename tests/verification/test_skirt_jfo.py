"""Mass-conserving (JFO) cavitation on the piston skirt: the Reynolds limit, the discrete
mass balance of every control volume, the content's periodicity and memory on a periodic
orbit, and starvation by a thin oil layer on the bore wall."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from crankfilm import adapters
from crankfilm.config import load_case
from crankfilm.dynamics.piston import (
    PistonState,
    piston_cycle,
    piston_from_vector,
    piston_vector,
    step_piston,
)
from crankfilm.dynamics.piston_orbit import piston_cycle_map, theta_change
from crankfilm.dynamics.shooting import newton_orbit
from crankfilm.errors import InputError
from crankfilm.film.journal import Grid
from crankfilm.film.skirt import PistonParams, skirt_film
from crankfilm.film.skirt_jfo import SkirtJFOSolution
from crankfilm.film.skirt_stiffness import with_stiffness


@pytest.fixture(scope="module")
def baseline():
    return load_case(None, [])


def _params(case, grid=(18, 10), **kw) -> PistonParams:
    return dataclasses.replace(adapters.piston_params(case), grid=Grid(*grid), **kw)


def _window(inputs, a, b, **changes):
    sub = {f.name: getattr(inputs, f.name)[a:b] for f in dataclasses.fields(inputs)}
    return dataclasses.replace(inputs, **{**sub, **changes})


def test_full_jfo_skirt_step_is_the_reynolds_step(baseline):
    # A top pressure far above the wedge and squeeze pressures keeps the film full: with
    # θ = 1 and the content h(q_n) the balance is the Reynolds equation.
    films = {}
    for cav in ("reynolds", "jfo"):
        par = _params(baseline, cavitation=cav)
        C, L = par.clearance, par.skirt_length
        f = skirt_film(par, np.array([0.05, -0.05]) * C, np.array([1e-5, -1e-5]), 1.0,
                       0.8 * L, 3e6, dt=1e-4)
        films[cav] = with_stiffness(par, f, 1.0)
    r, j = films["reynolds"], films["jfo"]
    assert r.cavitated_share == j.cavitated_share == 0.0
    assert np.abs(j.solution.theta - 1.0).max() == 0.0
    p_max = np.abs(r.solution.p).max()
    assert np.abs(j.solution.p - r.solution.p).max() < 1e-11 * p_max
    for name in ("force", "moment", "friction", "jacobian", "stiffness", "friction_v",
                 "friction_q"):
        np.testing.assert_allclose(getattr(j, name), getattr(r, name), rtol=1e-9,
                                   atol=1e-12 * np.abs(getattr(r, name)).max(), err_msg=name)
    # the start position enters only through a content that is not full: not here
    assert np.abs(j.start_stiffness).max() < 1e-9 * np.abs(r.stiffness).max()


def test_full_jfo_skirt_march_and_its_tangent_are_the_reynolds_ones(baseline):
    inputs = adapters.cycle_inputs(baseline, 180)
    inp = _window(inputs, 0, 24, p_top=inputs.p_top[:24] + 3e6)
    start = piston_from_vector(_params(baseline), np.array([0.05, 0.1, 1e-4, -1e-4]))
    runs = {cav: piston_cycle(_params(baseline, cavitation=cav), inp, start, tangent=True)
            for cav in ("reynolds", "jfo")}
    (_, _), orb_r, out_r = runs["reynolds"]
    (_, _), orb_j, out_j = runs["jfo"]
    assert out_j["cavitated_share"].max() == 0.0 and out_r["cavitated_share"].max() == 0.0
    # to the steps' Newton tolerance (1e-7 of the loads; the two take different paths)
    np.testing.assert_allclose(orb_j, orb_r, rtol=1e-7, atol=1e-12)
    for name in ("force", "moment", "friction", "max_pressure"):
        np.testing.assert_allclose(out_j[name], out_r[name], rtol=1e-6,
                                   atol=1e-6 * np.abs(out_r[name]).max(), err_msg=name)
    np.testing.assert_allclose(out_j["monodromy"], out_r["monodromy"], rtol=1e-6, atol=1e-9)


def _gap(par, q, l_p, x):
    """h = C_p - e(x′) cos θ at skirt points x′ (independent of the solver's geometry)."""
    e = q[0] + (q[1] - q[0]) * x / par.skirt_length
    return par.clearance - np.cos(par.grid.theta)[:, None] * e[None, :]


def _balance(par, film, q, v_p, l_p, dt):
    """Content change and net inflow of every interior control volume [m³/s], and the
    largest face flow."""
    g, mu, R = par.grid, par.viscosity, par.radius
    sol = film.solution
    p, th = sol.p, sol.theta
    dx, dth = l_p / g.n_axial, g.dtheta
    x = g.s * l_p
    h = _gap(par, q, l_p, x)
    h_a = _gap(par, q, l_p, 0.5 * (x[1:] + x[:-1]))
    h_c = par.clearance - np.cos(g.theta + 0.5 * dth)[:, None] * (
        q[0] + (q[1] - q[0]) * x / par.skirt_length)[None, :]
    th_up = th[:, :-1] if v_p >= 0 else th[:, 1:]
    axial = R * dth * (h_a**3 / (12 * mu) * (p[:, :-1] - p[:, 1:]) / dx + 0.5 * v_p * h_a * th_up)
    circ = dx * h_c**3 / (12 * mu) * (p - np.roll(p, -1, axis=0)) / (R * dth)
    inflow = (axial[:, :-1] - axial[:, 1:]) + (np.roll(circ, 1, axis=0) - circ)[:, 1:-1]
    change = R * dth * dx * (h * th - sol.content_start)[:, 1:-1] / dt
    return change, inflow, max(np.abs(axial).max(), np.abs(circ).max()), axial


def test_skirt_content_change_is_the_net_inflow_of_every_control_volume(baseline):
    # A march from rest over 0-260°: the film ruptures, reforms, leaves the bore and comes
    # back, the wall slides both ways. Each cell's content change is what its faces let in
    # (pressure flow plus the Couette flow of the upstream content), and the film's oil
    # changes by the edge flows plus the part the moving bore end covers or uncovers.
    # _balance writes the smooth film's face flows (h³, h): the case's default skirt is
    # rough now (flow factors, mean gap), so the balance asks for a smooth one.
    par = _params(baseline, cavitation="jfo", surface=None)
    inputs = adapters.cycle_inputs(baseline, 180)
    dt = 2 * np.pi / par.omega / 180
    state, warm = PistonState.at_rest(), None
    worst, domain, chain, flows, shares = 0.0, [], [], [], []
    for k in range(130):
        state, st = step_piston(par, state, k, inputs, dt, warm)
        f = st.film
        assert isinstance(f.solution, SkirtJFOSolution)
        change, inflow, largest, axial = _balance(par, f, state.q, inputs.v_p[k],
                                                  inputs.l_p[k], dt)
        worst = max(worst, np.abs(change - inflow).max() / largest)
        # the whole film: the edge flows are the outer faces' flows
        assert f.q_top == pytest.approx(axial[:, 0].sum(), rel=1e-12, abs=1e-12 * largest)
        domain.append(abs(change.sum() - (f.q_top - f.q_bottom)))
        if warm is not None:  # the oil in the film, step to step
            d_volume = (f.solution.volume - warm.volume) / dt
            chain.append(abs(d_volume - (f.q_top - f.q_bottom + f.swept)))
        flows.append(largest)
        shares.append(f.cavitated_share)
        warm = f.solution
    assert worst < 1e-8, worst  # each step against its own largest face flow
    # the film's totals against the largest flow of the march (at the dead centres the
    # flows vanish, the content's rounding does not)
    assert max(domain) < 1e-8 * max(flows), max(domain) / max(flows)
    assert max(chain) < 1e-8 * max(flows), max(chain) / max(flows)
    assert max(shares) > 0.3  # the film did rupture
    assert inputs.l_p[:130].min() < 0.6 * par.skirt_length  # and left the bore


@pytest.fixture(scope="module")
def orbit(baseline):
    """A periodic orbit of the piston under jfo at 12x8, 90 steps (Newton shooting with the
    content carried from revolution to revolution). It repels weakly (|λ| = 1.007): the
    baseline piston has no attracting orbit under jfo at these numerics, which does not
    matter to what the content does on it."""
    par = _params(baseline, (12, 8), cavitation="jfo")
    inputs = adapters.cycle_inputs(baseline, 90)
    cycle = piston_cycle_map(par, inputs)
    first = cycle(np.zeros(4), False)
    orb, _ = newton_orbit(cycle, first.end, 1e-8, 12)
    return par, inputs, orb


def test_jfo_piston_orbit_is_periodic_with_its_content_and_the_content_returns(orbit):
    par, inputs, orb = orbit
    assert orb is not None
    ev = orb.cycle
    assert ev.residual < 1e-8
    out = ev.extra
    # the film content at the end is the content it started with
    assert theta_change(ev) < 1e-9
    assert out["cavitated_share"].mean() > 0.1  # a film that ruptures and reforms
    # cycle-mean net flow into the film (edges + what the bore end covers) vanishes
    net = out["q_top"] - out["q_bottom"] + out["q_swept"]
    scale = np.abs(out["q_top"]).max()
    assert abs(net.mean()) < 1e-7 * scale, net.mean() / scale
    dt = 2 * np.pi / par.omega / inputs.phi.size
    assert out["content"][-1] - out["content"][0] == pytest.approx(
        dt * net[1:].sum(), rel=1e-8, abs=1e-10 * out["content"].max())


def test_jfo_content_perturbation_on_the_orbit_is_forgotten_within_a_revolution(orbit):
    # Double the void of the cavity the orbit's film has at bottom dead centre, and march
    # on: the wall carries the deficit off, the squeeze and the edges refill it, and where
    # the film runs full its memory is erased. By the end of the revolution the content
    # carries no trace of it: the content's part of the cycle map contracts to nothing
    # here (the film runs full round top dead centre), and the revolution after differs
    # only through the mechanical kick the perturbation gave meanwhile.
    par, inputs, orb = orbit
    ref, n = orb.cycle.extra, inputs.phi.size
    k = n // 2  # the step ending at 180°
    theta = ref["theta"][k - 1]
    assert theta.min() < 0.99  # a cavity to perturb

    def start(th):
        return SkirtJFOSolution(p=np.zeros(th.shape), dp=None,
                                cavitated=np.zeros((th.shape[0], th.shape[1] - 2), bool),
                                iterations=0, theta=th, supply=None,
                                l_p=float(inputs.l_p[k - 1]),
                                volume=float(ref["content"][k - 1]))

    state = PistonState(np.array([ref["e_top"][k - 1], ref["e_bottom"][k - 1]]),
                        np.array([ref["e_t_dot"][k - 1], ref["e_b_dot"][k - 1]]))
    rest = _window(inputs, k, n)
    perturbed = np.clip(2.0 * theta - 1.0, 0.0, 1.0)
    (s1, w1), _, o1 = piston_cycle(par, rest, state, start(perturbed))
    (s0, w0), _, o0 = piston_cycle(par, rest, state, start(theta))
    diff = np.abs(o1["theta"] - o0["theta"]).max(axis=(1, 2))
    d0 = np.abs(perturbed - theta).max()
    assert diff[0] > 0.2 * d0  # the perturbation is there at first
    gone = int(np.argmax(diff < 1e-12))
    assert 0 < gone and diff[gone:].max() < 1e-12  # once gone it stays gone
    assert np.degrees(rest.phi[gone]) < 300.0, np.degrees(rest.phi[gone])
    assert np.abs(w1.theta - w0.theta).max() < 1e-12
    # the mechanical kick it left is small beside the orbit's size
    kick = np.abs(piston_vector(par, s1) - piston_vector(par, s0)).max()
    assert kick < 0.1 * np.abs(orb.state[:2]).max(), kick


def _starved(case, wall_film):
    par = _params(case, (36, 20), cavitation="jfo", wall_film=wall_film)
    C, L = par.clearance, par.skirt_length
    # tilted so that the gap converges along the sliding direction on the θ = 0 side
    return skirt_film(par, np.array([0.0, 0.6]) * C, np.zeros(2), 3.0, L, 0.0)


def test_thin_wall_oil_layer_starves_the_skirt_film(baseline):
    C = adapters.piston_params(baseline).clearance
    flooded = _starved(baseline, None)
    layers = np.array([0.45, 0.4, 0.35, 0.3, 0.25]) * C
    starved = [_starved(baseline, w) for w in layers]
    loads = [abs(flooded.force)] + [abs(f.force) for f in starved]
    shares = [flooded.cavitated_share] + [f.cavitated_share for f in starved]
    assert all(a > b for a, b in zip(loads, loads[1:], strict=False)), loads
    assert all(a < b for a, b in zip(shares, shares[1:], strict=False)), shares
    assert loads[-1] < 0.1 * loads[0]
    # a layer thinner than half the smallest gap fills the film nowhere: no load at all
    assert _starved(baseline, 0.2 * C).force == 0.0
    # where it is thinner than half the gap all round, the oil entering at the top edge
    # is the layer's own flow V h_wall
    width = 2 * np.pi * adapters.piston_params(baseline).radius
    for w, f in zip(layers[2:], starved[2:], strict=True):
        assert f.q_top == pytest.approx(3.0 * w * width, rel=1e-12)
    # a layer of half the gap or more (everywhere round the edge) floods it
    same = _starved(baseline, 0.6 * C)
    assert same.force == pytest.approx(flooded.force, rel=1e-12)


@pytest.mark.parametrize("bad", [-1e-6, float("nan"), float("inf"), "thin"])
def test_bad_wall_oil_layer_is_an_input_error(baseline, bad):
    with pytest.raises(InputError, match="wall_film"):
        _params(baseline, wall_film=bad)
