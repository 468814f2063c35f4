"""Film geometry of a journal bearing with a tilted journal (Theory, "Journal films").

Frames: θ is measured from +X in the direction of rotation; ζ is the axial coordinate
from the bearing centre, ζ ∈ [-L/2, L/2]. The journal centre at ζ is
``(X + ζ β, Y - ζ α)`` and the film thickness is

    h(θ, ζ) = C - (X + ζ β) cos θ - (Y - ζ α) sin θ.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np

from crankfilm.constants import BEARING_GRID, MAX_CLEARANCE_RATIO, MIN_FILM_PARAMETER
from crankfilm.errors import ContactError, InputError
from crankfilm.film.reynolds import FilmProblem
from crankfilm.film.rough.surface import Roughness, is_rough

#: Names of the journal velocity components, in the order of the unit-velocity fields.
VELOCITIES = ("dx", "dy", "dalpha", "dbeta")


@dataclass(frozen=True)
class JournalBearing:
    """Geometry of one plain journal bearing.

    Attributes
    ----------
    radius : float
        Journal radius R [m].
    length : float
        Bearing length L [m].
    clearance : float
        Radial clearance C [m].
    surface : Roughness or None
        The journal and bushing surfaces (asperity contact, rough-film flow, boundary
        friction); None: smooth surfaces, the smooth film exactly.
    """

    radius: float
    length: float
    clearance: float
    surface: Roughness | None = None

    def __post_init__(self) -> None:
        for name in ("radius", "length", "clearance"):
            v = getattr(self, name)
            if not np.isfinite(v) or v <= 0.0:
                raise InputError(name, v, "must be a positive length")
        if self.clearance > MAX_CLEARANCE_RATIO * self.radius:
            raise InputError("clearance", self.clearance,
                             f"must be small against the radius (C/R <= {MAX_CLEARANCE_RATIO:g})")


@dataclass(frozen=True)
class Grid:
    """Nodes of a film grid: ``n_theta`` around (periodic), ``n_axial`` axial intervals.

    Attributes
    ----------
    n_theta : int
        Circumferential nodes (even, ≥ 8).
    n_axial : int
        Axial intervals (≥ 2); nodes ``j = 0 .. n_axial``, the two edges prescribed.
    """

    n_theta: int = BEARING_GRID[0]
    n_axial: int = BEARING_GRID[1]

    def __post_init__(self) -> None:
        if self.n_theta < 8 or self.n_theta % 2:
            raise InputError("grid", f"{self.n_theta}x{self.n_axial}",
                             "needs an even number of circumferential nodes, at least 8")
        if self.n_axial < 2:
            raise InputError("grid", f"{self.n_theta}x{self.n_axial}",
                             "needs at least 2 axial intervals")

    @classmethod
    def parse(cls, text: str, field: str = "grid") -> Grid:
        """Grid from text ``"72x24"`` (circumferential x axial)."""
        try:
            a, b = (int(v) for v in str(text).lower().split("x"))
        except ValueError:
            raise InputError(field, text, "must read NTHETAxNAXIAL, e.g. 72x24") from None
        try:
            return cls(a, b)
        except InputError as exc:
            raise InputError(field, text, exc.why) from None

    @cached_property
    def dtheta(self) -> float:
        """Circumferential spacing [rad]."""
        return 2.0 * np.pi / self.n_theta

    @cached_property
    def theta(self) -> np.ndarray:
        """Circumferential nodes [rad], shape (n_theta,)."""
        return np.arange(self.n_theta) * self.dtheta

    @cached_property
    def theta_face(self) -> np.ndarray:
        """Circumferential faces i + 1/2 [rad], shape (n_theta,)."""
        return self.theta + 0.5 * self.dtheta

    @cached_property
    def s(self) -> np.ndarray:
        """Axial nodes on the unit interval [-], shape (n_axial + 1,)."""
        return np.linspace(0.0, 1.0, self.n_axial + 1)

    @cached_property
    def s_face(self) -> np.ndarray:
        """Axial faces j + 1/2 on the unit interval [-], shape (n_axial,)."""
        return 0.5 * (self.s[1:] + self.s[:-1])


@dataclass(frozen=True)
class JournalState:
    """Position and velocity of the journal at the bearing centre (one step).

    Attributes
    ----------
    x, y : float
        Journal-centre offset at the bearing centre [m].
    alpha, beta : float
        Tilt about X and Y [rad].
    dx, dy : float
        Rates of x, y [m/s].
    dalpha, dbeta : float
        Rates of alpha, beta [rad/s].
    """

    x: float = 0.0
    y: float = 0.0
    alpha: float = 0.0
    beta: float = 0.0
    dx: float = 0.0
    dy: float = 0.0
    dalpha: float = 0.0
    dbeta: float = 0.0

    @property
    def aligned(self) -> bool:
        """True when the journal is parallel to the bearing and not tilting."""
        return self.alpha == 0.0 and self.beta == 0.0

    def velocities(self) -> np.ndarray:
        """Velocity vector (dx, dy, dalpha, dbeta)."""
        return np.array([self.dx, self.dy, self.dalpha, self.dbeta])


def film_thickness(bearing: JournalBearing, state: JournalState, theta: np.ndarray,
                   zeta: np.ndarray) -> np.ndarray:
    """Film thickness h(θ, ζ) [m] on the outer product of ``theta`` [rad] and ``zeta`` [m]."""
    return gap_reference(bearing, state, np.cos(theta)[:, None], np.sin(theta)[:, None],
                         np.asarray(zeta)[None, :])


def squeeze_unit_fields(theta: np.ndarray, zeta: np.ndarray) -> np.ndarray:
    """∂h/∂t per unit of each velocity in :data:`VELOCITIES`, shape (4, n_θ, n_ζ) [m/unit]."""
    c, s = np.cos(theta)[:, None], np.sin(theta)[:, None]
    z = np.asarray(zeta)[None, :]
    one = np.ones_like(z)
    return np.stack([-c * one, -s * one, z * s, -z * c])


def min_film_thickness(bearing: JournalBearing, state: JournalState) -> float:
    """Smallest film thickness in the bearing [m] (exact: h is linear in ζ, so at an edge)."""
    h = bearing.clearance
    for z in (-0.5 * bearing.length, 0.5 * bearing.length):
        off = np.hypot(state.x + z * state.beta, state.y - z * state.alpha)
        h = min(h, bearing.clearance - off)
    return float(h)


def zeta_nodes(bearing: JournalBearing, grid: Grid) -> np.ndarray:
    """Axial node positions ζ [m], shape (n_axial + 1,)."""
    return (grid.s - 0.5) * bearing.length


@dataclass(frozen=True, eq=False)
class _Frame:
    """Everything of a journal film that depends only on the bearing and the grid."""

    z: np.ndarray
    zf: np.ndarray
    c_n: np.ndarray
    s_n: np.ndarray
    c_f: np.ndarray
    s_f: np.ndarray
    unit: np.ndarray
    zero: np.ndarray
    no_hold: np.ndarray
    unit_tf: np.ndarray
    unit_af: np.ndarray


@lru_cache(maxsize=64)
def _frame(bearing: JournalBearing, grid: Grid) -> _Frame:
    # Built once per bearing and grid: the time loop then only evaluates h and the sources.
    z = zeta_nodes(bearing, grid)
    zf = (grid.s_face - 0.5) * bearing.length
    fr = _Frame(z=z, zf=zf, c_n=np.cos(grid.theta)[:, None], s_n=np.sin(grid.theta)[:, None],
                c_f=np.cos(grid.theta_face)[:, None], s_f=np.sin(grid.theta_face)[:, None],
                unit=squeeze_unit_fields(grid.theta, z), zero=np.zeros(grid.n_theta),
                no_hold=np.zeros((grid.n_theta, grid.n_axial - 1), dtype=bool),
                unit_tf=squeeze_unit_fields(grid.theta_face, z),
                unit_af=squeeze_unit_fields(grid.theta, zf))
    # Shared by every solve: read-only, except the edge pressures and the hold mask, which
    # go into the compiled kernels as they are (a read-only array is another type to
    # numba, and would compile every kernel they reach a second time; none writes them).
    for a in (fr.z, fr.zf, fr.c_n, fr.s_n, fr.c_f, fr.s_f, fr.unit, fr.unit_tf, fr.unit_af):
        a.flags.writeable = False
    return fr


def gap_reference(bearing: JournalBearing, st: JournalState, c: np.ndarray, s: np.ndarray,
                  z: np.ndarray) -> np.ndarray:
    """The film thickness formula of the journal films [m] (cos θ, sin θ and ζ broadcast):
    the numpy twin of :func:`_h`."""
    return bearing.clearance - (st.x + z * st.beta) * c - (st.y - z * st.alpha) * s


def _h(bearing: JournalBearing, st: JournalState, c: np.ndarray, s: np.ndarray,
       z: np.ndarray) -> np.ndarray:
    # A frame's gaps (c, s: (n_θ, 1), z: (n_ζ,)), compiled: the solves call it several
    # times each, where numpy's temporaries cost ten times the arithmetic.
    from crankfilm.film._journal_face_kernels import journal_gap

    return journal_gap(float(bearing.clearance), float(st.x), float(st.y), float(st.alpha),
                       float(st.beta), c, s, z)


def journal_problem(bearing: JournalBearing, grid: Grid, state: JournalState, omega: float,
                    viscosity: float, feed="none") -> tuple[FilmProblem, np.ndarray]:
    """Discrete Reynolds problem of a journal bearing (bearing fixed, journal spinning).

    Parameters
    ----------
    bearing, grid, state
        Geometry, grid and journal state.
    omega : float
        Journal speed [rad/s].
    viscosity : float
        Dynamic viscosity μ [Pa s].
    feed : {"none", "hmax"} or crankfilm.film.feed.Feed
        ``"hmax"`` holds p = 0 along the line of maximum film thickness; a
        :class:`~crankfilm.film.feed.Feed` also gives a groove and a supply pressure.

    Returns
    -------
    problem : FilmProblem
        Field 0 at the actual state, fields 1-4 per unit of (dx, dy, dalpha, dbeta).
    h : ndarray, shape (n_theta, n_axial + 1)
        Film thickness at the nodes [m].
    """
    problem, h, _ = journal_build(bearing, grid, state, omega, viscosity, feed)
    return problem, h


def journal_build(bearing: JournalBearing, grid: Grid, state: JournalState, omega: float,
                  viscosity: float, feed="none"):
    """:func:`journal_problem` and, on a rough surface, the Patir–Cheng factors it was
    built with (:class:`~crankfilm.film.journal_rough.FaceFactors`; None when smooth), so
    that :func:`journal_position_fields` of the same state need not evaluate them again.

    Returns
    -------
    problem : FilmProblem
    h : ndarray, shape (n_theta, n_axial + 1)
        Film thickness at the nodes [m].
    factors : FaceFactors or None
    """
    from crankfilm.film.feed import as_feed

    fd = as_feed(feed)
    fr = _frame(bearing, grid)
    R = bearing.radius
    dth = grid.dtheta
    dz = bearing.length / grid.n_axial
    h = _h(bearing, state, fr.c_n, fr.s_n, fr.z)
    floor = (MIN_FILM_PARAMETER * bearing.surface.sigma
             if bearing.surface is not None and bearing.surface.sigma > 0.0 else 0.0)
    if np.any(h <= floor):  # rough surfaces: the asperities carry what the film cannot
        raise ContactError(float(h.min()))
    h_tf = _h(bearing, state, fr.c_f, fr.s_f, fr.z)
    h_af = _h(bearing, state, fr.c_n, fr.s_n, fr.zf)
    if fd.empty:
        held, p_held = fr.no_hold, 0.0
    else:
        held, p_held = fd.held(grid.theta, fr.z, R, state)
        p_held = p_held if np.ptp(p_held[held]) > 0.0 else float(p_held[held][0])
    if is_rough(bearing.surface):  # Patir–Cheng factors (crankfilm.film.journal_rough)
        from crankfilm.film.journal_rough import face_factors, rough_sources

        ff = face_factors(bearing.surface, h_tf, h_af, h)
        f = rough_sources(ff, fr.unit, state.velocities(), omega, viscosity, dth)
        return FilmProblem(gt=ff.gt / (R * dth) ** 2, ga=ff.ga / dz**2, f=f, p_lo=fr.zero,
                           p_hi=fr.zero, held=held, p_held=p_held), h, ff
    # Conductances of the equation scaled by the cell area (Δθ Δζ cancels against R).
    gt = h_tf**3 / (R * dth) ** 2
    ga = h_af**3 / dz**2
    n_t, n_n = h.shape
    f = np.empty((5, n_t, n_n))
    np.multiply(12.0 * viscosity, fr.unit, out=f[1:])
    v = state.velocities()
    dh_dtheta = (h_tf - np.roll(h_tf, 1, axis=0)) / dth
    f[0] = 6.0 * viscosity * omega * dh_dtheta + np.tensordot(v, f[1:], axes=1)
    return FilmProblem(gt=gt, ga=ga, f=f, p_lo=fr.zero, p_hi=fr.zero, held=held,
                       p_held=p_held), h, None


#: Names of the journal position coordinates, in the order of the position derivatives.
POSITIONS = ("x", "y", "alpha", "beta")


def journal_position_fields(bearing: JournalBearing, grid: Grid, state: JournalState,
                            omega: float, viscosity: float, coordinates: int = 4,
                            factors=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Derivatives of :func:`journal_problem`'s conductances and source per unit position.

    ∂h/∂q for q in :data:`POSITIONS` is the same field as ∂h/∂t per unit velocity
    (:func:`squeeze_unit_fields`); the conductances go as h³ and the source's wedge term
    as the discrete ∂h/∂θ, while its squeeze part does not depend on the position. On a
    rough surface the Patir–Cheng factors move too, and the squeeze with dh_T/dh
    (:mod:`crankfilm.film.journal_rough`).

    ``coordinates`` = n keeps the first n of them (2: the translations, 1: x alone).
    ``factors``: the rough film's face factors at this state, if already evaluated
    (:func:`journal_build`).

    Returns
    -------
    dgt : ndarray, shape (n, n_theta, n_axial + 1)
    dga : ndarray, shape (n, n_theta, n_axial)
    df : ndarray, shape (n, n_theta, n_axial + 1)
        Per unit of (x, y, alpha, beta) [per m, per m, per rad, per rad], in the units of
        the problem's ``gt``, ``ga`` and ``f``.
    """
    fr = _frame(bearing, grid)
    R = bearing.radius
    dth = grid.dtheta
    dz = bearing.length / grid.n_axial
    h_tf = _h(bearing, state, fr.c_f, fr.s_f, fr.z)
    h_af = _h(bearing, state, fr.c_n, fr.s_n, fr.zf)
    u_tf = fr.unit_tf[:coordinates]
    u_af = fr.unit_af[:coordinates]
    if is_rough(bearing.surface):
        from crankfilm.film.journal_rough import face_factors, rough_position_fields

        ff = factors
        if ff is None:
            ff = face_factors(bearing.surface, h_tf, h_af, _h(bearing, state, fr.c_n, fr.s_n,
                                                              fr.z))
        return rough_position_fields(ff, u_tf, u_af, fr.unit[:coordinates],
                                     state.velocities(), fr.unit, omega, viscosity,
                                     1.0 / (R * dth) ** 2, 1.0 / dz**2, dth)
    dgt = 3.0 * h_tf**2 * u_tf / (R * dth) ** 2
    dga = 3.0 * h_af**2 * u_af / dz**2
    df = 6.0 * viscosity * omega * (u_tf - np.roll(u_tf, 1, axis=1)) / dth
    return dgt, dga, df


def node_unit_fields(bearing: JournalBearing, grid: Grid) -> np.ndarray:
    """∂h per unit of each journal coordinate (x, y, alpha, beta) at the nodes, shape
    (4, n_theta, n_axial + 1) [m/unit] (:func:`squeeze_unit_fields`, cached per bearing
    and grid; read-only)."""
    return _frame(bearing, grid).unit


def node_film(bearing: JournalBearing, grid: Grid, state: JournalState) -> np.ndarray:
    """Film thickness at the grid's nodes [m], shape (n_theta, n_axial + 1)."""
    fr = _frame(bearing, grid)
    return _h(bearing, state, fr.c_n, fr.s_n, fr.z)
