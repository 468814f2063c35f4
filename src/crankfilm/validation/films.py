"""Validation of the films: Raimondi & Boyd, Ocvirk and the short limit, Petroff, and the
closed-form squeeze and sliding films of a concentric piston sleeve."""

from __future__ import annotations

import csv
import dataclasses
from importlib import resources

import numpy as np

from crankfilm.validation.common import MU, OMEGA, Comparison

RAIMONDI_BOYD = "Raimondi & Boyd (1958), ASLE Trans. 1(1):159–209, full (360°) bearing"
OCVIRK = "Ocvirk (1952) short-bearing closed forms, π film"

#: Raimondi–Boyd quantities compared: key, label, tolerance, kind.
RB_QUANTITIES = (
    ("sommerfeld", "Sommerfeld number S", 0.02, "rel"),
    ("attitude_deg", "attitude angle [deg]", 1.5, "abs"),
    ("friction_variable", "friction variable (R/C) f", 0.02, "rel"),
    ("flow_variable", "flow variable Q/(R C N L)", 0.02, "rel"),
    ("side_flow_ratio", "side-flow ratio Q_s/Q", 0.02, "abs"),
    ("p_over_pmax", "P/p_max", 0.04, "rel"),
)


def raimondi_boyd_table() -> list[dict[str, float]]:
    """Rows of the Raimondi–Boyd table shipped with the package
    (``config/data/raimondi_boyd.csv``)."""
    text = resources.files("crankfilm").joinpath("config", "data", "raimondi_boyd.csv").read_text()
    lines = [ln for ln in text.splitlines() if not ln.startswith("#")]
    return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(lines)]


def raimondi_boyd(row: dict[str, float] | None = None) -> list[Comparison]:
    """The finite model (Reynolds cavitation, oil fed on the line of maximum film, default
    grid) against one row of the Raimondi–Boyd table, or every row when ``row`` is None.

    Q_s of the side-flow ratio is the leakage the film reports (conserved and second
    order, :func:`crankfilm.film.bearing.film_flows`)."""
    from crankfilm.film.steady import dimensionless

    rows = raimondi_boyd_table() if row is None else [row]
    out = []
    for r in rows:
        got = dimensionless(r["l_over_d"], r["eps"], "finite", "reynolds", "hmax")
        case = f"L/D = {r['l_over_d']:g}, ε = {r['eps']:g}"
        out += [Comparison("Raimondi–Boyd", case, label, float(got[key]), r[key], tol, kind,
                           RAIMONDI_BOYD) for key, label, tol, kind in RB_QUANTITIES]
    return out


#: (L/D, ε) of the Ocvirk comparison on the default grid.
OCVIRK_POINTS = tuple((ld, e) for ld in (0.25, 0.5, 1.0) for e in (0.1, 0.3, 0.5, 0.7))
#: At ε = 0.9 the pressure peak is narrow: the θ quadrature needs more nodes.
OCVIRK_FINE = (0.5, 0.9, (288, 24))
_OCVIRK_QUANTITIES = {
    "sommerfeld": "Sommerfeld number S",
    "attitude": "tan(attitude angle)",
    "side_flow_ratio": "side-flow ratio Q_s/Q",
}


def ocvirk_short_bearing(l_over_d: float, eps: float, grid: tuple[int, int] | None = None,
                         cavitation: str = "gumbel",
                         quantities: tuple[str, ...] = tuple(_OCVIRK_QUANTITIES),
                         ) -> list[Comparison]:
    """The short-bearing model against Ocvirk's closed forms, relative tolerance 0.5 %.

    ``quantities`` among ``"sommerfeld"``, ``"attitude"`` (compared as the tangent of the
    attitude angle) and ``"side_flow_ratio"``; ``grid`` as (n_θ, n_axial), default grid
    when None.
    """
    from crankfilm.film.journal import Grid
    from crankfilm.film.steady import dimensionless, ocvirk

    got = dimensionless(l_over_d, eps, "short", cavitation, "none",
                        Grid(*grid) if grid else None)
    ref = ocvirk(l_over_d, eps)
    got["attitude"] = float(np.tan(np.radians(got["attitude_deg"])))
    ref["attitude"] = float(np.tan(np.radians(ref["attitude_deg"])))
    case = f"L/D = {l_over_d:g}, ε = {eps:g}" + (f", {grid[0]}x{grid[1]} grid" if grid else "")
    return [Comparison("Ocvirk", case, _OCVIRK_QUANTITIES[k], float(got[k]), float(ref[k]),
                       0.005, "rel", OCVIRK) for k in quantities]


def ocvirk_all() -> list[Comparison]:
    """:func:`ocvirk_short_bearing` at :data:`OCVIRK_POINTS`, and at :data:`OCVIRK_FINE`
    (S and Q_s/Q, Reynolds cavitation)."""
    out = [c for ld, e in OCVIRK_POINTS for c in ocvirk_short_bearing(ld, e)]
    ld, e, grid = OCVIRK_FINE
    return out + ocvirk_short_bearing(ld, e, grid, "reynolds", ("sommerfeld", "side_flow_ratio"))


#: L/D values of the finite-to-short limit, longest first.
SHORT_LIMIT_L_OVER_D = (0.5, 0.25, 0.125)


def finite_to_short_ratios(eps: float) -> list[float]:
    """Load ratio finite / short (Gümbel, no feed) at each L/D of :data:`SHORT_LIMIT_L_OVER_D`."""
    from crankfilm.film.steady import dimensionless

    ratios = []
    for ld in SHORT_LIMIT_L_OVER_D:
        fin = dimensionless(ld, eps, "finite", "gumbel", "none")
        sho = dimensionless(ld, eps, "short", "gumbel", "none")
        ratios.append(float(sho["sommerfeld"] / fin["sommerfeld"]))
    return ratios


def finite_to_short_limit(eps: float, ratios: list[float] | None = None) -> Comparison:
    """The finite model's load capacity tends to the short model's as L/D → 0 (within 3 %
    at L/D = 1/8); ``ratios`` from :func:`finite_to_short_ratios` if already computed."""
    ratios = finite_to_short_ratios(eps) if ratios is None else ratios
    return Comparison("Short-bearing limit", f"ε = {eps:g}, L/D = 1/8",
                      "load ratio finite / short", ratios[-1], 1.0, 0.03, "abs",
                      "short-bearing theory: the θ-diffusion term vanishes as L/D → 0")


def petroff_friction() -> list[Comparison]:
    """Friction of a nearly concentric journal (ε = 1e-4, main bearing, default grid)
    against Petroff's T = 2π μ ω R³ L / C."""
    from crankfilm.film.bearing import solve_bearing
    from crankfilm.film.journal import Grid, JournalBearing, JournalState

    b = JournalBearing(radius=8e-3, length=19.5e-3, clearance=11e-6)
    bf = solve_bearing(b, Grid(), JournalState(x=1e-4 * b.clearance), OMEGA, MU)
    petroff = 2 * np.pi * MU * OMEGA * b.radius**3 * b.length / b.clearance
    src = "Petroff (1883): T = 2π μ ω R³ L / C"
    case = "main bearing, ε = 1e-4"
    return [
        Comparison("Petroff", case, "friction torque", float(bf.loads.friction_torque),
                   petroff, 1e-4, "rel", src, "N m"),
        Comparison("Petroff", case, "friction power", float(bf.loads.power), petroff * OMEGA,
                   1e-4, "rel", src, "W"),
    ]


# --------------------------------------------------------------------------------------
# the piston film: closed forms of a concentric sleeve

SLEEVE = "closed form of a concentric sleeve: p = P(x′) cos θ, P″ − P/R² = −12 μ ė / C³"


def _piston_params(grid, cavitation: str):
    from crankfilm import adapters
    from crankfilm.config import load_case

    # The closed forms are of the smooth film: the case's default surfaces are rough, so
    # the checks ask for smooth ones (and a straight skirt) explicitly.
    return dataclasses.replace(adapters.piston_params(load_case(None, [])), grid=grid,
                               cavitation=cavitation, surface=None, profile=None)


def sleeve_squeeze_force(par, edot: float) -> float:
    """Full-film squeeze force of a concentric sleeve moving sideways at ``edot`` [N].

    p = P(x′) cos θ with P″ − P/R² = −12 μ ė / C³ and P(0) = P(L) = 0, so
    F = −π R (12 μ ė R² / C³) (L − 2 R tanh(L / 2R)).
    """
    R, L, C, mu = par.radius, par.skirt_length, par.clearance, par.viscosity
    return float(-np.pi * R * (12 * mu * edot * R**2 / C**3) * (L - 2 * R * np.tanh(L / (2 * R))))


def squeeze_film_half(edot: float = 1e-4) -> Comparison:
    """Half-Sommerfeld (Gümbel) squeeze film of the concentric baseline skirt (96 x 48):
    half the full-film closed form, within 1 %."""
    from crankfilm.dynamics.piston import skirt_film
    from crankfilm.film.journal import Grid

    par = _piston_params(Grid(96, 48), "gumbel")
    film = skirt_film(par, np.zeros(2), np.array([edot, edot]), 0.0, par.skirt_length, 0.0)
    return Comparison("Squeeze film", "skirt, Gümbel, ė = 0.1 mm/s", "lateral force",
                      film.force, 0.5 * sleeve_squeeze_force(par, edot), 0.01, "rel",
                      "half of the " + SLEEVE, "N")


def squeeze_film_full(cavitation: str, edot: float = 1e-4) -> Comparison:
    """Squeeze film with a top pressure (1e10 Pa) that keeps the whole film positive: the
    full-film closed form, within 1 %, under either cavitation condition."""
    from crankfilm.dynamics.piston import skirt_film
    from crankfilm.film.journal import Grid

    par = _piston_params(Grid(96, 48), cavitation)
    film = skirt_film(par, np.zeros(2), np.array([edot, edot]), 0.0, par.skirt_length, 1e10)
    if film.solution.cavitated.sum():
        raise RuntimeError("the squeeze film cavitated; the closed form does not apply")
    return Comparison("Squeeze film", f"skirt, {cavitation}, uncavitated", "lateral force",
                      film.force, sleeve_squeeze_force(par, edot), 0.01, "rel", SLEEVE, "N")


def concentric_sliding_film(p_top: float) -> list[Comparison]:
    """Concentric skirt sliding at 3 m/s over 0.8 L_p with a top pressure ``p_top``: the
    friction is μ V_p A / C + π R C p_top and the flow past the top is the Couette plus the
    Poiseuille flow, both to 1e-9."""
    from crankfilm.dynamics.piston import skirt_film
    from crankfilm.film.journal import Grid

    par = _piston_params(Grid(36, 20), "reynolds")
    R, C, mu = par.radius, par.clearance, par.viscosity
    v_p, l_p = 3.0, 0.8 * par.skirt_length
    film = skirt_film(par, np.zeros(2), np.zeros(2), v_p, l_p, p_top)
    area = 2 * np.pi * R * l_p
    q = 2 * np.pi * R * (v_p * C / 2 + C**3 * p_top / (12 * mu * l_p))
    case = f"skirt, V_p = 3 m/s, p_top = {p_top / 1e6:g} MPa"
    return [
        Comparison("Sliding film", case, "friction force", film.friction,
                   -(mu * v_p * area / C + np.pi * R * C * p_top), 1e-9, "rel",
                   "τ = μ V_p / C − (C/2) ∂p/∂x′, linear pressure drop", "N"),
        Comparison("Sliding film", case, "flow past the top", film.q_top, q, 1e-9, "rel",
                   "Couette V_p C/2 plus Poiseuille C³ Δp / (12 μ l_p) per unit width",
                   "m³/s"),
    ]


