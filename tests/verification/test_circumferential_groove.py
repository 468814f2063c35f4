"""A circumferential groove at ambient pressure splits a journal bearing in two.

An aligned bearing of length L with a groove of width w round its middle, held at the
crankcase pressure, is two bearings of length (L - w)/2 side by side: the film of each
half sees p = 0 at the groove's edge as at an outer edge, and an aligned film does not
depend on where along the axis it lies. When the groove's edges fall on nodes and each
half has the node spacing of a standalone grid of the half bearing, the discrete problems
are the same, so pressure, force, flows and dynamic coefficients agree to rounding; with
the edges between nodes the groove holds the nodes inside it, the film is a little
longer, and the difference falls at first order in the spacing.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from crankfilm.film.bearing import BearingFilm, solve_bearing, supply_flow
from crankfilm.film.coefficients import film_coefficients
from crankfilm.film.feed import CircumferentialGroove
from crankfilm.film.journal import (
    Grid,
    JournalBearing,
    JournalState,
    journal_problem,
    zeta_nodes,
)
from crankfilm.film.steady import equilibrium

R, C, MU, OMEGA = 0.01, 1e-5, 0.01, 2 * np.pi * 50
#: 36 mm long with a 4 mm groove: two 16 mm halves. 1 mm spacing puts the groove's
#: edges on nodes (5 node rows held) and gives each half 16 intervals.
LENGTH, WIDTH = 0.036, 0.004
FULL, HALF = JournalBearing(R, LENGTH, C), JournalBearing(R, (LENGTH - WIDTH) / 2, C)
FULL_GRID, HALF_GRID = Grid(72, 36), Grid(72, 16)
GROOVE = [CircumferentialGroove(0.0, WIDTH, 0.0)]
LOWER, UPPER = slice(0, 17), slice(20, 37)  # the full grid's node rows of each half
#: Line of centres off the grid's axes (the film is fixed in the frame of its nodes).
STATE = JournalState(x=0.6 * C * np.cos(0.3), y=0.6 * C * np.sin(0.3))


def _solve(bearing: JournalBearing, grid: Grid, feed) -> BearingFilm:
    return solve_bearing(bearing, grid, STATE, OMEGA, MU, "finite", "reynolds", feed)


def _axial_face_flows(bearing: JournalBearing, grid: Grid, film: BearingFilm) -> np.ndarray:
    """Pressure flow through each row of axial faces j + 1/2, towards +ζ [m³/s]
    (shape (n_axial,)): ``h³/(12μ) (p_j - p_{j+1})/Δζ R Δθ`` summed round the film."""
    problem, _ = journal_problem(bearing, grid, STATE, OMEGA, MU)
    dz = bearing.length / grid.n_axial
    p = film.solution.p
    area = bearing.radius * grid.dtheta * dz
    return (problem.ga * (p[:, :-1] - p[:, 1:])).sum(axis=0) * area / (12.0 * MU)


@pytest.fixture(scope="module")
def films() -> tuple[BearingFilm, BearingFilm]:
    return _solve(FULL, FULL_GRID, GROOVE), _solve(HALF, HALF_GRID, "none")


# (length [m], n_axial, 2 x centre, width) with centre and width in node spacings: the
# groove's edges on nodes, on and off the mid-plane, even and odd widths, and (the last)
# edges half-way between nodes.
COVER_CASES = [(0.036, 36, 0, 4), (0.0195, 24, 5, 3), (0.05, 48, -9, 7), (0.3, 100, 0, 10),
               (0.0195, 30, 1, 1), (0.036, 36, 4, 0), (0.0195, 24, 6, 3)]


@pytest.mark.parametrize(("length", "n", "twice_centre", "width"), COVER_CASES)
def test_circumferential_groove_covers_exactly_the_nodes_in_its_width(length, n,
                                                                      twice_centre, width):
    """Node j lies at ζ = (j - n/2) Δζ; the groove holds it iff ``|2j - n - 2a| <= k``
    (centre a Δζ, width k Δζ, its edges included), whatever the rounding of either."""
    dz = length / n
    groove = CircumferentialGroove(0.5 * twice_centre * dz, width * dz)
    z = zeta_nodes(JournalBearing(R, length, C), Grid(8, n))
    rows = groove.cover(np.zeros(8), z[1:-1], R, STATE)
    j = np.arange(1, n)
    assert rows.shape == (8, n - 1)
    assert np.array_equal(rows[0], np.abs(2 * j - n - twice_centre) <= width)
    assert np.all(rows == rows[0])


def test_circumferential_groove_narrower_than_the_spacing_holds_the_nearest_row():
    z = zeta_nodes(FULL, FULL_GRID)[1:-1]
    rows = CircumferentialGroove(0.3e-3, 0.2e-3).cover(np.zeros(8), z, R, STATE)[0]
    assert np.flatnonzero(rows).tolist() == [17]  # ζ = 0, the nearest to 0.3 mm


def test_each_half_of_the_grooved_film_is_the_half_bearing_film(films):
    full, half = films
    p, ph = full.solution.p, half.solution.p
    scale = ph.max()
    assert_allclose(p[:, LOWER], ph, rtol=0, atol=1e-12 * scale)
    assert_allclose(p[:, UPPER], ph, rtol=0, atol=1e-12 * scale)
    assert np.all(p[:, 17:20] == 0.0)  # the groove holds the crankcase pressure


def test_grooved_bearing_carries_twice_the_half_bearing_load(films):
    full, half = films
    assert_allclose(full.loads.force, 2 * half.loads.force, rtol=1e-9)


def test_grooved_bearing_leaks_what_the_two_halves_leak(films):
    full, half = films
    q = _axial_face_flows(FULL, FULL_GRID, full)
    qh = _axial_face_flows(HALF, HALF_GRID, half)
    outer, inner = -qh[0], qh[-1]  # the half's two edges, out of it
    assert_allclose(outer, inner, rtol=1e-9)  # (each half is symmetric)
    # Out at the full bearing's two outer edges: each half's outer edge.
    assert_allclose(-q[0] + q[-1], 2 * outer, rtol=1e-9)
    # Into the groove, from both sides: the halves' inner edges.
    into_groove = q[15] - q[20]
    assert_allclose(into_groove, 2 * inner, rtol=1e-9)
    # The feed's flow is the same oil, leaving the film into the groove.
    fed = supply_flow(FULL, FULL_GRID, STATE, OMEGA, MU, full, "finite", GROOVE)
    assert_allclose(-fed, into_groove, rtol=1e-9)


def test_grooved_bearing_coefficients_are_twice_the_half_bearings(films):
    full, half = films
    cf = film_coefficients(FULL, FULL_GRID, STATE, OMEGA, MU, full, "finite", "reynolds",
                           GROOVE)
    ch = film_coefficients(HALF, HALF_GRID, STATE, OMEGA, MU, half, "finite", "reynolds",
                           "none")
    assert_allclose(cf.stiffness, 2 * ch.stiffness, rtol=1e-9, atol=1e-12 * abs(ch.stiffness).max())
    assert_allclose(cf.damping, 2 * ch.damping, rtol=1e-9, atol=1e-12 * abs(ch.damping).max())


def test_grooved_bearing_under_twice_the_load_sits_where_the_half_does():
    load = 400.0  # [N] on each half
    full = equilibrium(FULL, OMEGA, MU, 2 * load, "finite", "reynolds", GROOVE, FULL_GRID)
    half = equilibrium(HALF, OMEGA, MU, load, "finite", "reynolds", "none", HALF_GRID)
    assert 0.3 < half.eccentricity < 0.9
    assert_allclose(full.xy_fixed, half.xy_fixed, rtol=1e-7)


def test_groove_edges_between_nodes_converge_to_the_split_at_first_order():
    """Spacings of L/37, L/73, L/145 leave the groove's edges 0.54, 0.27 and 0.14 mm
    beyond the outermost node it holds: the film is that much longer, and its force
    approaches the two halves' (on a fine grid) with the error halving each time. (36
    nodes around, the same for all: the error is the axial grid's.)"""
    ref = 2 * _solve(HALF, Grid(36, 64), "none").loads.force
    errors = []
    for n in (37, 73, 145):
        force = _solve(FULL, Grid(36, n), GROOVE).loads.force
        errors.append(np.hypot(*(force - ref)) / np.hypot(*ref))
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    assert np.all((1.6 < ratios) & (ratios < 2.5)), (errors, ratios)
    assert errors[-1] < 0.025
