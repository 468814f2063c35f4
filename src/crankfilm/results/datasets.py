"""Results as xarray datasets over crank angle, each variable with a ``units`` attribute.

One builder per dataset: :func:`piston_dataset` (``piston.nc``, the sweeps' piston job)
and :func:`run_dataset` (``result.nc``, a sweep case or study point of the coupled run);
both take their piston part from :func:`piston_variables`.

Vectors and repeated places are dimensions, not parts of names:

- ``axis = ["x", "y"]``: the frame's lateral axes (the piston's rod forces, the bearings'
  journal offsets, film forces and moments);
- ``skirt_point = ["top", "pin", "boundary", "bottom"]``: where along the piston skirt;
- ``bearing = ["main", "sub"]``: the crankshaft's bearings;
- ``location = ["centre", "lower_edge", "upper_edge"]``: where along a bearing
  (ζ = 0, -L/2, +L/2);
- ``film_theta``, ``film_axial`` and ``skirt_theta``, ``skirt_axial``: the film nodes of
  the bearings and of the skirt, for the film fraction θ of a mass-conserving (jfo) run.

The cavitation model and each bearing's resolved feed are the attributes ``cavitation``,
``feed.main`` and ``feed.sub``.

The case travels with the results: every case field becomes a dataset attribute named
``section.field`` with its SI value (eccentric masses as ``eccentric_masses.NAME.field``).
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Any

import numpy as np

from crankfilm.results.finite import finite_or_none, missing
from crankfilm.results.summaries import multiplier_of, orbit_verdict
from crankfilm.units import to_cm3_per_h

if TYPE_CHECKING:  # xarray (and pandas under it) is imported where a dataset is made
    import xarray as xr

    from crankfilm.config import Case
    from crankfilm.dynamics.piston import PistonRun
    from crankfilm.dynamics.shaft_orbit import CrankshaftRun

__all__ = ["AXES", "BEARING_NAMES", "LOCATIONS", "PISTON_VARIABLES", "SKIRT_POINTS",
           "bearing_variables", "film_fraction_coords",
           "case_attributes", "piston_dataset", "piston_variables", "run_dataset",
           "stability_variables"]

#: Coordinates of the ``axis`` dimension.
AXES = ("x", "y")
#: Coordinates of the ``skirt_point`` dimension, and the piston outputs they come from.
SKIRT_POINTS = ("top", "pin", "boundary", "bottom")
#: Coordinates of the ``bearing`` dimension (the summary's ``main_bearing``, ``sub_bearing``).
BEARING_NAMES = ("main", "sub")
#: Coordinates of the ``location`` dimension: the bearing centre and its two edges.
LOCATIONS = ("centre", "lower_edge", "upper_edge")

#: Units and descriptions of the piston outputs kept one variable each, ``piston_<name>``
#: (see :mod:`crankfilm.dynamics.piston`); the offsets and the rod forces have dimensions.
PISTON_VARIABLES = {
    "e_t_dot": ("m/s", "rate of the skirt-axis displacement at the top"),
    "e_b_dot": ("m/s", "rate of the skirt-axis displacement at the bottom"),
    "min_film": ("m", "smallest film thickness over the engaged skirt"),
    "min_film_at": ("m", "distance of the smallest film below the top"),
    "friction": ("N", "axial friction force on the piston (viscous and boundary), +X "
                 "towards the head"),
    "power": ("W", "friction power -F_f V_p (viscous and boundary)"),
    "boundary_friction": ("N", "axial boundary (asperity) friction on the piston, +X "
                          "towards the head"),
    "boundary_power": ("W", "boundary (asperity) share of the friction power"),
    "contact_force": ("N", "lateral asperity contact force on the piston"),
    "contact_moment": ("N*m", "asperity contact moment about the centre of mass"),
    "q_top": ("m^3/s", "oil flow past the top edge, cylinder -> crankcase positive"),
    "q_bottom": ("m^3/s", "oil flow past the skirt boundary, towards the crankcase positive"),
    "force": ("N", "lateral film force F_h"),
    "moment": ("N*m", "film moment about the centre of mass (pressure + friction)"),
    "max_pressure": ("Pa", "peak film pressure (gauge)"),
    "l_p": ("m", "engaged skirt length"),
    "v_p": ("m/s", "piston axial velocity"),
    "p_top": ("Pa", "cylinder pressure above the case pressure"),
}
#: Piston variables with a dimension: name -> (outputs stacked along it, dim, units, text).
_PISTON_STACKED = {
    "piston_offset": (tuple(f"e_{p}" for p in SKIRT_POINTS), "skirt_point", "m",
                      "skirt-axis displacement (+Y) of the piston"),
    "piston_rod_force": (("T_x", "T_y"), "axis", "N", "rod force on the piston"),
    "piston_pin_force": (("S_x", "S_y"), "axis", "N", "rod force on the crankshaft (at the "
                                                      "crank pin)"),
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


def piston_variables(run: PistonRun) -> dict[str, tuple]:
    """The piston's variables: its outputs over the orbit, the revolutions integrated and
    the orbit's stability."""
    o = run.outputs
    data: dict[str, tuple] = {
        f"piston_{k}": ("crank_angle", o[k], {"units": u, "long_name": d})
        for k, (u, d) in PISTON_VARIABLES.items()}
    for name, (keys, dim, unit, text) in _PISTON_STACKED.items():
        data[name] = (("crank_angle", dim), np.stack([o[k] for k in keys], axis=-1),
                      {"units": unit, "long_name": text})
    data["history_piston_offset"] = (
        ("history_angle", "skirt_end"), run.history * run.params.clearance,
        {"units": "m", "long_name": "skirt-axis displacement at the top and the bottom over "
         "every revolution integrated (the first from rest, then the Newton iterates)"})
    if run.params.surface is not None and run.params.surface.sigma > 0.0:
        data["piston_min_film_parameter"] = (
            "crank_angle", o["min_film_parameter"],
            _declared(o["min_film_parameter"], {
                "units": "1", "long_name": "smallest film parameter h/sigma over the engaged "
                "skirt"}, SMOOTH))
    data.update(stability_variables("piston", run.multipliers, run.monodromy,
                                    run.converged))
    return data


def _declared(values: Any, attrs: dict[str, Any], reason: str) -> dict[str, Any]:
    """``attrs``, declaring the NaN of ``values`` missing for ``reason`` if it has any."""
    return missing(attrs, reason) if np.isnan(np.asarray(values)).any() else attrs


#: Why h/σ is missing: a smooth film has no roughness.
SMOOTH = "smooth surfaces: no roughness, so the film parameter h/sigma is not defined"


def _piston_attrs(run: PistonRun) -> dict[str, Any]:
    lam = finite_or_none(run.max_multiplier)
    attrs = {"converged": int(run.converged), "cycles": run.cycles,
             "newton_starts_after_cycles": ",".join(str(k) for k in run.restarts),
             "piston_orbit": run.message,
             "piston_verdict": orbit_verdict(run.converged, run.cycles),
             "piston_max_multiplier_of": multiplier_of(run.converged, lam)}
    return attrs


def _coords(run: PistonRun, shaft: bool) -> dict[str, tuple]:
    n = run.phi.size
    hdeg = np.arange(1, run.history.shape[0] + 1) * 360.0 / n
    coords: dict[str, tuple] = {
        "crank_angle": ("crank_angle", np.degrees(run.phi), {"units": "deg"}),
        "history_angle": ("history_angle", hdeg,
                          {"units": "deg", "long_name": "crank angle since the start"}),
        "axis": ("axis", list(AXES)),
        "skirt_point": ("skirt_point", list(SKIRT_POINTS)),
        "skirt_end": ("skirt_end", ["top", "bottom"]),
    }
    if shaft:
        coords["bearing"] = ("bearing", list(BEARING_NAMES))
        coords["location"] = ("location", list(LOCATIONS))
    return coords


def piston_dataset(run: PistonRun, case: Case) -> xr.Dataset:
    """``piston.nc``: the piston's periodic orbit, its stability and the revolutions that
    found it."""
    # Non-finite numbers are no attributes (a search with no Newton matrix has no
    # multiplier): left out, with the verdict and what the multiplier is of beside them.
    numbers = {"orbit_change": finite_or_none(run.change), "power_W": run.power,
               "piston_max_multiplier": finite_or_none(run.max_multiplier)}
    attrs = {
        **case_attributes(case), **_piston_attrs(run),
        **{k: v for k, v in numbers.items() if v is not None},
        "leakage_cm3_per_h": to_cm3_per_h(run.leakage),
        "leakage_sign": "positive from the cylinder towards the crankcase (minus the flow "
                        "into the cylinder)",
    }
    import xarray as xr

    data, coords = piston_variables(run), _coords(run, shaft=False)
    _add_piston_theta(run, data, coords)
    ds = xr.Dataset(data, coords=coords, attrs={**attrs, "cavitation": run.params.cavitation})
    for name in ("piston_film_fraction", "piston_contact_pressure"):
        if name in ds:
            ds[name].encoding.update({"zlib": True, "complevel": 4})
    return ds


def bearing_variables(shaft: CrankshaftRun) -> dict[str, tuple]:
    """The bearings' variables over the shaft's converged cycle, along ``bearing``."""
    cyc, sp = shaft.cycle, shaft.params
    clearance = np.array([b.bearing.clearance for b in sp.bearings])
    per = ("crank_angle", "bearing")
    data: dict[str, tuple] = {
        "eccentricity": (
            (*per, "location", "axis"), cyc.eccentricity * clearance[:, None, None],
            {"units": "m", "long_name": "journal offset from the bearing centre, e = ε C"}),
        "film_force": ((*per, "axis"), cyc.force,
                       {"units": "N", "long_name": "film force on the journal"}),
        "film_moment": ((*per, "axis"), cyc.moment, {
            "units": "N*m", "long_name": "film moment on the journal about the bearing centre"}),
        "bearing_clearance": ("bearing", clearance, {"units": "m",
                                                     "long_name": "radial clearance C"}),
    }
    for key, unit, text, arr in (("power", "W", "friction power", cyc.power),
                                 ("leakage", "m^3/s", "side leakage, outward positive "
                                  "(face flow next to the edges plus the edge half cells: "
                                  "conserved, second order)", cyc.leakage),
                                 ("min_film", "m", "minimum film", cyc.min_film),
                                 ("max_pressure", "Pa", "peak film pressure (gauge)",
                                  cyc.max_pressure),
                                 ("supply", "m^3/s", "oil flow into the film through the feed "
                                  "(the short model: its side leakage)", cyc.supply),
                                 ("leakage_edge_gradient", "m^3/s", "diagnostic: side "
                                  "leakage from the one-sided edge pressure gradients",
                                  cyc.leakage_edge_gradient),
                                 ("cavitated", "1", "cavitated share of the film area",
                                  cyc.cavitated)):
        data[f"bearing_{key}"] = (per, arr, {"units": unit, "long_name": text})
    for key, unit, text in (("contact_force", "N", "asperity contact force on the journal "
                             "(magnitude)"),
                            ("boundary_power", "W", "boundary (asperity) share of the friction "
                             "power")):
        arr = getattr(cyc, key, None)
        if arr is not None:
            data[f"bearing_{key}"] = (per, arr, {"units": unit, "long_name": text})
    h_par = getattr(cyc, "min_film_parameter", None)
    if h_par is not None and not np.all(np.isnan(h_par)):
        data["bearing_min_film_parameter"] = (per, h_par, _declared(h_par, {
            "units": "1", "long_name": "smallest film parameter h/sigma (missing: a smooth "
            "bearing)"}, SMOOTH))
    pc = getattr(cyc, "contact_pressure", None)
    if pc is not None and np.any(pc):
        data["bearing_contact_pressure"] = (
            (*per, "film_theta", "film_axial"), np.asarray(pc, dtype=np.float32),
            {"units": "Pa", "long_name": "asperity contact pressure on the journal (nominal "
             "area)"})
    theta = getattr(cyc, "theta", None)
    if theta is not None:
        data["bearing_film_fraction"] = (
            (*per, "film_theta", "film_axial"), np.asarray(theta, dtype=np.float32),
            {"units": "1", "long_name": "film fraction θ of the mass-conserving (JFO) film: "
             "1 full, below 1 cavitated (share of the gap filled with oil)"})
    return data


def film_fraction_coords(shape: tuple[int, ...], prefix: str, text: str) -> dict[str, tuple]:
    """Coordinates of a film-fraction array whose last two axes are the film's nodes:
    ``<prefix>_theta`` [deg] from +X in the direction of rotation, and ``<prefix>_axial``,
    the axial node s = j / n_axial [-] along ``text``."""
    n_theta, n_axial = shape[-2], shape[-1]
    return {f"{prefix}_theta": (f"{prefix}_theta", np.arange(n_theta) * 360.0 / n_theta,
                                {"units": "deg", "long_name": "film angle from +X in the "
                                 "direction of rotation"}),
            f"{prefix}_axial": (f"{prefix}_axial", np.linspace(0.0, 1.0, n_axial),
                                {"units": "1", "long_name": f"axial node s along {text}"})}


def _add_piston_theta(run: PistonRun, data: dict, coords: dict) -> None:
    """The skirt's film fraction and asperity pressure fields (and their node
    coordinates), where the run has them."""
    skirt = ("crank_angle", "skirt_theta", "skirt_axial")
    shape = None
    if (theta := _piston_theta(run)) is not None:
        data["piston_film_fraction"] = (
            skirt, np.asarray(theta, np.float32),
            {"units": "1", "long_name": "film fraction θ of the mass-conserving (JFO) skirt "
             "film: 1 full, below 1 cavitated"})
        shape = np.shape(theta)
    pc = run.outputs.get("contact_pressure") if isinstance(run.outputs, dict) else None
    if pc is not None and np.any(pc):  # only where the asperities touch at all
        data["piston_contact_pressure"] = (
            skirt, np.asarray(pc, np.float32),
            {"units": "Pa", "long_name": "asperity contact pressure on the skirt (nominal "
             "area)"})
        shape = np.shape(pc)
    if shape is not None:
        coords.update(film_fraction_coords(shape, "skirt",
                                           "the engaged skirt, from the piston top (0)"))


def _piston_theta(run: PistonRun) -> np.ndarray | None:
    """The skirt film's film fraction over the orbit, (steps, n_theta, n_axial + 1), if
    the run carries one (the mass-conserving skirt)."""
    o = run.outputs
    theta = o.get("theta") if isinstance(o, dict) else None
    return theta if theta is not None else getattr(run, "theta", None)


def run_dataset(case: Case, model: str, piston: PistonRun, shaft: CrankshaftRun,
                summary: dict) -> xr.Dataset:
    """``result.nc``: every state, load, pressure, power and flow of the coupled run over
    the converged cycle, with the orbits' stability and the summary as attributes."""
    import xarray as xr

    data = {**piston_variables(piston), **bearing_variables(shaft),
            **stability_variables("shaft", shaft.multipliers, shaft.monodromy,
                                  shaft.converged)}
    coords = _coords(piston, shaft=True)
    field = next((k for k in ("bearing_film_fraction", "bearing_contact_pressure")
                  if k in data), None)
    if field is not None:
        coords.update(film_fraction_coords(data[field][1].shape, "film",
                                           "the bearing, from its lower edge ζ = -L/2 (0) "
                                           "to its upper edge ζ = +L/2 (1)"))
    _add_piston_theta(piston, data, coords)
    films = shaft.params.films
    # The model that ran (a ``--bearing-model`` override included), not the case file's.
    attrs = {**case_attributes(case), "numerics.bearing_model": model,
             **_piston_attrs(piston), "bearing_model": model,
             "cavitation": films.cavitation,
             **{f"feed.{name}": _feed_text(b.feed if b.feed is not None else films.feed)
                for name, b in zip(BEARING_NAMES, shaft.params.bearings, strict=False)},
             "converged": int(summary["converged"]), "cycles": summary["cycles"],
             "shaft_orbit": shaft.result.message}
    for sec, values in summary.items():
        if isinstance(values, dict):
            attrs.update({f"summary.{sec}.{k}": _attribute(v) for k, v in values.items()
                          if _attribute(v) is not None})
    ds = xr.Dataset(data, coords=coords, attrs=attrs)
    for name in ("bearing_film_fraction", "piston_film_fraction", "piston_contact_pressure",
                 "bearing_contact_pressure"):
        if name in ds:  # mostly 1 (full film) or 0 (no contact): compresses well
            ds[name].encoding.update({"zlib": True, "complevel": 4})
    return ds


def _attribute(value: Any) -> float | int | str | None:
    """A summary value as a netCDF attribute: a flag as 0/1, a number as a float, a text
    as is; None (not defined, e.g. h/σ of a smooth film, whose reason is in a text beside
    it) is left out."""
    if isinstance(value, bool):
        return int(value)
    if isinstance(value, int | float):
        return finite_or_none(value)
    return value if isinstance(value, str) else None


def _feed_text(feed: Any) -> str:
    """A bearing's feeds as one attribute text: ``none``, ``hmax at 0 MPa``, ``axial groove
    at 90 deg, 20 deg wide, at 0.1 MPa`` (gauge), several joined by ``;``."""
    from crankfilm.film.feed import as_feed

    return as_feed(feed).describe()


#: What the state vector of each orbit's monodromy matrix holds.
_STATES = {"piston": "(e_t, e_b)/C_p, (de_t/dt, de_b/dt)/(omega C_p)",
           "shaft": "(q, v, q_prev, v_prev): bearing-edge clearances, velocities / omega"}


def stability_variables(name: str, multipliers: np.ndarray, monodromy: np.ndarray,
                        converged: bool = True) -> dict[str, tuple]:
    """Floquet multipliers and the monodromy matrix of the ``name`` orbit (``"piston"`` or
    ``"shaft"``) as dataset variables.

    Multipliers are stored as magnitude and argument (netCDF has no complex type). Of a
    search that gave up (``converged`` false) they are its last Newton matrix's, and say
    so; with no Newton matrix at all they are missing values, with the reason.
    """
    dim = f"{name}_mode"
    of = (f"the {name} orbit" if converged else f"the last Newton (shooting) matrix of a "
          f"search that found no attracting {name} orbit, not an orbit's")
    why = "the search gave up before a revolution with tangent: no Newton matrix"
    return {
        f"{name}_multiplier_abs": (dim, np.abs(multipliers), _declared(multipliers, {
            "units": "1", "long_name": f"Floquet multiplier magnitudes of {of} (largest "
                                       "first; all below 1: it attracts)"}, why)),
        f"{name}_multiplier_arg": (dim, np.angle(multipliers), _declared(multipliers, {
            "units": "rad", "long_name": f"Floquet multiplier arguments of {of}"}, why)),
        f"{name}_monodromy": ((f"{name}_state", f"{name}_state_in"), monodromy, _declared(
            monodromy, {"units": "1",
                        "long_name": f"monodromy matrix of {of} over {_STATES[name]}"}, why)),
    }
