"""The oil film between the piston skirt and the bore (Theory, "Skirt film").

Coordinates on the skirt: θ from +Y around the piston, x′ from the piston top downwards.
The skirt axis is displaced laterally by ``e(x′) = e_t + (e_b - e_t) x′/L_p`` and the film
is ``h = C_p - e(x′) cos θ`` over the engaged length ``0 ≤ x′ ≤ l_p(φ)``.

The film is solved by the same Reynolds kernel as the journal bearings (axial direction
= x′, edge pressures p_cyl - p_case at the top and 0 at the bottom), with the sliding
(Couette) term of the bore wall moving at +V_p along x′. Besides the loads, a solve gives
their exact derivatives on its cavitation set: per unit of the velocities (ė_t, ė_b) from
the unit fields of the same factorisation, and, on request, per unit of the positions
(e_t, e_b) by back-substitutions on its factor (:mod:`crankfilm.film.skirt_stiffness`).

Under ``cavitation = "jfo"`` the film is mass-conserving and its content is state: each
solve is one backward-Euler step from the previous step's content
(:mod:`crankfilm.film.skirt_jfo`; its exact step derivatives, content included, in
:mod:`crankfilm.film.skirt_tangent`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crankfilm.constants import CAVITATION_MODELS, COLLAPSE_FRACTION, MIN_FILM_PARAMETER
from crankfilm.errors import InputError, SolverError
from crankfilm.film import _skirt_kernels as _k
from crankfilm.film import reynolds, skirt_jfo, skirt_rough
from crankfilm.film.jfo import JFOTerms
from crankfilm.film.journal import Grid
from crankfilm.film.reynolds import FilmFactor, FilmProblem, FilmSolution
from crankfilm.film.rough.profile import SkirtProfile
from crankfilm.film.rough.surface import Roughness, is_rough
from crankfilm.film.skirt_flows import edge_flows
from crankfilm.film.skirt_geometry import (
    _Geometry,
    _geometry,
    cosines,
    eccentricity_at,  # noqa: F401 (re-exported: crankfilm.dynamics.piston)
)
from crankfilm.film.skirt_rough import ContactLoads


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
        ``"reynolds"``, ``"gumbel"`` or ``"jfo"`` (mass-conserving, the film content
        carried step to step: :mod:`crankfilm.film.skirt_jfo`).
    collapse_fraction : float
        h_min / C_p at which the run stops with film collapse.
    wall_film : float or None
        Oil layer left on the bore wall that feeds the skirt film under ``"jfo"`` [m];
        None: fully flooded.
    surface : Roughness or None
        The skirt and bore surfaces (asperity contact, rough-film flow, boundary
        friction); None: smooth surfaces, the smooth film exactly.
    profile : SkirtProfile or None
        Barrel, taper and ovality of the skirt; None: the straight cylinder.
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
    collapse_fraction: float = COLLAPSE_FRACTION
    wall_film: float | None = None
    surface: Roughness | None = None
    profile: SkirtProfile | None = None

    def __post_init__(self) -> None:
        if self.cavitation not in CAVITATION_MODELS:
            raise InputError("cavitation", self.cavitation,
                             f"must be one of {', '.join(CAVITATION_MODELS)}")
        w = self.wall_film
        try:
            ok = w is None or (not isinstance(w, bool) and np.isfinite(float(w)) and w >= 0.0)
        except (TypeError, ValueError):
            ok = False
        if not ok:
            raise InputError("wall_film", w, "must be a finite oil-layer thickness >= 0 m, "
                             "or None for a flooded skirt")

    @property
    def mass_matrix(self) -> np.ndarray:
        """M in ``M (ë_t, ë_b) = (F_lateral, M_tilt)`` [kg, kg m]."""
        L, a = self.skirt_length, self.com
        return np.array([[self.mass * (1 - a / L), self.mass * a / L],
                         [-self.inertia / L, self.inertia / L]])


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
        ∂(F_h, M_h + M_f)/∂(ė_t, ė_b) on the fixed cavitation set [N s/m, N s].
    friction : float
        F_f,X [N].
    friction_v : ndarray, shape (2,)
        ∂F_f,X/∂(ė_t, ė_b) [N s/m].
    q_top, q_bottom : float or None
        Flows along +x′ at x′ = 0 and x′ = l_p [m³/s] (:func:`edge_flows`); None for a
        film solved without them (``flows=False``: a Newton iterate), until
        :func:`~crankfilm.film.skirt_flows.with_flows` adds them.
    min_film : float
        Smallest film over the engaged length [m].
    min_film_at : float
        x′ of that minimum [m].
    max_pressure : float
        Peak film pressure (gauge) [Pa].
    stiffness : ndarray, shape (2, 2) or None
        ∂(F_h, M_h + M_f)/∂(e_t, e_b) on the fixed cavitation set [N/m, N] (only when
        asked for).
    friction_q : ndarray, shape (2,) or None
        ∂F_f,X/∂(e_t, e_b) [N/m] (only when asked for).
    cavitated_share : float
        Share of the engaged film area that is cavitated (p = 0 under reynolds/gumbel,
        θ < 1 under jfo) [-].
    swept : float
        Under jfo, the oil the moving bore end adds to the film per unit time as the
        content is carried to this step's nodes (negative: it uncovers film) [m³/s].
    start_stiffness, friction_q0 : ndarray or None
        Under jfo (a time step), ∂(F_h, M_h + M_f)/∂q_n and ∂F_f,X/∂q_n at fixed end
        velocity [N/m, N] (only when asked for; see :func:`with_stiffness`).
    contact : ContactLoads or None
        Rough surfaces: the asperities' force, moment and boundary friction and their
        position derivatives (:mod:`crankfilm.film.skirt_rough`); None when smooth.
        ``friction`` is then the total (viscous + boundary), ``force`` and ``moment``
        stay the film's, and ``stiffness``/``friction_q`` (when asked for) include the
        contact's.
    factor : FilmFactor or None
        Under reynolds and gumbel, the solve's final factorisation, which gives
        :func:`with_stiffness` its position derivative by back-substitution.
    """

    solution: FilmSolution
    force: float
    moment: float
    jacobian: np.ndarray
    friction: float
    friction_v: np.ndarray
    q_top: float | None
    q_bottom: float | None
    min_film: float
    min_film_at: float
    max_pressure: float
    stiffness: np.ndarray | None = None
    friction_q: np.ndarray | None = None
    problem: FilmProblem | None = None
    geometry: _Geometry | None = None
    cavitated_share: float = 0.0
    swept: float = 0.0
    terms: JFOTerms | None = None
    start_stiffness: np.ndarray | None = None
    friction_q0: np.ndarray | None = None
    contact: ContactLoads | None = None
    velocity: np.ndarray | None = None
    factor: FilmFactor | None = None

    @property
    def lateral(self) -> tuple[float, float]:
        """(lateral force, moment) on the piston, film and asperities [N, N m]."""
        if self.contact is None:
            return self.force, self.moment
        return self.force + self.contact.force, self.moment + self.contact.moment

    @property
    def boundary_friction(self) -> float:
        """Axial asperity friction F_b,X [N] (0 when smooth)."""
        return 0.0 if self.contact is None else self.contact.friction


def skirt_film(par: PistonParams, q: np.ndarray, v: np.ndarray, v_p: float, l_p: float,
               p_top: float, warm: FilmSolution | None = None,
               where: str = "piston", *, dt: float | None = None,
               start: FilmSolution | None = None, flows: bool = True) -> PistonFilm:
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
    warm
        A previous solution to start the active set from.
    where
        Text naming the instant, for error messages.
    dt
        Under jfo: the backward-Euler step [s] that ends here, from ``q - dt v``; None
        solves the steady film (squeeze of ``v`` only).
    start
        Under jfo: the accepted solution of the previous step, whose θ is the content
        the step starts from (None: a full film).
    flows
        Also the flows through the edges (``q_top``, ``q_bottom``); a Newton iterate
        needs only the loads.

    Raises
    ------
    SolverError
        If the film is thinner than ``collapse_fraction`` of C_p anywhere.
    """
    g = par.grid
    R, L, C, mu = par.radius, par.skirt_length, par.clearance, par.viscosity
    geo = _geometry(par, q, l_p)
    h_min = float(geo.h.min())
    rough = is_rough(par.surface)
    if rough:
        if h_min <= MIN_FILM_PARAMETER * par.surface.sigma:
            raise Penetration(f"{where}: skirt pressed through the bore, h_min/sigma = "
                              f"{h_min / par.surface.sigma:.3f} (limit "
                              f"{MIN_FILM_PARAMETER:g})")
    elif h_min <= par.collapse_fraction * C:
        i, j = np.unravel_index(np.argmin(geo.h), geo.h.shape)
        raise SolverError(
            f"{where}: piston film collapse, h_min = {h_min * 1e6:.3f} um at x' = "
            f"{geo.x[j] * 1e3:.2f} mm below the top, theta = {np.degrees(g.theta[i]):.0f} deg "
            f"from +Y (limit {par.collapse_fraction:g} C_p)")
    n_t = g.n_theta
    if not rough:
        cos_n = cosines(g)[:, None]
        gt = geo.h_tf**3 / (R * g.dtheta) ** 2
        ga = geo.h_af**3 / geo.dx**2
        # Field k + 1 is the source per unit ė_k: 12 μ ∂h/∂ė_k.
        f = np.empty((3, g.n_theta, g.n_axial + 1))
        f[1:] = 12.0 * mu * geo.shape_n
        tilt = (q[1] - q[0]) / L
        f[0] = 6.0 * mu * v_p * (-tilt * cos_n) + v[0] * f[1] + v[1] * f[2]
        if geo.slope is not None:  # the profile's own wedge, 6 μ V_p ∂δ/∂x′
            f[0] += 6.0 * mu * v_p * geo.slope[None, :]
    else:
        geo, gt, ga, f = skirt_rough.rough_film(par.surface, geo, R * g.dtheta, mu, v, v_p)
    prob = FilmProblem(gt=gt, ga=ga, f=f, p_lo=np.full(n_t, p_top), p_hi=np.zeros(n_t),
                       held=np.zeros((n_t, g.n_axial - 1), dtype=bool))
    if par.cavitation == "jfo":
        sol, terms, swept = skirt_jfo.skirt_step(prob, geo, R * g.dtheta, mu, v, v_p, l_p, L,
                                                 par.wall_film, warm, dt, start, where)
        factor = None
    else:
        (sol, factor), terms, swept = reynolds.solve_factored(
            prob, par.cavitation, warm=warm, where=where), None, 0.0
    fields = np.concatenate([sol.p[None], sol.dp])
    contact = None if geo.rough is None else skirt_rough.contact_loads(par, geo, v_p)
    return _skirt_loads(par, sol, geo, fields, v_p, h_min, terms, problem=prob, swept=swept,
                        contact=contact, velocity=v, factor=factor, flows=flows)


class Penetration(SolverError):
    """A rough skirt pressed through the bore (h ≤ 0): a Newton trial to cut back."""


_NO_EDGES = np.zeros((0, 2))


def _skirt_loads(par: PistonParams, sol: FilmSolution, geo: _Geometry, fields: np.ndarray,
                 v_p: float, h_min: float, terms: JFOTerms | None = None, *,
                 contact: ContactLoads | None = None, flows: bool = True,
                 **extra) -> PistonFilm:
    """Loads of field 0 and their velocity derivatives from the unit fields.

    Under jfo the Couette shear acts on the oil present, θ μ V_p / h; the edge flows are
    :func:`edge_flows` (``extra["problem"]``, the film's problem). ``contact``'s
    friction is added to the film's; ``extra`` goes to the :class:`PistonFilm` as is.
    Compiled integrals (:func:`crankfilm.film._skirt_kernels.film_loads`; the numpy twin
    :func:`crankfilm.film._skirt_twin.skirt_loads_reference`).
    """
    R, mu = par.radius, par.viscosity
    dth = par.grid.dtheta
    h, rg = geo.h, geo.rough
    couette = mu * v_p / h if rg is None else mu * v_p * rg.shear
    if terms is None:
        share = sol.cavitated.sum() / (sol.cavitated.shape[0] * par.grid.n_axial)
    else:
        couette = couette * sol.theta
        share = skirt_jfo.cavitated_share(sol, par.grid.n_axial)
    ints, out = _k.film_loads(np.ascontiguousarray(fields), np.ascontiguousarray(geo.lever),
                              couette, h, geo.x, float(geo.dx), float(par.com), float(R),
                              float(dth), cosines(par.grid), 0, _NO_EDGES, _NO_EDGES,
                              float(mu), float(v_p))
    q_top = q_bottom = None
    if flows:
        q_top, q_bottom = (float(q) for q in edge_flows(sol, geo, v_p, R * dth, mu, terms,
                                                         extra.get("problem")))
    friction = float(out[0] + ints[2, 0])
    if contact is not None:
        friction = friction + contact.friction
    return PistonFilm(
        solution=sol, force=float(ints[0, 0]), moment=float(ints[1, 0] + out[1]),
        jacobian=ints[:2, 1:3], friction=friction, friction_v=ints[2, 1:3],
        q_top=q_top, q_bottom=q_bottom,
        min_film=h_min, min_film_at=float(geo.x[int(out[5])]), max_pressure=float(out[4]),
        cavitated_share=float(share), geometry=geo, terms=terms, contact=contact, **extra,
    )
