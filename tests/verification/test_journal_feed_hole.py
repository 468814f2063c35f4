"""A feed hole in the journal, turning with it: footprint, mass conservation under JFO, and
a cycle map that stays smooth (its position depends on the crank angle, not the state)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from crankfilm import adapters, config
from crankfilm.dynamics import crankshaft as cs
from crankfilm.dynamics import shaft_orbit as so
from crankfilm.film import jfo, reynolds
from crankfilm.film.feed import FeedSet, JournalHole
from crankfilm.film.journal import (
    Grid,
    JournalState,
    film_thickness,
    journal_problem,
    zeta_nodes,
)
from crankfilm.film.journal_jfo import journal_jfo_step_terms, journal_jfo_terms
from crankfilm.film.leakage import edge_outflows, jfo_edge_sources
from tests.conftest import MU, OMEGA

HOLE = JournalHole(angle=0.0, position=0.0, width=3e-3, length=3e-3)


def test_hole_footprint_converges_to_its_area(main_bearing):
    """The nodes a round hole holds cover its area, to first order in the cell size."""
    area = np.pi * (0.5 * HOLE.width) ** 2
    errors = []
    for n in (48, 96, 192, 384):
        grid = Grid(n, n // 4)
        z = zeta_nodes(main_bearing, grid)
        held, _ = FeedSet((HOLE,)).held(grid.theta, z, main_bearing.radius, JournalState())
        cell = main_bearing.radius * grid.dtheta * main_bearing.length / grid.n_axial
        errors.append(abs(held.sum() * cell - area) / area)
    assert errors[-1] < 0.1
    assert errors[-1] < errors[0]


def test_hole_turns_with_the_journal_and_grooves_stay(main_bearing):
    """Turned by whole cells, the held nodes of a hole move by as many columns around."""
    grid = Grid(72, 24)
    z = zeta_nodes(main_bearing, grid)
    fs = FeedSet((HOLE,))
    a, _ = fs.held(grid.theta, z, main_bearing.radius, JournalState())
    b, _ = fs.turned(5 * grid.dtheta).held(grid.theta, z, main_bearing.radius, JournalState())
    np.testing.assert_array_equal(np.roll(a, 5, axis=0), b)
    assert fs.turns and not fs.rotation_invariant


def _revolutions(bearing, grid, state, feeds, steps, revolutions):
    """Implicit JFO steps of a journal held at ``state`` while its feeds turn at ω; per
    revolution the mean feed flow, the leakage as reported (problem units) and the
    content change."""
    z = zeta_nodes(bearing, grid)
    dt = 2 * np.pi / OMEGA / steps
    prob, _ = journal_problem(bearing, grid, state, OMEGA, MU, feeds)
    sol = jfo.solve_jfo(prob, journal_jfo_terms(bearing, grid, state, OMEGA, MU, prob.p_held),
                        reynolds.solve(prob, "reynolds"))
    h, th = film_thickness(bearing, state, grid.theta, z), sol.theta
    out = []
    for rev in range(revolutions):
        supply = side = 0.0
        start = (h * th)[:, 1:-1].sum()
        for k in range(steps):
            fd = feeds.turned(OMEGA * dt * (rev * steps + k + 1))
            prob, _ = journal_problem(bearing, grid, state, OMEGA, MU, fd)
            terms = journal_jfo_step_terms(bearing, grid, state, OMEGA, MU, h, th, dt,
                                           prob.p_held)
            sol = jfo.solve_jfo(prob, terms, sol)
            supply += sol.supply.sum()
            side += sum(edge_outflows(prob, sol.p, jfo_edge_sources(terms, sol.theta), 1.0))
            th = sol.theta
        # content change in the problem's units: 12 μ / Δt per unit of h θ summed
        out.append((supply / steps, side / steps,
                    12 * MU / dt * ((h * th)[:, 1:-1].sum() - start) / steps))
    return out


def test_film_fed_through_a_turning_hole_conserves_mass_and_settles(main_bearing):
    """Under a constant load (the journal held still) the hole carries its oil around:
    every revolution feed = leakage + content change, and once the content repeats the
    revolution's mean feed equals its mean leakage within 1e-6."""
    C = main_bearing.clearance
    revs = _revolutions(main_bearing, Grid(48, 12), JournalState(x=0.6 * C, y=-0.2 * C),
                        FeedSet((HOLE,)), 72, 16)
    for supply, side, dcontent in revs:
        assert abs(supply - side - dcontent) <= 1e-9 * abs(side)
    supply, side, _ = revs[-1]
    assert side > 0.0
    assert abs(supply - side) <= 1e-6 * side
    assert abs(revs[0][0] - revs[0][1]) > 1e-3 * revs[0][1]  # it did start off the cycle


STEPS = 90
PIN = np.tile([[-300.0, 100.0]], (STEPS, 1))  # a constant crank-pin load [N]


def _holed_shaft():
    case = config.load_case(None, [f"numerics.steps_per_cycle={STEPS}",
                                   "numerics.bearing_grid=36x12"])
    sp = adapters.shaft_params(case, cavitation="jfo")
    holes = FeedSet((HOLE,))
    bearings = tuple(dataclasses.replace(b, feed=holes) for b in sp.bearings)
    films = dataclasses.replace(sp.films, newton_tol=1e-10)
    return dataclasses.replace(sp, bearings=bearings, films=films)


def test_shaft_search_starts_concentric_where_a_film_at_rest_has_no_steady_solution(
        monkeypatch):
    """The quasi-static start is only the search's first guess. Where a steady film at
    rest cannot be solved at a trial position (under jfo, a row cavitated all round that
    no turning hole reaches holds any content: the solver raises), the search starts from
    the paper's start, concentric and at rest, instead of failing the run."""
    from crankfilm.errors import SolverError
    from crankfilm.film import bearing

    sp = _holed_shaft()
    raised = []

    def undetermined(*args, **kwargs):
        raised.append(kwargs.get("where"))
        raise SolverError("sub bearing: JFO film content undetermined")

    monkeypatch.setattr(bearing, "solve_bearing", undetermined)
    start = so.quasi_static_start(sp, PIN[-1])
    assert raised  # the film was tried, and failed
    assert np.all(start.q == 0.0) and np.all(start.v == 0.0)


@pytest.mark.slow
def test_cycle_map_with_turning_holes_is_smooth_monodromy_equals_differences():
    """The hole's position depends on the crank angle only, so the revolution's map stays
    smooth in the state: its monodromy (film content carried) equals central differences
    of whole revolutions from the same content, along random directions of the state,
    within 1e-4 of the largest."""
    sp = _holed_shaft()
    body = sp.body
    carry = (so.quasi_static_start(sp, PIN[-1]), None)
    for _ in range(2):  # near the orbit, with a ruptured, carried film content
        (st, warm), *_ = cs.shaft_cycle(sp, PIN, carry)
        carry = (dataclasses.replace(st, t=0.0), warm)
    x0 = so.to_vector(body, carry[0])

    def cycle(x, tangent=False):  # each revolution from the same carried content
        one, _ = so.shaft_cycle_map(sp, PIN, lambda c, t: cs.shaft_cycle(sp, PIN, c, t), warm)
        ev = one(x, tangent)
        return ev.end, ev.monodromy

    _, m = cycle(x0, True)
    # Along a few random directions (every column would take 2n revolutions).
    dirs = np.random.default_rng(7).standard_normal((x0.size, 3))
    dirs /= np.linalg.norm(dirs, axis=0)
    h = 1e-5
    fd = np.column_stack([(cycle(x0 + h * d)[0] - cycle(x0 - h * d)[0]) / (2 * h)
                          for d in dirs.T])
    assert np.abs(m @ dirs - fd).max() < 1e-4 * np.abs(fd).max()
