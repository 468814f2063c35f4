"""Exact tangent of one implicit crankshaft step, the factor of the monodromy matrix.

With the BDF2 predictor ``ŷ = a y_n - b y_{n-1}`` the differentiated step is

    J dv' = K (a dq - b dq_prev) + (M/(γΔt)) (a dv - b dv_prev),   dq' = dq̂ + γΔt dv',

``J = M/(γΔt) + G - Σ Tᵀ(D + γΔt K_f) T`` and ``K = Σ Tᵀ K_f T`` from each film's damping
D (unit-velocity fields) and stiffness K_f (:func:`crankfilm.film.bearing.position_jacobian`).
"""

from __future__ import annotations

import numpy as np

from crankfilm.dynamics.journal import BodyState, StepResult, bdf_coefficients
from crankfilm.film.bearing import position_jacobian
from crankfilm.film.journal import JournalState

__all__ = ["film_stiffness", "local_state", "step_tangent"]


def local_state(sup, q, v) -> JournalState:
    """The journal state of support ``sup`` at body position ``q`` and velocity ``v``."""
    xl, vl = sup.kinematics @ q, sup.kinematics @ v
    return JournalState(*xl, *vl)


def film_stiffness(body, sup, film, q, v, feed=None) -> np.ndarray:
    """Stiffness of one support's film in body coordinates, ``Tᵀ K_f T`` [N/m ...].

    ``feed``: the feed the film was solved with (default: the support's). A film that
    kept its solve's build (a step's last Newton iterate) is differentiated where it was
    solved, from its own factorisation; ``q``, ``v`` then only stand in for a film
    without one.
    """
    opt = body.options
    st = film.state if getattr(film, "kept_build", False) else local_state(sup, q, v)
    kf = position_jacobian(sup.bearing, opt.grid, st, body.omega, opt.viscosity, film,
                           opt.model, opt.cavitation, feed or sup.feed_of(opt))
    return sup.kinematics.T @ kf @ sup.kinematics


def step_tangent(body, before: BodyState, after: BodyState, result: StepResult,
                 dt: float, stiffness: list | None = None, newton: bool = False):
    """∂y_{n+1}/∂y_n of an accepted step over ``y = (q, v, q_prev, v_prev)``, (4n, 4n).

    ``stiffness``: each film's local stiffness (4, 4) if already known; ``newton``: also
    return the step's Newton matrix J (for loads that enter beside the state's).
    """
    n = body.n
    gamma, a, b, _ = bdf_coefficients(body.options.scheme, before, dt)
    gdt = gamma * dt
    m_gdt = body.mass / gdt
    k_tot = np.zeros((n, n))
    d_tot = np.zeros((n, n))
    feeds = result.feeds or (None,) * len(body.supports)
    for k, (sup, film, feed) in enumerate(zip(body.supports, result.films, feeds, strict=True)):
        T = sup.kinematics
        if stiffness is None:
            k_tot += film_stiffness(body, sup, film, after.q, after.v, feed)
        else:
            k_tot += T.T @ stiffness[k] @ T
        d_tot += T.T @ film.loads.jacobian @ T
    J = m_gdt + body.gyro - d_tot - gdt * k_tot
    bq = np.linalg.solve(J, k_tot)
    bv = np.linalg.solve(J, m_gdt)
    out = np.zeros((4 * n, 4 * n))
    i_q, i_v, i_qp, i_vp = (slice(k * n, (k + 1) * n) for k in range(4))
    # dv' = bq dq̂ + bv dv̂ with dq̂ = a dq - b dq_prev, dv̂ = a dv - b dv_prev
    out[i_v, i_q], out[i_v, i_qp] = a * bq, -b * bq
    out[i_v, i_v], out[i_v, i_vp] = a * bv, -b * bv
    eye = np.eye(n)
    out[i_q] = gdt * out[i_v]
    out[i_q, i_q] += a * eye
    out[i_q, i_qp] += -b * eye
    out[i_qp, i_q] = eye
    out[i_vp, i_v] = eye
    return (out, J) if newton else out
