"""The oil flows through the skirt film's edges (the piston's leakage)."""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING

from crankfilm.film import skirt_jfo
from crankfilm.film.leakage import sliding_edge_flows

if TYPE_CHECKING:
    from crankfilm.film.jfo import JFOTerms
    from crankfilm.film.problem import FilmProblem, FilmSolution
    from crankfilm.film.skirt_geometry import _Geometry

__all__ = ["edge_flows", "with_flows"]


def edge_flows(sol: FilmSolution, geo: _Geometry, v_p: float, width: float, viscosity: float,
               terms: JFOTerms | None, problem: FilmProblem) -> tuple[float, float]:
    """Flows along +x′ through the top and bottom edges [m³/s]: under jfo the balance's
    own through the first and last rings of faces; else the edge faces' flow plus the
    edge half cells' source (:func:`crankfilm.film.leakage.sliding_edge_flows`: second
    order). ``v_p`` [m/s], ``width`` R Δθ [m], ``viscosity`` μ [Pa s]."""
    if terms is not None:
        q = skirt_jfo.face_flows(viscosity, sol, terms, geo.h_af, geo.dx, v_p, width,
                                 geo.rough)
        return float(q[0]), float(q[-1])
    if geo.rough is None:
        return sliding_edge_flows(problem, sol.p, sol.cavitated, geo.h[:, [0, -1]], v_p,
                                  width, geo.dx, viscosity)
    return sliding_edge_flows(problem, sol.p, sol.cavitated, geo.rough.edge_gap, v_p, width,
                              geo.dx, viscosity, geo.rough.gap_a)


def with_flows(par, film, v_p: float):
    """``film`` (a :class:`~crankfilm.film.skirt.PistonFilm` solved with ``flows=False``)
    with its edge flows, ``par`` its :class:`~crankfilm.film.skirt.PistonParams`, ``v_p``
    the piston's axial velocity [m/s]; a film that has them is returned as it is."""
    if film.q_top is not None:
        return film
    q_top, q_bottom = edge_flows(film.solution, film.geometry, v_p,
                                 par.radius * par.grid.dtheta, par.viscosity, film.terms,
                                 film.problem)
    return dataclasses.replace(film, q_top=float(q_top), q_bottom=float(q_bottom))
