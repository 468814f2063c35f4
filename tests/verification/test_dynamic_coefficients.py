"""Dynamic coefficients: short-bearing closed forms, and the finite film against its own forces."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from crankfilm.film import _deriv_twin, reynolds
from crankfilm.film.bearing import position_jacobian, solve_bearing
from crankfilm.film.coefficients import (
    PAIRS,
    ROSS_COLUMNS,
    dimensionless_coefficients,
    equilibrium_coefficients,
    short_bearing_closed_form,
    speed_table,
    write_ross_table,
)
from crankfilm.film.journal import Grid, JournalState, journal_position_fields, journal_problem
from tests.conftest import MU, OMEGA

TILTED = JournalState(x=4e-6, y=-3e-6, alpha=2e-4, beta=-1.5e-4, dx=2e-3, dy=-1e-3,
                      dalpha=0.05, dbeta=0.08)


def _matrices(d):
    K = np.array([d[f"K_{p}"] for p in PAIRS]).reshape(2, 2)
    B = np.array([d[f"B_{p}"] for p in PAIRS]).reshape(2, 2)
    return K, B


@pytest.mark.parametrize("eps", [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9])
def test_short_bearing_coefficients_match_their_closed_forms(eps):
    # 360 nodes around resolve the π film's peak at ε = 0.9; the short model is a
    # closed form per column, so 4 axial intervals lose nothing in K and B (ratios to W).
    K, B = _matrices(dimensionless_coefficients(0.5, eps, "short", "gumbel", "none",
                                                Grid(360, 4)))
    K_ref, B_ref = short_bearing_closed_form(eps)
    np.testing.assert_allclose(K, K_ref, rtol=0.005)
    np.testing.assert_allclose(B, B_ref, rtol=0.005)


def test_short_bearing_closed_form_damping_is_symmetric_and_dissipative():
    for eps in (0.2, 0.5, 0.8):
        _, B = short_bearing_closed_form(eps)
        assert B[0, 1] == pytest.approx(B[1, 0], rel=1e-14)
        assert np.linalg.eigvalsh(B).min() > 0.0


def _central_difference(bearing, grid, state, model, cavitation, feed, base):
    steps = {"x": 1e-6 * bearing.clearance, "y": 1e-6 * bearing.clearance,
             "alpha": 1e-6 * bearing.clearance / bearing.length,
             "beta": 1e-6 * bearing.clearance / bearing.length}
    fd = np.empty((4, 4))
    for k, (name, d) in enumerate(steps.items()):
        out = []
        for sgn in (1.0, -1.0):
            st = replace(state, **{name: getattr(state, name) + sgn * d})
            ld = solve_bearing(bearing, grid, st, OMEGA, MU, model, cavitation, feed,
                               warm=base.solution).loads
            out.append(np.concatenate([ld.force, ld.moment]))
        fd[:, k] = (out[0] - out[1]) / (2 * d)
    return fd


@pytest.mark.parametrize("cavitation", ["reynolds", "gumbel"])
@pytest.mark.parametrize("model", ["finite", "short"])
def test_position_jacobian_equals_central_differences_of_the_film_force(main_bearing, model,
                                                                         cavitation):
    grid = Grid(48, 16)
    base = solve_bearing(main_bearing, grid, TILTED, OMEGA, MU, model, cavitation)
    J = position_jacobian(main_bearing, grid, TILTED, OMEGA, MU, base, model, cavitation)
    fd = _central_difference(main_bearing, grid, TILTED, model, cavitation, "none", base)
    # moments and tilts brought to force and length units so one scale fits all entries
    s = np.diag([1.0, 1.0, main_bearing.length, main_bearing.length])
    Js, fds = s @ J @ s, s @ fd @ s
    assert np.abs(Js - fds).max() <= 1e-4 * np.abs(fds).max()


@pytest.mark.parametrize("cavitation", ["reynolds", "gumbel"])
def test_finite_stiffness_at_the_default_grid_equals_central_differences(main_bearing,
                                                                         cavitation):
    """Aligned, steady, fed at h_max: the case the coefficients are quoted for."""
    grid = Grid()
    st = JournalState(x=0.6 * main_bearing.clearance)
    base = solve_bearing(main_bearing, grid, st, OMEGA, MU, "finite", cavitation, "hmax")
    J = position_jacobian(main_bearing, grid, st, OMEGA, MU, base, "finite", cavitation, "hmax")
    fd = _central_difference(main_bearing, grid, st, "finite", cavitation, "hmax", base)
    assert np.abs(J[:2, :2] - fd[:2, :2]).max() <= 1e-4 * np.abs(fd[:2, :2]).max()


@pytest.mark.parametrize("cavitation", ["reynolds", "gumbel"])
def test_compiled_position_derivative_matches_numpy_twin(main_bearing, cavitation):
    grid = Grid(36, 12)
    prob, _ = journal_problem(main_bearing, grid, TILTED, OMEGA, MU)
    sol = reynolds.solve(prob, cavitation)
    fields = journal_position_fields(main_bearing, grid, TILTED, OMEGA, MU)
    fast = reynolds.position_derivative(prob, sol, *fields, cavitation=cavitation)
    ref = _deriv_twin.position_derivative_reference(prob, sol, *fields, cavitation=cavitation)
    np.testing.assert_allclose(fast, ref, rtol=0, atol=1e-10 * np.abs(ref).max())


def test_finite_coefficients_tend_to_the_short_bearing_ones_as_l_over_d_vanishes():
    gaps = []
    for ld in (0.5, 0.25, 0.125):
        K, B = _matrices(dimensionless_coefficients(ld, 0.5, "finite", "gumbel", "none",
                                                    Grid(144, 16)))
        K_s, B_s = _matrices(dimensionless_coefficients(ld, 0.5, "short", "gumbel", "none",
                                                        Grid(144, 16)))
        gaps.append(max(np.abs(K - K_s).max() / np.abs(K_s).max(),
                        np.abs(B - B_s).max() / np.abs(B_s).max()))
    assert gaps[0] > gaps[1] > gaps[2]
    assert gaps[2] < 0.05


def test_speed_table_rows_are_the_equilibrium_coefficients_in_rotor_axes(main_bearing,
                                                                         tmp_path):
    speeds = np.array([200.0, 400.0])
    rows = speed_table(main_bearing, MU, 300.0, speeds, "short", "reynolds", "hmax")
    path = tmp_path / "coeffs.csv"
    write_ross_table(path, rows)
    import csv

    with path.open() as fh:
        back = list(csv.DictReader(fh))
    assert tuple(back[0]) == ROSS_COLUMNS
    for row, w in zip(back, speeds, strict=True):
        co = equilibrium_coefficients(main_bearing, w, MU, 300.0, "short", "reynolds", "hmax")
        # rotor axes: x = our y (ahead of the load), y = against the load
        assert float(row["frequency"]) == w
        assert float(row["kxx"]) == pytest.approx(co.stiffness[1, 1], rel=1e-12)
        assert float(row["kyy"]) == pytest.approx(co.stiffness[0, 0], rel=1e-12)
        assert float(row["kxy"]) == pytest.approx(-co.stiffness[1, 0], rel=1e-12)
        assert float(row["cyx"]) == pytest.approx(-co.damping[0, 1], rel=1e-12)
    # a faster shaft runs less eccentric under the same load: its direct stiffness drops
    assert float(back[1]["kyy"]) < float(back[0]["kyy"])
