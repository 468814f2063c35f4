"""Summaries: the few numbers of a run, built once for every command that reports them.

:func:`run_summary` is ``summary.json`` of ``crankfilm run``, a sweep case's summary and
a study point's (with the bearing sections None when only the piston ran, as in the sweeps'
piston job); :func:`piston_cli_summary` is what ``crankfilm piston --json`` prints. Units
follow the key names (:mod:`crankfilm.units`): films in µm, pressures in MPa, flows in
cm³/h, powers in W.

Summaries are strict JSON: a number that is not defined (h/σ of a smooth film, the
multiplier of a search that found no orbit and has no Newton matrix) is None, with what
it is (or why it is missing) in a text beside it, never NaN. A search that gave up says
``no attracting orbit within N revolutions`` (``orbit_search``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from crankfilm.results.finite import finite_or_none
from crankfilm.units import to_cm3_per_h, to_mpa, to_um

if TYPE_CHECKING:
    from crankfilm.config import Case
    from crankfilm.dynamics.piston import PistonRun
    from crankfilm.dynamics.shaft_orbit import CrankshaftRun

__all__ = ["BEARINGS", "BEARING_KEYS", "CONTACT_KEYS", "PISTON_KEYS", "bearing_summary",
           "multiplier_of", "orbit_verdict", "piston_cli_summary", "piston_summary",
           "run_summary", "search_summary", "stability_summary"]

#: Bearing sections of a summary, in the order of the crankshaft's bearings.
BEARINGS: tuple[str, ...] = ("main_bearing", "sub_bearing")
#: Keys of the mixed-lubrication numbers of every film section: the boundary (asperity)
#: share of the friction power [W], the largest asperity force [N], the share of the cycle
#: with asperity load above 1 % of the film's [-], and the smallest film parameter h/σ
#: (None for smooth surfaces, where it is not defined).
CONTACT_KEYS = ("contact_power_W", "max_contact_force_N", "contact_fraction",
                "min_film_parameter")
#: Keys of the piston section.
PISTON_KEYS = ("power_W", "leakage_cm3_per_h", "max_eccentricity_ratio", "min_film_um",
               *CONTACT_KEYS)
#: Keys of each bearing section.
BEARING_KEYS = ("power_W", "leakage_cm3_per_h", "max_eccentricity_ratio", "min_film_um",
                "max_pressure_MPa", "supply_cm3_per_h", "leakage_edge_gradient_cm3_per_h",
                "cavitated_fraction", *CONTACT_KEYS)


def piston_summary(run: PistonRun) -> dict[str, float | None]:
    """The piston section: cycle-mean power [W] (viscous and boundary) and leakage
    [cm³/h], the largest ``|e|``/C_p and the smallest film [µm] over the orbit, and the
    mixed-lubrication numbers (:data:`CONTACT_KEYS`)."""
    return {"power_W": run.power, "leakage_cm3_per_h": to_cm3_per_h(run.leakage),
            "max_eccentricity_ratio": run.max_eccentricity_ratio,
            "min_film_um": to_um(run.min_film),
            "contact_power_W": float(run.contact_power),
            "max_contact_force_N": float(run.max_contact_force),
            "contact_fraction": float(run.contact_fraction),
            "min_film_parameter": finite_or_none(run.min_film_parameter)}


def bearing_summary(shaft: CrankshaftRun | None, i: int) -> dict[str, float | None]:
    """Bearing ``i``'s section (all None, ``null``, without a shaft run): cycle-mean power [W] and
    side leakage [cm³/h] (conserved and second order,
    :func:`crankfilm.film.bearing.film_flows`: under jfo it equals the feed flow over the
    cycle), the largest centre eccentricity ratio, the smallest film [µm], the peak
    pressure [MPa], the cycle-mean flow in through the feed [cm³/h] (the short model: its
    leakage), the diagnostic ``leakage_edge_gradient_cm3_per_h`` (the same leakage from
    the one-sided edge pressure gradients [cm³/h]; it differs by the discretisation
    error and is not conserved), the cycle-mean cavitated share of the film area [-] and
    the mixed-lubrication numbers (:data:`CONTACT_KEYS`)."""
    if shaft is None:
        return dict.fromkeys(BEARING_KEYS, None)
    cyc = shaft.cycle
    centre = cyc.eccentricity[:, i, 0, :]
    contact = {"contact_power_W": float(shaft.contact_power[i]),
               "max_contact_force_N": float(shaft.max_contact_force[i]),
               "contact_fraction": float(shaft.contact_fraction[i]),
               "min_film_parameter": finite_or_none(shaft.min_film_parameter[i])}
    return {"power_W": float(cyc.power[:, i].mean()),
            "leakage_cm3_per_h": to_cm3_per_h(cyc.leakage[:, i].mean()),
            "max_eccentricity_ratio": float(np.hypot(centre[:, 0], centre[:, 1]).max()),
            "min_film_um": to_um(cyc.min_film[:, i].min()),
            "max_pressure_MPa": to_mpa(cyc.max_pressure[:, i].max()),
            "supply_cm3_per_h": to_cm3_per_h(cyc.supply[:, i].mean()),
            "leakage_edge_gradient_cm3_per_h": to_cm3_per_h(
                cyc.leakage_edge_gradient[:, i].mean()),
            "cavitated_fraction": float(cyc.cavitated[:, i].mean()), **contact}


def orbit_verdict(converged: bool, revolutions: int) -> str:
    """One line on an orbit search: found, or ``no attracting orbit within N revolutions``."""
    if converged:
        return f"attracting orbit found in {revolutions} revolutions"
    return f"no attracting orbit within {revolutions} revolutions"


def multiplier_of(converged: bool, value: float | None) -> str:
    """What a reported largest multiplier is of (the text beside it in every summary)."""
    if converged:
        return "the attracting orbit (all |lambda| < 1)"
    if value is not None:
        return ("the last Newton (shooting) matrix of a search that gave up: not the "
                "stability of an orbit")
    return "none: the search gave up before a revolution with tangent (no Newton matrix)"


def stability_summary(piston: PistonRun, shaft: CrankshaftRun | None) -> dict[str, Any]:
    """The ``stability`` section: each part's largest multiplier (None where there is
    none: ``null``) and, beside it, what it is the multiplier of."""
    out: dict[str, Any] = {}
    for part, run in (("piston", piston), ("shaft", shaft)):
        if run is None:
            out.update({f"{part}_max_multiplier": None,
                        f"{part}_max_multiplier_of": "not computed: only the piston ran"})
            continue
        value = finite_or_none(run.max_multiplier)
        out.update({f"{part}_max_multiplier": value,
                    f"{part}_max_multiplier_of": multiplier_of(run.converged, value)})
    return out


def search_summary(piston: PistonRun, shaft: CrankshaftRun | None) -> dict[str, Any]:
    """The ``orbit_search`` section: per part, whether it found an attracting orbit, the
    revolutions it took, its residual ``max |P(x) - x|`` (the orbit's; of a search that
    gave up, its smallest) [scaled], the verdict and how it went."""
    out: dict[str, Any] = {}
    for part, run in (("piston", piston), ("shaft", shaft)):
        if run is None:
            out.update({f"{part}_converged": None, f"{part}_revolutions": None,
                        f"{part}_residual": None,
                        f"{part}_verdict": "not computed: only the piston ran",
                        f"{part}_search": "not computed: only the piston ran"})
            continue
        residual = run.change if part == "piston" else run.result.residual
        message = run.message if part == "piston" else run.result.message
        out.update({f"{part}_converged": bool(run.converged),
                    f"{part}_revolutions": int(run.cycles),
                    f"{part}_residual": finite_or_none(residual),
                    f"{part}_verdict": orbit_verdict(run.converged, run.cycles),
                    f"{part}_search": message})
    return out


def run_summary(case: Case, model: str, piston: PistonRun, shaft: CrankshaftRun | None,
                wall: float) -> dict[str, Any]:
    """``summary.json``: the case, the model, convergence, and the piston, bearing,
    stability and orbit-search sections (strict JSON: nothing non-finite).

    Parameters
    ----------
    case, model
        The case and the bearing model it ran under.
    piston
        The piston's orbit.
    shaft
        The shaft's orbit; None when only the piston ran (bearing sections and the
        shaft's numbers None, ``converged`` and ``cycles`` the piston's).
    wall
        Wall time of the run [s].
    """
    converged = piston.converged and (shaft is None or shaft.converged)
    return {
        "case": case.name,
        "bearing_model": model,
        "converged": bool(converged),
        "cycles": int(piston.cycles + (shaft.cycles if shaft is not None else 0)),
        "wall_time_s": float(wall),
        "piston": piston_summary(piston),
        **{name: bearing_summary(shaft, i) for i, name in enumerate(BEARINGS)},
        "stability": stability_summary(piston, shaft),
        "orbit_search": search_summary(piston, shaft),
    }


def piston_cli_summary(run: PistonRun) -> dict[str, Any]:
    """What ``crankfilm piston --json`` prints: convergence, the revolutions, the residual
    and verdict of the search, the piston section and the largest multiplier (None when
    there is none, with what it is of beside it)."""
    search = search_summary(run, None)
    stab = stability_summary(run, None)
    return {"converged": run.converged, "cycles": run.cycles,
            "residual": search["piston_residual"], "verdict": search["piston_verdict"],
            **piston_summary(run),
            "piston_max_multiplier": stab["piston_max_multiplier"],
            "piston_max_multiplier_of": stab["piston_max_multiplier_of"]}
