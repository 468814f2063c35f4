"""Newton on the end velocity of one backward-Euler piston step
(:func:`crankfilm.dynamics.piston.step_piston`), and its tangent.

:func:`newton` is the plain iteration of the Reynolds and Gumbel films, and under jfo
with a line search; :func:`trust_newton` the trust-region (dogleg) fallback on the
exact matrix for a jfo film that carries no load until it fills.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from crankfilm.constants import MIN_FILM_PARAMETER
from crankfilm.dynamics.piston_state import CycleInputs, PistonStep
from crankfilm.errors import SolverError
from crankfilm.film.rough.surface import is_rough
from crankfilm.film.skirt import (
    Penetration,
    PistonFilm,
    PistonParams,
    eccentricity_at,
    skirt_film,
)
from crankfilm.film.skirt_stiffness import with_stiffness
from crankfilm.film.skirt_tangent import step_derivatives

__all__ = ["film_stiffness", "newton", "step_tangent", "trust_newton"]

#: A plain step accepts ``v + dv`` unsolved once its residual is within this many times
#: ``newton_tol`` (Newton's next residual, ``C |r|²`` with C ≤ 10 measured on the baseline,
#: is then 1e-9 of the loads, 100 times inside the default tolerance 1e-7).
ACCEPT = 100.0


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
    # With the film's stiffness in the matrix, a Reynolds or Gumbel step accepts its last
    # Newton correction on its size, without solving the film again.
    accept = mode == "plain" and par.cavitation != "jfo" and state.stiffness is not None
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
        inertia = M @ (v - state.v) / dt
        r = inertia - G
        # Relative to the loads in play (the pin force), so a nearly unloaded piston at
        # rest converges too.
        scale = np.abs(G).max() + np.abs(T).max() + np.abs(inertia).max()
        if np.abs(r).max() <= newton_tol * scale:
            return q, v, film, T, it
        # The line search's merit, |r| in velocity units [m/s] (plain Newton has none).
        merit = np.linalg.norm(np.linalg.solve(M / dt, r)) if mode != "plain" else 0.0
        if mode != "plain" and base is not None and lam > 2.0**-12 and (
                merit > (1 - 1e-4 * lam) * base[0]):
            lam *= 0.5  # Armijo on |r| in velocity units
            v = base[1] + lam * base[2]
            continue
        dv = -(_inverse2(_step_matrix(par, film, inputs, k, dt, state)) @ r)
        if accept and np.abs(r).max() <= ACCEPT * newton_tol * scale:
            # Quadratic convergence: the corrected velocity's residual, ~C |r|² with C of
            # order 1-10, is far inside the tolerance; no further film solve is needed.
            film = _corrected(film, state, dv, dt)
            return (state.q + dt * (v + dv), v + dv, film,
                    inputs.T0[k] + film.friction * inputs.dT[k], it)
        base, lam, v_prev = (merit, v, dv), 1.0, v
        v = v + dv
    if back:  # still cut back at the wall: the step's solution lies beyond it
        raise SolverError(_no_admissible(par, where))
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


def _step_matrix(par, film, inputs, k, dt, state):
    """``M/dt - G_v - dt G_q`` of a Reynolds or Gumbel step: G_v exact at the iterate
    (friction feedback included), the asperities' G_q exact (large and local), the film's
    G_q that of the end of the last step (``state.stiffness``; None: left out). The film's
    stiffness changes by O(dt) from step to step, so Newton converges quadratically."""
    arm = inputs.dT[k][1] * np.array([1.0, par.pin - par.com])
    J = par.mass_matrix / dt - film.jacobian - np.outer(arm, film.friction_v)
    if state.stiffness is not None:
        J = J - dt * (state.stiffness + np.outer(arm, state.friction_q))
    if film.contact is not None:
        J = J - dt * _contact_stiffness(par, film, inputs, k)
    return J


def film_stiffness(film) -> tuple[np.ndarray, np.ndarray]:
    """The film's own ∂(F_h, M_h + M_f)/∂(e_t, e_b) [N/m, N] and ∂F_f,X/∂(e_t, e_b) [N/m],
    asperities excluded, of a film with its position derivatives
    (:func:`~crankfilm.film.skirt_stiffness.with_stiffness`)."""
    if film.contact is None:
        return film.stiffness, film.friction_q
    return film.stiffness - film.contact.stiffness, film.friction_q - film.contact.friction_q


def _corrected(film, state, dv, dt):
    """``film`` with its loads moved to the velocity ``v + dv`` by the step's linearisation
    (the film's position part from ``state.stiffness``), so that the equation of motion
    holds for the loads reported with the accepted velocity."""
    dq = dt * dv
    force, moment = np.array([film.force, film.moment]) + film.jacobian @ dv + (
        state.stiffness @ dq)
    friction = film.friction + film.friction_v @ dv + state.friction_q @ dq
    contact = film.contact
    if contact is not None:
        cf, cm = np.array([contact.force, contact.moment]) + contact.stiffness @ dq
        cfr = contact.friction + contact.friction_q @ dq
        contact = dataclasses.replace(contact, force=cf, moment=cm, friction=cfr)
        friction = friction + contact.friction_q @ dq
    return dataclasses.replace(film, force=float(force), moment=float(moment),
                               friction=float(friction), contact=contact)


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
    """The film of a Newton iterate (loads only: the accepted one gets its flows from
    :func:`~crankfilm.film.skirt_flows.with_flows`), or None where it is inadmissible."""
    lp = inputs.l_p[k]
    if is_rough(par.surface):  # the asperities push back: only h/σ below the limit is cut
        try:
            return skirt_film(par, q, v, inputs.v_p[k], lp, inputs.p_top[k], warm, where,
                              dt=dt, start=start, flows=False)
        except Penetration:
            return None
    e = np.abs(eccentricity_at(q, np.array([0.0, lp]), par.skirt_length))
    if e.max() >= (1.0 - par.collapse_fraction) * par.clearance:
        return None
    return skirt_film(par, q, v, inputs.v_p[k], lp, inputs.p_top[k], warm, where, dt=dt,
                      start=start, flows=False)


def step_tangent(par: PistonParams, step: PistonStep, k: int, inputs: CycleInputs,
                 dt: float, film: PistonFilm | None = None) -> np.ndarray:
    """∂(q, v)_{n+1}/∂(q, v)_n of an accepted backward-Euler step, shape (4, 4).

    Differentiating ``M (v' - v)/dt = G(q + dt v', v')`` (friction feedback included)
    gives ``J dv' = G_q dq + (M/dt) dv`` with ``J = M/dt - G_v - dt G_q``, and
    ``dq' = dq + dt dv'``. G_q and G_v are the exact film derivatives on the step's
    cavitation set, at the step's accepted film ``step.film``.

    Under jfo, G_{q_n} (the start content c_n = h(q_n) θ_n, θ_n held) joins G_q on the
    right; :func:`~crankfilm.film.skirt_tangent.content_step_tangent` carries θ_n too.
    """
    M = par.mass_matrix
    lever = par.pin - par.com
    if film is None or film.stiffness is None:
        where = f"piston at crank angle {np.degrees(inputs.phi[k]) % 360:.1f} deg"
        film = with_stiffness(par, step.film, inputs.v_p[k], where)
    arm = inputs.dT[k][1] * np.array([1.0, lever])  # ∂G/∂F_f through T_y
    g_v = film.jacobian + np.outer(arm, film.friction_v)
    g_q = film.stiffness + np.outer(arm, film.friction_q)
    J_inv = _inverse2(M / dt - g_v - dt * g_q)
    g_start = g_q
    if film.start_stiffness is not None:
        g_start = g_q + film.start_stiffness + np.outer(arm, film.friction_q0)
    a = np.empty((4, 4))
    a[2:, :2] = J_inv @ g_start  # dv' per dq
    a[2:, 2:] = J_inv @ (M / dt)  # dv' per dv
    a[:2] = dt * a[2:]
    a[0, 0] += 1.0
    a[1, 1] += 1.0
    return a


def _inverse2(a: np.ndarray) -> np.ndarray:
    """The inverse of a 2x2 matrix by its adjugate (a LAPACK solve of a 2x2 system costs
    more in its call than in its arithmetic); :class:`numpy.linalg.LinAlgError` if it is
    exactly singular, where :func:`numpy.linalg.solve` raises too."""
    (p, q), (r, s) = a.tolist()
    det = p * s - q * r
    if det == 0.0:
        raise np.linalg.LinAlgError("singular 2x2 Newton matrix")
    return np.array([[s, -q], [-r, p]]) / det
