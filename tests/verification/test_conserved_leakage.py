"""One side leakage per film, conserved by the discrete balance and second-order accurate.

The leakage a film reports is the pressure flow through the axial faces next to its
edges plus the edge half-cells' source (:mod:`crankfilm.film.leakage`). Independent
checks: a mass-conserving film leaks what it is fed (steady, and over a cycle with its
content change), the Richardson limit of the edge-gradient leakage on ever finer grids,
Raimondi & Boyd's side-flow ratio, and the skirt's flow past its top edge against the
extrapolated one-sided edge flow.
"""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from crankfilm import validation
from crankfilm.film.bearing import film_flows, solve_bearing
from crankfilm.film.feed import Feed
from crankfilm.film.journal import Grid, JournalBearing, JournalState, node_film
from crankfilm.film.journal_jfo import ContentHistory
from crankfilm.film.loads import circumferential_flow
from tests.cli import run_cli
from tests.conftest import MU, OMEGA

BEARING_ARGS = ("bearing", "--radius", "8mm", "--length", "19.5mm", "--clearance", "11um",
                "--viscosity", "5 mPa*s", "--speed", "3570rpm", "--load", "800N", "--json",
                "--cavitation", "jfo")


@pytest.mark.parametrize("feed", [(), ("--feed", "groove", "--groove-angle", "90deg",
                                       "--groove-width", "20deg")], ids=["hmax", "groove"])
def test_steady_mass_conserving_bearing_reports_the_leakage_it_is_fed(feed):
    """``crankfilm bearing`` under jfo: the leakage it prints is the feed flow (1e-6)."""
    r = run_cli(*BEARING_ARGS, *feed)
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["supply_cm3_per_h"] > 0.0
    assert out["leakage_cm3_per_h"] == pytest.approx(out["supply_cm3_per_h"], rel=1e-6)


@pytest.mark.parametrize("feed", ["hmax", Feed("groove", angle=np.pi / 2,
                                               width=np.radians(20.0))], ids=["hmax", "groove"])
def test_steady_mass_conserving_film_leaks_its_feed(main_bearing, feed):
    grid = Grid(72, 24)
    st = JournalState(x=0.3 * main_bearing.clearance, y=-0.5 * main_bearing.clearance)
    bf = solve_bearing(main_bearing, grid, st, OMEGA, MU, cavitation="jfo", feed=feed)
    supply, leak = film_flows(main_bearing, grid, st, OMEGA, MU, bf, "finite", feed)
    assert supply > 0.0
    assert leak == pytest.approx(supply, rel=1e-6)


def _content(bearing, grid, state, theta) -> float:
    """Oil in the film [m³]: interior cells and the edge rows' half cells."""
    w = np.ones(grid.n_axial + 1)
    w[[0, -1]] = 0.5
    cell = bearing.radius * grid.dtheta * bearing.length / grid.n_axial
    return float((node_film(bearing, grid, state) * theta * w).sum() * cell)


def test_mass_conserving_film_over_a_cycle_feeds_its_leakage_and_content(main_bearing):
    """A journal whirling and tilting on a prescribed periodic path, its JFO film marched
    by backward Euler from a full film for three revolutions (groove feed, coarse grid):
    every step the feed flow is the leakage plus the content change, and over the last
    revolution the mean leakage is the mean feed less the (small) content difference."""
    C, L = main_bearing.clearance, main_bearing.length
    grid, n = Grid(36, 12), 36
    feed = Feed("groove", angle=np.pi / 2, width=np.radians(20.0))
    dt = 2.0 * np.pi / (OMEGA * n)

    def q(t):  # x, y, alpha, beta
        a = OMEGA * t
        return np.array([0.5 * C * np.cos(a), -0.4 * C + 0.3 * C * np.sin(a),
                         0.1 * C / L * np.sin(a), 0.0])

    def state(k):
        p, v = q(k * dt), (q(k * dt) - q((k - 1) * dt)) / dt
        return JournalState(*p, *v)

    theta = np.ones((grid.n_theta, grid.n_axial + 1))
    content = [_content(main_bearing, grid, state(0), theta)]
    supply, leak, warm = [], [], None
    for k in range(1, 3 * n + 1):
        h_old = node_film(main_bearing, grid, state(k - 1))
        hist = ContentHistory(h_old, h_old * theta, dt)
        st = state(k)
        bf = solve_bearing(main_bearing, grid, st, OMEGA, MU, cavitation="jfo", feed=feed,
                           warm=warm, history=hist)
        warm, theta = bf.solution, bf.solution.theta
        s, lk = film_flows(main_bearing, grid, st, OMEGA, MU, bf, "finite", feed)
        supply.append(s)
        leak.append(lk)
        content.append(_content(main_bearing, grid, st, theta))
    supply, leak, rate = np.array(supply), np.array(leak), np.diff(content) / dt
    assert np.max(np.abs(supply - leak - rate)) < 1e-6 * np.abs(leak).max()
    assert np.any(warm.cavitated)  # the film does rupture
    last = slice(2 * n, 3 * n)
    mean_feed = supply[last].mean() - (content[-1] - content[2 * n]) / (n * dt)
    assert leak[last].mean() == pytest.approx(mean_feed, rel=1e-6)


def test_mass_conserving_shaft_reports_a_cycle_mean_leakage_equal_to_its_feed():
    """The coupled shaft under jfo at its equilibrium orbit (constant pin load, fed at
    h_max): the leakage its cycle and summary report is the feed flow (1e-6)."""
    from crankfilm.results.summaries import bearing_summary
    from tests.verification.test_shaft_jfo import _run

    run = _run("jfo", 0.0)
    assert run.converged
    cyc = run.cycle
    rel = np.abs(cyc.mean_leakage - cyc.mean_supply) / cyc.mean_supply
    assert np.all(rel < 1e-6), rel
    for i in range(2):
        s = bearing_summary(run, i)
        assert s["leakage_cm3_per_h"] == pytest.approx(s["supply_cm3_per_h"], rel=1e-6)


def _richardson(values: list[float]) -> tuple[float, float]:
    """(observed order, extrapolated limit) of values on grids refined by 2."""
    a, b, c = values
    r = (a - b) / (b - c)
    return float(np.log2(r)), float(c + (c - b) / (r - 1.0))


def test_reynolds_leakage_is_second_order_at_the_default_grid(main_bearing):
    """Swift–Stieber film of the baseline main bearing at ε = 0.58: the reported leakage at
    72x24 within 0.5 % of the Richardson limit of the edge-gradient leakage (72x24,
    144x48, 288x96; measured 0.13 %, where the face flow alone is 4.7 % short)."""
    C = main_bearing.clearance
    st = JournalState(x=0.3 * C, y=-0.5 * C)
    grads = []
    for k in (1, 2, 4):
        g = Grid(72 * k, 24 * k)
        bf = solve_bearing(main_bearing, g, st, OMEGA, MU)
        grads.append(bf.loads.leakage)
        if k == 1:
            leak = film_flows(main_bearing, g, st, OMEGA, MU, bf)[1]
    order, limit = _richardson(grads)
    assert 1.6 < order < 3.0, order
    assert leak == pytest.approx(limit, rel=5e-3)


ROWS = validation.raimondi_boyd_table()


@pytest.mark.parametrize("row", ROWS, ids=[f"LD{r['l_over_d']:g}-eps{r['eps']:g}" for r in ROWS])
def test_raimondi_boyd_side_flow_ratio_from_the_reported_leakage(row):
    """Q_s/Q within 2 % of Raimondi & Boyd, Q_s the leakage the film reports (Reynolds
    cavitation, fed at h_max, default grid), and the steady calculator's ratio is it."""
    from crankfilm.film.steady import _feed_face, dimensionless

    R, C, N = 0.01, 1e-5, 50.0
    bearing = JournalBearing(R, 2 * R * row["l_over_d"], C)
    grid, omega, st = Grid(), 2 * np.pi * N, JournalState(x=row["eps"] * C)
    bf = solve_bearing(bearing, grid, st, omega, 0.01, feed="hmax")
    q_s = film_flows(bearing, grid, st, omega, 0.01, bf, "finite", "hmax")[1]
    q = circumferential_flow(bf.solution, bf.h, bearing, grid, omega, 0.01, _feed_face(grid, 0.0))
    assert q_s / q == pytest.approx(row["side_flow_ratio"], rel=0.02)
    got = dimensionless(row["l_over_d"], row["eps"], "finite", "reynolds", "hmax")
    assert got["side_flow_ratio"] == pytest.approx(q_s / q, rel=1e-12)


@pytest.mark.parametrize("rough", [False, True], ids=["smooth", "rough"])
def test_skirt_flow_past_the_top_is_second_order(rough):
    """A squeezed, tilted skirt on a Swift–Stieber film (cylinder at crankcase pressure),
    smooth and with the case's rough surfaces: the reported flow past the top on 36x20
    within 0.5 % of the Richardson limit of the one-sided edge flow (first order, 36x20 to
    144x80), and itself converging at about second order (measured 0.26 %, where the
    one-sided flow is 13 % off, smooth)."""
    from crankfilm import adapters
    from crankfilm.config import load_case
    from crankfilm.film import _skirt_twin as twin
    from crankfilm.film.skirt import skirt_film
    from crankfilm.validation.films import _piston_params

    surface = adapters.piston_params(load_case(None, [])).surface if rough else None
    reported, one_sided = [], []
    for k in (1, 2, 4):
        par = dataclasses.replace(_piston_params(Grid(36 * k, 20 * k), "reynolds"),
                                  surface=surface)
        C = par.clearance
        q, v = np.array([0.3 * C, 0.3 * C]), np.array([0.05, -0.05])
        f = skirt_film(par, q, v, 3.0, 0.95 * par.skirt_length, 0.0)
        fields = np.concatenate([f.solution.p[None], f.solution.dp])
        ref = twin.skirt_loads_reference(par, f.solution, f.geometry, fields, 3.0,
                                         f.min_film, None)
        reported.append(f.q_top)
        one_sided.append(ref.q_top)
    order, _ = _richardson(one_sided)
    assert 0.8 < order < 1.2, order
    limit = one_sided[2] + (one_sided[2] - one_sided[1])  # first order: r = 2
    assert reported[0] == pytest.approx(limit, rel=5e-3)
    order, _ = _richardson(reported)
    assert order > 1.4, order



def test_rough_skirt_in_the_smooth_limit_reports_the_smooth_edge_flows():
    """A rough film's source has no wedge on its edge rows (face-gap differences, interior
    only): the edge half cells take theirs from the edge node's and the face's gaps. At
    σ = 1 nm (h/σ in the thousands) the rough film is the smooth one, edge flows included
    (without the half cells' wedge they are 3e-4 apart on a tilted, sliding skirt)."""
    from crankfilm import adapters
    from crankfilm.config import load_case
    from crankfilm.film.skirt import skirt_film
    from crankfilm.validation.films import _piston_params

    surface = adapters.piston_params(load_case(None, ["piston.roughness=1 nm"])).surface
    flows = []
    for s in (None, surface):
        par = dataclasses.replace(_piston_params(Grid(36, 20), "reynolds"), surface=s)
        C = par.clearance
        f = skirt_film(par, np.array([0.4 * C, 0.1 * C]), np.array([0.05, -0.05]), 3.0,
                       0.95 * par.skirt_length, 0.0)
        flows.append((f.q_top, f.q_bottom))
    np.testing.assert_allclose(flows[1], flows[0], rtol=1e-9)
