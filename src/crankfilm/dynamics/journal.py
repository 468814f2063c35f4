"""A rigid body carried by journal-bearing films: its options, supports and state.

The implicit step itself is :func:`crankfilm.dynamics.step.step` (Theory, "Time integration").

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
and :class:`FilmCollapseError` is raised. On rough surfaces the asperity contact
(:mod:`crankfilm.film.journal_contact`) carries what the film cannot: the load on the
journal is film + contact, the Newton matrix gains the contact's exact stiffness γΔt K_c,
the threshold is h = 0 itself, and a step whose solution lies beyond it (the surfaces
pressed through each other) is a :class:`~crankfilm.errors.FilmCollapse` naming the
bearing, the crank angle and h/σ.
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
from crankfilm.errors import FilmCollapse, InputError
from crankfilm.film.bearing import BearingFilm
from crankfilm.film.feed import Feed, FeedSet, HmaxLine, as_feed
from crankfilm.film.journal import Grid, JournalBearing, JournalState


class FilmCollapseError(FilmCollapse):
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
    cavitation : {"reynolds", "gumbel", "jfo"}
        ``"jfo"``: mass-conserving, finite model only; the film fraction θ of each film is
        carried from step to step (:mod:`crankfilm.dynamics.film_content`).
    feed : {"none", "hmax", "groove"} or crankfilm.film.feed.Feed
        Oil feed of every support that has none of its own (:attr:`Support.feed`).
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
    feed: str | Feed | FeedSet = "none"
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
                              ("stiffness", STIFFNESS_MODELS), ("scheme", SCHEMES)):
            if getattr(self, name) not in allowed:
                raise InputError(name, getattr(self, name), f"must be one of {', '.join(allowed)}")
        if not isinstance(self.feed, Feed | FeedSet) and self.feed not in DYNAMIC_FEEDS:
            raise InputError("feed", self.feed, f"must be one of {', '.join(DYNAMIC_FEEDS)}")
        if self.cavitation == "jfo" and self.model != "finite":
            raise InputError("cavitation", self.cavitation,
                             "needs the finite bearing model (the short model has no "
                             "circumferential flow to carry the film content)")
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
    feed : crankfilm.film.feed.Feed or None
        The bearing's oil feed; None takes :attr:`FilmOptions.feed`.
    """

    name: str
    bearing: JournalBearing
    kinematics: np.ndarray
    feed: Feed | FeedSet | None = None

    def feed_of(self, options: FilmOptions) -> FeedSet:
        """The feeds this support's film is solved with."""
        return as_feed(self.feed if self.feed is not None else options.feed)

    def step_feed(self, options: FilmOptions, q: np.ndarray, turn: float = 0.0) -> FeedSet:
        """The feeds of a step that starts at body position ``q`` and ends with the journal
        turned by ``turn`` [rad] (ω t: its holes are there for the whole step).

        A line at the largest film (``"hmax"``) is where the journal at the start of the
        step puts it, held there for the step: it jumps from node to node as the journal
        moves, and a feed moving within the step's Newton iteration would make the film
        force discontinuous in the unknowns. A hole in the journal depends on time only,
        so the step's film stays smooth in the unknowns.
        """
        fd = self.feed_of(options).turned(turn)
        if not any(isinstance(it, HmaxLine) for it in fd.items):
            return fd
        x, y = (self.kinematics @ q)[:2]
        return fd.frozen_at(JournalState(x=x, y=y))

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
    feeds : tuple of Feed
        The feed each film was solved with (:meth:`Support.step_feed`).
    contact : ndarray, shape (n_supports, 4), or None
        The asperity part of ``loads`` [N, N m] (rough surfaces; None when all are smooth).
    """

    films: tuple[BearingFilm, ...]
    loads: np.ndarray
    min_film: np.ndarray
    iterations: int
    corrections: tuple[float, ...] = ()
    feeds: tuple[Feed, ...] = ()
    contact: np.ndarray | None = None


def crank_angle_deg(omega: float, t: float) -> float:
    """Crank angle ω t in [0, 360) [deg]."""
    return float(np.degrees(omega * t) % 360.0)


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
