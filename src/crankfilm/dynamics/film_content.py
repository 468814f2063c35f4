"""The film content of mass-conserving (JFO) journal films as state of the dynamics.

Under ``cavitation = "jfo"`` each film's fraction θ (the share of the gap filled with
oil) carries history: the content ``hθ`` at the start of a step enters its squeeze term
(:class:`crankfilm.film.journal.ContentHistory`). What a film carries from one step to
the next is a :class:`FilmCarry`: the last solution (its split starts the next solve) and
θ at the end of the last two steps, the history BDF2 needs.

The content is rebuilt at every step from θ and the film thickness at the accepted
positions, ``c_n = h(q_n) θ_n``. Where the film is full (θ = 1) the content is then exactly
the gap, whatever position the state was moved to: a periodic-orbit solver that moves
the mechanical state between revolutions (Newton shooting) while θ is carried over does
not inject a spurious squeeze where the film is full.

θ at the start of a revolution is not part of the shooting vector. Its part of the cycle
map contracts: the content is carried by the Couette flow into the full film, where
θ = 1 erases it (a flooded start on the orbit returns to the orbit's θ within 0.03 after
one revolution and 1e-8 after two); :func:`crankfilm.dynamics.shaft_orbit.periodic_shaft`
iterates it to convergence. Within the revolution the content is state like any other:
:func:`jfo_step_tangent` carries ∂θ through every step, so the monodromy matrix of the
mechanical state is exact (:class:`ContentTangent`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crankfilm.film.journal import JournalState, node_film
from crankfilm.film.journal_jfo import ContentHistory
from crankfilm.film.problem import FilmSolution
from crankfilm.film.rough.surface import is_rough

__all__ = ["FilmCarry", "content_history", "film_solution", "moved_content", "theta_of"]


@dataclass(frozen=True, eq=False)
class FilmCarry:
    """What a JFO film carries from step to step.

    Attributes
    ----------
    solution : FilmSolution
        The last solve (its cavitation split starts the next).
    theta : ndarray, shape (n_theta, n_axial + 1)
        Film fraction θ at the end of the last step [-].
    theta_prev : ndarray or None
        θ one step earlier (None: the same as ``theta``).
    dtheta, dtheta_prev : ndarray, shape (m, n_theta, n_axial + 1), or None
        After a revolution with the tangent: ∂θ and ∂θ_prev per unit of each component of
        the revolution's start (its SI state columns), for :func:`moved_content`.
    """

    solution: FilmSolution
    theta: np.ndarray
    theta_prev: np.ndarray | None = None
    dtheta: np.ndarray | None = None
    dtheta_prev: np.ndarray | None = None


def moved_content(carries, dy: np.ndarray):
    """The content a revolution started ``dy`` away from the last one's start would end
    with, to first order: θ + ∂θ/∂y dy (and θ_prev likewise), clipped to [0, 1].

    Newton shooting moves the mechanical state between revolutions while θ is carried
    (not a shooting variable). Carried unchanged, θ is the content of the last start, not
    of the new one, and the next revolution repeats the mismatch (Newton's residual then
    falls only linearly, and a converged orbit needs one more revolution for θ to
    settle). The last revolution's tangent says how its end content moves with its start.

    Parameters
    ----------
    carries : tuple of FilmCarry, or anything else
        What the last revolution ended with. Carries without ``dtheta`` (a revolution
        without the tangent, content set from outside) are returned as they are.
    dy : ndarray, shape (m,)
        New start minus the last revolution's start (SI state units).

    Returns
    -------
    tuple of FilmCarry, or ``carries`` unchanged
        Without their tangents (they belong to the last start).
    """
    if not carries or not all(isinstance(c, FilmCarry) and c.dtheta is not None
                              for c in carries):
        return carries

    def moved(theta, d):
        return np.clip(theta + np.tensordot(dy, d, axes=1), 0.0, 1.0)

    return tuple(FilmCarry(c.solution, moved(c.theta, c.dtheta),
                           moved(theta_of(c, c.theta.shape)[1], c.dtheta_prev))
                 for c in carries)


def film_solution(carry) -> FilmSolution | None:
    """The solution to warm-start from, out of a carry or a bare solution (or None)."""
    return carry.solution if isinstance(carry, FilmCarry) else carry


def theta_of(carry, shape: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """(θ_n, θ_{n-1}) of a carry; a film with none (a cold start) is full, θ = 1."""
    if isinstance(carry, FilmCarry) and carry.theta.shape == shape:
        prev = carry.theta if carry.theta_prev is None else carry.theta_prev
        return carry.theta, prev
    full = np.ones(shape)
    return full, full


def content_history(sup, grid, carry, q: np.ndarray, q_prev: np.ndarray | None,
                    coefficients: tuple[float, float, float], dt: float) -> ContentHistory:
    """The content history of support ``sup``'s film for a step from ``q``.

    Parameters
    ----------
    sup : crankfilm.dynamics.journal.Support
    grid : Grid
    carry
        The film's :class:`FilmCarry` (or anything else: a full film).
    q, q_prev : ndarray
        Body position at the start of the step and one step earlier (None: no history).
    coefficients : (γ, a, b)
        The step's BDF coefficients (:func:`crankfilm.dynamics.journal.bdf_coefficients`).
    dt : float
        Step [s].
    """
    gamma, a, b = coefficients
    b_ = sup.bearing
    h_n = node_film(b_, grid, JournalState(*(sup.kinematics @ q)))
    th_n, th_p = theta_of(carry, h_n.shape)
    if b and q_prev is not None:
        h_p = node_film(b_, grid, JournalState(*(sup.kinematics @ q_prev)))
        return ContentHistory(a * h_n - b * h_p,
                              a * _gap(b_, h_n) * th_n - b * _gap(b_, h_p) * th_p, gamma * dt)
    return ContentHistory(h_n, _gap(b_, h_n) * th_n, gamma * dt)


def _gap(bearing, h: np.ndarray) -> np.ndarray:
    """The gap the content fills: h, or on a rough surface the mean gap h_T."""
    if not is_rough(bearing.surface):
        return h
    from crankfilm.film.journal_rough import gap_factors

    return gap_factors(bearing.surface, h)[0]


def _gap_slope(bearing, h: np.ndarray):
    """dh_T/dh at the gaps ``h`` (1 on a smooth surface)."""
    if not is_rough(bearing.surface):
        return 1.0
    from crankfilm.film.journal_rough import gap_factors

    return gap_factors(bearing.surface, h)[1]


@dataclass(frozen=True, eq=False)
class ContentTangent:
    """Sensitivities of the films' fraction θ to the start of a revolution.

    Attributes
    ----------
    theta, theta_prev : tuple of ndarray, shape (m, n_theta, n_axial + 1) each
        ∂θ_n and ∂θ_{n-1} of every film, per column of the tangent.
    """

    theta: tuple[np.ndarray, ...]
    theta_prev: tuple[np.ndarray, ...]

    @classmethod
    def zero(cls, n_films: int, m: int, shape: tuple[int, int]) -> ContentTangent:
        """No sensitivity: θ at the start is carried, not a shooting variable."""
        z = tuple(np.zeros((m, *shape)) for _ in range(n_films))
        return cls(z, z)


def jfo_step_tangent(body, before, after, result, dt: float, Y: np.ndarray, carries,
                     ct: ContentTangent) -> tuple[np.ndarray, ContentTangent]:
    """One implicit JFO step's tangent applied to ``Y`` (4n, m), the film content included.

    The step's films depend on the history content ``ĉ = a h_n θ_n - b h_{n-1} θ_{n-1}``
    and film ``ĥ``: besides the position and velocity terms of
    :func:`crankfilm.dynamics.shaft_tangent.step_tangent`, their loads change by the
    response of the split to ``d rhs = 12μ/(γΔt) (dĉ - θ dĥ)`` and drive the velocity
    through the step's Newton matrix. θ at the end of the step follows from the same
    response plus its position and velocity derivatives on the split.
    """
    from crankfilm.dynamics.journal import bdf_coefficients
    from crankfilm.dynamics.shaft_tangent import local_state, step_tangent
    from crankfilm.film.bearing import content_sensitivity
    from crankfilm.film.journal import node_unit_fields

    opt = body.options
    n = body.n
    gamma, a, b, _ = bdf_coefficients(opt.scheme, before, dt)
    gdt = gamma * dt
    k = 12.0 * opt.viscosity / gdt
    i_q, i_v, i_qp = slice(0, n), slice(n, 2 * n), slice(2 * n, 3 * n)
    sens, drive, dth_hist = [], np.zeros((n, Y.shape[1])), []
    carries = carries if carries is not None else (None,) * len(body.supports)
    for j, (sup, film, feed) in enumerate(zip(body.supports, result.films, result.feeds,
                                              strict=True)):
        T, grid = sup.kinematics, opt.grid
        # Differentiated where the step's last Newton iterate solved it, on that solve's
        # build and factorised split (a film that kept none: at the accepted state).
        at = film.state if film.kept_build else local_state(sup, after.q, after.v)
        cs = content_sensitivity(sup.bearing, grid, at, body.omega, opt.viscosity, film,
                                 feed)
        sens.append(cs)
        unit = node_unit_fields(sup.bearing, grid)
        h_n = node_film(sup.bearing, grid, JournalState(*(T @ before.q)))
        th_n, th_p = theta_of(carries[j], h_n.shape)
        dh_n = np.tensordot((T @ Y[i_q]).T, unit, axes=1)
        # Content h_T θ (h_T = h on smooth surfaces): dc = h_T dθ + θ h_T' dh.
        bb = sup.bearing
        dc = a * (_gap(bb, h_n) * ct.theta[j] + th_n * _gap_slope(bb, h_n) * dh_n)
        dh = a * dh_n
        if b and before.q_prev is not None:
            h_p = node_film(sup.bearing, grid, JournalState(*(T @ before.q_prev)))
            dh_p = np.tensordot((T @ Y[i_qp]).T, unit, axes=1)
            dc -= b * (_gap(bb, h_p) * ct.theta_prev[j] + th_p * _gap_slope(bb, h_p) * dh_p)
            dh -= b * dh_p
        # s = 12 μ h_T(h_end)/(γΔt) moves with ĥ by h_T'(h_end) (h_end = the film of the end).
        slope = _gap_slope(bb, film.h)
        loads, dth = cs.response(k * (dc - film.solution.theta * slope * dh))
        drive += T.T @ loads
        dth_hist.append(dth)
    out, J = step_tangent(body, before, after, result, dt, [c.stiffness for c in sens],
                          newton=True)
    Y_new = out @ Y
    dv_extra = np.linalg.solve(J, drive)
    Y_new[i_v] += dv_extra
    Y_new[i_q] += gdt * dv_extra
    thetas = []
    for sup, cs, dth in zip(body.supports, sens, dth_hist, strict=True):
        T = sup.kinematics
        dth = dth + np.tensordot((T @ Y_new[i_q]).T, cs.theta_position, axes=1)
        dth = dth + np.tensordot((T @ Y_new[i_v]).T, cs.theta_velocity, axes=1)
        thetas.append(dth)
    return Y_new, ContentTangent(tuple(thetas), ct.theta)
