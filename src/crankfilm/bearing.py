"""One journal-bearing film at one instant, by either model: the entry point of the dynamics."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from crankfilm import reynolds
from crankfilm.bearing_loads import BearingLoads, bearing_loads
from crankfilm.errors import InputError
from crankfilm.film import Grid, JournalBearing, JournalState, journal_problem
from crankfilm.reynolds import FilmSolution
from crankfilm.short_bearing import solve_short

BearingModel = Literal["finite", "short"]
MODELS = ("finite", "short")


@dataclass(frozen=True)
class BearingFilm:
    """Solved film: pressure fields, film thickness and loads."""

    solution: FilmSolution
    h: np.ndarray
    loads: BearingLoads


def solve_bearing(
    bearing: JournalBearing,
    grid: Grid,
    state: JournalState,
    omega: float,
    viscosity: float,
    model: BearingModel = "finite",
    cavitation: reynolds.Cavitation = "reynolds",
    feed: str = "none",
    method: reynolds.Method = "direct",
    warm: FilmSolution | None = None,
    where: str = "bearing",
    sor_tol: float = 1e-9,
) -> BearingFilm:
    """Pressure, loads and damping of a journal bearing.

    Parameters
    ----------
    bearing, grid, state
        Geometry [m], grid and journal state [m, rad, m/s, rad/s].
    omega : float
        Journal speed [rad/s].
    viscosity : float
        μ [Pa s].
    model : {"finite", "short"}
        2-D Reynolds equation, or the short-bearing approximation on the same grid.
    cavitation : {"reynolds", "gumbel"}
    feed : {"none", "hmax"}
        ``"hmax"``: p = 0 along the line of maximum film (finite model only; the short
        model has no circumferential flow for a feed line to act on).
    method : {"direct", "sor"}
        Finite model only.
    warm
        Previous solution to start from.
    where
        Label for error messages (bearing name and crank angle).
    sor_tol
        Convergence tolerance of the SOR reference (relative change per sweep).
    """
    if model not in MODELS:
        raise InputError("model", model, f"must be one of {', '.join(MODELS)}")
    if not viscosity > 0.0:
        raise InputError("viscosity", viscosity, "must be positive")
    if model == "finite":
        problem, h = journal_problem(bearing, grid, state, omega, viscosity, feed)
        sol = reynolds.solve(problem, cavitation, method, warm, where=where, sor_tol=sor_tol)
    else:
        sol, h = solve_short(bearing, grid, state, omega, viscosity, cavitation)
    return BearingFilm(sol, h, bearing_loads(sol, h, bearing, grid, state, omega, viscosity))
