"""Summaries: the few numbers of a run, built once for every command that reports them.

:func:`run_summary` is ``summary.json`` of ``crankfilm run``, a sweep case's summary and
a study point's (with the bearing sections NaN when only the piston ran, as in the sweeps'
piston job); :func:`piston_cli_summary` is what ``crankfilm piston --json`` prints. Units
follow the key names (:mod:`crankfilm.units`): films in µm, pressures in MPa, flows in
cm³/h, powers in W.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from crankfilm.units import to_cm3_per_h, to_mpa, to_um

if TYPE_CHECKING:
    from crankfilm.config import Case
    from crankfilm.dynamics.piston import PistonRun
    from crankfilm.dynamics.shaft_orbit import CrankshaftRun

__all__ = ["BEARINGS", "BEARING_KEYS", "CONTACT_KEYS", "PISTON_KEYS", "bearing_summary",
           "piston_cli_summary", "piston_summary", "run_summary"]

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
                "max_pressure_MPa", "supply_cm3_per_h", "side_flow_cm3_per_h",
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
            "min_film_parameter": _optional(run.min_film_parameter)}


def _optional(value: float | None) -> float | None:
    """A number that smooth surfaces do not define: None (``null`` in JSON), never NaN."""
    return None if value is None or not math.isfinite(value) else float(value)


def bearing_summary(shaft: CrankshaftRun | None, i: int) -> dict[str, float]:
    """Bearing ``i``'s section (all NaN without a shaft run): cycle-mean power [W] and
    leakage [cm³/h], the largest centre eccentricity ratio, the smallest film [µm], the
    peak pressure [MPa], the cycle-mean flow in through the feed [cm³/h] (the short model:
    its leakage), the cycle-mean side flow as the finite volumes conserve it [cm³/h]
    (under jfo it equals the feed flow over the cycle; ``leakage_cm3_per_h`` takes the edge
    gradient to second order instead, and differs from it by the discretisation error)
    the cycle-mean cavitated share of the film area [-] and the mixed-lubrication numbers
    (:data:`CONTACT_KEYS`)."""
    if shaft is None:
        return dict.fromkeys(BEARING_KEYS, math.nan)
    cyc = shaft.cycle
    centre = cyc.eccentricity[:, i, 0, :]
    contact = {"contact_power_W": float(shaft.contact_power[i]),
               "max_contact_force_N": float(shaft.max_contact_force[i]),
               "contact_fraction": float(shaft.contact_fraction[i]),
               "min_film_parameter": _optional(shaft.min_film_parameter[i])}
    return {"power_W": float(cyc.power[:, i].mean()),
            "leakage_cm3_per_h": to_cm3_per_h(cyc.leakage[:, i].mean()),
            "max_eccentricity_ratio": float(np.hypot(centre[:, 0], centre[:, 1]).max()),
            "min_film_um": to_um(cyc.min_film[:, i].min()),
            "max_pressure_MPa": to_mpa(cyc.max_pressure[:, i].max()),
            "supply_cm3_per_h": to_cm3_per_h(cyc.supply[:, i].mean()),
            "side_flow_cm3_per_h": to_cm3_per_h(cyc.side_flow[:, i].mean()),
            "cavitated_fraction": float(cyc.cavitated[:, i].mean()), **contact}


def run_summary(case: Case, model: str, piston: PistonRun, shaft: CrankshaftRun | None,
                wall: float) -> dict[str, Any]:
    """``summary.json``: the case, the model, convergence, and the piston, bearing and
    stability sections.

    Parameters
    ----------
    case, model
        The case and the bearing model it ran under.
    piston
        The piston's orbit.
    shaft
        The shaft's orbit; None when only the piston ran (bearing sections NaN, the
        shaft's multiplier NaN, ``converged`` and ``cycles`` the piston's).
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
        "stability": {"piston_max_multiplier": piston.max_multiplier,
                      "shaft_max_multiplier": (shaft.max_multiplier if shaft is not None
                                               else math.nan)},
    }


def piston_cli_summary(run: PistonRun) -> dict[str, Any]:
    """What ``crankfilm piston --json`` prints: convergence, the piston section and the
    largest Floquet multiplier."""
    return {"converged": run.converged, "cycles": run.cycles, **piston_summary(run),
            "piston_max_multiplier": run.max_multiplier}
