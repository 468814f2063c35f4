"""Implicit time step of a rigid body carried by journal-bearing films (DESIGN.md §8).

The body has ``n`` generalised coordinates ``q`` (translations [m], small rotations
[rad]) with velocities ``v``; its equations of motion are

    M v̇ + G v = Q_ext(t) + Σ_i T_iᵀ f_i(T_i q, T_i v),

with M the mass matrix, G the gyroscopic matrix, and for each bearing i a constant
kinematic map T_i (4 x n) from the body coordinates to the bearing's local journal state
(x, y, α, β) at the bearing centre, ``f_i = (F_X, F_Y, M_X, M_Y)`` the film loads on the
journal. Tᵢᵀ carries the film loads back to generalised forces (virtual work), so a force
at height z adds M_X = -z F_Y, M_Y = z F_X.

Time stepping (implicit, velocities unknown): BDF2 (variable step; backward Euler on the
first step and whenever no history is available) writes both the position and the
velocity update as ``y_{n+1} = ŷ + γ Δt ẏ_{n+1}`` with the history ``ŷ``:

    q_{n+1} = q̂ + γ Δt v,    M (v - v̂) / (γ Δt) + G v - Q_ext - Σ Tᵀ f(T q_{n+1}, T v) = 0.

Newton on v. Its matrix is ``M/(γΔt) + G - Σ Tᵀ (J + γ Δt K̃) T + B`` with J the film's
exact velocity Jacobian (minus the damping matrix, from the unit-velocity fields of the
same factorisation), K̃ an approximation of the film stiffness and B a secant correction:

* K̃ is the *rotating-frame* part of the stiffness: the Reynolds source
  ``6μω ∂h/∂θ + 12μ ∂h/∂t`` is exactly the pure squeeze source of the effective velocity
  ``v + W x`` (ẋ + ωy/2, ẏ - ωx/2, α̇ + ωβ/2, β̇ - ωα/2), so ``K̃ = J W`` costs nothing.
  What it leaves out, the change of the conductances h³ with position, dominates at
  moderate and high eccentricity; since Δt K / D ~ ω Δt the Newton iteration still
  contracts linearly at a rate of order ω Δt (median 0.01-0.04 per iteration at 360 steps
  per revolution for ε up to 0.97).
* B is a Broyden (secant) update, within the step, of what the analytic matrix misses, in
  the metric of bearing-edge displacements. It matters where the squeeze velocity is large
  (the first steps from rest under a heavy load), where the neglected stiffness would make
  the iteration oscillate.

Convergence: when the last Newton correction moves every bearing edge by less than
``newton_tol`` of that bearing's clearance, the corrected velocity is accepted without a
further film solve. The film force and moment reported for the step are corrected to first
order by the same linearisation (so the equation of motion holds for the reported loads to
the accuracy of the linearisation); power, leakage and peak pressure are those of the last
solve, and the minimum film is recomputed exactly at the accepted position.

Film collapse: no trial position may thin a film to ``collapse_fraction`` of its
clearance; a Newton step that would is cut to keep half the remaining margin. When
``_MAX_CUTS`` consecutive steps aim past the threshold, the step's solution lies beyond it
and :class:`FilmCollapseError` is raised.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from crankfilm.constants import (
    BEARING_MODELS,
    CAVITATION_MODELS,
    COLLAPSE_FRACTION,
    DYNAMIC_FEEDS,
    SCHEMES,
    STIFFNESS_MODELS,
)
from crankfilm.errors import InputError, SolverError
from crankfilm.film.bearing import BearingFilm, solve_bearing
from crankfilm.film.journal import Grid, JournalBearing, JournalState
from crankfilm.film.reynolds import FilmSolution

#: Consecutive Newton steps that must be cut short at the collapse threshold before the
#: step counts as a film collapse (each cut halves the remaining gap to the threshold).
_MAX_CUTS = 8


class FilmCollapseError(SolverError):
    """A film thinned to the collapse threshold (h_min ≤ collapse fraction × C).

    Attributes
    ----------
    bearing : str
        Name of the bearing.
    crank_angle_deg : float
        Crank angle of the step [deg].
    h_min : float
        Smallest film thickness reached [m].
    threshold : float
        Collapse threshold [m].
    """

    def __init__(self, bearing: str, crank_angle_deg: float, h_min: float,
                 threshold: float, clearance: float) -> None:
        self.bearing = bearing
        self.crank_angle_deg = crank_angle_deg
        self.h_min = h_min
        self.threshold = threshold
        super().__init__(
            f"{bearing}: film collapse at crank angle {crank_angle_deg:.1f} deg: h_min = "
            f"{h_min * 1e6:.3g} um <= {threshold * 1e6:.3g} um "
            f"({threshold / clearance:g} of the clearance {clearance * 1e6:g} um)")


@dataclass(frozen=True)
class FilmOptions:
    """How the films are solved and the step is iterated.

    Attributes
    ----------
    viscosity : float
        Oil viscosity μ [Pa s].
    model : {"finite", "short"}
    cavitation : {"reynolds", "gumbel"}
    feed : {"none", "hmax"}
    grid : Grid
    collapse_fraction : float
        h_min / C at or below which the film counts as collapsed [-].
    newton_tol : float
        Largest accepted last Newton correction of any bearing-edge position [fraction of
        the clearance].
    max_newton : int
        Newton iterations (film solves per bearing) allowed per step.
    stiffness : {"rotating", "none"}
        Film-stiffness part of the Newton matrix: the rotating-frame part J W, or none.
    scheme : {"bdf2", "euler"}
        BDF2 (second order) or backward Euler (first order).
    """

    viscosity: float
    model: str = "finite"
    cavitation: str = "reynolds"
    feed: str = "none"
    grid: Grid = field(default_factory=Grid)
    collapse_fraction: float = COLLAPSE_FRACTION
    newton_tol: float = 1e-5
    max_newton: int = 30
    stiffness: str = "rotating"
    scheme: str = "bdf2"

    def __post_init__(self) -> None:
        if not np.isfinite(self.viscosity) or self.viscosity <= 0.0:
            raise InputError("viscosity", self.viscosity, "must be positive")
        for name, allowed in (("model", BEARING_MODELS), ("cavitation", CAVITATION_MODELS),
                              ("feed", DYNAMIC_FEEDS), ("stiffness", STIFFNESS_MODELS),
                              ("scheme", SCHEMES)):
            if getattr(self, name) not in allowed:
                raise InputError(name, getattr(self, name), f"must be one of {', '.join(allowed)}")
        if not 0.0 < self.collapse_fraction < 1.0:
            raise InputError("collapse_fraction", self.collapse_fraction, "must be in (0, 1)")
        if not 0.0 < self.newton_tol < 1.0:
            raise InputError("newton_tol", self.newton_tol, "must be in (0, 1)")
        if self.max_newton < 2:
            raise InputError("max_newton", self.max_newton, "must be at least 2")


@dataclass(frozen=True, eq=False)
class Support:
    """A journal bearing carrying the body.

    Attributes
    ----------
    name : str
        Name used in messages (``"main bearing"``).
    bearing : JournalBearing
        Geometry [m].
    kinematics : ndarray, shape (4, n)
        Local journal state (x, y, α, β) at the bearing centre per unit of each body
        coordinate.
    """

    name: str
    bearing: JournalBearing
    kinematics: np.ndarray

    @cached_property
    def edges(self) -> np.ndarray:
        """(x, y) at ζ = -L/2 and ζ = +L/2, per unit of body coordinate [-], shape (4, n).

        Rows: x_lo, y_lo, x_hi, y_hi, each divided by the clearance.
        """
        half = 0.5 * self.bearing.length
        to_edges = np.array([[1.0, 0.0, 0.0, -half], [0.0, 1.0, half, 0.0],
                             [1.0, 0.0, 0.0, half], [0.0, 1.0, -half, 0.0]])
        return to_edges @ self.kinematics / self.bearing.clearance


@dataclass(frozen=True, eq=False)
class FilmBody:
    """A rigid body on journal-bearing films.

    Attributes
    ----------
    mass : ndarray, shape (n, n)
        Mass matrix [kg, kg m²] (zero for a massless journal).
    gyro : ndarray, shape (n, n)
        Gyroscopic matrix G [kg m²/s].
    supports : tuple of Support
    omega : float
        Shaft speed [rad/s].
    options : FilmOptions
    """

    mass: np.ndarray
    gyro: np.ndarray
    supports: tuple[Support, ...]
    omega: float
    options: FilmOptions

    @cached_property
    def rotating(self) -> np.ndarray:
        """W: effective squeeze velocity per unit local position (see module docstring)."""
        w = 0.5 * self.omega
        return np.array([[0.0, w, 0.0, 0.0], [-w, 0.0, 0.0, 0.0],
                         [0.0, 0.0, 0.0, w], [0.0, 0.0, -w, 0.0]])

    @cached_property
    def metric(self) -> np.ndarray:
        """Weights of the coordinates: squared bearing-edge motion per unit [C²/unit²]."""
        w = np.zeros(self.n)
        for s in self.supports:
            w = np.maximum(w, np.max(s.edges**2, axis=0))
        return np.where(w > 0.0, w, 1.0)

    @property
    def n(self) -> int:
        """Number of body coordinates."""
        return self.mass.shape[0]


@dataclass(frozen=True, eq=False)
class BodyState:
    """Position and velocity of the body after a step, with the integrator's history.

    Attributes
    ----------
    t : float
        Time [s] (crank angle ω t).
    q, v : ndarray, shape (n,)
        Coordinates [m, rad] and velocities [m/s, rad/s].
    q_prev, v_prev : ndarray or None
        The previous step's values (BDF2 history); None at the start.
    dt_prev : float or None
        Length of the step that ended at ``t`` [s].
    """

    t: float
    q: np.ndarray
    v: np.ndarray
    q_prev: np.ndarray | None = None
    v_prev: np.ndarray | None = None
    dt_prev: float | None = None

    @classmethod
    def at_rest(cls, n: int, t: float = 0.0) -> BodyState:
        """Concentric, at rest, no history."""
        return cls(t, np.zeros(n), np.zeros(n))


@dataclass(frozen=True, eq=False)
class StepResult:
    """Films and loads of one accepted step.

    Attributes
    ----------
    films : tuple of BearingFilm
        Last film solve of each bearing (pressure, power, leakage, peak pressure).
    loads : ndarray, shape (n_supports, 4)
        (F_X, F_Y, M_X, M_Y) on the journal [N, N m], corrected to the accepted velocity.
    min_film : ndarray, shape (n_supports,)
        Smallest film thickness at the accepted position [m].
    iterations : int
        Newton iterations (= film solves per bearing).
    corrections : tuple of float
        Size of each Newton correction, largest bearing-edge displacement [fraction of
        the clearance]: the convergence history of the step.
    """

    films: tuple[BearingFilm, ...]
    loads: np.ndarray
    min_film: np.ndarray
    iterations: int
    corrections: tuple[float, ...] = ()


def crank_angle_deg(omega: float, t: float) -> float:
    """Crank angle ω t in [0, 360) [deg]."""
    return float(np.degrees(omega * t) % 360.0)


def _min_film(sup: Support, q: np.ndarray) -> float:
    e = sup.edges @ q
    # h is linear in ζ, so the thinnest film is at an edge.
    return sup.bearing.clearance * (1.0 - max(np.hypot(e[0], e[1]), np.hypot(e[2], e[3])))


def bdf_coefficients(scheme: str, state: BodyState, dt: float
                     ) -> tuple[float, float, float, float]:
    """``(γ, a, b, r)`` of the step: ``y_{n+1} = a y_n - b y_{n-1} + γ Δt ẏ_{n+1}``.

    Variable-step BDF2 with the step ratio r = Δt / Δt_prev; backward Euler (γ = a = 1,
    b = 0) for ``scheme="euler"`` or when the state has no history.
    """
    if scheme == "bdf2" and state.q_prev is not None and state.dt_prev:
        r = dt / state.dt_prev
        return ((1.0 + r) / (1.0 + 2.0 * r), (1.0 + r) ** 2 / (1.0 + 2.0 * r),
                r**2 / (1.0 + 2.0 * r), r)
    return 1.0, 1.0, 0.0, 0.0


def step(body: FilmBody, state: BodyState, dt: float, q_ext: np.ndarray,
         warm: tuple[FilmSolution | None, ...] | None = None,
         ) -> tuple[BodyState, StepResult, tuple[FilmSolution, ...]]:
    """Advance the body by one implicit step.

    Parameters
    ----------
    body
        The body, its bearings and options.
    state
        State at the start of the step.
    dt : float
        Step length [s].
    q_ext : ndarray, shape (n,)
        Generalised external load at the end of the step [N, N m].
    warm
        Each bearing's previous film solution (None for a cold start).

    Returns
    -------
    state : BodyState
        State at ``state.t + dt``.
    result : StepResult
    warm : tuple of FilmSolution
        The films' last solutions, to start the next step from.

    Raises
    ------
    FilmCollapseError
        If a film thins to the collapse threshold.
    SolverError
        If Newton does not converge in ``options.max_newton`` iterations.
    """
    opt = body.options
    sups = body.supports
    if not np.isfinite(dt) or dt <= 0.0:
        raise InputError("dt", dt, "must be a positive time step [s]")
    t_next = state.t + dt
    deg = crank_angle_deg(body.omega, t_next)
    q, v = state.q, state.v
    gamma, a, b, r = bdf_coefficients(opt.scheme, state, dt)
    if b:
        q_hat = a * q - b * state.q_prev
        v_hat = a * v - b * state.v_prev
        v_try = v + r * (v - state.v_prev)  # linear extrapolation as the predictor
    else:
        q_hat, v_hat = q, v
        v_try = v.copy()
    gdt = gamma * dt
    m_gdt = body.mass / gdt
    base = m_gdt + body.gyro
    rhs0 = q_ext + m_gdt @ v_hat
    # Local Newton factor of each film: J (I + γΔt W), J from the solve.
    lin = np.eye(4) + gdt * body.rotating if opt.stiffness == "rotating" else np.eye(4)
    warm = list(warm) if warm is not None else [None] * len(sups)
    thresholds = [opt.collapse_fraction * s.bearing.clearance for s in sups]
    v_safe = (q - q_hat) / gdt  # the velocity that leaves the body where it is

    def collapse(vel: np.ndarray) -> tuple[int, float] | None:
        qq = q_hat + gdt * vel
        for k, s in enumerate(sups):
            h = _min_film(s, qq)
            if h <= thresholds[k]:
                return k, h
        return None

    def margin(vel: np.ndarray) -> float:
        # Smallest film clearance above the threshold, as a fraction of the clearance.
        qq = q_hat + gdt * vel
        return min((_min_film(s, qq) - thresholds[k]) / s.bearing.clearance
                   for k, s in enumerate(sups))

    def cut(vel: np.ndarray, dv: np.ndarray) -> np.ndarray:
        # Shorten dv so that the thinnest film keeps half its margin over the threshold
        # (bisection: the film thickness is concave along a straight line of positions).
        target = 0.5 * margin(vel)
        lo, hi = 0.0, 1.0
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if margin(vel + mid * dv) > target else (lo, mid)
        return lo * dv

    if collapse(v_try) is not None:
        v_try = v_safe
        if (hit := collapse(v_safe)) is not None:  # the step starts collapsed
            k, h = hit
            raise FilmCollapseError(sups[k].name, deg, h, thresholds[k],
                                    sups[k].bearing.clearance)
    v_cur = v_try
    films: list[BearingFilm] = [None] * len(sups)  # type: ignore[list-item]
    local_lin = [None] * len(sups)
    loads = np.empty((len(sups), 4))
    measure = np.inf
    history = []
    cuts = 0
    # Secant (Broyden) correction of the Newton matrix for the film stiffness that the
    # analytic part leaves out, in the metric of bearing-edge displacements.
    extra = np.zeros_like(base)
    v_last = r_last = None
    labels = [f"{s.name} at crank angle {deg:.1f} deg" for s in sups]
    for it in range(1, opt.max_newton + 1):  # noqa: B007 (it is reported)
        q_cur = q_hat + gdt * v_cur
        res = base @ v_cur - rhs0
        jac = base.copy()
        for k, s in enumerate(sups):
            T = s.kinematics
            xl, vl = T @ q_cur, T @ v_cur
            st = JournalState(xl[0], xl[1], xl[2], xl[3], vl[0], vl[1], vl[2], vl[3])
            bf = solve_bearing(s.bearing, opt.grid, st, body.omega, opt.viscosity, opt.model,
                               opt.cavitation, opt.feed, warm=warm[k],
                               where=labels[k])
            films[k] = bf
            warm[k] = bf.solution
            ld = bf.loads
            loads[k, :2] = ld.force
            loads[k, 2:] = ld.moment
            jl = ld.jacobian @ lin
            local_lin[k] = jl
            res -= T.T @ loads[k]
            jac -= T.T @ jl @ T
        if v_last is not None:
            sv = v_cur - v_last
            ws = body.metric * sv
            den = float(sv @ ws)
            if den > 0.0:
                extra += np.outer(res - r_last - (jac + extra) @ sv, ws) / den
        v_last, r_last = v_cur, res
        try:
            dv = np.linalg.solve(jac + extra, -res)
            # Without bearings the equations are linear and one solve is exact.
            measure = max((float(np.max(np.abs(s.edges @ dv))) for s in sups),
                          default=0.0) * gdt
        except np.linalg.LinAlgError:
            # Only a massless body whose films carry no pressure (concentric, at rest)
            # gets here: no damping to take a Newton step with. Nudge the journals along
            # the unbalanced load by 1e-3 of the clearance, where the films have pressure.
            if not np.any(res):
                dv, measure = np.zeros_like(v_cur), 0.0
            else:
                size = max((float(np.max(np.abs(s.edges @ res))) for s in sups),
                           default=1.0) * gdt
                dv, measure = -1e-3 * res / size, np.inf
        history.append(measure)
        # Keep every trial position clear of the collapse threshold (damped Newton). If
        # Newton keeps aiming past it from ever closer, the step's solution lies beyond:
        # the film collapses.
        step_v = dv
        hit = collapse(v_cur + dv)
        if hit is not None:
            cuts += 1
            if cuts >= _MAX_CUTS:
                k, h = hit
                raise FilmCollapseError(sups[k].name, deg, max(h, 0.0), thresholds[k],
                                        sups[k].bearing.clearance)
            step_v = cut(v_cur, dv)
        else:
            cuts = 0
        if measure <= opt.newton_tol and step_v is dv:
            v_new = v_cur + dv
            for k, s in enumerate(sups):
                loads[k] += local_lin[k] @ (s.kinematics @ dv)
            break
        v_cur = v_cur + step_v
    else:
        raise SolverError(
            f"{', '.join(s.name for s in sups)}: Newton iteration of the step to crank angle "
            f"{deg:.1f} deg did not converge in {opt.max_newton} iterations (last correction "
            f"{measure:.3g} of the clearance, tolerance {opt.newton_tol:g}; residual "
            f"{float(np.max(np.abs(res))):.3g} N or N m)")
    q_new = q_hat + gdt * v_new
    h_min = np.array([_min_film(s, q_new) for s in sups])
    new_state = BodyState(t_next, q_new, v_new, q, v, dt)
    return new_state, StepResult(tuple(films), loads, h_min, it, tuple(history)), tuple(warm)


def check_speed(omega: float, field_name: str = "speed") -> None:
    """Reject a non-positive or non-finite shaft speed."""
    if not np.isfinite(omega) or omega <= 0.0:
        raise InputError(field_name, omega, "must be a positive speed [rad/s]")



def extrapolate_start(body: FilmBody, starts: list) -> tuple[BodyState, object] | None:
    """Aitken Δ² start for :func:`crankfilm.dynamics.periodic.march_to_periodic`, or None.

    ``starts`` holds the last three cycle-end carries ``(BodyState, warm)``. The slow mode
    of a lightly loaded journal is the half-speed whirl: over one revolution it changes
    sign (decay ratio near -0.6 for the baseline's bearings), so negative ratios are
    tried first, then the slow monotone decay of :func:`~crankfilm.dynamics.periodic.aitken_start`.
    Coordinates are weighted by bearing-edge motion per clearance, velocities also by 1/ω.
    The extrapolated state has no BDF2 history (its next step is backward Euler).
    """
    from crankfilm.dynamics.periodic import aitken_start

    sc = np.sqrt(body.metric)
    x = [np.concatenate([s.q * sc, s.v * sc / body.omega]) for s, _ in starts]
    new = aitken_start(*x, ratio_range=(-0.995, -0.3))
    if new is None:
        new = aitken_start(*x)
    if new is None:
        return None
    n = body.n
    last, warm = starts[-1]
    return BodyState(last.t, new[:n] / sc, new[n:] * body.omega / sc), warm
