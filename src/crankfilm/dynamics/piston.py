"""Secondary motion of the ringless piston on its oil film (Theory, "Skirt film" and "Time
integration").

Coordinates on the skirt: θ from +Y around the piston, x′ from the piston top
downwards. The two degrees of freedom are the Y displacements of the skirt axis at the
top (e_t) and at the bottom (e_b); the film is ``h = C_p - e(x′) cos θ`` over the
engaged length ``0 ≤ x′ ≤ l_p(φ)``.

The skirt film is :mod:`crankfilm.film.skirt` (under jfo its content is state, carried
in the film solution from step to step: :mod:`crankfilm.film.skirt_jfo`).

Sign conventions of the outputs:

* ``friction`` F_f,X: axial viscous force on the piston, +X towards the head;
* power ``W = -F_f,X V_p`` ≥ 0;
* ``q_top``, ``q_bottom``: volume flow along +x′ (from the cylinder towards the
  crankcase) through the top edge and through the skirt boundary x′ = l_p. The leakage
  reported is the cycle mean of ``q_top``: oil carried past the piston top from the
  cylinder side towards the crankcase (positive), equal to minus the flow *into the
  cylinder*. Under reynolds and gumbel each is the flow through the ring of faces next to
  its edge plus the source of the half cells between (conserved, second order:
  :func:`crankfilm.film.skirt_flows.edge_flows`); under jfo the balance's own flows through
  the first and last rings of faces, half a cell inside the edges.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from crankfilm.constants import MIN_FILM_PARAMETER
from crankfilm.dynamics.piston_newton import (
    film_stiffness,
    newton,
    step_tangent,
    trust_newton,
)
from crankfilm.dynamics.piston_state import CycleInputs, PistonState, PistonStep
from crankfilm.dynamics.recorder import Recorder
from crankfilm.errors import FilmCollapse, SolverError
from crankfilm.film.reynolds import FilmSolution
from crankfilm.film.skirt import (
    PistonFilm,
    PistonParams,
    eccentricity_at,
    skirt_film,
)
from crankfilm.film.skirt_flows import with_flows
from crankfilm.film.skirt_jfo import carry
from crankfilm.film.skirt_stiffness import with_stiffness
from crankfilm.film.skirt_tangent import content_step_tangent
from crankfilm.mechanism import kinematics
from crankfilm.mechanism.gas import CylinderPressure
from crankfilm.mechanism.loads import Mechanism, mechanism_loads

__all__ = ["CycleInputs", "PistonFilm", "PistonParams", "PistonRun", "PistonState",
           "PistonStep", "cycle_inputs", "eccentricity_at", "piston_cycle", "skirt_film",
           "step_piston", "step_tangent"]


#: Newton tolerance of a step: the residual of the equation of motion relative to the
#: loads in play (:func:`crankfilm.dynamics.piston_newton.newton`).
STEP_TOLERANCE = 1e-7


def step_piston(par: PistonParams, state: PistonState, k: int, inputs: CycleInputs, dt: float,
                warm: FilmSolution | None, newton_tol: float = STEP_TOLERANCE,
                max_newton: int = 25,
                guess: np.ndarray | None = None) -> tuple[PistonState, PistonStep]:
    """Advance the piston over one step to ``inputs.phi[k]`` by backward Euler.

    Newton on the end velocities ``v``: ``M (v - v_n)/dt = G(q_n + dt v, v)``, with the
    film damping ∂G/∂v from the unit-velocity pressure fields (exact for the cavitation
    set), the friction's feedback into the pin force, and the film stiffness of the end
    of the last step (``state.stiffness``) in the Newton matrix. Under reynolds and
    gumbel a correction whose residual is within ``ACCEPT`` times the tolerance is
    accepted without a further film solve (:mod:`crankfilm.dynamics.piston_newton`).
    ``guess`` replaces the linear predictor of the end velocities (e.g. a neighbouring
    revolution's, moved along its tangent).
    """
    where = f"piston at crank angle {np.degrees(inputs.phi[k]) % 360:.1f} deg"
    # Linear predictor: the quasi-static piston's velocity changes smoothly step to step.
    if guess is not None:
        v0 = np.array(guess, dtype=float)
    else:
        v0 = state.v + state.dv if state.dv is not None else state.v.copy()
    # Under jfo the film is only piecewise smooth in v (a partly filled film carries no
    # load until it fills): if plain Newton fails, Newton with a line search, then a
    # trust-region (dogleg) Newton on the exact matrix.
    modes = ("plain", "search", "dogleg") if par.cavitation == "jfo" else ("plain",)
    for mode in modes:
        try:
            solve = trust_newton if mode == "dogleg" else newton
            q, v, film, T, it = solve(par, state, k, inputs, dt, warm, v0, newton_tol,
                                      max_newton, mode, where)
            break
        except SolverError as exc:
            if mode == modes[-1]:
                raise exc from None
    if film.contact is not None:
        if film.contact.min_parameter <= MIN_FILM_PARAMETER:
            raise FilmCollapse(f"{where}: rough skirt pressed through the bore, h_min/sigma = "
                              f"{film.contact.min_parameter:.3f} (limit "
                              f"{MIN_FILM_PARAMETER:g})")
    elif film.min_film <= par.collapse_fraction * par.clearance:
        raise FilmCollapse(f"{where}: piston film collapse, h_min = {film.min_film * 1e6:.3f} um")
    S = inputs.S0[k] + film.friction * inputs.dS[k]
    film = with_flows(par, film, inputs.v_p[k])  # the accepted film's leakage
    return PistonState(q, v, v - state.v), PistonStep(film, T, S, it)


def cycle_inputs(mech: Mechanism, pressure: CylinderPressure, skirt_length: float,
                 bore_length: float, steps: int) -> CycleInputs:
    """Per-step kinematics, gas pressure and friction-free pin loads for one cycle.

    Parameters
    ----------
    mech
        The mechanism.
    pressure
        Its cylinder pressure.
    skirt_length, bore_length
        Skirt length L_p and bore length L_c [m] (they give the engaged length l_p).
    steps
        Time steps per revolution; the inputs are at the end of each step.
    """
    phi = 2 * np.pi * np.arange(1, steps + 1) / steps
    mo = kinematics.motion(phi, mech.crank)
    p_cyl = pressure.p(phi)
    l0 = mechanism_loads(phi, p_cyl, mech, 0.0, mo)
    l1 = mechanism_loads(phi, p_cyl, mech, 1.0, mo)
    T0 = np.stack([l0.T_x, l0.T_y], axis=-1)
    S0 = np.stack([l0.S_x, l0.S_y], axis=-1)
    return CycleInputs(
        phi=phi, v_p=mo.v_P,
        l_p=kinematics.engaged_length(phi, mech.crank, skirt_length, bore_length),
        p_top=p_cyl - mech.case_pressure,
        T0=T0, dT=np.stack([l1.T_x, l1.T_y], axis=-1) - T0,
        S0=S0, dS=np.stack([l1.S_x, l1.S_y], axis=-1) - S0,
    )


#: Names of the per-step outputs collected over a cycle.
OUTPUTS = ("e_top", "e_pin", "e_boundary", "e_bottom", "e_t_dot", "e_b_dot", "min_film",
           "min_film_at", "friction", "power", "q_top", "q_bottom", "force", "moment",
           "max_pressure", "T_x", "T_y", "S_x", "S_y", "l_p", "v_p", "p_top",
           "contact_force", "contact_moment", "boundary_friction", "boundary_power",
           "min_film_parameter")


@dataclass(frozen=True)
class PistonRun:
    """A periodic piston run: the orbit's outputs, its stability and how it was found.

    Attributes
    ----------
    phi : ndarray
        Crank angles of the steps [rad].
    outputs : dict
        Per-step outputs over the periodic orbit (names in :data:`OUTPUTS`).
    history : ndarray, shape (steps x revolutions, 2)
        (e_top, e_bottom) / C_p over every revolution integrated: the first from rest,
        then one per Newton iterate.
    cycles : int
        Revolutions integrated.
    converged : bool
        An attracting periodic orbit was found.
    change : float
        ``max |P(x) - x|`` of the reported orbit [C_p; velocities / (ω C_p)].
    params : PistonParams
    restarts : tuple of int
        Revolutions after which the solver set a new start (Newton steps).
    multipliers : ndarray of complex
        Floquet multipliers of the reported orbit, largest magnitude first.
    monodromy : ndarray, shape (4, 4)
        ∂P/∂x over the state (e_t, e_b)/C_p, (ė_t, ė_b)/(ω C_p).
    repelling : tuple of float
        Largest multiplier magnitude of each repelling periodic orbit passed on the way.
    message : str
        How the orbit was found.
    """

    phi: np.ndarray
    outputs: dict
    history: np.ndarray
    cycles: int
    converged: bool
    change: float
    params: PistonParams
    restarts: tuple = ()
    multipliers: np.ndarray = field(default_factory=lambda: np.full(4, np.nan))
    monodromy: np.ndarray = field(default_factory=lambda: np.full((4, 4), np.nan))
    repelling: tuple = ()
    message: str = ""

    @property
    def max_multiplier(self) -> float:
        """Largest Floquet multiplier magnitude (below 1: the orbit attracts)."""
        return float(np.abs(self.multipliers[0]))

    @property
    def power(self) -> float:
        """Cycle-mean friction power [W]."""
        return float(np.mean(self.outputs["power"]))

    @property
    def leakage(self) -> float:
        """Cycle-mean flow past the top edge, cylinder → crankcase [m³/s]."""
        return float(np.mean(self.outputs["q_top"]))

    @property
    def max_eccentricity_ratio(self) -> float:
        """Largest ``|e|`` / C_p over the skirt in the bore in the converged cycle.

        ``e`` is linear along the skirt, so the largest is at an end of the engaged
        length: the top or the boundary x′ = l_p (the bottom while the skirt is wholly in
        the bore); the part of the skirt outside the bore has no film and no wall to meet.
        """
        o = self.outputs
        return float(max(np.abs(o["e_top"]).max(), np.abs(o["e_boundary"]).max())
                     / self.params.clearance)

    @property
    def min_film(self) -> float:
        """Smallest film over the converged cycle [m]."""
        return float(np.min(self.outputs["min_film"]))

    @property
    def contact_power(self) -> float:
        """Cycle-mean boundary (asperity) friction power [W], part of :attr:`power`."""
        return float(np.mean(self.outputs["boundary_power"]))

    @property
    def max_contact_force(self) -> float:
        """Largest lateral asperity force over the cycle, ``max |contact_force|`` [N]."""
        return float(np.abs(self.outputs["contact_force"]).max())

    @property
    def contact_fraction(self) -> float:
        """Share of the steps whose asperity force exceeds 1 % of the lateral load,
        ``|F_c| > 0.01 (|F_h| + |F_c|)`` [-]."""
        fc, fh = np.abs(self.outputs["contact_force"]), np.abs(self.outputs["force"])
        return float(np.mean(fc > 0.01 * (fh + fc)))

    @property
    def min_film_parameter(self) -> float | None:
        """Smallest h/σ over the cycle [-]; None for smooth surfaces."""
        h = self.outputs["min_film_parameter"]
        return None if np.isnan(h).all() else float(np.nanmin(h))


def piston_cycle(par: PistonParams, inputs: CycleInputs, state: PistonState,
                 warm: FilmSolution | None = None, tangent: bool = False,
                 guess: np.ndarray | None = None, newton_tol: float = STEP_TOLERANCE):
    """Integrate one revolution.

    ``guess`` (steps, 2), if given, is each step's predicted end velocity [m/s];
    ``newton_tol`` each step's Newton tolerance (:func:`step_piston`).

    Returns
    -------
    carry : tuple
        (state, warm) at the end, to start the next revolution from.
    orbit : ndarray, shape (steps, 2)
        (e_top, e_bottom) / C_p.
    out : dict
        Per-step outputs (names in :data:`OUTPUTS` and ``cavitated_share``, the cavitated
        share of the engaged film area [-]); under jfo also ``theta`` (steps, n_theta,
        n_axial + 1), the film fraction on the grid [-], ``content`` (steps,), the oil in
        the film [m³], ``q_swept`` (steps,), the oil the moving bore end adds [m³/s]
        (:mod:`crankfilm.film.skirt_jfo`), and ``theta_start``, θ at the start; with
        ``tangent``, also ``"monodromy"``, ∂(end state)/∂(start state) in
        :func:`piston_vector` units (under jfo at a fixed start content, the content's
        tangent carried step to step), and ``"tangents"`` (steps, 4, 4), SI.
    """
    n = inputs.phi.size
    dt = 2 * np.pi / par.omega / n
    rec = Recorder(n)
    phi_t = np.eye(4)
    tangents = np.empty((n, 4, 4)) if tangent else None
    jfo = par.cavitation == "jfo"
    theta_start = getattr(warm, "theta", None) if jfo else None
    theta_t = l_prev = None  # under jfo, ∂θ/∂(start state) on the last step's nodes
    for k in range(n):
        start = state
        state, st = step_piston(par, start, k, inputs, dt, warm, newton_tol,
                                guess=None if guess is None else guess[k])
        warm = st.film.solution
        stiff = None
        if not jfo:  # the film's stiffness, for the tangent and the next step's Newton
            stiff = with_stiffness(par, st.film, inputs.v_p[k], "piston")
            kq, fq = film_stiffness(stiff)
            state = dataclasses.replace(state, stiffness=kq, friction_q=fq)
        rec.record(k, step_outputs(k, par, inputs, state, st))
        if jfo:
            rec.record(k, {"theta": warm.theta, "content": warm.volume,
                           "q_swept": st.film.swept})
        if tangent:
            if jfo:  # the content's tangent is carried to this step's nodes
                dirs = (np.zeros((4,) + warm.theta.shape) if theta_t is None
                        else carry(theta_t, l_prev, st.film.geometry.x))
                phi_t, theta_t = content_step_tangent(par, st.film, inputs.v_p[k],
                                                      inputs.dT[k][1], dt, phi_t, dirs)
                l_prev = warm.l_p
            else:
                phi_t = step_tangent(par, st, k, inputs, dt, stiff) @ phi_t
            tangents[k] = phi_t
    out = rec.arrays
    if jfo:
        shape = out["theta"].shape[1:]
        ok = theta_start is not None and theta_start.shape == shape
        out["theta_start"] = theta_start if ok else np.ones(shape)
    if tangent:
        out["tangents"] = tangents
        d = np.r_[1.0, 1.0, 1.0 / par.omega, 1.0 / par.omega]
        out["monodromy"] = (d[:, None] * phi_t) / d[None, :]
    orbit = np.stack([out["e_top"], out["e_bottom"]], axis=-1) / par.clearance
    return (state, warm), orbit, out


def step_outputs(k: int, par: PistonParams, inputs: CycleInputs, state: PistonState,
                 st: PistonStep) -> dict[str, float]:
    """The outputs of step ``k`` by name (:data:`OUTPUTS`)."""
    lp = inputs.l_p[k]
    e = eccentricity_at(state.q, np.array([0.0, par.pin, lp, par.skirt_length]),
                        par.skirt_length)
    f = st.film
    c = f.contact
    rough = ((0.0, 0.0, 0.0, 0.0, np.nan) if c is None else
             (c.force, c.moment, c.friction, -c.friction * inputs.v_p[k], c.min_parameter))
    vals = (e[0], e[1], e[2], e[3], state.v[0], state.v[1], f.min_film, f.min_film_at,
            f.friction, -f.friction * inputs.v_p[k], f.q_top, f.q_bottom, f.force,
            f.moment, f.max_pressure, st.T[0], st.T[1], st.S[0], st.S[1], lp,
            inputs.v_p[k], inputs.p_top[k], *rough)
    out = {**dict(zip(OUTPUTS, (float(v) for v in vals), strict=True)),
           "cavitated_share": f.cavitated_share}
    if c is not None:
        out["contact_pressure"] = f.geometry.rough.p_c
    return out


def piston_vector(par: PistonParams, st: PistonState) -> np.ndarray:
    """Piston state as fractions of C_p (velocities divided by ω)."""
    return np.concatenate([st.q, st.v / par.omega]) / par.clearance


def piston_from_vector(par: PistonParams, x: np.ndarray) -> PistonState:
    """Inverse of :func:`piston_vector` (no predictor history)."""
    x = x * par.clearance
    return PistonState(x[:2], x[2:] * par.omega)
