"""Rigid crankshaft + rotor whirling in its journal bearings (Theory, "Crankshaft whirl").

Degrees of freedom ``q = (X0, Y0, α, β)``: translation of the centre of mass O [m] and
small rotations about X and Y [rad]; the shaft axis at height z is at
``(X0 + z β, Y0 - z α)``. Equations of motion (spin ω about +Z):

    M Ẍ0 = ΣF_X,   M Ÿ0 = ΣF_Y,
    I_t α̈ + I_p ω β̇ = ΣM_X,   I_t β̈ - I_p ω α̇ = ΣM_Y,

where a force (F_X, F_Y) at height z adds M_X = -z F_Y, M_Y = z F_X. Loads: the crank-pin
force S (rod on crankshaft) at z_pin, supplied by the caller per step; the centrifugal
force ``m_i r_i ω²`` of each eccentric mass along the angle ``φ + ψ_i`` at z_i
(φ = ω t, φ = 0 at TDC with the crank pin on +X); and the films of the bearings, each
seeing the local journal state ``X_i = X0 + z_i β``, ``Y_i = Y0 - z_i α`` and the tilt.

One call of :func:`step_crankshaft` advances the shaft by one implicit step (BDF2, Newton
on the velocities; see :mod:`crankfilm.dynamics.journal`), so a coupled simulation calls
one function per time step, and :func:`shaft_cycle` one revolution (with its tangent);
:func:`crankfilm.dynamics.shaft_orbit.run_crankshaft` finds the shaft's attracting periodic orbit
under a prescribed pin-force history.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from crankfilm.dynamics.film_content import ContentTangent, jfo_step_tangent
from crankfilm.dynamics.journal import (
    BodyState,
    FilmBody,
    FilmCollapseError,
    FilmOptions,
    StepResult,
    Support,
    check_speed,
)
from crankfilm.dynamics.recorder import Recorder
from crankfilm.dynamics.shaft_outputs import (
    CYCLE_FIELDS,
    ShaftCycle,
    ShaftOutputs,
    outputs,
    theta_change,
)
from crankfilm.dynamics.shaft_tangent import step_tangent
from crankfilm.dynamics.step import NewtonStall, step
from crankfilm.errors import InputError
from crankfilm.film.feed import Feed
from crankfilm.film.journal import JournalBearing
from crankfilm.film.reynolds import FilmSolution

__all__ = [
    "CrankshaftParams",
    "FilmCollapseError",
    "FilmOptions",
    "ShaftBearing",
    "ShaftCycle",
    "ShaftOutputs",
    "Unbalance",
    "at_rest",
    "step_crankshaft",
]

Warm = tuple[FilmSolution | None, ...] | None


@dataclass(frozen=True)
class ShaftBearing:
    """A journal bearing of the crankshaft.

    Attributes
    ----------
    name : str
        ``"main bearing"``, ``"sub bearing"`` (used in messages).
    bearing : JournalBearing
        Radius, length, clearance [m].
    height : float
        Height z_i of the bearing centre above O [m].
    feed : crankfilm.film.feed.Feed or None
        Its oil feed (None: the films' default, :attr:`FilmOptions.feed`).
    """

    name: str
    bearing: JournalBearing
    height: float
    feed: Feed | None = None


@dataclass(frozen=True)
class Unbalance:
    """An eccentric mass rotating with the crank.

    Attributes
    ----------
    name : str
    mass_radius : float
        m_i r_i [kg m].
    angle : float
        ψ_i, ahead of the crank pin [rad].
    height : float
        z_i [m].
    """

    name: str
    mass_radius: float
    angle: float
    height: float


@dataclass(frozen=True)
class CrankshaftParams:
    """Rigid shaft + rotor on its bearings, SI units.

    Attributes
    ----------
    mass : float
        M [kg].
    transverse_inertia : float
        I_t about O [kg m²].
    polar_inertia : float
        I_p [kg m²].
    pin_height : float
        z_pin [m].
    omega : float
        Spin ω [rad/s].
    bearings : tuple of ShaftBearing
        The journal bearings (two for a compressor; none gives the free rotor).
    unbalances : tuple of Unbalance
    films : FilmOptions
        Viscosity, film model, grid, Newton and scheme settings.
    """

    mass: float
    transverse_inertia: float
    polar_inertia: float
    pin_height: float
    omega: float
    bearings: tuple[ShaftBearing, ...]
    unbalances: tuple[Unbalance, ...]
    films: FilmOptions

    def __post_init__(self) -> None:
        for name in ("mass", "transverse_inertia"):
            v = getattr(self, name)
            if not np.isfinite(v) or v <= 0.0:
                raise InputError(f"crankshaft.{name}", v, "must be positive")
        if not np.isfinite(self.polar_inertia) or self.polar_inertia < 0.0:
            raise InputError("crankshaft.polar_inertia", self.polar_inertia,
                             "must not be negative")
        check_speed(self.omega, "operating.speed")
        object.__setattr__(self, "bearings", tuple(self.bearings))
        object.__setattr__(self, "unbalances", tuple(self.unbalances))

    @cached_property
    def body(self) -> FilmBody:
        """The assembled system (mass, gyroscopic matrix, bearing maps), built once."""
        m, it, ip = self.mass, self.transverse_inertia, self.polar_inertia
        gyro = np.zeros((4, 4))
        gyro[2, 3] = ip * self.omega
        gyro[3, 2] = -ip * self.omega
        sups = []
        for b in self.bearings:
            z = b.height
            # (x, y, α, β) at the bearing centre: x = X0 + z β, y = Y0 - z α.
            T = np.array([[1.0, 0.0, 0.0, z], [0.0, 1.0, -z, 0.0],
                          [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
            sups.append(Support(b.name, b.bearing, T, b.feed))
        return FilmBody(np.diag([m, m, it, it]), gyro, tuple(sups), self.omega, self.films)

    @cached_property
    def _unbalance(self) -> tuple[complex, complex]:
        # Σ m r ω² e^{iψ} and Σ z m r ω² e^{iψ}: the load at φ is their product with e^{iφ}.
        w2 = self.omega**2
        f = sum(u.mass_radius * w2 * np.exp(1j * u.angle) for u in self.unbalances)
        m = sum(u.height * u.mass_radius * w2 * np.exp(1j * u.angle) for u in self.unbalances)
        return complex(f), complex(m)

    def unbalance_load(self, phi: float) -> np.ndarray:
        """Generalised load (F_X, F_Y, M_X, M_Y about O) of the eccentric masses at φ [rad]."""
        f, m = self._unbalance
        rot = complex(np.cos(phi), np.sin(phi))
        fr, mr = f * rot, m * rot
        return np.array([fr.real, fr.imag, -mr.imag, mr.real])

    def pin_load(self, pin_force: np.ndarray) -> np.ndarray:
        """Generalised load of the crank-pin force S = (S_x, S_y) [N] at z_pin."""
        z = self.pin_height
        sx, sy = pin_force
        return np.array([sx, sy, -z * sy, z * sx])


def at_rest(params: CrankshaftParams) -> BodyState:
    """The shaft concentric in its bearings and at rest, at t = 0."""
    return BodyState.at_rest(4)


def step_crankshaft(params: CrankshaftParams, state: BodyState, dt: float,
                    pin_force: np.ndarray, warm: Warm = None,
                    ) -> tuple[BodyState, ShaftOutputs, tuple[FilmSolution, ...]]:
    """Advance the crankshaft by one implicit step.

    Parameters
    ----------
    params
        Shaft, bearings and options.
    state
        State at the start of the step (:func:`at_rest` to begin).
    dt : float
        Step [s]; the step ends at t = state.t + dt, crank angle ω t.
    pin_force : array_like, shape (2,)
        Crank-pin force on the shaft (S_x, S_y) at the end of the step [N].
    warm
        The ``warm`` returned by the previous step (None at the start).

    Returns
    -------
    state : BodyState
    outputs : ShaftOutputs
    warm : tuple of FilmSolution
        Pass to the next step.

    Raises
    ------
    FilmCollapseError
        A film thinned to ``films.collapse_fraction`` of its clearance (names the bearing,
        the crank angle [deg] and h_min [µm]).
    SolverError
        Newton did not converge (names the crank angle and the residual).
    """
    body = params.body
    phi = params.omega * (state.t + dt)
    pin = params.pin_load(np.asarray(pin_force, dtype=float))
    new, res, warm, _ = _advance(body, state, dt,
                                 lambda t: pin + params.unbalance_load(params.omega * t), warm)
    return new, outputs(params, new, res, phi), warm


#: Newton iterations of a retried shaft step, per iteration of a first try.
RETRY_NEWTON = 4
#: Substeps a shaft step is split into when its Newton stalls on the retry too, and how
#: many times a substep may be split again (2, then 4 substeps of the step).
SUBSTEPS, MAX_SPLITS = 2, 2


def _step(body, state, dt, q_ext, warm):
    """:func:`~crankfilm.dynamics.step.step`; a step whose Newton stalled (a film's split
    flipping between iterates, a contact setting in) gets a fresh start with RETRY_NEWTON
    times the iterations before the run gives up."""
    try:
        return step(body, state, dt, q_ext, warm)
    except NewtonStall:
        opt = body.options
        retry = dataclasses.replace(body, options=dataclasses.replace(
            opt, max_newton=RETRY_NEWTON * opt.max_newton))
        return step(retry, state, dt, q_ext, warm)


@dataclass(frozen=True, eq=False)
class _Part:
    """One accepted step (or substep) of a time interval: what its tangent needs."""

    before: BodyState
    after: BodyState
    result: StepResult
    dt: float
    carries: Warm


def _advance(body, state, dt, load_at, warm, depth: int = 0):
    """The body from ``state.t`` to ``state.t + dt``: one step (:func:`_step`), or where
    its Newton stalls even on the retry, :data:`SUBSTEPS` substeps of the same interval
    (each split again, down to ``SUBSTEPS**MAX_SPLITS``). A shorter step has a better
    predictor and a film nearer to linear over the Newton iterates: a split that cycles
    over a full step settles over a part of it. BDF2 takes the variable steps as they
    come (its step ratio), the next full step included.

    ``load_at(t)``: the generalised external load at time ``t``. Returns (state, the
    last (sub)step's result, warm, the :class:`_Part` of every (sub)step in order).
    """
    try:
        new, res, w = _step(body, state, dt, load_at(state.t + dt), warm)
        return new, res, w, [_Part(state, new, res, dt, warm)]
    except NewtonStall as stall:
        if depth >= MAX_SPLITS:
            raise NewtonStall(f"{stall}; also in {SUBSTEPS**MAX_SPLITS} substeps") from None
    parts: list[_Part] = []
    cur, w = state, warm
    for _ in range(SUBSTEPS):
        cur, res, w, more = _advance(body, cur, dt / SUBSTEPS, load_at, w, depth + 1)
        parts += more
    return cur, res, w, parts


def _pin_load_at(params: CrankshaftParams, pins: np.ndarray, i: int, dt: float):
    """The load at time t within step ``i`` of a revolution: the pin force linear between
    the ends of the step (``pins[i - 1]`` at its start, periodic), the unbalance exact."""
    start, end = params.pin_load(pins[i - 1]), params.pin_load(pins[i])

    def load_at(t: float) -> np.ndarray:
        w = t / dt - i
        return (1.0 - w) * start + w * end + params.unbalance_load(params.omega * t)

    return load_at


def shaft_cycle(params: CrankshaftParams, pins: np.ndarray, carry: tuple, tangent: bool = False):
    """Integrate one revolution from ``carry = (state at t = 0, warm)``.

    Returns
    -------
    carry : tuple
        (state, warm) at the end of the revolution.
    orbit : ndarray, shape (n, 2 n_b)
        Bearing-centre X_i/C_i, Y_i/C_i.
    cycle : ShaftCycle
    monodromy : ndarray or None
        With ``tangent``, ∂y_end/∂y_start over ``y = (q, v, q_prev, v_prev)`` (SI).
    """

    n = pins.shape[0]
    n_b = len(params.bearings)
    phi = 2.0 * np.pi * np.arange(1, n + 1) / n
    dt = 2.0 * np.pi / (params.omega * n)
    state, warm = carry
    # Time enters only through φ = ω t: restart each cycle at t = 0 so that every cycle
    # sees exactly the same crank angles.
    state = dataclasses.replace(state, t=0.0)
    rec = Recorder(n)
    mono = np.eye(4 * params.body.n) if tangent else None
    body = params.body
    jfo = body.options.cavitation == "jfo"
    ct = None
    for i in range(n):
        state, res, warm, parts = _advance(body, state, dt, _pin_load_at(params, pins, i, dt),
                                           warm)
        out = outputs(params, state, res, params.omega * state.t)
        rec.record(i, {k: getattr(out, k) for k in CYCLE_FIELDS})
        if out.theta is not None:
            rec.record(i, {"theta": out.theta})
        if out.contact_pressure is not None:
            rec.record(i, {"contact_pressure": out.contact_pressure})
        for p in parts if tangent else ():  # the pin loads are given: no state in them
            if jfo:
                if ct is None:
                    ct = ContentTangent.zero(len(body.supports), mono.shape[1],
                                             res.films[0].h.shape)
                mono, ct = jfo_step_tangent(body, p.before, p.after, p.result, p.dt, mono,
                                            p.carries, ct)
            else:
                mono = step_tangent(body, p.before, p.after, p.result, p.dt) @ mono
    if ct is not None:  # how the end content moves with the start: moved_content
        warm = tuple(dataclasses.replace(w, dtheta=d, dtheta_prev=dp)
                     for w, d, dp in zip(warm, ct.theta, ct.theta_prev, strict=True))
    cyc = rec.arrays
    orbit = cyc["eccentricity"][:, :, 0, :].reshape(n, 2 * n_b)
    shaft = ShaftCycle(crank_angle=phi % (2 * np.pi), pin_force=pins,
                       theta_change=theta_change(carry[1], warm), **cyc)
    return (state, warm), orbit, shaft, mono
