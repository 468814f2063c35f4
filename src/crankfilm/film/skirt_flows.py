"""The oil flows through the skirt film's edges (the piston's leakage)."""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING

import numpy as np

from crankfilm.film import _skirt_kernels as _k
from crankfilm.film import skirt_jfo

if TYPE_CHECKING:
    from crankfilm.film.jfo import JFOTerms
    from crankfilm.film.problem import FilmProblem, FilmSolution
    from crankfilm.film.skirt_geometry import _Geometry

__all__ = ["edge_flows", "with_flows"]


def edge_flows(sol: FilmSolution, geo: _Geometry, v_p: float, width: float, viscosity: float,
               terms: JFOTerms | None, problem: FilmProblem) -> tuple[float, float]:
    """Flows along +x′ through the top and bottom edges [m³/s]: under jfo the balance's
    own through the first and last rings of faces; else the edge faces' flow plus the
    edge half cells' source (second order). ``v_p`` [m/s], ``width`` R Δθ [m],
    ``viscosity`` μ [Pa s].

    The latter in one compiled pass (:func:`crankfilm.film._skirt_kernels.edge_flows`);
    its numpy twin is :func:`crankfilm.film.leakage.sliding_edge_flows`
    (:func:`crankfilm.film._skirt_twin.edge_flows_numpy`).
    """
    if terms is not None:
        q = skirt_jfo.face_flows(viscosity, sol, terms, geo.h_af, geo.dx, v_p, width,
                                 geo.rough)
        return float(q[0]), float(q[-1])
    rg = geo.rough
    edge_gap = geo.h[:, [0, -1]] if rg is None else rg.edge_gap
    face_gap = _NO_FACES if rg is None else rg.gap_a
    return _k.edge_flows(problem.f[0], problem.ga, sol.p, sol.cavitated, edge_gap, face_gap,
                         np.bool_(rg is not None), float(v_p), float(width), float(geo.dx),
                         float(viscosity))


_NO_FACES = np.zeros((0, 0))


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
