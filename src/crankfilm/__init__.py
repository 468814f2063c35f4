"""crankfilm: lubricated mechanism of small reciprocating compressors (after Kim & Han, 2004).

The public API, for scripts and notebooks::

    import crankfilm

    case = crankfilm.load_case(None, ["numerics.bearing_grid=36x12"])
    sim = crankfilm.simulate(case)
    sim.summary["piston"]["power_W"], sim.dataset        # numbers and an xarray.Dataset

Names are imported on first use, so ``import crankfilm`` stays cheap.
"""

from __future__ import annotations

import importlib
from importlib.metadata import PackageNotFoundError, version
from typing import TYPE_CHECKING, Any

try:
    __version__ = version("crankfilm")
except PackageNotFoundError:  # a source tree that was never installed
    __version__ = "0+unknown"

#: Public name -> module that defines it.
_API = {
    "load_case": "crankfilm.config",
    "Case": "crankfilm.config",
    "simulate": "crankfilm.runs",
    "Simulation": "crankfilm.runs",
    "run_piston": "crankfilm.runs",
    "solve_bearing": "crankfilm.film.bearing",
    "equilibrium": "crankfilm.film.steady",
    "solve_orbit": "crankfilm.dynamics.orbit",
    "LoadTable": "crankfilm.dynamics.orbit",
    "JournalBearing": "crankfilm.film.journal",
    "JournalState": "crankfilm.film.journal",
    "Grid": "crankfilm.film.journal",
    "load_sweep": "crankfilm.studies.sweeps",
    "run_sweep": "crankfilm.studies.sweeps",
    "Roughness": "crankfilm.film.rough",
    "SkirtProfile": "crankfilm.film.rough",
    "asperity_pressure": "crankfilm.film.rough",
    "contact_area_ratio": "crankfilm.film.rough",
    "composite_modulus": "crankfilm.film.rough",
    "flow_factors": "crankfilm.film.rough",
}

__all__ = [
    "Case",
    "Grid",
    "JournalBearing",
    "JournalState",
    "LoadTable",
    "Roughness",
    "Simulation",
    "SkirtProfile",
    "__version__",
    "asperity_pressure",
    "composite_modulus",
    "contact_area_ratio",
    "equilibrium",
    "flow_factors",
    "load_case",
    "load_sweep",
    "run_piston",
    "run_sweep",
    "simulate",
    "solve_bearing",
    "solve_orbit",
]

if TYPE_CHECKING:
    from crankfilm.config import Case, load_case
    from crankfilm.dynamics.orbit import LoadTable, solve_orbit
    from crankfilm.film.bearing import solve_bearing
    from crankfilm.film.journal import Grid, JournalBearing, JournalState
    from crankfilm.film.rough import (
        Roughness,
        SkirtProfile,
        asperity_pressure,
        composite_modulus,
        contact_area_ratio,
        flow_factors,
    )
    from crankfilm.film.steady import equilibrium
    from crankfilm.runs import Simulation, run_piston, simulate
    from crankfilm.studies.sweeps import load_sweep, run_sweep


def __getattr__(name: str) -> Any:
    if name in _API:
        value = getattr(importlib.import_module(_API[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'crankfilm' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)
