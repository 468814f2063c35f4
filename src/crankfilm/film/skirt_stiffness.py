"""The position derivatives of the skirt film's loads (its stiffness), for the piston's
Newton matrix and its step tangent.

Under reynolds cavitation three compiled passes on the solve's own bordered factor
(:func:`position_loads`; the numpy twin
:func:`crankfilm.film._skirt_twin.position_loads_reference`); under gumbel the same
parts from Python; under jfo one more solve with the mass-conserving film's own matrix.
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING

import numpy as np

from crankfilm.film import _skirt_stiffness_kernels as _sk
from crankfilm.film import jfo, reynolds, skirt_jfo, skirt_rough
from crankfilm.film._border_kernels import border_derivative
from crankfilm.film.skirt_geometry import _field_integrals, cosines, shear_through_gap

if TYPE_CHECKING:
    from crankfilm.film.skirt import PistonFilm, PistonParams

__all__ = ["position_fields", "position_loads", "with_stiffness"]


def with_stiffness(par: PistonParams, film: PistonFilm, v_p: float,
                   where: str = "piston") -> PistonFilm:
    """``film`` with its position derivatives (back-substitutions on the solve's factor;
    under jfo one more solve with its own matrix).

    Under jfo, on the solution's split (full and cavitated nodes held): the derivative at
    fixed start content, and (a time step) the part through the start position q_n,
    ``start_stiffness``, with the start's θ_n held (:func:`skirt_jfo.start_position_fields`).
    θ's own response in the cavity is left out of the friction's derivatives.

    Parameters
    ----------
    par
        Piston constants.
    film
        A film returned by :func:`skirt_film`.
    v_p : float
        Piston axial velocity V_p of that film [m/s].
    where
        Text naming the instant, for error messages.
    """
    factor = film.factor
    if film.terms is None and factor is not None and factor.border is not None:
        stiffness, friction_q = position_loads(par, film, v_p)
        extra = {}
    else:
        stiffness, friction_q, extra = _assembled(par, film, v_p)
    if film.contact is not None:
        stiffness = stiffness + film.contact.stiffness
        friction_q = friction_q + film.contact.friction_q
    return dataclasses.replace(film, stiffness=stiffness, friction_q=friction_q, **extra)


def position_loads(par: PistonParams, film: PistonFilm,
                   v_p: float) -> tuple[np.ndarray, np.ndarray]:
    """∂(F_h, M_h + M_f)/∂(e_t, e_b) (2, 2) [N/m, N] and ∂F_f,X/∂(e_t, e_b) (2,) [N/m] of a
    Reynolds film solved on one bordered factor (``film.factor.border``), asperities
    excluded: three compiled passes (:mod:`crankfilm.film._skirt_stiffness_kernels`)."""
    g, geo, fac = par.grid, film.geometry, film.factor
    rg = geo.rough
    none = _NONE
    rough = np.bool_(rg is not None)
    width, dx, cos_n = float(par.radius * g.dtheta), float(geo.dx), cosines(g)
    mu, v_p = float(par.viscosity), float(v_p)
    dgt, dga, df = _sk.position_terms(
        rough, geo.h_tf, geo.h_af, rg.dcond_t if rough else none,
        rg.dcond_a if rough else none, rg.dgap_a if rough else none,
        rg.d2gap_n if rough else none, geo.shape_tf, geo.shape_af, geo.shape_n, cos_n, width,
        dx, float(par.skirt_length), mu, float(film.velocity[0]), float(film.velocity[1]), v_p)
    dp = border_derivative(fac.a, fac.band, fac.pos, *fac.border, dgt, dga, df, fac.p_lin)
    return _sk.derivative_loads(
        dp, film.solution.p, rough, geo.h, rg.dshear if rough else geo.h,
        rg.dlever if rough else geo.h, np.ascontiguousarray(geo.lever), geo.shape_n, geo.x,
        cos_n, dx, float(par.com), float(par.radius), float(g.dtheta), mu, v_p)


#: The rough fields' stand-in for a smooth film (not read).
_NONE = np.zeros((0, 0))


def position_fields(par: PistonParams, film: PistonFilm,
                    v_p: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """∂gt, ∂ga and (Reynolds and Gümbel) ∂f_0 per unit (e_t, e_b) of ``film``, in numpy
    (the compiled form is :func:`crankfilm.film._skirt_stiffness_kernels.position_terms`);
    ∂f_0 is None under jfo, whose sources differentiate with their own terms."""
    g, geo, mu = par.grid, film.geometry, par.viscosity
    width, L = par.radius * g.dtheta, par.skirt_length
    rough = geo.rough is not None
    if rough:
        dgt, dga = skirt_rough.conductances(geo, width)[2:]
    else:
        dgt = 3.0 * geo.h_tf**2 * geo.shape_tf / width**2
        dga = 3.0 * geo.h_af**2 * geo.shape_af / geo.dx**2
    if film.terms is not None:
        return dgt, dga, None
    if rough:
        return dgt, dga, skirt_rough.reynolds_source_derivative(geo, mu, film.velocity, v_p)
    # Couette source 6 μ V_p ∂h/∂x′ = -6 μ V_p (e_b - e_t)/L cos θ.
    cos_n = cosines(g)[:, None]
    df = np.broadcast_to(np.stack([6.0 * mu * v_p / L * cos_n, -6.0 * mu * v_p / L * cos_n]),
                         (2, g.n_theta, g.n_axial + 1))
    return dgt, dga, df


def _assembled(par, film, v_p):
    """(stiffness, friction_q, extra) of a Gümbel or jfo film (or one without its factor),
    part by part; asperities excluded."""
    geo, prob, sol, mu = film.geometry, film.problem, film.solution, par.viscosity
    dgt, dga, df = position_fields(par, film, v_p)
    theta, extra = 1.0, {}
    if film.terms is None:
        if film.factor is not None:  # back-substitutions on the solve's own factor
            dq = reynolds.factor_derivative(film.factor, dgt, dga, df)
        else:
            dq = reynolds.position_derivative(prob, sol, dgt, dga, np.ascontiguousarray(df),
                                              par.cavitation)
    else:
        terms, theta = film.terms, sol.theta
        dc = skirt_jfo.couette_derivative(geo, mu, v_p, terms)
        ds = skirt_jfo.steady_squeeze_derivative(geo, mu, sol, film.velocity)
        dq = jfo.position_derivative(prob, terms, sol, dgt, dga, dc, ds)
        if sol.dt is not None:
            dq0 = skirt_jfo.start_position_fields(prob, terms, sol, terms.unit, sol.dt)
            f0, m0, fr0 = _field_integrals(par, geo, dq0)
            extra = {"start_stiffness": np.array([f0, m0]), "friction_q0": fr0}
    force, moment, fr_p = _field_integrals(par, geo, dq)
    # The shear also changes through h itself (Couette μ V_p θ/h, Poiseuille lever h/2).
    fr_geo, mf_geo = shear_through_gap(par, geo, sol.p, theta, v_p)
    return np.array([force, moment + mf_geo]), fr_p + fr_geo, extra
