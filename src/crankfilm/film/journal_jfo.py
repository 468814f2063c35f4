"""The journal film's mass-conserving (JFO) terms: Couette, squeeze and time-step history.

The terms of :mod:`crankfilm.film.jfo`'s balance for the journal film of
:mod:`crankfilm.film.journal` (same frames and grid): the steady form, one backward-Euler
step, a step of any BDF scheme with its content history (:class:`ContentHistory`), and
their derivatives per unit position.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crankfilm.film.journal import Grid, JournalBearing, JournalState, _frame, _h
from crankfilm.film.rough.surface import is_rough


def journal_jfo_terms(bearing: JournalBearing, grid: Grid, state: JournalState, omega: float,
                      viscosity: float, p_supply: float = 0.0):
    """Mass-balance terms of :mod:`crankfilm.film.jfo` for the journal film (steady form).

    The Couette coefficient ``6 μ ω h_{i+1/2} / Δθ`` and the squeeze term
    ``12 μ ∂h/∂t`` split the source of :func:`journal_problem` (``f = c_i - c_{i-1} + s``).
    """
    from crankfilm.film.jfo import JFOTerms

    fr = _frame(bearing, grid)
    h_tf = _h(bearing, state, fr.c_f, fr.s_f, fr.z)
    if is_rough(bearing.surface):  # content h_T θ, Couette (h_T + σφ_s) θ
        couette, slope = _rough_couette(bearing, grid, state, omega, viscosity)
        unit = 12.0 * viscosity * slope * fr.unit
        return JFOTerms(couette=couette, squeeze=np.tensordot(state.velocities(), unit, axes=1),
                        constant=np.zeros_like(h_tf), unit=unit, p_supply=p_supply)
    unit = 12.0 * viscosity * fr.unit
    return JFOTerms(couette=6.0 * viscosity * omega * h_tf / grid.dtheta,
                    squeeze=np.tensordot(state.velocities(), unit, axes=1),
                    constant=np.zeros_like(h_tf), unit=unit, p_supply=p_supply)


def _rough_couette(bearing, grid, state, omega, viscosity, derivative=False):
    """Rough film: the Couette coefficient ``6 μ ω (h_T + σφ_s)/Δθ`` on the θ faces and
    dh_T/dh at the nodes (with ``derivative``: their h-derivatives instead)."""
    from crankfilm.film.journal_rough import face_factors, rough_couette

    fr = _frame(bearing, grid)
    h_tf = _h(bearing, state, fr.c_f, fr.s_f, fr.z)
    h_af = _h(bearing, state, fr.c_n, fr.s_n, fr.zf)
    h = _h(bearing, state, fr.c_n, fr.s_n, fr.z)
    ff = face_factors(bearing.surface, h_tf, h_af, h)
    if derivative:
        return rough_couette(ff.dcouette, omega, viscosity, grid.dtheta), ff.curvature
    return rough_couette(ff.couette, omega, viscosity, grid.dtheta), ff.slope


def steady_squeeze_position_fields(bearing: JournalBearing, grid: Grid, state: JournalState,
                                   viscosity: float, coordinates: int = 4) -> np.ndarray | None:
    """∂s/∂q of the steady form's squeeze ``12 μ (dh_T/dh) ∂h/∂t(v)`` on a rough surface
    (it moves with the gap where the journal moves); None where it does not depend on the
    position (smooth surfaces, or the journal at rest)."""
    if not is_rough(bearing.surface) or not np.any(state.velocities()):
        return None
    from crankfilm.film.journal_rough import gap_factors

    fr = _frame(bearing, grid)
    h = _h(bearing, state, fr.c_n, fr.s_n, fr.z)
    dhdt = np.tensordot(state.velocities(), fr.unit, axes=1)
    return 12.0 * viscosity * gap_factors(bearing.surface, h)[2] * dhdt * fr.unit[:coordinates]


def couette_position_fields(bearing: JournalBearing, grid: Grid, omega: float,
                            viscosity: float, coordinates: int = 4,
                            state: JournalState | None = None) -> np.ndarray:
    """∂c/∂q of the JFO Couette coefficient ``6 μ ω h_{i+1/2}/Δθ`` per unit position.

    Shape (coordinates, n_theta, n_axial + 1), for q in :data:`POSITIONS`. A rough film's
    coefficient ``6 μ ω (h_T + σφ_s)/Δθ`` is not linear in h: it needs the ``state``.
    """
    fr = _frame(bearing, grid)
    if is_rough(bearing.surface):
        if state is None:
            raise ValueError("a rough film's Couette derivative needs the journal state")
        dc = _rough_couette(bearing, grid, state, omega, viscosity, derivative=True)[0]
        return dc * fr.unit_tf[:coordinates]
    return 6.0 * viscosity * omega * fr.unit_tf[:coordinates] / grid.dtheta


def journal_jfo_step_terms(bearing: JournalBearing, grid: Grid, state: JournalState,
                           omega: float, viscosity: float, h_old: np.ndarray,
                           theta_old: np.ndarray, dt: float, p_supply: float = 0.0):
    """JFO terms of one implicit (backward Euler) time step of the journal film.

    The film content at the start of the step enters the squeeze term:
    ``12 μ ∂(hθ)/∂t ≈ 12 μ (h θ - h_old θ_old) / Δt``, so ``s = 12 μ h / Δt`` and
    ``s0 = -12 μ h_old θ_old / Δt`` (h at the nodes, the state at the end of the step;
    its velocities are not used: the step's motion is in ``h - h_old``).

    Parameters
    ----------
    h_old, theta_old : ndarray, shape (n_theta, n_axial + 1)
        Film thickness [m] and film fraction [-] at the start of the step.
    dt : float
        Step [s].
    """
    from crankfilm.film.jfo import JFOTerms

    fr = _frame(bearing, grid)
    h_tf = _h(bearing, state, fr.c_f, fr.s_f, fr.z)
    h = _h(bearing, state, fr.c_n, fr.s_n, fr.z)
    k = 12.0 * viscosity / dt
    return JFOTerms(couette=6.0 * viscosity * omega * h_tf / grid.dtheta, squeeze=k * h,
                    constant=-k * h_old * theta_old, unit=12.0 * viscosity * fr.unit,
                    p_supply=p_supply)


def squeeze_position_fields(bearing: JournalBearing, grid: Grid, viscosity: float, dt: float,
                            coordinates: int = 4) -> np.ndarray:
    """∂s/∂q of a time step's ``s = 12 μ h / Δt`` per unit position (q in :data:`POSITIONS`)."""
    return 12.0 * viscosity / dt * _frame(bearing, grid).unit[:coordinates]


@dataclass(frozen=True, eq=False)
class ContentHistory:
    """What the JFO film content brings into an implicit step (any BDF scheme).

    The step writes ``y_{n+1} = ŷ + γΔt ẏ_{n+1}`` for the positions; the film content
    ``hθ`` is differentiated by the same formula, so
    ``∂(hθ)/∂t ≈ (h θ - ĉ) / (γΔt)`` with ``ĉ = a (hθ)_n - b (hθ)_{n-1}``. Since h is affine
    in the journal position, ``h = ĥ + γΔt ∂h/∂t(v)`` exactly, with ``ĥ`` the film of the
    history position q̂.

    Attributes
    ----------
    h_hat : ndarray, shape (n_theta, n_axial + 1)
        ĥ: film thickness at the history position [m].
    content_hat : ndarray, shape (n_theta, n_axial + 1)
        ĉ: the history of the film content [m] (on a rough surface of the mean gap,
        ``a h_T,n θ_n - b h_T,n-1 θ_n-1``).
    gdt : float
        γ Δt [s].
    """

    h_hat: np.ndarray
    content_hat: np.ndarray
    gdt: float


def journal_jfo_history_terms(bearing: JournalBearing, grid: Grid, state: JournalState,
                              omega: float, viscosity: float, history: ContentHistory,
                              p_supply: float = 0.0):
    """JFO terms of an implicit step of the journal film with content history.

    ``12 μ ∂(hθ)/∂t = s θ + s0`` with ``s = 12 μ (∂h/∂t(v) + ĥ/(γΔt))`` and
    ``s0 = -12 μ ĉ/(γΔt)`` (:class:`ContentHistory`). Written so, ``s`` depends on the
    velocity through the same unit fields as the Reynolds problem's squeeze (the damping
    fields and the step's Newton matrix carry over) and not on the position; where the
    film is full and stayed full (θ = 1, ``ĉ = ĥ``) the term is the Reynolds squeeze
    ``12 μ ∂h/∂t`` exactly.
    """
    from crankfilm.film.jfo import JFOTerms

    fr = _frame(bearing, grid)
    h_tf = _h(bearing, state, fr.c_f, fr.s_f, fr.z)
    k = 12.0 * viscosity / history.gdt
    if is_rough(bearing.surface):
        # s θ = 12 μ h_T(h) θ/(γΔt) with h = ĥ + γΔt ∂h/∂t(v): a function of the velocity
        # (its unit fields 12 μ dh_T/dh ∂h/∂t), not of the position, as on smooth surfaces.
        from crankfilm.film.journal_rough import gap_factors

        couette = _rough_couette(bearing, grid, state, omega, viscosity)[0]
        h_end = history.h_hat + history.gdt * np.tensordot(state.velocities(), fr.unit, axes=1)
        h_T, slope, _ = gap_factors(bearing.surface, h_end)
        return JFOTerms(couette=couette, squeeze=k * h_T, constant=-k * history.content_hat,
                        unit=12.0 * viscosity * slope * fr.unit, p_supply=p_supply)
    unit = 12.0 * viscosity * fr.unit
    return JFOTerms(couette=6.0 * viscosity * omega * h_tf / grid.dtheta,
                    squeeze=np.tensordot(state.velocities(), unit, axes=1) + k * history.h_hat,
                    constant=-k * history.content_hat, unit=unit, p_supply=p_supply)
