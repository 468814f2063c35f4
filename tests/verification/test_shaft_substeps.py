"""A shaft step whose Newton stalls is taken again in substeps of the same interval: the
revolution stays within the time discretisation's own error, and its monodromy (the
substeps' tangents in turn) is still the derivative of the revolution."""

from __future__ import annotations

import numpy as np
import pytest

from crankfilm import adapters
from crankfilm.config import load_case
from crankfilm.dynamics import crankshaft as cs
from crankfilm.dynamics import shaft_orbit as so
from crankfilm.dynamics.shaft_orbit import shaft_cycle_map
from crankfilm.dynamics.step import NewtonStall
from crankfilm.film.journal import Grid

N = 36
#: Steps (1-based, of N) whose full-length Newton is made to stall.
STALLED = {5, 6, 7, 20}


@pytest.fixture(scope="module")
def shaft():
    case = load_case()
    par = adapters.shaft_params(case, model="finite", grid=Grid(18, 6), newton_tol=1e-10)
    pins = adapters.pin_force(case)
    return par, pins


def _pins(pins, n):
    return pins(2 * np.pi * np.arange(1, n + 1) / n)


def _stalling(par, n, split_too=False):
    """``step`` that stalls on the full-length steps of :data:`STALLED` (and, with
    ``split_too``, on every substep of them)."""
    real = cs.step
    full = 2 * np.pi / (par.omega * n)

    def stalling(body, state, dt, q_ext, warm=None):
        k = int(round((state.t + dt) / full + 0.499))  # the step the interval lies in
        if k in STALLED and (split_too or dt > 0.75 * full):
            raise NewtonStall(f"forced stall at step {k}")
        return real(body, state, dt, q_ext, warm)

    return stalling


def _revolutions(par, pins, n, count=4):
    p = _pins(pins, n)
    carry = (cs.at_rest(par), None)
    for _ in range(count):
        carry, *_ = cs.shaft_cycle(par, p, carry)
    return carry[0]


@pytest.mark.slow
def test_a_stalled_step_in_substeps_stays_within_the_time_discretisation_error(
        shaft, monkeypatch):
    par, pins = shaft
    plain = _revolutions(par, pins, N)
    finer = _revolutions(par, pins, 2 * N)
    monkeypatch.setattr(cs, "step", _stalling(par, N))
    split = _revolutions(par, pins, N)
    c = par.bearings[0].bearing.clearance
    assert np.abs(split.q - plain.q).max() > 0.0  # the substeps were taken
    assert np.abs(split.q - plain.q).max() < 0.5 * np.abs(finer.q - plain.q).max() + 1e-6 * c


@pytest.mark.slow
def test_the_monodromy_of_a_revolution_with_substeps_is_its_derivative(shaft, monkeypatch):
    par, pins = shaft
    p = _pins(pins, N)
    x0 = so.run_crankshaft(par, p, steps=N).result.orbit.state
    monkeypatch.setattr(cs, "step", _stalling(par, N))
    cycle, _ = shaft_cycle_map(par, p, lambda c, t: cs.shaft_cycle(par, p, c, t))
    m = cycle(x0, True).monodromy
    h = 1e-5
    fd = np.column_stack([(cycle(x0 + e, False).end - cycle(x0 - e, False).end) / (2 * h)
                          for e in h * np.eye(x0.size)])
    assert np.abs(m - fd).max() <= 1e-4 * np.abs(fd).max()


def test_a_step_that_stalls_in_every_substep_says_where_and_that_substeps_were_tried(
        shaft, monkeypatch):
    par, pins = shaft
    monkeypatch.setattr(cs, "step", _stalling(par, N, split_too=True))
    with pytest.raises(NewtonStall, match=rf"step 5.*also in {cs.SUBSTEPS**cs.MAX_SPLITS} "
                                          "substeps"):
        cs.shaft_cycle(par, _pins(pins, N), (cs.at_rest(par), None))


def test_a_jfo_step_in_substeps_carries_the_film_content(shaft, monkeypatch):
    _, pins = shaft
    jfo = adapters.shaft_params(load_case(), model="finite", cavitation="jfo",
                                grid=Grid(18, 6), newton_tol=1e-10)
    p = _pins(pins, N)
    carry = (cs.at_rest(jfo), None)
    for _ in range(2):
        carry, *_ = cs.shaft_cycle(jfo, p, carry)
    monkeypatch.setattr(cs, "step", _stalling(jfo, N))
    (state, warm), orbit, cyc, _ = cs.shaft_cycle(jfo, p, carry)
    assert np.all(np.isfinite(orbit)) and all(0.0 <= w.theta.min() and w.theta.max() <= 1.0 + 1e-9
                                              for w in warm)
