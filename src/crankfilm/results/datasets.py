"""Results as xarray datasets over crank angle, each variable with a ``units`` attribute.

The case travels with the results: every case field becomes a dataset attribute named
``section.field`` with its SI value (eccentric masses as ``eccentric_masses.NAME.field``).
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

from crankfilm.film.loads import M3S_TO_CM3H

if TYPE_CHECKING:
    from crankfilm.config import Case
    from crankfilm.dynamics.piston import PistonRun

#: Units and descriptions of the piston outputs (see :mod:`crankfilm.dynamics.piston`).
PISTON_VARIABLES = {
    "e_top": ("m", "skirt-axis displacement (+Y) at the piston top"),
    "e_pin": ("m", "skirt-axis displacement at the piston pin"),
    "e_boundary": ("m", "skirt-axis displacement at the skirt boundary x' = l_p"),
    "e_bottom": ("m", "skirt-axis displacement at the skirt bottom"),
    "e_t_dot": ("m/s", "rate of e_top"),
    "e_b_dot": ("m/s", "rate of e_bottom"),
    "min_film": ("m", "smallest film thickness over the engaged skirt"),
    "min_film_at": ("m", "distance of the smallest film below the top"),
    "friction": ("N", "axial viscous force on the piston, +X towards the head"),
    "power": ("W", "friction power -F_f V_p"),
    "q_top": ("m^3/s", "oil flow past the top edge, cylinder -> crankcase positive"),
    "q_bottom": ("m^3/s", "oil flow past the skirt boundary, towards the crankcase positive"),
    "force": ("N", "lateral film force F_h"),
    "moment": ("N*m", "film moment about the centre of mass (pressure + friction)"),
    "max_pressure": ("Pa", "peak film pressure (gauge)"),
    "T_x": ("N", "rod force on the piston, X"),
    "T_y": ("N", "rod force on the piston, Y"),
    "S_x": ("N", "rod force on the crankshaft, X"),
    "S_y": ("N", "rod force on the crankshaft, Y"),
    "l_p": ("m", "engaged skirt length"),
    "v_p": ("m/s", "piston axial velocity"),
    "p_top": ("Pa", "cylinder pressure above the case pressure"),
}


def case_attributes(case: Case) -> dict[str, float | int | str]:
    """Flat ``section.field -> SI value`` attributes of a case (netCDF-safe types)."""
    attrs: dict[str, float | int | str] = {"case": case.name}
    for f in dataclasses.fields(case):
        obj = getattr(case, f.name)
        items = obj if isinstance(obj, tuple) else [obj]
        if not dataclasses.is_dataclass(items[0] if items else None):
            continue
        for o in items:
            prefix = f.name if not isinstance(obj, tuple) else f"{f.name}.{o.name}"
            for g in dataclasses.fields(o):
                v = getattr(o, g.name)
                if v is None:
                    continue
                if isinstance(v, tuple):
                    v = "x".join(str(x) for x in v)
                elif isinstance(v, bool):
                    v = int(v)
                elif not isinstance(v, int | float | str):
                    v = str(v)
                attrs[f"{prefix}.{g.name}"] = v
    return attrs


def piston_dataset(run: PistonRun, case: Case) -> xr.Dataset:
    """The piston's periodic orbit, its stability and the revolutions that found it."""
    deg = np.degrees(run.phi)
    data = {f"piston_{k}": ("crank_angle", run.outputs[k], {"units": u, "long_name": d})
            for k, (u, d) in PISTON_VARIABLES.items()}
    n_steps = run.phi.size
    step_deg = np.arange(1, run.history.shape[0] + 1) * 360.0 / n_steps
    data["history_piston_e_top"] = ("history_angle", run.history[:, 0] * run.params.clearance,
                             {"units": "m", "long_name": "e_top over every cycle from rest"})
    data.update(stability_variables(run))
    data["history_piston_e_bottom"] = ("history_angle", run.history[:, 1] * run.params.clearance,
                                {"units": "m", "long_name": "e_bottom over every cycle"})
    ds = xr.Dataset(
        data,
        coords={
            "crank_angle": ("crank_angle", deg, {"units": "deg"}),
            "history_angle": ("history_angle", step_deg,
                              {"units": "deg", "long_name": "crank angle since the start"}),
        },
        attrs={
            **case_attributes(case),
            "converged": int(run.converged), "cycles": run.cycles,
            "orbit_change": run.change, "power_W": run.power,
            "newton_starts_after_cycles": ",".join(str(k) for k in run.restarts),
            "piston_orbit": run.message,
            "piston_max_multiplier": run.max_multiplier,
            "leakage_cm3_per_h": run.leakage * M3S_TO_CM3H,
            "leakage_sign": "positive from the cylinder towards the crankcase (minus the flow "
                            "into the cylinder)",
        },
    )
    return ds


def stability_variables(piston: PistonRun, shaft=None) -> dict:
    """Floquet multipliers and monodromy matrices as dataset variables.

    Multipliers are stored as magnitude and argument (netCDF has no complex type).
    """
    data = {}
    parts = [("piston", piston.multipliers, piston.monodromy,
              "(e_t, e_b)/C_p, (de_t/dt, de_b/dt)/(omega C_p)")]
    if shaft is not None:
        parts.append(("shaft", shaft.multipliers, shaft.monodromy,
                      "(q, v, q_prev, v_prev): bearing-edge clearances, velocities / omega"))
    for name, mult, mono, state in parts:
        dim = f"{name}_mode"
        data[f"{name}_multiplier_abs"] = (dim, np.abs(mult), {
            "units": "1", "long_name": f"Floquet multiplier magnitudes of the {name} orbit "
                                       "(largest first; all below 1: it attracts)"})
        data[f"{name}_multiplier_arg"] = (dim, np.angle(mult), {
            "units": "rad", "long_name": f"Floquet multiplier arguments of the {name} orbit"})
        data[f"{name}_monodromy"] = ((f"{name}_state", f"{name}_state_in"), mono, {
            "units": "1", "long_name": f"monodromy matrix of the {name} orbit over {state}"})
    return data
