"""Case-to-solver adapters: the one place where a :class:`~crankfilm.config.Case` becomes
the plain parameter objects of the physics.

Everything below this module (mechanism, films, dynamics) takes those objects and never
sees the case; everything above (results, runs, studies, command line) goes through here.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from crankfilm.config import Bearing, Case, Piston, feed_kind
from crankfilm.config.feeds import FeedSpec
from crankfilm.config.tables import read_pressure_table
from crankfilm.constants import PATTERN_RATIO_RANGE
from crankfilm.dynamics.crankshaft import CrankshaftParams, FilmOptions, ShaftBearing, Unbalance
from crankfilm.dynamics.piston import CycleInputs
from crankfilm.dynamics.piston import cycle_inputs as _cycle_inputs
from crankfilm.film.feed import (
    AxialGroove,
    CircumferentialGroove,
    Feed,
    FeedSet,
    HmaxLine,
    JournalHole,
)
from crankfilm.film.journal import Grid, JournalBearing
from crankfilm.film.rough import Roughness, SkirtProfile, composite_modulus
from crankfilm.film.skirt import PistonParams
from crankfilm.mechanism.gas import CylinderPressure, GasParams
from crankfilm.mechanism.gas import cylinder_pressure as _cylinder_pressure
from crankfilm.mechanism.kinematics import SliderCrank
from crankfilm.mechanism.loads import Mechanism, crank_pin_force

__all__ = ["bearing_surface", "cycle_inputs", "cylinder_pressure", "feed", "gas_params",
           "journal_bearing", "mechanism", "piston_params", "piston_surface", "pin_force",
           "shaft_params", "skirt", "skirt_profile", "slider_crank"]


def slider_crank(case: Case) -> SliderCrank:
    """The slider crank of ``case``: crank radius, rod, pin offset, speed."""
    return SliderCrank(case.crank.radius, case.rod.length, case.crank.pin_offset,
                       case.operating.speed, case.rod.com_from_crank_pin)


def skirt(case: Case) -> tuple[SliderCrank, float, float]:
    """``(slider crank, skirt length L_p, bore length L_c)`` of ``case``: the arguments of
    :func:`~crankfilm.mechanism.kinematics.engaged_length` and
    :func:`~crankfilm.mechanism.kinematics.skirt_exit_angles`."""
    return slider_crank(case), case.piston.skirt_length, case.piston.bore_length


def mechanism(case: Case) -> Mechanism:
    """The moving parts of ``case`` and its shell pressure."""
    return Mechanism(slider_crank(case), case.piston.mass, case.piston.area, case.rod.mass,
                     case.rod.inertia, case.operating.case_pressure)


def gas_params(case: Case) -> GasParams:
    """The gas side of ``case`` (reads the measured table of the ``table`` model)."""
    op, gas = case.operating, case.gas
    table = read_pressure_table(gas.table) if gas.model == "table" else None
    return GasParams(gas.model, op.suction_pressure, op.discharge_pressure,
                     gas.clearance_volume_ratio, gas.polytropic_exponent, gas.refrigerant,
                     gas.suction_temperature, table)


def cylinder_pressure(case: Case) -> CylinderPressure:
    """The cylinder-pressure model of ``case``."""
    return _cylinder_pressure(gas_params(case), slider_crank(case), case.piston.area)


def pin_force(case: Case) -> Callable[[np.ndarray], np.ndarray]:
    """Crank-pin force S(φ) of ``case`` without piston friction, ``phi -> (n, 2)`` [N]."""
    return crank_pin_force(mechanism(case), cylinder_pressure(case))


def cycle_inputs(case: Case, steps: int) -> CycleInputs:
    """The piston's per-step inputs of ``case`` over one revolution of ``steps`` steps."""
    return _cycle_inputs(mechanism(case), cylinder_pressure(case), case.piston.skirt_length,
                         case.piston.bore_length, steps)


def _surface(film: Piston | Bearing, e1: float, nu1: float, e2: float, nu2: float
             ) -> Roughness | None:
    """The rough surfaces of one film section: E′ from the moduli unless given."""
    if film.roughness == 0.0:
        return None
    e = film.composite_modulus
    if e is None:
        e = composite_modulus(e1, nu1, e2, nu2)
    # The case admits γ to ten digits of 1/9 (written 0.1111111111): keep it in the tables.
    gamma = min(max(film.pattern_ratio, PATTERN_RATIO_RANGE[0]), PATTERN_RATIO_RANGE[1])
    return Roughness(sigma=film.roughness, density_radius=film.asperity_density_radius,
                     asperity_ratio=film.asperity_ratio, pattern_ratio=gamma, modulus=e,
                     boundary_friction=film.boundary_friction)


def piston_surface(case: Case) -> Roughness | None:
    """The skirt and bore surfaces of ``case``; None when ``piston.roughness`` is 0 (smooth).

    E′ is ``piston.composite_modulus`` where given, else
    :func:`~crankfilm.film.rough.composite_modulus` of the skirt's and the bore's moduli
    and Poisson ratios.
    """
    p = case.piston
    return _surface(p, p.skirt_modulus, p.skirt_poisson_ratio, p.bore_modulus,
                    p.bore_poisson_ratio)


def bearing_surface(bearing: Bearing) -> Roughness | None:
    """The journal and bushing surfaces of one bearing of a case; None when its roughness
    is 0 (smooth). E′ as in :func:`piston_surface`, from the journal's and the bushing's
    moduli."""
    b = bearing
    return _surface(b, b.journal_modulus, b.journal_poisson_ratio, b.bushing_modulus,
                    b.bushing_poisson_ratio)


def skirt_profile(case: Case) -> SkirtProfile | None:
    """The skirt profile of ``case``; None for the straight skirt (crown height, taper and
    ovality all 0). An unset ``piston.crown_position`` is the middle of the skirt."""
    p = case.piston
    if p.crown_height == 0.0 and p.taper == 0.0 and p.ovality == 0.0:
        return None
    x_c = 0.5 * p.skirt_length if p.crown_position is None else p.crown_position
    return SkirtProfile(crown_height=p.crown_height, crown_position=x_c, taper=p.taper,
                        ovality=p.ovality, skirt_length=p.skirt_length)


def piston_params(case: Case) -> PistonParams:
    """The piston and its skirt film of ``case``.

    ``piston.wall_oil_film`` becomes ``PistonParams.wall_film`` (None: a fully flooded
    bore); the surfaces and the profile are :func:`piston_surface` and
    :func:`skirt_profile` (None: smooth, straight).
    """
    p, n = case.piston, case.numerics
    return PistonParams(
        radius=p.radius, skirt_length=p.skirt_length, clearance=p.clearance, mass=p.mass,
        inertia=p.inertia, com=p.com_below_top, pin=p.pin_below_top,
        viscosity=case.oil.viscosity, omega=case.operating.speed,
        grid=Grid(*n.piston_grid),
        cavitation=n.cavitation if n.piston_cavitation == "same" else n.piston_cavitation,
        collapse_fraction=n.collapse_fraction, wall_film=p.wall_oil_film,
        surface=piston_surface(case), profile=skirt_profile(case),
    )


def journal_bearing(bearing: Bearing) -> JournalBearing:
    """The film geometry and surfaces of one bearing of a case (:func:`bearing_surface`)."""
    return JournalBearing(bearing.radius, bearing.length, bearing.clearance,
                          surface=bearing_surface(bearing))


def feed(bearing: Bearing, cavitation: str) -> FeedSet:
    """The oil feeds of one bearing of a case under ``cavitation``, as the film takes them.

    A ``feeds`` list is taken as given (``feed = "auto"`` adds nothing to it); without one,
    the single feed of ``feed``, ``groove_angle``, ``groove_width`` and ``supply_pressure``
    (``"auto"`` resolved by :func:`crankfilm.config.feed_kind`), as before the lists.
    """
    if bearing.feeds is None:
        return Feed(feed_kind(bearing.feed, cavitation), bearing.groove_angle,
                    bearing.groove_width, bearing.supply_pressure).feeds()
    return FeedSet(tuple(_feed_item(it) for it in bearing.feeds))


def _feed_item(it: FeedSpec) -> AxialGroove | CircumferentialGroove | JournalHole | HmaxLine:
    """One feed of a case's list as the film's feed (SI throughout)."""
    if it.type == "axial_groove":
        return AxialGroove(it.angle, it.width, it.pressure)
    if it.type == "circumferential_groove":
        return CircumferentialGroove(it.position, it.width, it.pressure)
    if it.type == "journal_hole":  # round: as wide around the journal as along it
        return JournalHole(it.angle, it.position, it.diameter, it.diameter, it.pressure)
    if it.type == "journal_slot":
        return JournalHole(it.angle, it.position, it.width, it.length, it.pressure,
                           round=False)
    return HmaxLine(it.pressure)


def shaft_params(case: Case, model: str | None = None, cavitation: str | None = None,
                 grid: Grid | None = None, **options) -> CrankshaftParams:
    """The crankshaft, its bearings and eccentric masses of ``case``.

    Parameters
    ----------
    case
        Validated case (SI).
    model, cavitation, grid
        Override ``case.numerics`` (bearing model, cavitation, bearing grid).
    **options
        Further :class:`~crankfilm.dynamics.journal.FilmOptions` fields (``newton_tol``,
        ``scheme``...). Each bearing's feed and surfaces are the case's (:func:`feed`,
        :func:`journal_bearing`).
    """
    num = case.numerics
    films = FilmOptions(
        viscosity=case.oil.viscosity,
        model=model or num.bearing_model,
        cavitation=cavitation or num.cavitation,
        grid=grid or Grid(*num.bearing_grid),
        collapse_fraction=num.collapse_fraction,
        **options,
    )
    bearings = tuple(
        ShaftBearing(label, journal_bearing(b), b.height, feed(b, films.cavitation))
        for label, b in (("main bearing", case.main_bearing), ("sub bearing", case.sub_bearing))
    )
    unb = tuple(Unbalance(e.name, e.mass_radius, e.angle, e.height)
                for e in case.eccentric_masses)
    cs = case.crankshaft
    return CrankshaftParams(cs.mass, cs.transverse_inertia, cs.polar_inertia, cs.pin_height,
                            case.operating.speed, bearings, unb, films)
