"""What a crankshaft revolution records: the per-step bearing outputs and their cycle.

:class:`ShaftOutputs` are one step's (forces, moments, power, leakage, feed flow,
cavitated share, the film fraction under JFO, ...), :class:`ShaftCycle` a revolution's,
stacked with the step axis first; :func:`outputs` builds a step's from the step's result.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crankfilm.dynamics.journal import BodyState, FilmBody
from crankfilm.dynamics.shaft_tangent import local_state
from crankfilm.film.bearing import cavitated_fraction, film_flows

__all__ = ["CYCLE_FIELDS", "ShaftCycle", "ShaftOutputs", "outputs", "step_flows",
           "theta_change"]


@dataclass(frozen=True, eq=False)
class ShaftOutputs:
    """Bearing outputs of one step (index 0 = first bearing of ``params.bearings``).

    Attributes
    ----------
    crank_angle : float
        φ at the end of the step [rad], in [0, 2π).
    force : ndarray, shape (n_b, 2)
        Film force on the journal (F_X, F_Y) [N].
    moment : ndarray, shape (n_b, 2)
        Film moment on the journal about the bearing centre (M_X, M_Y) [N m].
    power : ndarray, shape (n_b,)
        Friction power [W].
    leakage : ndarray, shape (n_b,)
        Side leakage through both edges, outward positive [m³/s]: the face flow next to
        the edges plus the edge half-cells' balance, conserved by the discrete balance
        and second order (:func:`crankfilm.film.bearing.film_flows`); the short model:
        its closed-form leakage.
    supply : ndarray, shape (n_b,)
        Oil flow into the film through the feed [m³/s] (the short model: its leakage).
    leakage_edge_gradient : ndarray, shape (n_b,)
        Diagnostic: the side leakage from the one-sided edge pressure gradients
        (``BearingLoads.leakage``) [m³/s]; it tends to ``leakage`` as the grid is refined
        but is not what the balance conserves.
    cavitated : ndarray, shape (n_b,)
        Cavitated share of the film area [-].
    theta : ndarray or None, shape (n_b, n_theta, n_axial + 1)
        Film fraction θ [-] under JFO; None otherwise.
    min_film : ndarray, shape (n_b,)
        Smallest film thickness [m].
    max_pressure : ndarray, shape (n_b,)
        Peak film pressure [Pa].
    eccentricity : ndarray, shape (n_b, 3, 2)
        Journal offset / clearance (x/C, y/C) [-] at the bearing centre, the lower edge
        (ζ = -L/2) and the upper edge (ζ = +L/2).
    iterations : int
        Newton iterations of the step.
    contact_force : ndarray, shape (n_b,)
        Magnitude of the asperity force on the journal [N] (0 on smooth surfaces; ``force``
        and ``moment`` are the film's alone, the journal carries both).
    boundary_power : ndarray, shape (n_b,)
        The asperities' friction power [W] (part of ``power``, the total).
    min_film_parameter : ndarray, shape (n_b,)
        Smallest h/σ [-] (NaN on smooth surfaces).
    contact_pressure : ndarray or None, shape (n_b, n_theta, n_axial + 1)
        Asperity pressure [Pa] when any bearing is rough (zeros for a smooth one); else None.
    """

    crank_angle: float
    force: np.ndarray
    moment: np.ndarray
    power: np.ndarray
    leakage: np.ndarray
    supply: np.ndarray
    leakage_edge_gradient: np.ndarray
    cavitated: np.ndarray
    theta: np.ndarray | None
    min_film: np.ndarray
    max_pressure: np.ndarray
    eccentricity: np.ndarray
    iterations: int
    contact_force: np.ndarray | None = None
    boundary_power: np.ndarray | None = None
    min_film_parameter: np.ndarray | None = None
    contact_pressure: np.ndarray | None = None


def outputs(params, new: BodyState, res, phi: float) -> ShaftOutputs:
    """The outputs of a step of the shaft ``params`` that ended in ``new`` with result ``res``."""
    body = params.body
    n_b = len(body.supports)
    ecc = np.empty((n_b, 3, 2))
    for k, s in enumerate(body.supports):
        ecc[k, 0] = s.kinematics[:2] @ new.q / s.bearing.clearance
        ecc[k, 1:] = (s.edges @ new.q).reshape(2, 2)
    f = res.films
    flows = step_flows(body, new, res)
    film = res.loads if res.contact is None else res.loads - res.contact
    return ShaftOutputs(
        crank_angle=float(phi % (2.0 * np.pi)),
        force=film[:, :2].copy(),
        moment=film[:, 2:].copy(),
        power=np.array([b.loads.power for b in f]),
        leakage=flows[:, 1],
        supply=flows[:, 0],
        leakage_edge_gradient=np.array([b.loads.leakage for b in f]),
        cavitated=np.array([cavitated_fraction(b) for b in f]),
        theta=(np.stack([b.solution.theta for b in f])
               if body.options.cavitation == "jfo" else None),
        min_film=res.min_film,
        max_pressure=np.array([b.loads.max_pressure for b in f]),
        eccentricity=ecc,
        iterations=res.iterations,
        **_contact_outputs(res),
    )


def _contact_outputs(res) -> dict:
    """The contact outputs of a step (:class:`ShaftOutputs`), zeros/NaN when smooth."""
    n_b = len(res.films)
    c = res.contact if res.contact is not None else np.zeros((n_b, 4))
    rough = res.contact is not None
    return {
        "contact_force": np.hypot(c[:, 0], c[:, 1]),
        "boundary_power": np.array([b.loads.boundary_power for b in res.films], dtype=float),
        "min_film_parameter": np.array([b.loads.min_film_parameter for b in res.films],
                                       dtype=float),
        "contact_pressure": (np.stack([b.loads.contact_pressure if b.loads.contact_pressure
                                       is not None else np.zeros(b.h.shape) for b in res.films])
                             if rough else None),
    }


def step_flows(body: FilmBody, state: BodyState, res) -> np.ndarray:
    """(feed flow, leakage) of every support's film [m³/s]: where the step's last Newton
    iterate solved it, from that build (a film that kept none: at the accepted state)."""
    opt = body.options
    return np.array([film_flows(s.bearing, opt.grid,
                                b.state if b.state is not None
                                else local_state(s, state.q, state.v),
                                body.omega, opt.viscosity, b, opt.model, fd)
                     for s, b, fd in zip(body.supports, res.films, res.feeds, strict=True)],
                    dtype=float).reshape(-1, 2)  # (0, 2) for a free rotor


@dataclass(frozen=True, eq=False)
class ShaftCycle:
    """Outputs over one revolution, step by step (arrays have a leading step axis).

    Attributes mirror :class:`ShaftOutputs`: ``crank_angle`` (N,) [rad], ``force`` and
    ``moment`` (N, n_b, 2), ``power``, ``leakage``, ``supply``, ``leakage_edge_gradient``,
    ``cavitated``, ``min_film``, ``max_pressure`` (N, n_b), ``eccentricity``
    (N, n_b, 3, 2), ``iterations`` (N,), ``pin_force`` (N, 2) [N], the applied crank-pin
    force, and ``theta`` (N, n_b, n_theta, n_axial + 1) under JFO (else None);
    ``contact_force``, ``boundary_power``, ``min_film_parameter`` (N, n_b) and, when any
    bearing is rough, ``contact_pressure`` (N, n_b, n_theta, n_axial + 1) [Pa].
    ``theta_change``: under JFO, the largest change of the film fraction over the
    revolution, ``max |θ_end - θ_start|`` [-] (0 when it is periodic; θ is carried from
    revolution to revolution, not shot).
    """

    crank_angle: np.ndarray
    force: np.ndarray
    moment: np.ndarray
    power: np.ndarray
    leakage: np.ndarray
    supply: np.ndarray
    leakage_edge_gradient: np.ndarray
    cavitated: np.ndarray
    min_film: np.ndarray
    max_pressure: np.ndarray
    eccentricity: np.ndarray
    iterations: np.ndarray
    pin_force: np.ndarray
    theta: np.ndarray | None = None
    theta_change: float = 0.0
    contact_force: np.ndarray | None = None
    boundary_power: np.ndarray | None = None
    min_film_parameter: np.ndarray | None = None
    contact_pressure: np.ndarray | None = None

    @property
    def contact_power(self) -> np.ndarray:
        """Cycle-mean boundary (asperity) friction power of each bearing [W]."""
        return self.boundary_power.mean(axis=0)

    @property
    def max_contact_force(self) -> np.ndarray:
        """Largest asperity force on each journal over the revolution [N]."""
        return self.contact_force.max(axis=0)

    @property
    def contact_fraction(self) -> np.ndarray:
        """Share of the steps with ``|F_c| > 0.01 (|F_h| + |F_c|)``, per bearing [-]."""
        fh = np.hypot(self.force[..., 0], self.force[..., 1])
        return (self.contact_force > 0.01 * (fh + self.contact_force)).mean(axis=0)

    @property
    def min_film_parameters(self) -> tuple[float | None, ...]:
        """Smallest h/σ of each bearing over the revolution [-] (None: smooth surfaces)."""
        return tuple(None if np.all(np.isnan(c)) else float(np.nanmin(c))
                     for c in self.min_film_parameter.T)

    @property
    def mean_power(self) -> np.ndarray:
        """Cycle-mean friction power of each bearing [W]."""
        return self.power.mean(axis=0)

    @property
    def mean_leakage(self) -> np.ndarray:
        """Cycle-mean side leakage of each bearing [m³/s] (conserved: under JFO over a
        periodic orbit it equals :attr:`mean_supply`)."""
        return self.leakage.mean(axis=0)

    @property
    def mean_supply(self) -> np.ndarray:
        """Cycle-mean feed flow of each bearing [m³/s]."""
        return self.supply.mean(axis=0)

    @property
    def mean_leakage_edge_gradient(self) -> np.ndarray:
        """Diagnostic: cycle-mean edge-gradient leakage of each bearing [m³/s]."""
        return self.leakage_edge_gradient.mean(axis=0)

    @property
    def mean_cavitated(self) -> np.ndarray:
        """Cycle-mean cavitated share of each bearing's film area [-]."""
        return self.cavitated.mean(axis=0)


#: The per-step fields of :class:`ShaftOutputs` that a :class:`ShaftCycle` stacks.
CYCLE_FIELDS = ("force", "moment", "power", "leakage", "supply", "leakage_edge_gradient",
                "cavitated", "min_film", "max_pressure", "eccentricity", "iterations",
                "contact_force", "boundary_power", "min_film_parameter")


def theta_change(start, end) -> float:
    """``max |θ_end - θ_start|`` over the films of a revolution (0 without JFO carries)."""
    if start is None or end is None:
        return float("inf") if end is not None and hasattr(end[0], "theta") else 0.0
    out = 0.0
    for a, b in zip(start, end, strict=True):
        ta, tb = getattr(a, "theta", None), getattr(b, "theta", None)
        if ta is not None and tb is not None and ta.shape == tb.shape:
            out = max(out, float(np.abs(tb - ta).max()))
    return out
