"""The coupled simulation: piston on its film and crankshaft in its two bearings.

One coupled time step (Theory, "Periodic orbit and stability") advances the piston first
(implicit, Newton on its velocities, its skirt friction fed back into the pin forces), then
the crankshaft under the crank-pin force that this friction changed; the shaft's micron
motion does not act back on the piston (Theory, "Mechanism loads"), so this order is the
exact coupling, not a splitting.
Each orbit is found by Newton shooting on the cycle map (the state after one revolution),
first on coarse numerics and then on the case's own, the monodromy matrix coming from the
tangents of the implicit steps: the piston's first, then the shaft's under the pin-force
history of the piston's orbit. The Floquet multipliers (the monodromy matrix's
eigenvalues) say whether an orbit attracts; a repelling one is left and deflated, and a
search that finds no attracting orbit within ``numerics.max_cycles`` revolutions is
reported as not converged (:mod:`crankfilm.dynamics.shooting`).
"""

from __future__ import annotations

import copy
import hashlib
import pickle
import time
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from crankfilm import adapters
from crankfilm.config.feeds import short_problem
from crankfilm.constants import BEARING_MODELS
from crankfilm.dynamics import shaft_orbit as so
from crankfilm.dynamics.piston import PistonRun
from crankfilm.dynamics.piston_orbit import periodic_piston, piston_run
from crankfilm.errors import InputError
from crankfilm.results.datasets import run_dataset
from crankfilm.results.summaries import BEARINGS, run_summary

if TYPE_CHECKING:  # xarray is imported where the dataset is made (results.datasets)
    import xarray as xr

__all__ = ["BEARINGS", "Simulation", "run_case", "run_piston", "simulate"]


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
    S(φ) (the piston's friction included), from its quasi-static start. A process keeps
    its last few piston orbits: a case that differs from an earlier one only in its
    bearings or shaft reuses that piston (the same computation, identical results).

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
    if model == "short" and model != case.numerics.bearing_model:
        _check_short_feeds(case)
    t0 = time.perf_counter()
    num = case.numerics
    pp = adapters.piston_params(case)
    sp = adapters.shaft_params(case, model=model)
    inputs = adapters.cycle_inputs(case, num.steps_per_cycle)
    piston = _piston_orbit(pp, inputs, num.orbit_tolerance, num.max_cycles, progress)
    n_pre = piston.cycles

    def shaft_progress(cycle, residual):
        if progress is not None:
            progress(n_pre + cycle, residual)

    pins = np.stack([piston.outputs["S_x"], piston.outputs["S_y"]], axis=-1)
    shaft = so.run_crankshaft(sp, pins, steps=num.steps_per_cycle, tol=num.orbit_tolerance,
                              max_cycles=num.max_cycles, on_cycle=shaft_progress)
    wall = time.perf_counter() - t0
    summary = run_summary(case, model, piston, shaft, wall)
    ds = run_dataset(case, model, piston, shaft, summary)
    return Simulation(summary, ds, piston, shaft)


def _check_short_feeds(case) -> None:
    """The short model takes no groove, hole or supply pressure (the case rules say so for a
    case whose own model is short; this for ``--bearing-model short``), in a feeds list or
    in the single-feed fields."""
    for name in BEARINGS:
        b = getattr(case, name)
        if b.feeds is not None:
            if (bad := short_problem(b.feeds)) is not None:
                raise InputError("--bearing-model", "short", f"{name}.feeds[{bad[0]}] = "
                                 f"{b.feeds.items[bad[0]].text()}: {bad[1]}: use the "
                                 "finite model")
            continue
        if b.feed == "groove" or b.supply_pressure > 0.0:
            raise InputError("--bearing-model", "short",
                             f"takes no groove or supply pressure, but {name} has feed = "
                             f"{b.feed} at {b.supply_pressure / 1e6:g} MPa: use the finite "
                             "model")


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
    return _piston_orbit(par, inputs, n.orbit_tolerance, n.max_cycles, progress)


#: Piston orbits a process keeps, most recently used last. The points of a study over the
#: bearings (clearances, feeds, film models, cavitation of the bearing films) share one
#: piston: neither the bearings nor the shaft act back on it.
_PISTONS: OrderedDict[bytes, PistonRun] = OrderedDict()
#: How many distinct piston orbits :data:`_PISTONS` holds (each a few MB).
PISTON_MEMORY = 4


def _piston_orbit(par, inputs, tol: float, max_cycles: int, progress) -> PistonRun:
    """:func:`periodic_piston` and :func:`piston_run` of these inputs, or a copy of the
    same orbit found earlier in this process (the same computation: identical to the
    last bit; ``progress`` is then not called, no revolution being integrated)."""
    key = hashlib.blake2b(pickle.dumps((par, inputs, tol, max_cycles)), digest_size=16).digest()
    if (known := _PISTONS.get(key)) is not None:
        _PISTONS.move_to_end(key)
        return copy.deepcopy(known)
    result, revs = periodic_piston(par, inputs, tol, max_cycles, progress)
    run = piston_run(par, inputs, result, revs)
    _PISTONS[key] = copy.deepcopy(run)
    while len(_PISTONS) > PISTON_MEMORY:
        _PISTONS.popitem(last=False)
    return run


def run_case(case, bearing_model: str | None = None) -> tuple[dict, xr.Dataset]:
    """``(summary, dataset)`` of a coupled run: the job of a sweep."""
    sim = simulate(case, bearing_model)
    return sim.summary, sim.dataset
