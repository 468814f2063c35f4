"""Where a crankshaft orbit search starts: the quasi-static position, or a finer level's
start from the orbit of a coarser one (its state and, under jfo, its film content)."""

from __future__ import annotations

import numpy as np

from crankfilm.dynamics import crankshaft as cs
from crankfilm.dynamics.film_content import FilmCarry
from crankfilm.dynamics.journal import BodyState
from crankfilm.dynamics.shaft_tangent import film_stiffness, local_state
from crankfilm.errors import SolverError
from crankfilm.film.journal import Grid
from crankfilm.film.multilevel import prolong

__all__ = ["prolonged_content", "quasi_static_start", "refine_start"]


def quasi_static_start(params, pin_force: np.ndarray, max_iter: int = 40) -> BodyState:
    """The shaft at rest where its films carry the load at φ = 0 (Newton on position).

    Where no such position is found (Newton leaves the bearings, or a steady film at a
    trial position has no solution), the paper's start: concentric and at rest.

    Parameters
    ----------
    params : crankfilm.dynamics.crankshaft.CrankshaftParams
    pin_force : ndarray, shape (2,)
        Crank-pin force at φ = 0 [N].
    """
    from crankfilm.film.bearing import solve_bearing

    body = params.body
    opt = body.options
    q_ext = params.pin_load(pin_force) + params.unbalance_load(0.0)
    scale = 1.0 / np.sqrt(body.metric)
    zero = np.zeros(body.n)
    rest = BodyState(0.0, zero.copy(), zero.copy())
    if not np.any(np.abs(q_ext) > 1e-12 * (np.abs(q_ext).max() + 1.0)):
        return rest  # nothing to carry: concentric
    # Start a little off centre along the load, where a film at rest has pressure.
    q = -1e-2 * scale * np.sign(q_ext)
    for _ in range(max_iter):
        res, K = q_ext.copy(), np.zeros((body.n, body.n))
        for sup in body.supports:
            st = local_state(sup, q, zero)
            try:
                film = solve_bearing(sup.bearing, opt.grid, st, body.omega, opt.viscosity,
                                     opt.model, opt.cavitation, sup.feed_of(opt),
                                     where=sup.name)
            except SolverError:
                # A film at rest may have no steady solution at a trial position (under
                # jfo, a row cavitated all round that no feed reaches holds any content):
                # this is only the search's first guess, so the paper's start instead.
                return rest
            res += sup.kinematics.T @ np.r_[film.loads.force, film.loads.moment]
            K += film_stiffness(body, sup, film, q, zero)
        dq = np.linalg.lstsq(K, -res, rcond=None)[0]
        # Every trial stays well inside the bearings: at most a tenth of a clearance of
        # bearing-edge motion per step, and no edge beyond 0.9 of the clearance.
        size = float(np.max(np.abs(dq / scale)))
        if size > 0.1:
            dq *= 0.1 / size
        if size < 1e-9:
            return BodyState(0.0, q, zero.copy())
        q = q + dq
        if max(np.hypot(*(s.edges @ q).reshape(2, 2).T).max() for s in body.supports) > 0.9:
            break
    return rest  # no quasi-static position found: the paper's start instead


def prolonged_content(coarse: cs.ShaftCycle, grid: Grid) -> tuple | None:
    """Under jfo, each film's content at the end of a coarse orbit, interpolated to
    ``grid`` (every other node coarse), as the carry of the first fine revolution: the
    fine Newton then starts with the content near its periodic value instead of full
    films, which the first revolutions would have to carry off. None without jfo, or if
    the grids do not nest."""
    theta = coarse.theta
    if theta is None or theta.shape[0] < 2:
        return None
    n_t, n_nodes = grid.n_theta, grid.n_axial + 1
    if theta.shape[2:] != (n_t // 2, (n_nodes + 1) // 2) or n_t % 2 or n_nodes % 2 == 0:
        return None
    fine = [[np.clip(prolong(theta[k, b], n_t, n_nodes), 0.0, 1.0) for b in
             range(theta.shape[1])] for k in (-1, -2)]
    return tuple(FilmCarry(None, now, before) for now, before in zip(*fine, strict=True))


def refine_start(x: np.ndarray, n: int) -> np.ndarray:
    """A shooting vector of a run with half the step, from one with the step doubled.

    The history (the state one step earlier) is halved towards the current state.
    """
    out = np.array(x, dtype=float)
    out[2 * n:] = 0.5 * (x[:2 * n] + x[2 * n:])
    return out
