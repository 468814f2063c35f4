"""Solver failures kept physical: the input most likely responsible, and no impossible result.

:func:`explained` wraps a run of a case: a film collapse or a non-convergence keeps its
message (crank angle, quantity) and gains the case field most likely at fault, with a
number to compare (the load the film carries at most, the peak side force).
:func:`check_summary` refuses a result that claims what cannot be: for smooth surfaces an
eccentricity ratio of 1 or more is the journal or the skirt through the wall, a film
collapse, never a converged output; for rough surfaces (a section with a film parameter)
the nominal gap may close, the asperities carrying the load, and the limit is the film
parameter instead, h/σ > :data:`~crankfilm.constants.MIN_FILM_PARAMETER`; a non-finite
number is never an output either.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from typing import Any

from crankfilm import adapters
from crankfilm.constants import MIN_FILM_PARAMETER
from crankfilm.errors import SolverError

__all__ = ["check_summary", "explain", "explained"]


def _bearing_hint(case, exc) -> str:
    """Capacity of the collapsed bearing, as a steady load at the collapse threshold."""
    import numpy as np

    from crankfilm.film.bearing import solve_bearing
    from crankfilm.film.journal import Grid, JournalState

    name = "sub_bearing" if "sub" in str(getattr(exc, "bearing", "")) else "main_bearing"
    b = getattr(case, name)
    n = case.numerics
    jb = adapters.journal_bearing(b)  # the case's bearing, its surfaces included
    eps = 1.0 - n.collapse_fraction
    try:
        film = solve_bearing(jb, Grid(*n.bearing_grid), JournalState(x=eps * b.clearance),
                             case.operating.speed, case.oil.viscosity, n.bearing_model,
                             n.cavitation, adapters.feed(b, n.cavitation))
        most = float(np.hypot(*film.loads.force))
        cap = f"; as a steady load it carries at most about {most:.4g} N"
    except Exception:  # the hint is a courtesy: never let it hide the failure itself
        cap = ""
    return (f"the load on the {name.replace('_', ' ')} exceeds its film's capacity at "
            f"oil.viscosity = {case.oil.viscosity * 1e3:g} mPa*s and {name}.clearance = "
            f"{b.clearance * 1e6:g} um{cap} (raise oil.viscosity or {name}.length, or lower "
            f"{name}.clearance)")


def _piston_hint(case) -> str:
    import numpy as np

    try:

        side = float(np.abs(adapters.cycle_inputs(case, 360).T0[:, 1]).max())
        peak = f" (peak side force of the rod {side:.4g} N)"
    except Exception:  # a courtesy, as above
        peak = ""
    return (f"the side load on the piston{peak} exceeds what its film carries at "
            f"oil.viscosity = {case.oil.viscosity * 1e3:g} mPa*s and piston.clearance = "
            f"{case.piston.clearance * 1e6:g} um (raise oil.viscosity or lower "
            "piston.clearance or operating.discharge_pressure)")


def explain(case, exc: SolverError) -> SolverError:
    """``exc`` with the input most likely responsible added to its message."""
    text = str(exc)
    if "did not converge" in text and "Newton" in text:
        hint = (f"the step is too long for the film's stiffness at numerics.steps_per_cycle = "
                f"{case.numerics.steps_per_cycle}: raise it")
    elif "piston" in text:
        hint = _piston_hint(case)
    elif "collapse" in text:
        hint = _bearing_hint(case, exc)
    else:
        return exc
    return SolverError(f"{text}; {hint}")


@contextmanager
def explained(case) -> Iterator[None]:
    """Re-raise a :class:`SolverError` of the block with :func:`explain`'s hint."""
    try:
        yield
    except SolverError as exc:
        raise explain(case, exc) from exc


#: Summary sections of film results: a NaN among their numbers is a failure (unless the
#: whole section is NaN: not computed, as the bearings of the piston-alone job).
FILM_SECTIONS = ("piston", "main_bearing", "sub_bearing")


def _all_nan(section: Mapping[str, Any]) -> bool:
    values = [v for v in section.values() if isinstance(v, float)]
    return bool(values) and all(math.isnan(v) for v in values)


def check_summary(summary: Mapping[str, Any], where: str = "", nan_ok: bool = False) -> None:
    """Refuse a summary with a film through its wall or a non-finite number.

    A film section whose ``min_film_parameter`` is a number has rough surfaces: its
    nominal gap may close (an eccentricity ratio above 1, the asperities carrying the
    load), and it is refused when ``min_film_parameter`` <= :data:`MIN_FILM_PARAMETER`
    instead. Any other section (smooth surfaces: ``min_film_parameter`` None or absent) is
    refused at ``max_eccentricity_ratio`` >= 1, a film collapse.

    A number a run does not define is None in the summaries crankfilm builds (``null``
    in JSON, with the reason in a text beside it), and is skipped here. For summaries
    from other jobs NaN still means "not computed": a film section
    (:data:`FILM_SECTIONS`) whose numbers are all NaN is skipped, and other sections may
    hold NaN; infinities are refused everywhere. (The JSON and netCDF writers refuse
    any NaN left: :mod:`crankfilm.results.finite`.)

    Parameters
    ----------
    summary
        Nested summary (``{"piston": {"max_eccentricity_ratio": ...}, ...}``) or flat
        (one film section's keys).
    where
        Prefix of the names in the message.
    nan_ok
        Whether NaN is allowed at this level.

    Raises
    ------
    SolverError
        Naming the quantity and its value.
    """
    h_sigma = summary.get("min_film_parameter")
    rough = isinstance(h_sigma, int | float) and math.isfinite(h_sigma)
    for key, value in summary.items():
        name = f"{where}{key}"
        if isinstance(value, Mapping):
            if key in FILM_SECTIONS:
                if not _all_nan(value):
                    check_summary(value, f"{name}.")
            else:
                check_summary(value, f"{name}.", nan_ok=True)
            continue
        if isinstance(value, bool) or not isinstance(value, int | float):
            continue
        if math.isinf(value) or (math.isnan(value) and not nan_ok):
            raise SolverError(f"{name} = {value}: the run produced a non-finite number")
        if key == "min_film_parameter" and value <= MIN_FILM_PARAMETER:
            raise SolverError(f"{name} = {value:.3g}: rough surfaces pressed through each "
                              f"other by more than {-MIN_FILM_PARAMETER:g} roughness heights "
                              f"(h/sigma > {MIN_FILM_PARAMETER:g} is the limit of the "
                              "asperity model); this is a film collapse, not a result")
        if key.startswith("max_eccentricity_ratio") and value >= 1.0 and not rough:
            raise SolverError(f"{name} = {value:.3g}: an eccentricity ratio of 1 or more puts "
                              "the surfaces through each other; this is a film collapse, "
                              "not a result")
