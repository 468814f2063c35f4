"""Finite against short bearing leakage and power, split into a film and an orbit factor.

The paper argues that the finite (2-D Reynolds) film leaks less than the short film. A
run under each model differs in two ways: the film (its pressure and flow at a given
journal motion) and the motion itself (each model's load capacity sets its own orbit).
With ``X(film, orbit)`` the cycle mean of a quantity (side leakage or friction power) of
one film model along one run's periodic orbit, per bearing:

- film factor ``X(finite, o) / X(short, o)``: the two films on the same motion ``o``
  (the finite run's orbit or the short run's): the paper's argument, in its own terms;
- orbit factor ``X(m, finite orbit) / X(m, short orbit)``: one film ``m`` on the two
  orbits;
- net ``X(finite, finite orbit) / X(short, short orbit)``: what the runs report, and
  what the finding is judged on;

so that ``net = film factor (finite orbit) × orbit factor (short film)
= film factor (short orbit) × orbit factor (finite film)``, exactly.

The runs' own terms are the cycle means they report; the two crossed ones are evaluated
by :func:`crankfilm.dynamics.orbit_films.films_along` (the film solved along the other
run's recorded orbit, by the run's own output code), two evaluations per pair of runs.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from crankfilm import adapters
from crankfilm.dynamics.orbit_films import body_positions, films_along
from crankfilm.errors import InputError
from crankfilm.results.datasets import BEARING_NAMES

__all__ = ["QUANTITIES", "Decomposition", "Factors", "OrbitRun", "decompose",
           "decomposition_jobs", "explain", "finite_short_pairs", "from_dataset",
           "from_simulation", "orbit_run", "table"]

#: The quantities decomposed: the cycle-mean side leakage [m³/s] and friction power [W].
QUANTITIES = ("leakage", "power")


@dataclass(frozen=True, eq=False)
class OrbitRun:
    """A finished run as the decomposition reads it.

    Attributes
    ----------
    params : crankfilm.dynamics.crankshaft.CrankshaftParams
        The shaft with the run's film model and cavitation.
    positions : ndarray, shape (N, n)
        Body coordinates along its periodic orbit, one row per step [m, rad].
    leakage : ndarray, shape (n_b,)
        Cycle-mean side leakage it reports [m³/s].
    power : ndarray, shape (n_b,)
        Cycle-mean friction power it reports [W].
    """

    params: Any
    positions: np.ndarray
    leakage: np.ndarray
    power: np.ndarray

    @property
    def model(self) -> str:
        """Its bearing model (``"finite"``, ``"short"``)."""
        return self.params.films.model


def orbit_run(case, model: str, eccentricity: np.ndarray, leakage, power) -> OrbitRun:
    """An :class:`OrbitRun` of ``case`` under ``model`` from what the run records.

    ``eccentricity`` (N, n_b, 3, 2): each bearing's offset / clearance [-] at its centre
    and edges per step (:attr:`ShaftCycle.eccentricity
    <crankfilm.dynamics.shaft_outputs.ShaftCycle>`); ``leakage`` [m³/s] and ``power``
    [W]: the cycle means per bearing.
    """
    params = adapters.shaft_params(case, model=model)
    return OrbitRun(params, body_positions(params, eccentricity),
                    np.asarray(leakage, dtype=float), np.asarray(power, dtype=float))


def from_simulation(case, sim) -> OrbitRun:
    """The :class:`OrbitRun` of a :class:`crankfilm.runs.Simulation` of ``case``."""
    cyc = sim.shaft.cycle
    return orbit_run(case, sim.shaft.params.films.model, cyc.eccentricity,
                     cyc.mean_leakage, cyc.mean_power)


def from_dataset(case, ds) -> OrbitRun:
    """The :class:`OrbitRun` of a run's ``result.nc`` (an :class:`xarray.Dataset`) of
    ``case``, under the model it records."""
    ecc = ds["eccentricity"].transpose("crank_angle", "bearing", "location", "axis").values
    clearance = ds["bearing_clearance"].values
    mean = {k: ds[f"bearing_{k}"].transpose("crank_angle", "bearing").values.mean(axis=0)
            for k in QUANTITIES}
    return orbit_run(case, str(ds.attrs["bearing_model"]),
                     ecc / clearance[None, :, None, None], mean["leakage"], mean["power"])


@dataclass(frozen=True)
class Factors:
    """One quantity's four cycle means, per bearing, and the factors they give.

    Attributes are (n_b,) arrays in the quantity's unit (m³/s or W):
    ``finite_on_finite``, ``short_on_finite``, ``finite_on_short``, ``short_on_short``:
    film model on orbit.
    """

    finite_on_finite: np.ndarray
    short_on_finite: np.ndarray
    finite_on_short: np.ndarray
    short_on_short: np.ndarray

    @property
    def film_on_finite_orbit(self) -> np.ndarray:
        """Finite / short film, both on the finite run's orbit [-]."""
        return self.finite_on_finite / self.short_on_finite

    @property
    def film_on_short_orbit(self) -> np.ndarray:
        """Finite / short film, both on the short run's orbit [-]."""
        return self.finite_on_short / self.short_on_short

    @property
    def orbit_of_finite_film(self) -> np.ndarray:
        """The finite film on the finite / on the short orbit [-]."""
        return self.finite_on_finite / self.finite_on_short

    @property
    def orbit_of_short_film(self) -> np.ndarray:
        """The short film on the finite / on the short orbit [-]."""
        return self.short_on_finite / self.short_on_short

    @property
    def net(self) -> np.ndarray:
        """Finite run / short run, as they report it [-]."""
        return self.finite_on_finite / self.short_on_short


@dataclass(frozen=True)
class Decomposition:
    """Finite against short at one study point, per bearing.

    Attributes
    ----------
    leakage, power : Factors
        Side leakage [m³/s] and friction power [W].
    slenderness : ndarray, shape (n_b,)
        Each bearing's L/D [-] (the short model's premise is L/D well below 1).
    orbit_size : ndarray, shape (2, n_b)
        Largest centre eccentricity ratio ``|e|/C`` [-] of each bearing over the finite
        run's orbit (row 0) and the short run's (row 1).
    cavitation : tuple of str
        The finite and the short film's cavitation conditions.
    seconds : float
        Wall time of the two crossed evaluations [s].
    """

    leakage: Factors
    power: Factors
    slenderness: np.ndarray
    orbit_size: np.ndarray
    cavitation: tuple[str, str]
    seconds: float

    def rows(self, **labels: Any) -> list[dict[str, Any]]:
        """One row per bearing and quantity (``labels`` prepended to each): the four means
        and the five factors, as ``decomposition.csv`` holds them."""
        out = []
        for q in QUANTITIES:
            f: Factors = getattr(self, q)
            unit = "m^3/s" if q == "leakage" else "W"
            for k, name in enumerate(BEARING_NAMES[:len(self.slenderness)]):
                out.append({**labels, "bearing": name, "quantity": q, "unit": unit,
                            "L_over_D": self.slenderness[k],
                            **{a: float(getattr(f, a)[k]) for a in (
                                "finite_on_finite", "short_on_finite", "finite_on_short",
                                "short_on_short", "film_on_finite_orbit",
                                "film_on_short_orbit", "orbit_of_finite_film",
                                "orbit_of_short_film", "net")},
                            "finite_max_eccentricity": float(self.orbit_size[0, k]),
                            "short_max_eccentricity": float(self.orbit_size[1, k]),
                            "cavitation": "/".join(self.cavitation),
                            "evaluations_s": self.seconds})
        return out


def decompose(finite: OrbitRun, short: OrbitRun) -> Decomposition:
    """The film and orbit factors of a finite and a short run of the same case.

    Each film is evaluated on the other run's orbit (two evaluations of N steps on every
    bearing); the runs' own terms are what they report.

    Raises
    ------
    InputError
        If the runs are not one finite and one short run.
    """
    if finite.model != "finite" or short.model != "short":
        raise InputError("decompose", f"{finite.model}, {short.model}",
                         "takes a finite run and a short run, in that order")
    t0 = time.perf_counter()
    f_on_s = films_along(finite.params, short.positions)
    s_on_f = films_along(short.params, finite.positions)
    seconds = time.perf_counter() - t0
    factors = {q: Factors(getattr(finite, q), getattr(s_on_f, f"mean_{q}"),
                          getattr(f_on_s, f"mean_{q}"), getattr(short, q))
               for q in QUANTITIES}
    ld = np.array([b.bearing.length / (2.0 * b.bearing.radius)
                   for b in finite.params.bearings])
    size = np.array([_orbit_size(r) for r in (finite, short)])
    return Decomposition(factors["leakage"], factors["power"], ld, size,
                         (finite.params.films.cavitation, short.params.films.cavitation),
                         seconds)


def _orbit_size(run: OrbitRun) -> np.ndarray:
    """Largest ``|e|/C`` at each bearing's centre over the run's orbit [-]."""
    return np.array([np.hypot(*(s.kinematics[:2] @ run.positions.T)).max() / s.bearing.clearance
                     for s in run.params.body.supports])


def _pair(values: np.ndarray) -> str:
    return "/".join(f"{v:.3g}" for v in values)


def explain(dec: Decomposition, quantity: str, claim: str, argument: bool = False) -> str:
    """Why finite/short of ``quantity`` comes out as it does, with the numbers.

    ``claim``: the direction the paper gives the finite model, ``"lower"`` or
    ``"higher"``. Says whether the film factor goes that way on both bearings and orbits
    (with ``argument``: that this is the paper's argument, and whether it holds), how the
    orbits differ and the orbit factors, and on each bearing the net as film × orbit
    factor and which of the two decides it.
    """
    f: Factors = getattr(dec, quantity)
    sign = -1.0 if claim == "lower" else 1.0
    film, orbit, net = f.film_on_finite_orbit, f.orbit_of_short_film, f.net
    side = bool(np.all(sign * np.log(film) > 0) and np.all(
        sign * np.log(f.film_on_short_orbit) > 0))
    same = (f"the finite film gives {claim} {quantity} on the same motion on both bearings "
            "and orbits" if side else f"the finite film does not give {claim} {quantity} on "
            "the same motion on every bearing and orbit")
    if argument:
        same += f" (the paper's argument {'holds' if side else 'does not hold'})"
    decides = []
    for k, name in enumerate(BEARING_NAMES[:len(net)]):
        lf, lo = np.log(film[k]), np.log(orbit[k])
        if lf * lo >= 0.0:
            who = "film and orbit factor agree"
        else:
            who = "the film factor decides" if abs(lf) > abs(lo) else "the orbit factor decides"
        decides.append(f"{name} {net[k]:.3g} = {film[k]:.3g} × {orbit[k]:.3g} ({who})")
    return (f"why (main/sub): film factor, finite over short film on the same journal "
            f"motion, {_pair(film)} on the finite orbit, {_pair(f.film_on_short_orbit)} on "
            f"the short: {same}; orbit factor, one film on the finite over the short orbit "
            f"(largest |e|/C finite {_pair(dec.orbit_size[0])}, short "
            f"{_pair(dec.orbit_size[1])}; L/D {_pair(dec.slenderness)}): short film "
            f"{_pair(orbit)}, finite film {_pair(f.orbit_of_finite_film)}; net finite/short = "
            "film × orbit factor: " + ", ".join(decides))


def finite_short_pairs(results: dict[str, Any]) -> list[tuple[str, pd.Series, pd.Series]]:
    """Every study point of ``results`` (study key -> a finished study, with ``table``
    and ``field()``) with an ok finite and an ok short run: ``(study key, finite row,
    short row)``, in the studies' order."""
    pairs = []
    for key, res in results.items():
        t = res.table[res.table["status"] == "ok"]
        fin = t[t["bearing_model"] == "finite"].set_index(res.field() or "bearing_model")
        sho = t[t["bearing_model"] == "short"].set_index(res.field() or "bearing_model")
        if res.field() is None:
            fin.index, sho.index = [0] * len(fin), [0] * len(sho)
        for k in fin.index.intersection(sho.index):
            pairs.append((key, fin.loc[k], sho.loc[k]))
    return pairs


def decomposition_jobs(results: dict[str, Any],
                       ) -> list[tuple[tuple[str, str], OrbitRun, OrbitRun]]:
    """The finite/short pairs of ``results`` to decompose:
    ``((study key, finite case id), finite run, short run)``, each the arguments of
    :func:`decompose` after the key (``reproduce`` runs them on its worker pool).

    Each study gives its cases (``cases``: case id -> Case) and result datasets
    (``dataset(case_id)``). A pair whose case is not known is left out."""
    jobs = []
    for key, f, s in finite_short_pairs(results):
        res = results[key]
        cases = getattr(res, "cases", {}) or {}
        fid, sid = str(f["case_id"]), str(s["case_id"])
        if fid in cases and sid in cases:
            jobs.append(((key, fid), from_dataset(cases[fid], res.dataset(fid)),
                         from_dataset(cases[sid], res.dataset(sid))))
    return jobs


def table(decompositions: dict[tuple[str, str], Decomposition]) -> pd.DataFrame:
    """``decomposition.csv``: a row per study point, bearing and quantity."""
    return pd.DataFrame([r for (study, cid), d in decompositions.items()
                         for r in d.rows(study=study, case_id=cid)])
