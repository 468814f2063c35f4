"""Secondary motion of the ringless piston on its oil film (DESIGN.md §4, §8).

Coordinates on the skirt: θ from +Y around the piston, x′ from the piston top
downwards. The two degrees of freedom are the Y displacements of the skirt axis at the
top (e_t) and at the bottom (e_b); the film is ``h = C_p - e(x′) cos θ`` over the
engaged length ``0 ≤ x′ ≤ l_p(φ)``.

The film is solved by the same Reynolds kernel as the journal bearings (axial
direction = x′, edge pressures p_cyl - p_case at the top and 0 at the bottom), with the
sliding (Couette) term of the bore wall moving at +V_p along x′.

Sign conventions of the outputs:

* ``friction`` F_f,X: axial viscous force on the piston, +X towards the head;
* power ``W = -F_f,X V_p`` ≥ 0;
* ``q_top``, ``q_bottom``: volume flow along +x′ (from the cylinder towards the
  crankcase) through the top edge and through the skirt boundary x′ = l_p. The leakage
  reported is the cycle mean of ``q_top``: oil carried past the piston top from the
  cylinder side towards the crankcase (positive), equal to minus the flow *into the
  cylinder*.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crankfilm import reynolds
from crankfilm.errors import SolverError
from crankfilm.film import Grid
from crankfilm.periodic import Anderson, march_to_periodic
from crankfilm.reynolds import FilmProblem, FilmSolution


@dataclass(frozen=True)
class PistonParams:
    """Constants of the piston model for one case, SI.

    Attributes
    ----------
    radius, skirt_length, clearance : float
        R_p, L_p, C_p [m].
    mass, inertia : float
        m_p [kg], I_p about the centre of mass [kg m²].
    com, pin : float
        a_g, a_pin below the top [m].
    viscosity : float
        μ [Pa s].
    omega : float
        Shaft speed [rad/s].
    grid : Grid
        Skirt grid (circumferential x axial intervals over the engaged length).
    cavitation : str
        ``"reynolds"`` or ``"gumbel"``.
    collapse_fraction : float
        h_min / C_p at which the run stops with film collapse.
    """

    radius: float
    skirt_length: float
    clearance: float
    mass: float
    inertia: float
    com: float
    pin: float
    viscosity: float
    omega: float
    grid: Grid
    cavitation: str = "reynolds"
    collapse_fraction: float = 0.02

    @property
    def mass_matrix(self) -> np.ndarray:
        """M in ``M (ë_t, ë_b) = (F_lateral, M_tilt)`` [kg, kg m]."""
        L, a = self.skirt_length, self.com
        return np.array([[self.mass * (1 - a / L), self.mass * a / L],
                         [-self.inertia / L, self.inertia / L]])


@dataclass(frozen=True)
class CycleInputs:
    """Everything the piston needs per time step that does not depend on its own motion.

    Arrays over the steps of one cycle (crank angles ``phi``, at the end of each step).
    ``T = T0 + F_f,X * dT`` because the mechanism loads are linear in the friction force.
    """

    phi: np.ndarray
    v_p: np.ndarray
    l_p: np.ndarray
    p_top: np.ndarray
    T0: np.ndarray
    dT: np.ndarray
    S0: np.ndarray
    dS: np.ndarray


@dataclass(frozen=True)
class PistonState:
    """Position (e_t, e_b) [m] and velocity [m/s] of the skirt axis.

    ``dv`` is the velocity change of the last step, used only to predict the next one.
    """

    q: np.ndarray
    v: np.ndarray
    dv: np.ndarray | None = None

    @classmethod
    def at_rest(cls) -> PistonState:
        """Concentric and at rest (the start of the paper's procedure)."""
        return cls(np.zeros(2), np.zeros(2))


@dataclass(frozen=True)
class PistonFilm:
    """Film of the skirt at one instant and its loads on the piston.

    Attributes
    ----------
    solution : FilmSolution
    force : float
        Lateral film force F_h [N].
    moment : float
        Film moment about the centre of mass, pressure M_h plus friction M_f [N m].
    jacobian : ndarray, shape (2, 2)
        ∂(F_h, M_h + M_f)/∂(ė_t, ė_b) on the fixed cavitation set.
    friction : float
        F_f,X [N].
    q_top, q_bottom : float
        Flows along +x′ at x′ = 0 and x′ = l_p [m³/s].
    min_film : float
        Smallest film over the engaged length [m].
    min_film_at : float
        x′ of that minimum [m].
    max_pressure : float
        Peak film pressure (gauge) [Pa].
    """

    solution: FilmSolution
    force: float
    moment: float
    jacobian: np.ndarray
    friction: float
    q_top: float
    q_bottom: float
    min_film: float
    min_film_at: float
    max_pressure: float


def eccentricity_at(q: np.ndarray, x: float | np.ndarray, skirt_length: float):
    """Skirt-axis displacement e(x′) = e_t + (e_b - e_t) x′/L_p [m]."""
    return q[..., 0] + (q[..., 1] - q[..., 0]) * np.asarray(x) / skirt_length


def skirt_film(par: PistonParams, q: np.ndarray, v: np.ndarray, v_p: float, l_p: float,
               p_top: float, warm: FilmSolution | None = None,
               where: str = "piston") -> PistonFilm:
    """Solve the skirt film and integrate its loads.

    Parameters
    ----------
    par
        Piston constants.
    q, v : ndarray, shape (2,)
        (e_t, e_b) [m] and their rates [m/s].
    v_p : float
        Piston axial velocity V_p [m/s].
    l_p : float
        Engaged length [m].
    p_top : float
        Gauge pressure at the top edge, p_cyl - p_case [Pa].
    """
    g = par.grid
    R, L, C, mu = par.radius, par.skirt_length, par.clearance, par.viscosity
    th = g.theta
    dth = g.dtheta
    x = g.s * l_p
    dx = l_p / g.n_axial
    xf = g.s_face * l_p
    cos_n, cos_f = np.cos(th)[:, None], np.cos(g.theta_face)[:, None]
    tilt = (q[1] - q[0]) / L
    h = C - (q[0] + tilt * x)[None, :] * cos_n
    h_min = float(h.min())
    if h_min <= par.collapse_fraction * C:
        i, j = np.unravel_index(np.argmin(h), h.shape)
        raise SolverError(
            f"{where}: piston film collapse, h_min = {h_min * 1e6:.3f} um at x' = "
            f"{x[j] * 1e3:.2f} mm below the top, theta = {np.degrees(th[i]):.0f} deg from +Y "
            f"(limit {par.collapse_fraction:g} C_p)")
    h_tf = C - (q[0] + tilt * x)[None, :] * cos_f
    h_af = C - (q[0] + tilt * xf)[None, :] * cos_n
    gt = h_tf**3 / (R * dth) ** 2
    ga = h_af**3 / dx**2
    f = np.empty((3, g.n_theta, g.n_axial + 1))
    f[1] = -12.0 * mu * (1.0 - x / L)[None, :] * cos_n
    f[2] = -12.0 * mu * (x / L)[None, :] * cos_n
    f[0] = 6.0 * mu * v_p * (-tilt * cos_n) + v[0] * f[1] + v[1] * f[2]
    n_t = g.n_theta
    prob = FilmProblem(gt=gt, ga=ga, f=f, p_lo=np.full(n_t, p_top), p_hi=np.zeros(n_t),
                       held=np.zeros((n_t, g.n_axial - 1), dtype=bool))
    sol = reynolds.solve(prob, par.cavitation, warm=warm, where=where)
    return _skirt_loads(par, sol, h, x, dx, v_p, l_p, h_min)


def _skirt_loads(par, sol, h, x, dx, v_p, l_p, h_min) -> PistonFilm:
    R, mu, a_g = par.radius, par.viscosity, par.com
    dth = par.grid.dtheta
    cos_n = np.cos(par.grid.theta)
    w = np.full(x.size, dx)
    w[0] = w[-1] = 0.5 * dx
    fields = np.concatenate([sol.p[None], sol.dp])  # (3, n_t, n_x)
    col = fields @ w
    colm = fields @ (w * (x - a_g))
    force = -R * dth * (col @ cos_n)
    m_h = -R * dth * (colm @ cos_n)
    dpdx = np.gradient(fields, dx, axis=2)
    # τ = μ V_p / h - (h/2) ∂p/∂x′ along +x′; only its pressure part depends on ė.
    tau_p = -0.5 * h[None] * dpdx
    m_f_p = -R**2 * dth * ((tau_p @ w) @ cos_n)
    tau0 = mu * v_p / h + tau_p[0]
    friction = float(-R * dth * (tau0 @ w).sum())
    m_f_couette = float(-R**2 * dth * (((mu * v_p / h) @ w) @ cos_n))
    moment = m_h + m_f_p
    moment[0] += m_f_couette
    flux = v_p * h / 2.0 - h**3 / (12.0 * mu) * dpdx[0]
    q_edges = R * dth * flux.sum(axis=0)
    j = int(np.argmin(h.min(axis=0)))
    return PistonFilm(
        solution=sol, force=float(force[0]), moment=float(moment[0]),
        jacobian=np.array([force[1:], moment[1:]]), friction=friction,
        q_top=float(q_edges[0]), q_bottom=float(q_edges[-1]), min_film=h_min,
        min_film_at=float(x[j]), max_pressure=float(sol.p.max()),
    )


@dataclass(frozen=True)
class PistonStep:
    """Outputs of one time step (at its end)."""

    film: PistonFilm
    T: np.ndarray
    S: np.ndarray
    newton_iterations: int


def step_piston(par: PistonParams, state: PistonState, k: int, inputs: CycleInputs, dt: float,
                warm: FilmSolution | None, newton_tol: float = 1e-7,
                max_newton: int = 25) -> tuple[PistonState, PistonStep]:
    """Advance the piston over one step to ``inputs.phi[k]`` by backward Euler.

    Newton on the end velocities ``v``: ``M (v - v_n)/dt = G(q_n + dt v, v)``, with the
    film damping ∂G/∂v from the unit-velocity pressure fields (exact for the cavitation
    set) and the film stiffness neglected in the Newton matrix (``dt K`` is of order
    1e-2 of the damping at one degree per step). The friction force is fed back into
    the pin force at every iteration.
    """
    M = par.mass_matrix
    lever = par.pin - par.com
    phi = inputs.phi[k]
    where = f"piston at crank angle {np.degrees(phi) % 360:.1f} deg"
    # Linear predictor: the quasi-static piston's velocity changes smoothly step to step.
    v = state.v + state.dv if state.dv is not None else state.v.copy()
    # Fallback for a step that reaches the wall: halve back towards the last admissible
    # iterate (standing still, q = q_n, is admissible to begin with).
    v_prev = np.zeros(2)
    film = None
    for it in range(1, max_newton + 1):  # noqa: B007 (it is reported)
        q = state.q + dt * v
        # A Newton step that would push the skirt through the wall is shortened.
        film = _film_or_none(par, q, v, inputs, k, warm, where)
        back = 0
        while film is None:
            back += 1
            if back > 30:
                raise SolverError(f"{where}: piston film collapse (no admissible position "
                                  f"found, |e| -> C_p)")
            v = 0.5 * (v + v_prev)
            q = state.q + dt * v
            film = _film_or_none(par, q, v, inputs, k, warm, where)
        warm = film.solution
        T = inputs.T0[k] + film.friction * inputs.dT[k]
        G = np.array([film.force + T[1], film.moment + lever * T[1]])
        r = M @ (v - state.v) / dt - G
        # Relative to the loads in play (the pin force), so a nearly unloaded piston at
        # rest converges too.
        scale = np.abs(G).max() + np.abs(T).max() + np.abs(M @ (v - state.v) / dt).max()
        if np.abs(r).max() <= newton_tol * scale:
            break
        J = M / dt - film.jacobian
        v_prev = v
        v = v - np.linalg.solve(J, r)
    else:
        raise SolverError(f"{where}: Newton on the piston velocities did not converge "
                          f"(residual {np.abs(r).max():.3g} N)")
    if film.min_film <= par.collapse_fraction * par.clearance:
        raise SolverError(f"{where}: piston film collapse, h_min = {film.min_film * 1e6:.3f} um")
    S = inputs.S0[k] + film.friction * inputs.dS[k]
    return PistonState(q, v, v - state.v), PistonStep(film, T, S, it)


def _film_or_none(par, q, v, inputs, k, warm, where):
    lp = inputs.l_p[k]
    e = np.abs(eccentricity_at(q, np.array([0.0, lp]), par.skirt_length))
    if e.max() >= (1.0 - par.collapse_fraction) * par.clearance:
        return None
    return skirt_film(par, q, v, inputs.v_p[k], lp, inputs.p_top[k], warm, where)


def cycle_inputs(case, steps: int) -> CycleInputs:
    """Per-step kinematics, gas pressure and friction-free pin loads for one cycle."""
    from crankfilm import kinematics
    from crankfilm.gas import cylinder_pressure
    from crankfilm.mechanism import mechanism_loads

    phi = 2 * np.pi * np.arange(1, steps + 1) / steps
    mo = kinematics.motion(phi, case)
    p_cyl = cylinder_pressure(case).p(phi)
    l0 = mechanism_loads(phi, p_cyl, case, 0.0, mo)
    l1 = mechanism_loads(phi, p_cyl, case, 1.0, mo)
    T0 = np.stack([l0.T_x, l0.T_y], axis=-1)
    S0 = np.stack([l0.S_x, l0.S_y], axis=-1)
    return CycleInputs(
        phi=phi, v_p=mo.v_P, l_p=kinematics.engaged_length(phi, case),
        p_top=p_cyl - case.operating.case_pressure,
        T0=T0, dT=np.stack([l1.T_x, l1.T_y], axis=-1) - T0,
        S0=S0, dS=np.stack([l1.S_x, l1.S_y], axis=-1) - S0,
    )


def params_from_case(case) -> PistonParams:
    """:class:`PistonParams` of a :class:`crankfilm.case.Case`."""
    p, n = case.piston, case.numerics
    return PistonParams(
        radius=p.radius, skirt_length=p.skirt_length, clearance=p.clearance, mass=p.mass,
        inertia=p.inertia, com=p.com_below_top, pin=p.pin_below_top,
        viscosity=case.oil.viscosity, omega=case.operating.speed,
        grid=Grid(*n.piston_grid), cavitation=n.cavitation,
        collapse_fraction=n.collapse_fraction,
    )


#: Names of the per-step outputs collected over a cycle.
OUTPUTS = ("e_top", "e_pin", "e_boundary", "e_bottom", "e_t_dot", "e_b_dot", "min_film",
           "min_film_at", "friction", "power", "q_top", "q_bottom", "force", "moment",
           "max_pressure", "T_x", "T_y", "S_x", "S_y", "l_p", "v_p", "p_top")


@dataclass(frozen=True)
class PistonRun:
    """A periodic piston run: the converged cycle's outputs and the history from rest."""

    phi: np.ndarray
    outputs: dict
    history: np.ndarray
    cycles: int
    converged: bool
    change: float
    params: PistonParams
    extrapolated: tuple = ()
    unstable: bool = False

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
        """Largest |e| / C_p over the skirt (top and bottom) in the converged cycle."""
        o = self.outputs
        return float(max(np.abs(o["e_top"]).max(), np.abs(o["e_bottom"]).max())
                     / self.params.clearance)

    @property
    def min_film(self) -> float:
        """Smallest film over the converged cycle [m]."""
        return float(np.min(self.outputs["min_film"]))


def piston_cycle(par: PistonParams, inputs: CycleInputs, state: PistonState,
                 warm: FilmSolution | None = None):
    """Integrate one revolution; return (state, warm), per-step outputs, orbit / C_p."""
    n = inputs.phi.size
    dt = 2 * np.pi / par.omega / n
    out = {k: np.empty(n) for k in OUTPUTS}
    for k in range(n):
        state, st = step_piston(par, state, k, inputs, dt, warm)
        warm = st.film.solution
        record_step(out, k, par, inputs, state, st)
    orbit = np.stack([out["e_top"], out["e_bottom"]], axis=-1) / par.clearance
    return (state, warm), orbit, out


def record_step(out: dict, k: int, par: PistonParams, inputs: CycleInputs, state: PistonState,
                st: PistonStep) -> None:
    """Write the outputs of step ``k`` (names in :data:`OUTPUTS`) into ``out``."""
    lp = inputs.l_p[k]
    e = eccentricity_at(state.q, np.array([0.0, par.pin, lp, par.skirt_length]),
                        par.skirt_length)
    f = st.film
    vals = (e[0], e[1], e[2], e[3], state.v[0], state.v[1], f.min_film, f.min_film_at,
            f.friction, -f.friction * inputs.v_p[k], f.q_top, f.q_bottom, f.force,
            f.moment, f.max_pressure, st.T[0], st.T[1], st.S[0], st.S[1], lp,
            inputs.v_p[k], inputs.p_top[k])
    for name, val in zip(OUTPUTS, vals, strict=True):
        out[name][k] = val


def piston_vector(par: PistonParams, st: PistonState) -> np.ndarray:
    """Piston state as fractions of C_p (velocities divided by ω)."""
    return np.concatenate([st.q, st.v / par.omega]) / par.clearance


def piston_from_vector(par: PistonParams, x: np.ndarray) -> PistonState:
    """Inverse of :func:`piston_vector` (no predictor history)."""
    x = x * par.clearance
    return PistonState(x[:2], x[2:] * par.omega)


def piston_accelerator(par: PistonParams) -> Anderson:
    """Anderson acceleration of the piston's cycle map.

    The lateral position has a slow mode (weak film stiffness against strong squeeze
    damping): plain marching may take hundreds of cycles to walk to the periodic orbit.
    """
    return Anderson(lambda st: piston_vector(par, st[0]),
                    lambda x, st: (piston_from_vector(par, x), st[1]))


def run_piston(case, progress=None) -> PistonRun:
    """The piston alone on the mechanism of ``case``, marched to its periodic orbit.

    Parameters
    ----------
    case : crankfilm.case.Case
    progress : callable, optional
        ``progress(cycle, change)`` after each cycle.
    """
    par = params_from_case(case)
    n = case.numerics
    inputs = cycle_inputs(case, n.steps_per_cycle)

    def one(st):
        return piston_cycle(par, inputs, *st)

    run = march_to_periodic(one, (PistonState.at_rest(), None), n.orbit_tolerance,
                            n.max_cycles, on_cycle=progress, accelerate=piston_accelerator(par))
    hist = np.concatenate(run.orbits, axis=0)
    return PistonRun(inputs.phi, run.extra, hist, run.cycles, run.converged, run.change, par,
                     run.extrapolated, run.unstable)
