"""Newton on the end velocity of one backward-Euler piston step (:func:`step_piston`).

:func:`newton` is the plain iteration of the Reynolds and Gumbel films, and under jfo
with a line search; :func:`trust_newton` the trust-region (dogleg) fallback on the
exact matrix for a jfo film that carries no load until it fills.
"""

from __future__ import annotations

import numpy as np

from crankfilm.constants import MIN_FILM_PARAMETER
from crankfilm.errors import SolverError
from crankfilm.film.rough.surface import is_rough
from crankfilm.film.skirt import Penetration, eccentricity_at, skirt_film
from crankfilm.film.skirt_tangent import step_derivatives

__all__ = ["newton", "trust_newton"]


def newton(par, state, k, inputs, dt, warm, v, newton_tol, max_newton, mode, where):
    """Newton on the step's end velocity: (q, v, film, T, iterations).

    ``mode``: ``"plain"`` (the film damping as Newton matrix) or ``"search"`` (the same
    with an Armijo line search on the residual in velocity units).
    """
    M, lever = par.mass_matrix, par.pin - par.com
    # Fallback for a step that reaches the wall: halve back towards the last admissible
    # iterate (standing still, q = q_n, is admissible to begin with).
    v_prev = np.zeros(2)
    start = warm  # under jfo, the content this step starts from
    base, lam = None, 1.0
    for it in range(1, max_newton + 1 if mode == "plain" else 3 * max_newton + 1):
        q = state.q + dt * v
        # A Newton step that would push the skirt through the wall is shortened.
        film = _film_or_none(par, q, v, inputs, k, warm, where, dt, start)
        back = 0
        while film is None:
            back += 1
            if back > 30:
                raise SolverError(_no_admissible(par, where))
            v = 0.5 * (v + v_prev)
            q = state.q + dt * v
            film = _film_or_none(par, q, v, inputs, k, warm, where, dt, start)
        warm = film.solution
        T = inputs.T0[k] + film.friction * inputs.dT[k]
        if film.contact is None:
            G = np.array([film.force + T[1], film.moment + lever * T[1]])
        else:
            F, Mo = film.lateral
            G = np.array([F + T[1], Mo + lever * T[1]])
        r = M @ (v - state.v) / dt - G
        # Relative to the loads in play (the pin force), so a nearly unloaded piston at
        # rest converges too.
        scale = np.abs(G).max() + np.abs(T).max() + np.abs(M @ (v - state.v) / dt).max()
        if np.abs(r).max() <= newton_tol * scale:
            return q, v, film, T, it
        merit = np.linalg.norm(np.linalg.solve(M / dt, r))  # [m/s]
        if mode != "plain" and base is not None and lam > 2.0**-12 and (
                merit > (1 - 1e-4 * lam) * base[0]):
            lam *= 0.5  # Armijo on |r| in velocity units
            v = base[1] + lam * base[2]
            continue
        if film.contact is None:
            dv = -np.linalg.solve(M / dt - film.jacobian, r)
        else:  # the asperities' stiffness is large and local: it belongs in the matrix
            dv = -np.linalg.solve(M / dt - film.jacobian - dt * _contact_stiffness(
                par, film, inputs, k), r)
        base, lam, v_prev = (merit, v, dv), 1.0, v
        v = v + dv
    raise SolverError(f"{where}: Newton on the piston velocities did not converge "
                      f"(residual {np.abs(r).max():.3g} N)")


def trust_newton(par, state, k, inputs, dt, warm, v, newton_tol, max_newton, mode, where):
    """Trust-region Newton (Powell's dogleg) on the exact matrix: :func:`newton`'s result."""
    M, lever = par.mass_matrix, par.pin - par.com
    S = dt * np.linalg.inv(M)  # residuals in velocity units [m/s per N]
    start = warm

    def evaluate(v, warm):
        film = _film_or_none(par, state.q + dt * v, v, inputs, k, warm, where, dt, start)
        if film is None:
            return None
        T = inputs.T0[k] + film.friction * inputs.dT[k]
        F, Mo = film.lateral
        G = np.array([F + T[1], Mo + lever * T[1]])
        r = M @ (v - state.v) / dt - G
        scale = np.abs(G).max() + np.abs(T).max() + np.abs(M @ (v - state.v) / dt).max()
        return film, T, r, np.abs(r).max() <= newton_tol * scale

    cur = evaluate(v, warm)
    if cur is None:
        v = np.zeros(2)  # standing still is admissible, unless the start is not
        cur = evaluate(v, warm)
    if cur is None:
        raise SolverError(_no_admissible(par, where))
    radius = 0.05 * par.clearance / dt
    for it in range(1, 3 * max_newton + 1):
        film, T, r, done = cur
        if done:
            return state.q + dt * v, v, film, T, it
        J = _newton_matrix(par, film, inputs, k, dt)
        d = _dogleg(J, r, S, radius)
        size, merit = np.linalg.norm(d), np.linalg.norm(S @ r)
        predicted = merit - np.linalg.norm(S @ (r + J @ d))
        trial = evaluate(v + d, film.solution)
        rho = -1.0 if trial is None else (merit - np.linalg.norm(S @ trial[2])) / max(
            predicted, 1e-300)
        if rho > 0.1:
            v, cur = v + d, trial
        radius = 0.25 * size if rho < 0.25 else (2 * radius if rho > 0.75 and
                                                  size > 0.99 * radius else radius)
    raise SolverError(f"{where}: Newton on the piston velocities did not converge "
                      f"(residual {np.abs(cur[2]).max():.3g} N)")


def _dogleg(J: np.ndarray, r: np.ndarray, S: np.ndarray, radius: float) -> np.ndarray:
    """Powell's dogleg step for ``min |S (r + J d)|`` within ``|d| <= radius``."""
    d_n = -np.linalg.solve(J, r)
    if np.linalg.norm(d_n) <= radius:
        return d_n
    grad = J.T @ S.T @ (S @ r)
    sg = S @ J @ grad
    d_c = -(grad @ grad) / max(sg @ sg, 1e-300) * grad
    if np.linalg.norm(d_c) >= radius:
        return -radius * grad / np.linalg.norm(grad)
    e = d_n - d_c  # |d_c + b e| = radius
    a, b, c = e @ e, 2 * d_c @ e, d_c @ d_c - radius**2
    return d_c + (-b + np.sqrt(b * b - 4 * a * c)) / (2 * a) * e


def _newton_matrix(par, film, inputs, k, dt):
    """``M/dt - G_v - dt G_q`` of a jfo step, friction feedback included (exact on the split:
    a partly filled film's stiffness is not small beside its damping)."""
    d = step_derivatives(par, film, inputs.v_p[k], np.zeros((0,) + film.solution.theta.shape))
    arm = inputs.dT[k][1] * np.array([1.0, par.pin - par.com])
    g_v, g_q = (x[:2] + np.outer(arm, x[2]) for x in (d.loads_v, d.loads_q))
    return par.mass_matrix / dt - g_v - dt * g_q


def _contact_stiffness(par, film, inputs, k):
    """∂G/∂q of the asperities (lateral loads and boundary friction via the pin force)."""
    arm = inputs.dT[k][1] * np.array([1.0, par.pin - par.com])
    return film.contact.stiffness + np.outer(arm, film.contact.friction_q)


def _no_admissible(par, where):
    if is_rough(par.surface):
        return (f"{where}: rough skirt pressed through the bore (no Newton trial with "
                f"h/sigma > {MIN_FILM_PARAMETER:g} found)")
    return f"{where}: piston film collapse (no admissible position found, |e| -> C_p)"


def _film_or_none(par, q, v, inputs, k, warm, where, dt, start):
    lp = inputs.l_p[k]
    if is_rough(par.surface):  # the asperities push back: only h/σ below the limit is cut
        try:
            return skirt_film(par, q, v, inputs.v_p[k], lp, inputs.p_top[k], warm, where,
                              dt=dt, start=start)
        except Penetration:
            return None
    e = np.abs(eccentricity_at(q, np.array([0.0, lp]), par.skirt_length))
    if e.max() >= (1.0 - par.collapse_fraction) * par.clearance:
        return None
    return skirt_film(par, q, v, inputs.v_p[k], lp, inputs.p_top[k], warm, where, dt=dt,
                      start=start)
