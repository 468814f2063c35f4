"""Published dynamic mass-conserving case: the oscillatory squeeze of Ausas et al. (2009).

Source: R. F. Ausas, M. Jai, G. C. Buscaglia, "A mass-conserving algorithm for dynamical
lubrication problems with cavitation", J. Tribol. 131(3):031702 (2009), §3, the
oscillatory squeeze flow: plates on 0 <= x <= 1 flooded at both ends at p0 = 0.025,
gap h(t) = 0.125 cos(4πt) + 0.375, full film at t = 0, equation
∂x(h³ ∂x p) = 2 ∂t(θ h) (dimensionless); the paper's exact solution of the growing cavity,
right front Σ(t) = 1 - sqrt(p0 h³ / ḣ), and its discretisation, N = 450 nodes and
Δt = 6.6e-4. The paper itself could not be read from here: these data are as a public
re-implementation transcribes them (github.com/Daos711/GPU_reynolds,
reynolds_solver/cavitation/ausas/benchmark_squeeze.py, which also quotes the rupture
time 0.250079). The closed form derived in :mod:`crankfilm.validation.jfo_cases` gives
that same rupture time (checked below), which pins the equation's factor 2.

What is compared: the cavity's front over the whole life of the cavity (a prescribed
motion, so the "orbit" is the front history), on the paper's grid and step. Growth
against the paper's closed form; re-formation against the derived ODE of the front (the
content the cavity keeps is the gap when the front passed), to 1e-11.

Tolerance the discretisation supports (the paper's finite volumes and backward-Euler
steps, as ours): the front is known to a cell, Δx = 1/449, and lags by up to a step, so
every step's front must be within a cell plus the distance the exact front moves in one
step; the cavity must open within 1.5 steps (an implicit step sees the mean gap rate
of the step, half a step late) and close within a step; the widest cavity within a
cell. The same march on half the grid and twice the step shows the error is the
discretisation's: it halves.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from crankfilm.validation.jfo_cases import (
    AUSAS_SQUEEZE,
    ausas_squeeze,
    march_squeeze,
    squeeze_front,
)

N, DT = 450, 6.6e-4  # the paper's grid and step


@pytest.fixture(scope="module")
def reference():
    return squeeze_front(AUSAS_SQUEEZE)


@pytest.fixture(scope="module")
def paper_grid():
    return march_squeeze(AUSAS_SQUEEZE, N, DT)


def _front(march, ref):
    """Left front of the march and of the reference at each step, L/2 without a cavity."""
    got = np.where(np.isnan(march.left), 0.5, march.left)
    want = np.array([ref.front(t) for t in march.t])
    return got, np.where(np.isnan(want), 0.5, want)


def test_reference_front_has_the_published_rupture_time_and_the_paper_closed_form(reference):
    c = AUSAS_SQUEEZE
    assert reference.t_open == pytest.approx(0.250079, abs=5e-7)
    for t in np.linspace(reference.t_open, reference.t_turn, 7):
        sigma = 1.0 - np.sqrt(c.p_edge * c.h(t) ** 3 / c.hdot(t))  # the paper's form
        assert 1.0 - reference.front(t) == pytest.approx(min(sigma, 1.0), abs=1e-12)
    # widest cavity 1 - 2 a = 0.954 at t = 0.3148; it outlives the separation (t = 0.5)
    assert reference.a_turn == pytest.approx(0.023008, abs=1e-6)
    assert 0.5 < reference.t_close < 0.75


def test_jfo_squeeze_front_follows_ausas_2009_over_the_life_of_the_cavity(
        paper_grid, reference, validation_rows):
    rows = ausas_squeeze(N, DT, paper_grid)
    validation_rows("ausas_squeeze", rows)
    for row in rows:
        assert row.holds, row
    # the closure separates mass conservation from a cavity without memory: under
    # Reynolds' conditions the front stays on a_r(t) and the cavity shuts where a_r comes
    # back to L/2, a quarter period earlier than the film that must refill its content
    c = AUSAS_SQUEEZE
    t_no_memory = brentq(lambda t: c.rupture_front(t) - 0.5, reference.t_turn,
                         0.5 - 1e-9, xtol=1e-12)
    closes = [r for r in rows if r.quantity.startswith("cavity closes")][0]
    assert closes.computed - t_no_memory > 300 * DT


def test_jfo_squeeze_front_error_halves_with_the_grid_and_the_step(paper_grid, reference):
    coarse = march_squeeze(AUSAS_SQUEEZE, (N + 1) // 2, 2 * DT)
    errors = []
    for m in (coarse, paper_grid):
        got, want = _front(m, reference)
        errors.append(np.abs(got - want).mean())
    assert errors[1] <= 0.6 * errors[0]
    assert errors[1] <= 1.0 / (N - 1)  # on average within a cell, over the whole march


@pytest.mark.parametrize("t", [0.30, 0.45, 0.60, 0.70])
def test_cavity_keeps_the_content_it_had_when_the_front_passed(paper_grid, reference, t):
    """In the cavity nothing flows (p = 0, no sliding): θ h at x stays the gap h(t_c(x))
    of the instant the growing front passed x. A node's content is the gap at some
    instant its cell was being crossed, give or take 1.5 steps of |ḣ|."""
    m, c = paper_grid, AUSAS_SQUEEZE
    k = int(round(t / DT)) - 1
    dx = m.x[1] - m.x[0]
    x = m.x[1:-1]
    left = m.left[k]
    assert np.isfinite(left)
    inside = (x > left + dx) & (x < 1.0 - left - dx)  # not the front's own cells
    assert inside.sum() > 100

    def hc(z):
        return reference.content(min(z, 1.0 - z))

    slack = 1.5 * DT * c.h_amp * c.omega
    for xi, got in zip(x[inside], m.content[k][inside], strict=True):
        ends = sorted((hc(xi - 0.5 * dx), hc(xi + 0.5 * dx)))
        if xi - 0.5 * dx < 0.5 < xi + 0.5 * dx:
            ends[0] = min(ends[0], hc(0.5))
        assert ends[0] - slack <= got <= ends[1] + slack, (t, xi)
    # and that content is below the gap: the film there is partial
    assert np.all(m.content[k][inside] < c.h(m.t[k]))
