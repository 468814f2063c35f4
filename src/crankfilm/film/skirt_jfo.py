"""Mass-conserving (JFO) cavitation on the skirt film: one backward-Euler step of its content.

The unknowns are the pressure p and the film fraction θ at the nodes of the engaged
length (:mod:`crankfilm.film.jfo`); the oil content per unit area is ``c = h θ``. In an
implicit step from ``q_n`` to ``q_{n+1} = q_n + Δt v`` the content's rate is the
integrator's own, ``(h_{n+1} θ_{n+1} - c_n)/Δt``. The film is affine in the positions, so
``h_{n+1} = h(q_n) + Δt ḣ(v)`` exactly and the squeeze term of the balance is ``s θ + s0``
with

    s  = 12 μ (ḣ(v) + h(q_n)/Δt),     s0 = -12 μ c_n / Δt.

∂s/∂v is the unit field 12 μ ∂h/∂e of the Reynolds solve (same damping fields), and with
θ = 1 and ``c_n = h(q_n)`` the balance is the Reynolds equation itself.

The bore wall slides along x′ at V_p: the Couette flow runs along +x′ for V_p > 0 (oil
enters at the top edge, from the layer the wall carries over the cylinder side) and
along -x′ for V_p < 0 (it enters at the bottom edge). The layer's thickness is
``wall_film`` (None: flooded); see :func:`edge_fraction`. While the skirt hangs out of
the bore (l_p < L_p) the bottom edge is the bore's end, beyond which no wall brings oil:
sliding up, the oil that crosses it is the content already there (the carried θ at the
edge).

The skirt nodes sit at ``x′ = s l_p``: while the skirt hangs out of the bore they move
with l_p(φ). The content of the last step is carried to the new nodes at fixed points
of the skirt (θ interpolated linearly in x′, times h(q_n) there): the part of the film
the bore's end uncovers leaves with its oil (into the crankcase); a part it covers
again starts with the θ of the old bottom edge (full: the wall slides down then, the
bottom edge is downstream and at the crankcase pressure). The change of content this
transfer makes is reported as the swept flow, so that over any run
``Δ(content) = ∫ (q_top - q_bottom + q_swept) dt`` to solver tolerance.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from crankfilm.film.jfo import JFOSolution, JFOTerms, solve_jfo
from crankfilm.film.jfo_split import SplitSolver
from crankfilm.film.problem import FilmProblem, FilmSolution
from crankfilm.film.rough.flow_factors import mean_gap


@dataclass(frozen=True)
class SkirtJFOSolution(JFOSolution):
    """A JFO solution of the skirt film with what the next step needs of it.

    Attributes
    ----------
    l_p : float
        Engaged length of the nodes [m].
    volume : float
        Oil in the interior control volumes, ``Σ h θ R Δθ Δx′`` [m³].
    theta_start : ndarray, shape (n_t, n_a + 1)
        θ_n the step started from, carried to these nodes [-].
    content_start, h_start : ndarray, shape (n_t, n_a + 1)
        Content c_n = h(q_n) θ_n the step started from, and h(q_n), on these nodes [m].
    dt : float or None
        The step [s] (None: a steady film).
    """

    l_p: float = float("nan")
    volume: float = float("nan")
    theta_start: np.ndarray = None  # type: ignore[assignment]
    content_start: np.ndarray = None  # type: ignore[assignment]
    h_start: np.ndarray = None  # type: ignore[assignment]
    dt: float | None = None
    unit_start: np.ndarray | None = None


def edge_fraction(wall_film: float | None, h_edge: np.ndarray) -> np.ndarray:
    """Film fraction θ of the oil entering through the upstream edge [-].

    The layer of thickness ``wall_film`` rides on the wall at the wall's speed V, a flow
    ``V h_wall`` per unit width. JFO carries the content of a partly filled gap at the
    mean speed V/2 (``V h θ / 2``), so the same flow enters as ``θ = 2 h_wall / h``,
    at most 1 (a layer at least half the gap floods it; the excess is scraped off).

    Parameters
    ----------
    wall_film
        Oil layer on the bore wall [m], or None: fully flooded (θ = 1).
    h_edge : ndarray
        Gap at the upstream edge's face [m] (then the Couette inflow through it is the
        layer's flow ``V h_wall`` exactly).
    """
    if wall_film is None:
        return np.ones_like(h_edge)
    return np.minimum(1.0, 2.0 * wall_film / h_edge)


def carried_theta(start: SkirtJFOSolution | None, x: np.ndarray, n_t: int) -> np.ndarray:
    """θ of the last step at the skirt points ``x`` (n_a + 1,) of this step's nodes [-].

    No previous step: full (θ = 1). Shape (n_t, n_a + 1). See :func:`carry`.
    """
    if start is None or start.theta.shape[0] != n_t:
        return np.ones((n_t, x.size))
    return carry(start.theta, start.l_p, x)


def carry(theta: np.ndarray, l_old: float, x: np.ndarray) -> np.ndarray:
    """Fields on the nodes of engaged length ``l_old`` (last axis) at the skirt points ``x``.

    Linear in x′ between the old nodes; beyond the old engaged length the old bottom
    edge's value. Linear in ``theta`` (leading axes are kept), so it carries θ and its
    tangents alike.
    """
    n_a = theta.shape[-1] - 1
    u = np.minimum(x / (l_old / n_a), float(n_a))
    j0 = np.minimum(np.floor(u).astype(int), n_a - 1)
    w = u - j0
    return theta[..., j0] * (1.0 - w) + theta[..., j0 + 1] * w


def step_terms(viscosity: float, h_face: np.ndarray, dx: float, v_p: float, h_rate: np.ndarray,
               h_start: np.ndarray, content: np.ndarray, dt: float | None, unit: np.ndarray,
               wall_film: float | None, bottom: np.ndarray | None = None) -> JFOTerms:
    """JFO terms of one backward-Euler step of the skirt film (problem units).

    Parameters
    ----------
    viscosity
        μ [Pa s].
    h_face : ndarray, shape (n_t, n_a)
        Gap at the axial faces j + 1/2 at the end of the step [m].
    dx
        Axial spacing [m].
    v_p
        Wall speed along x′ (the piston velocity V_p) [m/s].
    h_rate, h_start, content : ndarray, shape (n_t, n_a + 1)
        ḣ(v) [m/s], h(q_n) [m] and the content c_n [m] at the nodes.
    dt
        Step [s], or None for the steady film (``s = 12 μ ḣ``, ``s0 = 0``; the gap of
        the instant is ``h_start``).
    unit : ndarray, shape (2, n_t, n_a + 1)
        12 μ ∂h/∂e per unit of each velocity.
    wall_film
        Oil layer on the bore wall [m] or None (flooded).
    bottom : ndarray, shape (n_t,), optional
        θ entering through the bottom edge while the wall slides up (V_p < 0), when the
        bottom edge is the bore's end (the skirt hangs out): no wall beyond it brings a
        layer, and the oil there is the content the step started with.
    """
    mu = viscosity
    c_face = 6.0 * mu * abs(v_p) * h_face / dx
    zero = np.zeros((h_face.shape[0], 1))
    if v_p >= 0.0:  # content leaves node j by face j + 1/2; oil enters at the top
        direction, couette, h_in = "+axial", np.hstack([c_face, zero]), h_face[:, 0]
    else:
        direction, couette, h_in = "-axial", np.hstack([zero, c_face]), h_face[:, -1]
    if dt is None:  # steady: the squeeze of the velocities alone
        squeeze, constant = 12.0 * mu * h_rate, np.zeros_like(h_rate)
    else:
        squeeze, constant = 12.0 * mu * (h_rate + h_start / dt), -12.0 * mu * content / dt
    theta_in = edge_fraction(wall_film, h_in) if bottom is None or v_p >= 0.0 else bottom
    return JFOTerms(couette=couette, squeeze=squeeze, constant=constant, unit=unit,
                    direction=direction, theta_edge=theta_in)


def solve_step(problem: FilmProblem, terms: JFOTerms, warm: FilmSolution | None, l_p: float,
               cell: float, h_end: np.ndarray, theta_start: np.ndarray,
               h_start: np.ndarray, dt: float | None, where: str) -> SkirtJFOSolution:
    """Solve one step's balance and keep what the next step needs.

    ``warm`` (any solution on the grid) starts the split; without one the film starts
    full. ``cell`` is the area of an interior control volume R Δθ Δx′ [m²], ``h_end`` and
    ``h_start`` the gap at the nodes at the end and the start of the step [m].
    """
    if warm is None or warm.cavitated.shape != problem.held.shape:
        warm = FilmSolution(p=None, dp=None, cavitated=np.zeros(problem.held.shape, bool),
                            iterations=0)
    sol = solve_jfo(problem, terms, warm, where=where)
    volume = float((h_end * sol.theta)[:, 1:-1].sum() * cell)
    return SkirtJFOSolution(p=sol.p, dp=sol.dp, cavitated=sol.cavitated,
                            iterations=sol.iterations, theta=sol.theta, supply=sol.supply,
                            l_p=float(l_p), volume=volume, theta_start=theta_start,
                            content_start=h_start * theta_start, h_start=h_start, dt=dt)


def face_flows(viscosity: float, sol: JFOSolution, terms: JFOTerms, h_face: np.ndarray,
               dx: float, v_p: float, width: float, rough=None) -> np.ndarray:
    """Flow along +x′ through each ring of axial faces j + 1/2 [m³/s], shape (n_a,).

    Pressure flow ``h³/(12 μ) (p_j - p_{j+1})/Δx′`` plus the Couette flow of the upstream
    node's content ``V_p h θ_up / 2``, summed round the skirt (``width`` = R Δθ): the
    fluxes the discrete balance conserves. ``rough``
    (:class:`crankfilm.film.skirt_rough.RoughGeometry`): φ_x h³ and the Couette gap
    h_T + σ φ_s instead.
    """
    p, th = sol.p, sol.theta
    th_up = th[:, :-1] if terms.direction == "+axial" else th[:, 1:]
    if rough is None:
        pressure = h_face**3 / (12.0 * viscosity) * (p[:, :-1] - p[:, 1:]) / dx
        return width * (pressure + 0.5 * v_p * h_face * th_up).sum(axis=0)
    pressure = rough.phi_a * h_face**3 / (12.0 * viscosity) * (p[:, :-1] - p[:, 1:]) / dx
    return width * (pressure + 0.5 * v_p * rough.gap_a * th_up).sum(axis=0)


def couette_derivative(geo, viscosity: float, v_p: float, terms: JFOTerms) -> np.ndarray:
    """∂c/∂(e_t, e_b) of the Couette coefficients (2, n_t, n_a + 1), at the face a node's
    content leaves by (rough: through the Couette gap h_T + σ φ_s)."""
    pad = np.zeros((2, geo.h.shape[0], 1))
    dc = 6.0 * viscosity * abs(v_p) * geo.shape_af / geo.dx
    if geo.rough is not None:
        dc = dc * geo.rough.dgap_a
    return np.concatenate([dc, pad] if terms.direction == "+axial" else [pad, dc], axis=2)


def steady_squeeze_derivative(geo, viscosity: float, sol, v: np.ndarray
                              ) -> np.ndarray | None:
    """∂s/∂q of a steady rough film (``s = 12 μ ∂h_T/∂h ḣ``); None otherwise (a step's
    s does not depend on the end position at fixed end velocity)."""
    if geo.rough is None or getattr(sol, "dt", None) is not None:
        return None
    rate = v[0] * geo.shape_n[0] + v[1] * geo.shape_n[1]
    return (12.0 * viscosity * geo.rough.d2gap_n * rate) * geo.shape_n


def start_position_fields(problem: FilmProblem, terms: JFOTerms, sol: SkirtJFOSolution,
                          unit: np.ndarray, dt: float) -> np.ndarray:
    """∂p/∂q_n at fixed end velocity: the start position's part of the step tangent.

    ``s`` holds h(q_n)/Δt and ``s0`` the content c_n = h(q_n) θ_n. With θ_n held fixed
    (the content slaved: its own dependence on earlier positions is left out) the
    balance on the solution's split changes by ``(12 μ/Δt) ∂h/∂q (θ - θ_n)`` per unit
    q_n, nothing where the film is full at both ends of the step. ``unit`` is
    12 μ ∂h/∂q (2, n_t, n_a + 1). Returns shape (2, n_t, n_a + 1) [Pa/m], zero off the
    full nodes.
    """
    lu = SplitSolver(problem.gt, problem.ga, problem.held, sol.cavitated, terms.couette,
                     terms.squeeze, terms.direction)
    r = np.ascontiguousarray(start_change(unit, sol, dt))
    dp_full, _ = lu.solve(r, r)
    out = np.zeros((unit.shape[0],) + sol.p.shape)
    out[:, :, 1:-1] = np.where(lu.full, dp_full, 0.0)
    return out


def start_change(unit: np.ndarray, sol: SkirtJFOSolution, dt: float) -> np.ndarray:
    """The balance's change (interior nodes) per unit start position q_n at the solution.

    ``s θ + s0`` holds h(q_n) through the end gap and the start content: smooth,
    ``(12 μ/Δt) ∂h/∂q (θ - θ_n)``; rough, the mean gap's slopes at the end and the start,
    ``(12 μ/Δt) ∂h/∂q (h_T′_end θ - h_T′_start θ_n)`` (``unit`` carries h_T′_end, the
    solution's ``unit_start`` h_T′_start).
    """
    if sol.unit_start is None:
        return -(unit / dt * (sol.theta - sol.theta_start)[None])[:, :, 1:-1]
    return -((unit * sol.theta[None] - sol.unit_start * sol.theta_start[None])
             / dt)[:, :, 1:-1]


def cavitated_share(sol: JFOSolution, n_axial: int) -> float:
    """Share of the film area with θ < 1 [-] (interior cells of width Δx′; the edges run
    full), over ``n_axial`` cells per row."""
    th = sol.theta[:, 1:-1]
    return float((th < 1.0).sum() / (th.shape[0] * n_axial))


def skirt_step(problem: FilmProblem, geo, width: float, viscosity: float, v: np.ndarray,
               v_p: float, l_p: float, skirt_length: float, wall_film: float | None,
               warm: FilmSolution | None,
               dt: float | None, start: FilmSolution | None, where: str
               ) -> tuple[SkirtJFOSolution, JFOTerms, float]:
    """The skirt's JFO step ending at the geometry ``geo`` (or its steady film).

    Parameters
    ----------
    problem
        The skirt's Reynolds problem at the end of the step.
    geo
        Its geometry (:class:`crankfilm.film.skirt._Geometry`: gaps, shapes, nodes).
    width
        R Δθ [m].
    viscosity
        μ [Pa s].
    v : ndarray, shape (2,)
        (ė_t, ė_b) of the step [m/s].
    v_p, l_p, skirt_length
        Wall speed [m/s], engaged length and skirt length L_p [m].
    wall_film
        Oil layer on the wall [m] or None.
    warm, dt, start
        As for :func:`crankfilm.film.skirt.skirt_film`.
    where
        Text for error messages.

    Returns
    -------
    solution, terms, swept
        The solution, its terms and the swept flow [m³/s] (module docstring).
    """
    mu = viscosity
    h_rate = v[0] * geo.shape_n[0] + v[1] * geo.shape_n[1]
    start = start if isinstance(start, SkirtJFOSolution) else None
    if dt is None:
        h0, th0 = geo.h, np.ones_like(geo.h)
    else:
        h0 = geo.h - dt * h_rate  # h(q_n): the film is affine in the positions
        th0 = carried_theta(start, geo.x, geo.h.shape[0])
    bottom = th0[:, -1] if dt is not None and l_p < skirt_length * (1.0 - 1e-12) else None
    h_end, h_face, unit, unit0 = geo.h, geo.h_af, 12.0 * mu * geo.shape_n, None
    if geo.rough is not None:  # content on the mean gap h_T, Couette on h_T + σ φ_s
        h_end, h_face, unit, h0, h_rate, unit0 = _rough_gaps(geo, mu, h0, h_rate, dt)
    c0 = h0 * th0
    terms = step_terms(mu, h_face, geo.dx, v_p, h_rate, h0, c0, dt, unit, wall_film, bottom)
    cell = width * geo.dx
    sol = solve_step(problem, terms, warm, l_p, cell, h_end, th0, h0, dt, where)
    if unit0 is not None:
        sol = dataclasses.replace(sol, unit_start=unit0)
    swept = 0.0
    if dt is not None and start is not None:
        swept = (c0[:, 1:-1].sum() * cell - start.volume) / dt
    return sol, terms, float(swept)


def _rough_gaps(geo, mu: float, h0: np.ndarray, h_rate: np.ndarray, dt: float | None):
    """The rough step's gaps: h_T at the end, the Couette gap at the faces, the unit
    fields 12 μ h_T′ ∂h/∂e, h_T(q_n), the rate (h_T,end - h_T,start)/Δt (steady:
    h_T′ ḣ) and the start's unit fields 12 μ h_T′(q_n) ∂h/∂e (None when steady)."""
    rg = geo.rough
    unit = (12.0 * mu * rg.dgap_n) * geo.shape_n
    if dt is None:
        return rg.gap_n, rg.gap_a, unit, rg.gap_n, rg.dgap_n * h_rate, None
    s = rg.surface.sigma
    g0, dg0, _ = mean_gap(h0 / s)
    hT0 = s * g0
    return (rg.gap_n, rg.gap_a, unit, hT0, (rg.gap_n - hT0) / dt,
            (12.0 * mu * dg0) * geo.shape_n)
