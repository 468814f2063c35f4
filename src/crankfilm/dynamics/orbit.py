"""Journal orbit of one dynamically loaded, aligned journal bearing (2 DOF).

The classic engine-bearing problem: a load W(t) = (W_X, W_Y) [N], periodic in the crank
angle φ = ω t, acts on the journal; the film force F balances it. Massless by default, as
in the mobility method: at every instant ``F(q, q̇) + W(t) = 0``, solved implicitly for
the journal velocity (BDF2, Newton with the film's exact damping; see
:mod:`crankfilm.dynamics.journal`). With a journal mass m the equation is
``m q̈ = F(q, q̇) + W(t)``.

The load table is a CSV file with the columns ``crank_angle_deg``, ``F_x_N``, ``F_y_N``
covering one revolution, interpolated periodically (linear in φ).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from crankfilm.constants import COLLAPSE_FRACTION
from crankfilm.dynamics.journal import (
    BodyState,
    FilmBody,
    FilmOptions,
    Support,
    check_speed,
    extrapolate_start,
)
from crankfilm.dynamics.periodic import PeriodicRun, march_to_periodic
from crankfilm.dynamics.recorder import Recorder
from crankfilm.dynamics.shaft_outputs import step_flows
from crankfilm.dynamics.step import step
from crankfilm.errors import InputError
from crankfilm.film.journal import Grid, JournalBearing
from crankfilm.units import to_mpa, to_um

__all__ = ["LoadTable", "OrbitResult", "solve_orbit"]

#: Journal state (x, y, α, β) per unit of the two coordinates (x, y): aligned journal.
_ALIGNED = np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 0.0], [0.0, 0.0]])


@dataclass(frozen=True, eq=False)
class LoadTable:
    """Periodic load on the journal.

    Attributes
    ----------
    crank_angle_deg : ndarray, shape (n,)
        Strictly increasing crank angles spanning less than one revolution [deg].
    force : ndarray, shape (n, 2)
        (W_X, W_Y) on the journal [N].
    """

    crank_angle_deg: np.ndarray
    force: np.ndarray

    def __call__(self, phi: np.ndarray) -> np.ndarray:
        """Load at crank angles ``phi`` [rad], shape (len(phi), 2) [N] (periodic, linear)."""
        d = np.degrees(np.asarray(phi, dtype=float))
        a = self.crank_angle_deg
        return np.stack([np.interp(d, a, self.force[:, k], period=360.0) for k in (0, 1)],
                        axis=-1)

    @classmethod
    def constant(cls, force: tuple[float, float]) -> LoadTable:
        """A load that does not change over the revolution [N]."""
        return cls(np.array([0.0, 180.0]), np.array([force, force], dtype=float))


@dataclass(frozen=True, eq=False)
class OrbitResult:
    """Periodic journal orbit over one revolution (arrays have a leading step axis).

    Attributes
    ----------
    crank_angle_deg : ndarray, shape (N,)
        Crank angle at the end of each step [deg], in (0, 360].
    position : ndarray, shape (N, 2)
        Journal centre (x, y) [m].
    force : ndarray, shape (N, 2)
        Film force on the journal [N].
    load : ndarray, shape (N, 2)
        Applied load on the journal [N].
    power, leakage, min_film, max_pressure : ndarray, shape (N,)
        Friction power [W], side leakage (conserved, :func:`crankfilm.film.bearing.film_flows`)
        [m³/s], smallest film [m], peak pressure [Pa].
    iterations : ndarray, shape (N,)
        Newton iterations per step.
    periodic : PeriodicRun
        Cycles, convergence, every cycle's orbit (x/C, y/C).
    clearance : float
        Radial clearance [m].
    """

    crank_angle_deg: np.ndarray
    position: np.ndarray
    force: np.ndarray
    load: np.ndarray
    power: np.ndarray
    leakage: np.ndarray
    min_film: np.ndarray
    max_pressure: np.ndarray
    iterations: np.ndarray
    periodic: PeriodicRun
    clearance: float

    @property
    def eccentricity(self) -> np.ndarray:
        """Eccentricity ratio e/C per step [-]."""
        return np.hypot(self.position[:, 0], self.position[:, 1]) / self.clearance

    def summary(self) -> dict[str, float]:
        """The headline numbers: the keys of ``crankfilm orbit --json``."""
        i = int(np.argmin(self.min_film))
        return {
            "min_film_um": to_um(self.min_film[i]),
            "min_film_crank_angle_deg": float(self.crank_angle_deg[i] % 360.0),
            "max_pressure_MPa": to_mpa(self.max_pressure.max()),
            "power_W": float(self.power.mean()),
            "max_eccentricity_ratio": float(self.eccentricity.max()),
        }


def _checked(omega: float, steps: int, mass: float,
             load: Callable[[np.ndarray], np.ndarray]) -> tuple[int, np.ndarray]:
    """Steps and the (steps, 2) load table, after the input checks of :func:`solve_orbit`."""
    check_speed(omega)
    if isinstance(steps, bool) or not isinstance(steps, int | np.integer) or steps < 36:
        raise InputError("steps", steps, "must be a whole number of at least 36 per revolution")
    if not np.isfinite(mass) or mass < 0.0:
        raise InputError("mass", mass, "must be zero (massless journal) or positive [kg]")
    n = int(steps)
    phi = 2.0 * np.pi * np.arange(1, n + 1) / n
    loads = np.asarray(load(phi), dtype=float)
    if loads.shape != (n, 2) or not np.all(np.isfinite(loads)):
        raise InputError("load", f"array of shape {loads.shape}",
                         f"must give finite (W_X, W_Y) [N] of shape ({n}, 2)")
    return n, loads


def _one_cycle(body: FilmBody, loads: np.ndarray, carry: tuple, clearance: float):
    """One revolution of the journal under ``loads``: carry, orbit / C, per-step outputs."""
    n = loads.shape[0]
    dt = 2.0 * np.pi / (body.omega * n)
    state, warm = carry
    state = dataclasses.replace(state, t=0.0)  # same crank angles every cycle
    rec = Recorder(n)
    for i in range(n):
        state, res, warm = step(body, state, dt, loads[i], warm)
        ld = res.films[0].loads
        leak = step_flows(body, state, res)[0, 1]  # conserved, second order
        rec.record(i, {"position": state.q, "force": res.loads[0, :2], "power": ld.power,
                       "leakage": leak, "min_film": res.min_film[0],
                       "max_pressure": ld.max_pressure, "iterations": res.iterations})
    return (state, warm), rec.arrays["position"] / clearance, rec.arrays


def solve_orbit(bearing: JournalBearing, omega: float, viscosity: float,
                load: Callable[[np.ndarray], np.ndarray], model: str = "finite",
                cavitation: str = "reynolds", feed: str = "none", grid: Grid | None = None,
                steps: int = 360, mass: float = 0.0, tol: float = 1e-3, max_cycles: int = 30,
                collapse_fraction: float = COLLAPSE_FRACTION, scheme: str = "bdf2",
                newton_tol: float = 1e-5,
                on_cycle: Callable[[int, float], None] | None = None,
                accelerate: bool = True) -> OrbitResult:
    """March the journal, from concentric at rest, to its periodic orbit.

    Parameters
    ----------
    bearing
        Radius, length, clearance [m].
    omega : float
        Shaft speed [rad/s].
    viscosity : float
        μ [Pa s].
    load
        Load on the journal, ``phi [rad] (N,) -> (N, 2) [N]`` (e.g. a :class:`LoadTable`).
    model, cavitation, feed, grid
        Film model (see :func:`crankfilm.film.bearing.solve_bearing`).
    steps : int
        Time steps per revolution.
    mass : float
        Journal mass [kg]; 0 for the massless (mobility-type) balance.
    tol : float
        Periodicity tolerance [fraction of the clearance].
    max_cycles : int
    collapse_fraction : float
        h_min / C that counts as film collapse.
    scheme : {"bdf2", "euler"}
    newton_tol : float
        Newton tolerance [fraction of the clearance].
    on_cycle
        Called with (cycle, change) after each cycle.
    accelerate : bool
        Extrapolate the start state when one slow mode dominates (Aitken; see
        :func:`crankfilm.dynamics.journal.extrapolate_start`).

    Returns
    -------
    OrbitResult
        ``periodic.converged`` says whether the orbit repeated within ``tol``.

    Raises
    ------
    FilmCollapseError
        If the film collapses (names the crank angle and h_min).
    SolverError
        If a step's Newton iteration fails.
    """
    n, loads = _checked(omega, steps, mass, load)
    opts = FilmOptions(viscosity, model, cavitation, feed, grid or Grid(), collapse_fraction,
                       newton_tol, scheme=scheme)
    body = FilmBody(mass * np.eye(2), np.zeros((2, 2)),
                    (Support("journal bearing", bearing, _ALIGNED),), omega, opts)
    C = bearing.clearance

    def one_cycle(carry):
        return _one_cycle(body, loads, carry, C)

    run = march_to_periodic(one_cycle, (BodyState.at_rest(2), None), tol=tol,
                            max_cycles=max_cycles, on_cycle=on_cycle,
                            extrapolate=(lambda s: extrapolate_start(body, s)) if accelerate
                            else None)
    out = run.extra
    deg = 360.0 * np.arange(1, n + 1) / n  # exact: no round-off in the reported angles
    return OrbitResult(deg, out["position"], out["force"], loads, out["power"], out["leakage"],
                       out["min_film"], out["max_pressure"], out["iterations"], run, C)
