"""The coupled simulation: piston on its film and crankshaft in its two bearings.

One coupled time step (DESIGN.md §8) advances the piston first (implicit, Newton on its
velocities, its skirt friction fed back into the pin forces), then the crankshaft under
the crank-pin force that this friction changed; the shaft's micron motion does not act
back on the piston (DESIGN.md §2), so this order is the exact coupling, not a splitting.
Whole cycles are marched from rest until the orbits of both repeat.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import xarray as xr

from crankfilm import crankshaft as cs
from crankfilm.bearing import MODELS
from crankfilm.bearing_loads import M3S_TO_CM3H
from crankfilm.errors import InputError
from crankfilm.periodic import Anderson, march_to_periodic
from crankfilm.piston import (
    OUTPUTS as PISTON_OUTPUTS,
)
from crankfilm.piston import (
    PistonRun,
    PistonState,
    cycle_inputs,
    params_from_case,
    piston_accelerator,
    piston_cycle,
    piston_from_vector,
    piston_vector,
    record_step,
    step_piston,
)
from crankfilm.results import PISTON_VARIABLES, case_attributes

#: Bearing names in the outputs, in the order of ``crankshaft.from_case``.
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
        The piston's part (outputs over the cycle, orbit history from rest).
    shaft_history : ndarray
        Bearing-centre orbits over every cycle from rest, (steps, 4): X1/C1, Y1/C1,
        X2/C2, Y2/C2.
    """

    summary: dict
    dataset: xr.Dataset
    piston: PistonRun
    shaft_history: np.ndarray


def _cycle(pp, inputs, sp, state):
    """One coupled revolution; returns the state, the orbit / clearances and outputs."""
    p_state, p_warm, s_state, s_warm = state
    n = inputs.phi.size
    dt = 2 * np.pi / pp.omega / n
    pout = {k: np.empty(n) for k in PISTON_OUTPUTS}
    nb = len(sp.bearings)
    sh = {k: np.empty((n, nb)) for k in ("power", "leakage", "min_film", "max_pressure")}
    sh["force"] = np.empty((n, nb, 2))
    sh["moment"] = np.empty((n, nb, 2))
    sh["eccentricity"] = np.empty((n, nb, 3, 2))
    sh["pin_force"] = np.empty((n, 2))
    for k in range(n):
        p_state, st = step_piston(pp, p_state, k, inputs, dt, p_warm)
        p_warm = st.film.solution
        s_state, so, s_warm = cs.step_crankshaft(sp, s_state, dt, st.S, s_warm)
        record_step(pout, k, pp, inputs, p_state, st)
        for key in ("power", "leakage", "min_film", "max_pressure", "force", "moment",
                    "eccentricity"):
            sh[key][k] = getattr(so, key)
        sh["pin_force"][k] = st.S
    orbit = np.concatenate([
        np.stack([pout["e_top"], pout["e_bottom"]], axis=-1) / pp.clearance,
        sh["eccentricity"][:, :, 0, :].reshape(n, -1),
    ], axis=-1)
    return (p_state, p_warm, s_state, s_warm), orbit, (pout, sh)


def simulate(case, bearing_model: str | None = None,
             progress: Callable[[int, float], None] | None = None) -> Simulation:
    """Run the coupled piston–crankshaft system of ``case`` to its periodic orbit.

    Parameters
    ----------
    case : crankfilm.case.Case
    bearing_model : {"finite", "short"}, optional
        Overrides ``case.numerics.bearing_model``.
    progress : callable, optional
        ``progress(cycle, change)`` after every cycle.
    """
    model = bearing_model or case.numerics.bearing_model
    if model not in MODELS:
        raise InputError("--bearing-model", model, f"must be one of {', '.join(MODELS)}")
    t0 = time.perf_counter()
    num = case.numerics
    pp = params_from_case(case)
    sp = cs.from_case(case, model=model)
    inputs = cycle_inputs(case, num.steps_per_cycle)

    def one(state):
        return _cycle(pp, inputs, sp, state)

    # One vector of the whole coupled state for Anderson mixing: piston and shaft
    # coordinates as fractions of their clearances, velocities divided by ω.
    c_ref = min(b.bearing.clearance for b in sp.bearings)
    z_ref = max(abs(b.height) for b in sp.bearings) or 1.0
    q_scale = np.array([c_ref, c_ref, c_ref / z_ref, c_ref / z_ref])

    def to_vector(state):
        sh = state[2]
        return np.concatenate([piston_vector(pp, state[0]), sh.q / q_scale,
                               sh.v / (q_scale * sp.omega)])

    def from_vector(x, state):
        sh = state[2]
        dq = x[4:8] * q_scale - sh.q
        dv = x[8:] * q_scale * sp.omega - sh.v
        # Shift the BDF2 history with the state, so the scheme restarts smoothly.
        shaft = dataclasses.replace(
            sh, q=sh.q + dq, v=sh.v + dv,
            q_prev=None if sh.q_prev is None else sh.q_prev + dq,
            v_prev=None if sh.v_prev is None else sh.v_prev + dv)
        return (piston_from_vector(pp, x[:4]), state[1], shaft, state[3])

    # The piston does not feel the shaft, so its periodic orbit is found first, alone and
    # cheaply; the coupled march then starts from it and only the shaft has to settle.
    def piston_one(state):
        return piston_cycle(pp, inputs, *state)

    pre = march_to_periodic(piston_one, (PistonState.at_rest(), None), num.orbit_tolerance,
                            num.max_cycles, on_cycle=progress,
                            accelerate=piston_accelerator(pp))
    n_pre = pre.cycles

    def coupled_progress(cycle, change):
        if progress is not None:
            progress(n_pre + cycle, change)

    state0 = (pre.state[0], pre.state[1], cs.at_rest(sp), None)
    # The coupled march has its own cycle budget: the piston's cycles alone are cheap.
    run = march_to_periodic(one, state0, num.orbit_tolerance, num.max_cycles,
                            on_cycle=coupled_progress,
                            accelerate=Anderson(to_vector, from_vector))
    pout, sh = run.extra
    hist = np.concatenate(run.orbits, axis=0)
    pre_hist = np.concatenate(pre.orbits, axis=0)
    # Shaft history starts with the coupled march (NaN while the piston ran alone).
    hist = np.concatenate([
        np.concatenate([pre_hist, np.full((pre_hist.shape[0], hist.shape[1] - 2), np.nan)],
                       axis=1), hist])
    jumps = (*pre.extrapolated, *(n_pre + c for c in run.extrapolated))
    converged = pre.converged and run.converged
    piston = PistonRun(inputs.phi, pout, hist[:, :2], n_pre + run.cycles, converged, run.change,
                       pp, jumps, pre.unstable or run.unstable)
    run = dataclasses.replace(run, cycles=n_pre + run.cycles, converged=converged)
    wall = time.perf_counter() - t0
    summary = _summary(case, model, run, piston, sh, sp, wall)
    ds = _dataset(case, model, inputs.phi, piston, sh, sp, summary, hist)
    return Simulation(summary, ds, piston, hist[:, 2:])


def run_case(case, bearing_model: str | None = None) -> tuple[dict, xr.Dataset]:
    """``(summary, dataset)`` of a coupled run: the job of a sweep."""
    sim = simulate(case, bearing_model)
    return sim.summary, sim.dataset


def _summary(case, model, run, piston, sh, sp, wall) -> dict:
    out = {
        "case": case.name,
        "bearing_model": model,
        "converged": bool(run.converged),
        "cycles": int(run.cycles),
        "wall_time_s": float(wall),
        "piston": {
            "power_W": piston.power,
            "leakage_cm3_per_h": piston.leakage * M3S_TO_CM3H,
            "max_eccentricity_ratio": piston.max_eccentricity_ratio,
            "min_film_um": piston.min_film * 1e6,
        },
    }
    for i, name in enumerate(BEARINGS):
        centre = sh["eccentricity"][:, i, 0, :]
        out[name] = {
            "power_W": float(sh["power"][:, i].mean()),
            "leakage_cm3_per_h": float(sh["leakage"][:, i].mean() * M3S_TO_CM3H),
            "max_eccentricity_ratio": float(np.hypot(centre[:, 0], centre[:, 1]).max()),
            "min_film_um": float(sh["min_film"][:, i].min() * 1e6),
            "max_pressure_MPa": float(sh["max_pressure"][:, i].max() * 1e-6),
        }
    return out


def _dataset(case, model, phi, piston, sh, sp, summary, hist) -> xr.Dataset:
    deg = np.degrees(phi)
    data = {f"piston_{k}": ("crank_angle", piston.outputs[k], {"units": u, "long_name": d})
            for k, (u, d) in PISTON_VARIABLES.items()}
    for i, name in enumerate(BEARINGS):
        C = sp.bearings[i].bearing.clearance
        ecc = sh["eccentricity"][:, i]
        label = name.replace("_", " ")
        for j, where in enumerate(("centre", "lower_edge", "upper_edge")):
            for a, axis in enumerate("XY"):
                data[f"{name}_{axis}_{where}"] = (
                    "crank_angle", ecc[:, j, a] * C,
                    {"units": "m", "long_name": f"journal {axis} offset, {label} {where}"})
        data[f"{name}_F_X"] = ("crank_angle", sh["force"][:, i, 0],
                               {"units": "N", "long_name": f"film force on the journal X, {label}"})
        data[f"{name}_F_Y"] = ("crank_angle", sh["force"][:, i, 1],
                               {"units": "N", "long_name": f"film force on the journal Y, {label}"})
        data[f"{name}_M_X"] = ("crank_angle", sh["moment"][:, i, 0],
                               {"units": "N*m", "long_name": f"film moment X, {label}"})
        data[f"{name}_M_Y"] = ("crank_angle", sh["moment"][:, i, 1],
                               {"units": "N*m", "long_name": f"film moment Y, {label}"})
        data[f"{name}_power"] = ("crank_angle", sh["power"][:, i],
                                 {"units": "W", "long_name": f"friction power, {label}"})
        data[f"{name}_leakage"] = ("crank_angle", sh["leakage"][:, i],
                                   {"units": "m^3/s", "long_name": f"side leakage, {label}"})
        data[f"{name}_min_film"] = ("crank_angle", sh["min_film"][:, i],
                                    {"units": "m", "long_name": f"minimum film, {label}"})
        data[f"{name}_max_pressure"] = ("crank_angle", sh["max_pressure"][:, i],
                                        {"units": "Pa", "long_name": f"peak pressure, {label}"})
    n = phi.size
    hdeg = np.arange(1, hist.shape[0] + 1) * 360.0 / n
    scale = (piston.params.clearance, piston.params.clearance,
             *(b.bearing.clearance for b in sp.bearings for _ in "XY"))
    hist_names = ("piston_e_top", "piston_e_bottom", "main_bearing_X", "main_bearing_Y",
                  "sub_bearing_X", "sub_bearing_Y")
    for j, hn in enumerate(hist_names):
        data[f"history_{hn}"] = ("history_angle", hist[:, j] * scale[j],
                                 {"units": "m", "long_name": f"{hn} over every cycle from rest"})
    for i, name in enumerate(BEARINGS):
        data[f"{name}_clearance"] = ((), sp.bearings[i].bearing.clearance, {"units": "m"})
    attrs = {**case_attributes(case), "bearing_model": model,
             "converged": int(summary["converged"]), "cycles": summary["cycles"],
             "extrapolated_after_cycles": ",".join(str(c) for c in piston.extrapolated),
             "orbit_unstable": int(piston.unstable)}
    for sec in ("piston", *BEARINGS):
        for k, v in summary[sec].items():
            attrs[f"summary.{sec}.{k}"] = float(v)
    return xr.Dataset(
        data,
        coords={"crank_angle": ("crank_angle", deg, {"units": "deg"}),
                "history_angle": ("history_angle", hdeg,
                                  {"units": "deg", "long_name": "crank angle since the start"})},
        attrs=attrs,
    )
