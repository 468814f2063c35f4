"""The coupled simulation: piston on its film and crankshaft in its two bearings.

One coupled time step (DESIGN.md §8) advances the piston first (implicit, Newton on its
velocities, its skirt friction fed back into the pin forces), then the crankshaft under
the crank-pin force that this friction changed; the shaft's micron motion does not act
back on the piston (DESIGN.md §2), so this order is the exact coupling, not a splitting.
Whole cycles are marched from rest until the orbits of both repeat.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import xarray as xr

from crankfilm import adapters
from crankfilm.constants import BEARING_MODELS
from crankfilm.dynamics import shaft_orbit as so
from crankfilm.dynamics.piston import PistonRun
from crankfilm.dynamics.piston_orbit import periodic_piston, piston_run
from crankfilm.errors import InputError
from crankfilm.film.loads import M3S_TO_CM3H
from crankfilm.results.datasets import PISTON_VARIABLES, case_attributes

#: Bearing names in the outputs, in the order of :func:`crankfilm.adapters.shaft_params`.
BEARINGS = ("main_bearing", "sub_bearing")


@dataclass(frozen=True, eq=False)
class Simulation:
    """Outcome of a coupled run.

    Attributes
    ----------
    summary : dict
        The numbers of ``summary.json``.
    dataset : xarray.Dataset
        Every state, load, pressure, power and flow over the converged cycle.
    piston : PistonRun
        The piston's orbit, its multipliers and the revolutions that found it.
    shaft : crankfilm.dynamics.crankshaft.CrankshaftRun
        The shaft's orbit under the piston's pin-force history, and its multipliers.
    """

    summary: dict
    dataset: xr.Dataset
    piston: PistonRun
    shaft: so.CrankshaftRun


def simulate(case, bearing_model: str | None = None,
             progress: Callable[[int, float], None] | None = None) -> Simulation:
    """Run the coupled piston–crankshaft system of ``case`` to its attracting periodic orbit.

    The piston does not feel the shaft's micron motion, so its attracting orbit is found
    first, alone; the shaft is then shot as a rotor under that orbit's pin-force history
    S(φ) (the piston's friction included), from its quasi-static start.

    Parameters
    ----------
    case : crankfilm.config.Case
    bearing_model : {"finite", "short"}, optional
        Overrides ``case.numerics.bearing_model``.
    progress : callable, optional
        ``progress(revolution, residual)`` after every revolution.
    """
    model = bearing_model or case.numerics.bearing_model
    if model not in BEARING_MODELS:
        raise InputError("--bearing-model", model, f"must be one of {', '.join(BEARING_MODELS)}")
    t0 = time.perf_counter()
    num = case.numerics
    pp = adapters.piston_params(case)
    sp = adapters.shaft_params(case, model=model)
    inputs = adapters.cycle_inputs(case, num.steps_per_cycle)
    p_result, p_revs = periodic_piston(pp, inputs, num.orbit_tolerance, num.max_cycles,
                                       progress)
    piston = piston_run(pp, inputs, p_result, p_revs)
    n_pre = piston.cycles

    def shaft_progress(cycle, residual):
        if progress is not None:
            progress(n_pre + cycle, residual)

    pins = np.stack([piston.outputs["S_x"], piston.outputs["S_y"]], axis=-1)
    shaft = so.run_crankshaft(sp, pins, steps=num.steps_per_cycle, tol=num.orbit_tolerance,
                              max_cycles=num.max_cycles, on_cycle=shaft_progress)
    wall = time.perf_counter() - t0
    summary = _summary(case, model, piston, shaft, wall)
    ds = _dataset(case, model, inputs.phi, piston, shaft, summary)
    return Simulation(summary, ds, piston, shaft)


def run_piston(case, progress: Callable[[int, float], None] | None = None) -> PistonRun:
    """The piston alone on the mechanism of ``case``, on its attracting periodic orbit.

    Parameters
    ----------
    case : crankfilm.config.Case
    progress : callable, optional
        ``progress(revolution, residual)`` after each revolution.
    """
    par = adapters.piston_params(case)
    n = case.numerics
    inputs = adapters.cycle_inputs(case, n.steps_per_cycle)
    result, revs = periodic_piston(par, inputs, n.orbit_tolerance, n.max_cycles, progress)
    return piston_run(par, inputs, result, revs)


def run_case(case, bearing_model: str | None = None) -> tuple[dict, xr.Dataset]:
    """``(summary, dataset)`` of a coupled run: the job of a sweep."""
    sim = simulate(case, bearing_model)
    return sim.summary, sim.dataset


def _summary(case, model, piston: PistonRun, shaft: so.CrankshaftRun, wall) -> dict:
    cyc = shaft.cycle
    out = {
        "case": case.name,
        "bearing_model": model,
        "converged": bool(piston.converged and shaft.converged),
        "cycles": int(piston.cycles + shaft.cycles),
        "wall_time_s": float(wall),
        "piston": {
            "power_W": piston.power,
            "leakage_cm3_per_h": piston.leakage * M3S_TO_CM3H,
            "max_eccentricity_ratio": piston.max_eccentricity_ratio,
            "min_film_um": piston.min_film * 1e6,
        },
    }
    for i, name in enumerate(BEARINGS):
        centre = cyc.eccentricity[:, i, 0, :]
        out[name] = {
            "power_W": float(cyc.power[:, i].mean()),
            "leakage_cm3_per_h": float(cyc.leakage[:, i].mean() * M3S_TO_CM3H),
            "max_eccentricity_ratio": float(np.hypot(centre[:, 0], centre[:, 1]).max()),
            "min_film_um": float(cyc.min_film[:, i].min() * 1e6),
            "max_pressure_MPa": float(cyc.max_pressure[:, i].max() * 1e-6),
        }
    out["stability"] = {"piston_max_multiplier": piston.max_multiplier,
                        "shaft_max_multiplier": shaft.max_multiplier}
    return out


def _bearing_variables(shaft: so.CrankshaftRun) -> dict:
    cyc, sp = shaft.cycle, shaft.params
    data = {}
    for i, name in enumerate(BEARINGS):
        C = sp.bearings[i].bearing.clearance
        ecc = cyc.eccentricity[:, i]
        label = name.replace("_", " ")
        for j, where in enumerate(("centre", "lower_edge", "upper_edge")):
            for a, axis in enumerate("XY"):
                data[f"{name}_{axis}_{where}"] = (
                    "crank_angle", ecc[:, j, a] * C,
                    {"units": "m", "long_name": f"journal {axis} offset, {label} {where}"})
        for a, axis in enumerate("XY"):
            data[f"{name}_F_{axis}"] = ("crank_angle", cyc.force[:, i, a], {
                "units": "N", "long_name": f"film force on the journal {axis}, {label}"})
            data[f"{name}_M_{axis}"] = ("crank_angle", cyc.moment[:, i, a], {
                "units": "N*m", "long_name": f"film moment {axis}, {label}"})
        for key, unit, text, arr in (("power", "W", "friction power", cyc.power),
                                     ("leakage", "m^3/s", "side leakage", cyc.leakage),
                                     ("min_film", "m", "minimum film", cyc.min_film),
                                     ("max_pressure", "Pa", "peak pressure", cyc.max_pressure)):
            data[f"{name}_{key}"] = ("crank_angle", arr[:, i],
                                     {"units": unit, "long_name": f"{text}, {label}"})
        data[f"{name}_clearance"] = ((), C, {"units": "m"})
    return data


def _dataset(case, model, phi, piston: PistonRun, shaft: so.CrankshaftRun,
             summary) -> xr.Dataset:
    from crankfilm.results.datasets import stability_variables

    deg = np.degrees(phi)
    n = phi.size
    data = {f"piston_{k}": ("crank_angle", piston.outputs[k], {"units": u, "long_name": d})
            for k, (u, d) in PISTON_VARIABLES.items()}
    data.update(_bearing_variables(shaft))
    hdeg = np.arange(1, piston.history.shape[0] + 1) * 360.0 / n
    for j, hn in enumerate(("piston_e_top", "piston_e_bottom")):
        data[f"history_{hn}"] = ("history_angle", piston.history[:, j] * piston.params.clearance,
                                 {"units": "m", "long_name": f"{hn} over every revolution "
                                  "integrated (the first from rest, then the Newton iterates)"})
    data.update(stability_variables(piston, shaft))
    attrs = {**case_attributes(case), "bearing_model": model,
             "converged": int(summary["converged"]), "cycles": summary["cycles"],
             "newton_starts_after_cycles": ",".join(str(c) for c in piston.restarts),
             "piston_orbit": piston.message, "shaft_orbit": shaft.result.message}
    for sec in ("piston", *BEARINGS, "stability"):
        for k, v in summary[sec].items():
            attrs[f"summary.{sec}.{k}"] = float(v)
    return xr.Dataset(
        data,
        coords={"crank_angle": ("crank_angle", deg, {"units": "deg"}),
                "history_angle": ("history_angle", hdeg,
                                  {"units": "deg", "long_name": "crank angle since the start"})},
        attrs=attrs,
    )
