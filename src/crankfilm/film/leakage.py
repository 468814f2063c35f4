"""The side leakage of a discrete film: conserved by its balance and second-order accurate.

The finite volumes of a film see the oil leave through the rows of axial faces half a
cell inside each edge (``j = 1/2`` and ``j = n_a - 1/2``). That flow is what the
discrete mass balance conserves, but it is the flow half a cell inside the film, which
differs from the flow through the edge itself at first order in the axial spacing. The
edge node rows close the gap: each carries half a control volume between its face and
the edge, and what that half cell takes in and does not keep leaves through the edge.
So the leakage through an edge is

    Q_edge = (face pressure flow towards the edge) - (the half cell's source),

the source being the Couette divergence and the squeeze (or a time step's content change)
of half a cell, i.e. half the edge row's right-hand side of the film equation. Written in
the problem's units (flows times 12 μ per unit of cell area), summed round the film:

    Q_lo = k sum_i [ga_i0 (p_i1 - p_i0) - f_i0 / 2],
    Q_hi = k sum_i [ga_i,n-1 (p_i,n-1 - p_i,n) - f_i,n / 2],

with ``k`` the cell area over 12 μ [m³/(s Pa) per conductance unit], outward positive.

* Mass-conserving (JFO) films: the edge rows run full (θ = 1), so the source is the
  balance's own content term there (Couette flux differences of θ = 1 plus the content
  change). The films' Couette sources along a row sum to zero round a journal, so a
  steady film leaks what it is fed exactly; over a cycle the edge rows' content change
  adds the half cells' content to the interior's: feed = leakage + d(content)/dt.
* Swift–Stieber and Gümbel films: the film equation holds only where the film is full,
  and so does the half cell's balance: the source counts where the node next to the
  edge is not cavitated. This is what makes the sum second order: the Couette source
  of the pressurised arc near the edge does not sum to zero (the arc ends where the
  film ruptures), and it is the first-order gap between the face flow and the edge flow.

Pure functions of the discrete problem and solution: the journal film
(:func:`crankfilm.film.bearing.film_flows`) and the piston skirt
(:mod:`crankfilm.film.skirt`) report their leakage through them.
"""

from __future__ import annotations

import numpy as np

from crankfilm.film.problem import FilmProblem

__all__ = ["edge_outflows", "edge_sources", "jfo_edge_sources", "sliding_edge_flows"]


def edge_sources(problem: FilmProblem, cavitated: np.ndarray) -> np.ndarray:
    """Sources of the two edge rows of a Swift–Stieber or Gümbel film, problem units.

    Parameters
    ----------
    problem
        The film's problem; its field 0 ``f[0]`` (n_t, n_a + 1) is the source of the
        actual state (Couette and squeeze).
    cavitated : ndarray of bool, shape (n_t, n_a - 1)
        The solution's cavitated interior nodes: an edge node's half cell counts only
        where its neighbour inside the film is full (held feed nodes are full).

    Returns
    -------
    ndarray, shape (n_t, 2)
        The source at ``j = 0`` and ``j = n_a`` [Pa per conductance unit, as ``f``],
        zero where the neighbour is cavitated.
    """
    f0 = problem.f[0]
    return np.stack([np.where(cavitated[:, 0], 0.0, f0[:, 0]),
                     np.where(cavitated[:, -1], 0.0, f0[:, -1])], axis=1)


def jfo_edge_sources(terms, theta: np.ndarray) -> np.ndarray:
    """Sources of the two edge rows of a mass-conserving (JFO) film, problem units.

    The balance's content term ``c θ - c_up θ_up + s θ + s0`` at the edge rows
    (:func:`crankfilm.film.jfo.residual` of an interior node), with the edges' own θ
    (1 on a journal; the upstream edge of a sliding film at its inflow content).

    Parameters
    ----------
    terms : crankfilm.film.jfo.JFOTerms
        The film's Couette, squeeze and history terms.
    theta : ndarray, shape (n_t, n_a + 1)
        Film fraction of the solution [-], edges included.

    Returns
    -------
    ndarray, shape (n_t, 2)
        The source at ``j = 0`` and ``j = n_a`` [as ``f``].
    """
    from crankfilm.film.jfo import _edge_theta
    from crankfilm.film.jfo_split import upstream

    th = _edge_theta(terms, theta)
    c = terms.couette * th
    content = c - upstream(c, terms.direction) + terms.squeeze * th + terms.constant
    return content[:, [0, -1]]


def edge_outflows(problem: FilmProblem, p: np.ndarray, sources: np.ndarray,
                  scale: float) -> tuple[float, float]:
    """Pressure flow out of the film through its two edges [m³/s], outward positive.

    The face pressure flow towards each edge less half the edge row's source (module
    docstring): conserved by the discrete balance and second order in the spacing.
    Couette flow across an edge (a sliding skirt) is not included: the caller adds
    its own.

    Parameters
    ----------
    problem
        The film's problem (its axial conductances ``ga``).
    p : ndarray, shape (n_t, n_a + 1)
        Pressure of the solution [Pa], edges included.
    sources : ndarray, shape (n_t, 2)
        The edge rows' sources (:func:`edge_sources` or :func:`jfo_edge_sources`).
    scale : float
        Cell area over 12 μ [m² / (Pa s)]: turns the problem's units into m³/s.

    Returns
    -------
    out_lo, out_hi : float
        Outflow through ``j = 0`` (towards -j) and through ``j = n_a`` (towards +j)
        [m³/s].
    """
    ga = problem.ga
    face_lo = ga[:, 0] * (p[:, 1] - p[:, 0])
    face_hi = ga[:, -1] * (p[:, -2] - p[:, -1])
    out_lo = (face_lo - 0.5 * sources[:, 0]).sum()
    out_hi = (face_hi - 0.5 * sources[:, 1]).sum()
    return float(out_lo * scale), float(out_hi * scale)


def sliding_edge_flows(problem: FilmProblem, p: np.ndarray, cavitated: np.ndarray,
                       edge_gap: np.ndarray, v_p: float, width: float, dx: float,
                       viscosity: float, face_gap: np.ndarray | None = None
                       ) -> tuple[float, float]:
    """Flows along +j through both edges of a sliding (skirt) Swift–Stieber or Gümbel film
    [m³/s]: the Couette flow of the wall at each edge node plus the pressure flow of
    :func:`edge_outflows` (conserved, second order).

    Parameters
    ----------
    problem, p, cavitated
        The film's problem, pressure [Pa] and cavitated interior nodes.
    edge_gap : ndarray, shape (n_t, 2)
        Couette gap at the edge nodes ``j = 0`` and ``j = n_a`` [m] (h; on a rough
        surface h_T + σ φ_s).
    v_p : float
        Wall speed along +j [m/s].
    width : float
        Circumferential width of a cell, R Δθ [m].
    dx : float
        Axial spacing [m].
    viscosity : float
        μ [Pa s].
    face_gap : ndarray, shape (n_t, n_a) or None
        Couette gap at the axial faces [m], where the problem's edge rows carry no wedge
        term (a rough film's source is a difference of face gaps, interior nodes only):
        the half cells' wedge is then the difference between the edge node's gap and its
        face's. None: ``f`` has it at the edges (a smooth film's ``6 μ V_p ∂h/∂x′``).

    Returns
    -------
    q_lo, q_hi : float
        Flow along +j through ``j = 0`` and through ``j = n_a`` [m³/s].
    """
    scale = width * dx / (12.0 * viscosity)
    sources = edge_sources(problem, cavitated)
    if face_gap is not None:  # the half cell's wedge, 6 μ V_p (face - edge) / (Δx/2)
        wedge = 12.0 * viscosity * v_p / dx * np.stack(
            [face_gap[:, 0] - edge_gap[:, 0], edge_gap[:, 1] - face_gap[:, -1]], axis=1)
        full = ~np.stack([cavitated[:, 0], cavitated[:, -1]], axis=1)
        sources = sources + np.where(full, wedge, 0.0)
    out_lo, out_hi = edge_outflows(problem, p, sources, scale)
    couette = 0.5 * v_p * width * np.asarray(edge_gap).sum(axis=0)
    return float(couette[0] - out_lo), float(couette[1] + out_hi)
