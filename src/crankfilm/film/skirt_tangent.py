"""Derivatives of one JFO step of the skirt film, the film content included.

A backward-Euler step of the skirt film under jfo (:mod:`crankfilm.film.skirt_jfo`)
depends on the end position Q = q_{n+1} (conductances, Couette coefficients), the end
velocity V (squeeze ḣ(V)), the start position Q0 = q_n (``h(q_n)/Δt`` in ``s``, and the
start content ``c_n = h(q_n) θ_n``) and the start film fraction θ_n. On the solution's
split (full and cavitated nodes held) the balance is linear in its unknowns (p on the
full nodes, θ on the cavitated ones), so each of these derivatives is one solve of the
split's matrix with the balance's change at the solution as right-hand side
(:class:`crankfilm.film.jfo_split.SplitSolver`); all of them share one factorisation.
The responses of p give the loads' derivatives, those of θ the content's, which the
step tangent carries on (:func:`content_step_tangent`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from crankfilm.film import jfo, skirt_jfo, skirt_rough
from crankfilm.film.jfo import JFOTerms
from crankfilm.film.jfo_split import SplitSolver
from crankfilm.film.skirt import PistonFilm, PistonParams
from crankfilm.film.skirt_geometry import _field_integrals, _weights, shear_through_gap


@dataclass(frozen=True)
class StepDerivatives:
    """Derivatives of a JFO skirt step's loads and end film fraction.

    Each ``loads_*`` has rows (F_h, M_h + M_f, F_f,X) [N, N m, N] per unit of the
    column: ``q`` the end position (e_t, e_b) [m], ``v`` the end velocity [m/s], ``q0``
    the start position [m], ``theta`` each given direction of θ_n [-]. Each ``theta_*``
    has the matching end θ response, shape (columns, n_t, n_a + 1), zero off the
    cavitated nodes.
    """

    loads_q: np.ndarray
    loads_v: np.ndarray
    loads_q0: np.ndarray
    loads_theta: np.ndarray
    theta_q: np.ndarray
    theta_v: np.ndarray
    theta_q0: np.ndarray
    theta_theta: np.ndarray


def step_derivatives(par: PistonParams, film: PistonFilm, v_p: float,
                     directions: np.ndarray) -> StepDerivatives:
    """All derivatives of the accepted JFO step ``film`` (:class:`StepDerivatives`).

    Parameters
    ----------
    par
        Piston constants (``cavitation = "jfo"``).
    film
        The step's film from :func:`crankfilm.film.skirt.skirt_film` with a ``dt``.
    v_p
        Its wall speed V_p [m/s].
    directions : ndarray, shape (m, n_t, n_a + 1)
        Directions of θ_n on the step's nodes (e.g. its tangent per start state).

    Notes
    -----
    The film fraction entering through the upstream edge moves with θ_n where it is the
    carried content (the bore's end upstream); the edge gap's part of a starved inflow
    (``2 h_wall / h``) is left out.
    """
    g, geo, prob, sol, terms = par.grid, film.geometry, film.problem, film.solution, film.terms
    R, mu, dt = par.radius, par.viscosity, sol.dt
    th, unit = sol.theta, terms.unit
    if geo.rough is None:
        dgt = 3.0 * geo.h_tf**2 * geo.shape_tf / (R * g.dtheta) ** 2
        dga = 3.0 * geo.h_af**2 * geo.shape_af / geo.dx**2
    else:
        dgt, dga = skirt_rough.conductances(geo, R * g.dtheta)[2:]
    dc = skirt_jfo.couette_derivative(geo, mu, v_p, terms)
    zero = np.zeros_like(th)
    cols = []
    for k in range(2):  # the balance's change per unit end position, at the solution
        dterms = JFOTerms(couette=dc[k], squeeze=zero, constant=zero, unit=unit[:0],
                          direction=terms.direction, theta_edge=terms.theta_edge)
        cols.append(jfo.residual(dataclasses.replace(prob, gt=dgt[k], ga=dga[k]), dterms,
                                 sol.p, th))
    cols += [-(unit[k] * th)[:, 1:-1] for k in range(2)]
    cols += list(skirt_jfo.start_change(unit, sol, dt))
    cols += [_content_change(par, film, d) for d in directions]
    r = np.ascontiguousarray(np.stack(cols))
    lu = SplitSolver(prob.gt, prob.ga, prob.held, sol.cavitated, terms.couette,
                     terms.squeeze, terms.direction)
    x_p, x_t = lu.solve(r, r)
    dp = np.zeros((r.shape[0],) + th.shape)
    dth = np.zeros_like(dp)
    dp[:, :, 1:-1] = np.where(lu.full, x_p, 0.0)
    dth[:, :, 1:-1] = np.where(sol.cavitated, x_t, 0.0)
    if _bottom_carried(par, film):  # the edge node holds the carried content
        dth[6:, :, -1] = directions[:, :, -1]
    loads = _loads(par, film, v_p, dp, dth)
    loads[:, :2] += _geometric(par, film, v_p)
    if film.contact is not None:  # the asperities: local, through the end position only
        loads[:2, :2] += film.contact.stiffness
        loads[2, :2] += film.contact.friction_q
    return StepDerivatives(loads[:, :2], loads[:, 2:4], loads[:, 4:6], loads[:, 6:],
                           dth[:2], dth[2:4], dth[4:6], dth[6:])


def _content_change(par: PistonParams, film: PistonFilm, d: np.ndarray) -> np.ndarray:
    """The balance's change (interior) per direction ``d`` of θ_n: through the start
    content ``12 μ h(q_n) d/Δt``, and the inflow ``c d`` through the bottom edge where the
    bore's end is upstream (:func:`crankfilm.film.skirt_jfo.step_terms`)."""
    sol, terms = film.solution, film.terms
    out = (12.0 * par.viscosity / sol.dt * sol.h_start * d)[:, 1:-1]
    if _bottom_carried(par, film):
        out[:, -1] += terms.couette[:, -1] * d[:, -1]
    return out


def _bottom_carried(par: PistonParams, film: PistonFilm) -> bool:
    """The bottom edge is the bore's end and upstream: its θ is the carried content."""
    return (film.terms.direction == "-axial"
            and film.solution.l_p < par.skirt_length * (1.0 - 1e-12))


def _loads(par: PistonParams, film: PistonFilm, v_p: float, dp: np.ndarray,
           dth: np.ndarray) -> np.ndarray:
    """(F_h, M, F_f) of pressure and film-fraction responses, shape (3, columns)."""
    geo, R, mu = film.geometry, par.radius, par.viscosity
    dth_c, cos_n = par.grid.dtheta, np.cos(par.grid.theta)
    force, moment, fr_p = _field_integrals(par, geo, dp)
    # The Couette shear θ μ V_p / h (rough: times φ_f + φ_fs) acts on the oil present.
    if geo.rough is None:
        shear = (mu * v_p / geo.h[None] * dth) @ _weights(geo)
    else:
        shear = (mu * v_p * geo.rough.shear[None] * dth) @ _weights(geo)
    friction = fr_p - R * dth_c * shear.sum(axis=1)
    moment = moment - R**2 * dth_c * (shear @ cos_n)
    return np.array([force, moment, friction])


def _geometric(par: PistonParams, film: PistonFilm, v_p: float) -> np.ndarray:
    """Friction and its moment through h itself, per unit end position (3, 2)."""
    fr, mf = shear_through_gap(par, film.geometry, film.solution.p, film.solution.theta, v_p)
    return np.array([np.zeros(2), mf, fr])


def content_step_tangent(par: PistonParams, film: PistonFilm, v_p: float, rod: float,
                         dt: float, phi_t: np.ndarray, theta_t: np.ndarray
                         ) -> tuple[np.ndarray, np.ndarray]:
    """The tangent of a jfo piston step, the film content carried along with the state.

    Differentiating the step ``M (v' - v)/dt = G(Q, V, Q0, θ_n)``, ``Q = q + dt v'``,
    ``V = v'``, ``Q0 = q`` (friction fed back into the pin force) gives
    ``J dv' = (G_Q + G_Q0) dq + (M/dt) dv + G_θ dθ_n`` with ``J = M/dt - G_V - dt G_Q``
    and ``dq' = dq + dt dv'``; the end θ follows from the same responses. Exact on the
    step's split (:func:`step_derivatives`).

    Parameters
    ----------
    par
        Piston constants.
    film
        The accepted film of the step.
    v_p
        Its wall speed V_p [m/s].
    rod
        ∂T_y/∂F_f,X, the rod force's change per unit friction [-].
    dt
        Step [s].
    phi_t : ndarray, shape (4, m)
        ∂(q, v)_n/∂x for m directions x (e.g. the revolution's start state), SI.
    theta_t : ndarray, shape (m, n_t, n_a + 1)
        ∂θ_n/∂x on this step's nodes (the last step's, carried).

    Returns
    -------
    phi_t, theta_t
        The same after the step (θ on this step's nodes).
    """
    M = par.mass_matrix
    d = step_derivatives(par, film, v_p, theta_t)
    arm = rod * np.array([1.0, par.pin - par.com])  # ∂G/∂F_f through T_y

    def g(loads):
        return loads[:2] + np.outer(arm, loads[2])

    J = M / dt - g(d.loads_v) - dt * g(d.loads_q)
    dq, dv = phi_t[:2], phi_t[2:]
    dv_new = np.linalg.solve(J, (g(d.loads_q) + g(d.loads_q0)) @ dq + M / dt @ dv
                             + g(d.loads_theta))
    dq_new = dq + dt * dv_new
    dth = (np.tensordot(dq_new.T, d.theta_q, axes=1) + np.tensordot(dv_new.T, d.theta_v, axes=1)
           + np.tensordot(dq.T, d.theta_q0, axes=1) + d.theta_theta)
    return np.vstack([dq_new, dv_new]), dth
