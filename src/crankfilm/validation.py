"""Comparisons of crankfilm with independent references, as data.

Each public function runs one comparison and returns :class:`Comparison` rows: what was
computed, the reference value, the tolerance and the margin left. The verification tests
(``tests/verification``) assert ``row.holds`` on exactly these rows, and the documentation's
validation page is rendered from them (``docs/_ext/gen_validation.py``), so the page
shows the numbers the tests check, with the tolerances they use.

The references:

* Raimondi & Boyd (1958): the finite journal bearing table (L/D = 1 and 1/2);
* Ocvirk's short-bearing closed forms, and the finite model's limit as L/D → 0;
* closed-form squeeze and sliding films of a concentric piston sleeve;
* Petroff's friction of a concentric journal;
* the work balance of the mechanism (crank work and gas power against ∮ p dV);
* a free gyroscopic rotor's precession rate ω I_p / I_t;
* a journal under a constant load settling at the steady equilibrium, and the mean film
  force balancing the mean of a rotating load over a periodic orbit;
* the periodic (shooting) solver against a long plain march from rest.
"""

from __future__ import annotations

import csv
import dataclasses
from dataclasses import dataclass
from importlib import resources
from typing import Literal

import numpy as np

__all__ = [
    "Comparison",
    "MarchCheck",
    "concentric_sliding_film",
    "constant_load_orbit",
    "finite_to_short_limit",
    "finite_to_short_ratios",
    "gyroscopic_precession",
    "long_plain_march",
    "ocvirk_all",
    "ocvirk_short_bearing",
    "petroff_friction",
    "raimondi_boyd",
    "raimondi_boyd_table",
    "rotating_load",
    "rotating_load_balance",
    "sleeve_squeeze_force",
    "squeeze_film_full",
    "squeeze_film_half",
    "work_balance",
]

#: Speed [rad/s] and viscosity [Pa s] of the dimensional checks (the baseline's).
OMEGA = 3570 * 2 * np.pi / 60
MU = 5e-3


@dataclass(frozen=True)
class Comparison:
    """One computed number against its independent reference.

    ``kind`` says how ``error`` is measured: ``"rel"`` is ``|computed − reference| /
    |reference|``, ``"abs"`` is ``|computed − reference|`` in ``unit``. The comparison
    holds when ``error <= tolerance``.
    """

    group: str
    case: str
    quantity: str
    computed: float
    reference: float
    tolerance: float
    kind: Literal["rel", "abs"]
    source: str
    unit: str = ""

    @property
    def error(self) -> float:
        """Measured error, relative or absolute as ``kind`` says."""
        diff = abs(self.computed - self.reference)
        return diff / abs(self.reference) if self.kind == "rel" else diff

    @property
    def margin(self) -> float:
        """Tolerance left unused, ``tolerance − error`` (negative: the check fails)."""
        return self.tolerance - self.error

    @property
    def holds(self) -> bool:
        """Whether the error is within the tolerance."""
        return bool(self.error <= self.tolerance)

    def __str__(self) -> str:
        return (f"{self.group} / {self.case} / {self.quantity}: computed {self.computed:.6g}, "
                f"reference {self.reference:.6g}, {self.kind} error {self.error:.3g} "
                f"(tolerance {self.tolerance:g})")


# --------------------------------------------------------------------------------------
# steady bearings

RAIMONDI_BOYD = "Raimondi & Boyd (1958), ASLE Trans. 1(1):159–209, full (360°) bearing"
OCVIRK = "Ocvirk (1952) short-bearing closed forms, π film"

#: Raimondi–Boyd quantities compared: key, label, tolerance, kind.
RB_QUANTITIES = (
    ("sommerfeld", "Sommerfeld number S", 0.02, "rel"),
    ("attitude_deg", "attitude angle [deg]", 1.5, "abs"),
    ("friction_variable", "friction variable (R/C) f", 0.02, "rel"),
    ("flow_variable", "flow variable Q/(R C N L)", 0.02, "rel"),
    ("side_flow_ratio", "side-flow ratio Q_s/Q", 0.02, "abs"),
    ("p_over_pmax", "P/p_max", 0.04, "rel"),
)


def raimondi_boyd_table() -> list[dict[str, float]]:
    """Rows of the Raimondi–Boyd table shipped with the package
    (``config/data/raimondi_boyd.csv``)."""
    text = resources.files("crankfilm").joinpath("config", "data", "raimondi_boyd.csv").read_text()
    lines = [ln for ln in text.splitlines() if not ln.startswith("#")]
    return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(lines)]


def raimondi_boyd(row: dict[str, float] | None = None) -> list[Comparison]:
    """The finite model (Reynolds cavitation, oil fed on the line of maximum film, default
    grid) against one row of the Raimondi–Boyd table, or every row when ``row`` is None."""
    from crankfilm.film.steady import dimensionless

    rows = raimondi_boyd_table() if row is None else [row]
    out = []
    for r in rows:
        got = dimensionless(r["l_over_d"], r["eps"], "finite", "reynolds", "hmax")
        case = f"L/D = {r['l_over_d']:g}, ε = {r['eps']:g}"
        out += [Comparison("Raimondi–Boyd", case, label, float(got[key]), r[key], tol, kind,
                           RAIMONDI_BOYD) for key, label, tol, kind in RB_QUANTITIES]
    return out


#: (L/D, ε) of the Ocvirk comparison on the default grid.
OCVIRK_POINTS = tuple((ld, e) for ld in (0.25, 0.5, 1.0) for e in (0.1, 0.3, 0.5, 0.7))
#: At ε = 0.9 the pressure peak is narrow: the θ quadrature needs more nodes.
OCVIRK_FINE = (0.5, 0.9, (288, 24))
_OCVIRK_QUANTITIES = {
    "sommerfeld": "Sommerfeld number S",
    "attitude": "tan(attitude angle)",
    "side_flow_ratio": "side-flow ratio Q_s/Q",
}


def ocvirk_short_bearing(l_over_d: float, eps: float, grid: tuple[int, int] | None = None,
                         cavitation: str = "gumbel",
                         quantities: tuple[str, ...] = tuple(_OCVIRK_QUANTITIES),
                         ) -> list[Comparison]:
    """The short-bearing model against Ocvirk's closed forms, relative tolerance 0.5 %.

    ``quantities`` among ``"sommerfeld"``, ``"attitude"`` (compared as the tangent of the
    attitude angle) and ``"side_flow_ratio"``; ``grid`` as (n_θ, n_axial), default grid
    when None.
    """
    from crankfilm.film.journal import Grid
    from crankfilm.film.steady import dimensionless, ocvirk

    got = dimensionless(l_over_d, eps, "short", cavitation, "none",
                        Grid(*grid) if grid else None)
    ref = ocvirk(l_over_d, eps)
    got["attitude"] = float(np.tan(np.radians(got["attitude_deg"])))
    ref["attitude"] = float(np.tan(np.radians(ref["attitude_deg"])))
    case = f"L/D = {l_over_d:g}, ε = {eps:g}" + (f", {grid[0]}x{grid[1]} grid" if grid else "")
    return [Comparison("Ocvirk", case, _OCVIRK_QUANTITIES[k], float(got[k]), float(ref[k]),
                       0.005, "rel", OCVIRK) for k in quantities]


def ocvirk_all() -> list[Comparison]:
    """:func:`ocvirk_short_bearing` at :data:`OCVIRK_POINTS`, and at :data:`OCVIRK_FINE`
    (S and Q_s/Q, Reynolds cavitation)."""
    out = [c for ld, e in OCVIRK_POINTS for c in ocvirk_short_bearing(ld, e)]
    ld, e, grid = OCVIRK_FINE
    return out + ocvirk_short_bearing(ld, e, grid, "reynolds", ("sommerfeld", "side_flow_ratio"))


#: L/D values of the finite-to-short limit, longest first.
SHORT_LIMIT_L_OVER_D = (0.5, 0.25, 0.125)


def finite_to_short_ratios(eps: float) -> list[float]:
    """Load ratio finite / short (Gümbel, no feed) at each L/D of :data:`SHORT_LIMIT_L_OVER_D`."""
    from crankfilm.film.steady import dimensionless

    ratios = []
    for ld in SHORT_LIMIT_L_OVER_D:
        fin = dimensionless(ld, eps, "finite", "gumbel", "none")
        sho = dimensionless(ld, eps, "short", "gumbel", "none")
        ratios.append(float(sho["sommerfeld"] / fin["sommerfeld"]))
    return ratios


def finite_to_short_limit(eps: float, ratios: list[float] | None = None) -> Comparison:
    """The finite model's load capacity tends to the short model's as L/D → 0 (within 3 %
    at L/D = 1/8); ``ratios`` from :func:`finite_to_short_ratios` if already computed."""
    ratios = finite_to_short_ratios(eps) if ratios is None else ratios
    return Comparison("Short-bearing limit", f"ε = {eps:g}, L/D = 1/8",
                      "load ratio finite / short", ratios[-1], 1.0, 0.03, "abs",
                      "short-bearing theory: the θ-diffusion term vanishes as L/D → 0")


def petroff_friction() -> list[Comparison]:
    """Friction of a nearly concentric journal (ε = 1e-4, main bearing, default grid)
    against Petroff's T = 2π μ ω R³ L / C."""
    from crankfilm.film.bearing import solve_bearing
    from crankfilm.film.journal import Grid, JournalBearing, JournalState

    b = JournalBearing(radius=8e-3, length=19.5e-3, clearance=11e-6)
    bf = solve_bearing(b, Grid(), JournalState(x=1e-4 * b.clearance), OMEGA, MU)
    petroff = 2 * np.pi * MU * OMEGA * b.radius**3 * b.length / b.clearance
    src = "Petroff (1883): T = 2π μ ω R³ L / C"
    case = "main bearing, ε = 1e-4"
    return [
        Comparison("Petroff", case, "friction torque", float(bf.loads.friction_torque),
                   petroff, 1e-4, "rel", src, "N m"),
        Comparison("Petroff", case, "friction power", float(bf.loads.power), petroff * OMEGA,
                   1e-4, "rel", src, "W"),
    ]


# --------------------------------------------------------------------------------------
# the piston film: closed forms of a concentric sleeve

SLEEVE = "closed form of a concentric sleeve: p = P(x′) cos θ, P″ − P/R² = −12 μ ė / C³"


def _piston_params(grid, cavitation: str):
    from crankfilm import adapters
    from crankfilm.config import load_case

    return dataclasses.replace(adapters.piston_params(load_case(None, [])), grid=grid,
                               cavitation=cavitation)


def sleeve_squeeze_force(par, edot: float) -> float:
    """Full-film squeeze force of a concentric sleeve moving sideways at ``edot`` [N].

    p = P(x′) cos θ with P″ − P/R² = −12 μ ė / C³ and P(0) = P(L) = 0, so
    F = −π R (12 μ ė R² / C³) (L − 2 R tanh(L / 2R)).
    """
    R, L, C, mu = par.radius, par.skirt_length, par.clearance, par.viscosity
    return float(-np.pi * R * (12 * mu * edot * R**2 / C**3) * (L - 2 * R * np.tanh(L / (2 * R))))


def squeeze_film_half(edot: float = 1e-4) -> Comparison:
    """Half-Sommerfeld (Gümbel) squeeze film of the concentric baseline skirt (96 x 48):
    half the full-film closed form, within 1 %."""
    from crankfilm.dynamics.piston import skirt_film
    from crankfilm.film.journal import Grid

    par = _piston_params(Grid(96, 48), "gumbel")
    film = skirt_film(par, np.zeros(2), np.array([edot, edot]), 0.0, par.skirt_length, 0.0)
    return Comparison("Squeeze film", "skirt, Gümbel, ė = 0.1 mm/s", "lateral force",
                      film.force, 0.5 * sleeve_squeeze_force(par, edot), 0.01, "rel",
                      "half of the " + SLEEVE, "N")


def squeeze_film_full(cavitation: str, edot: float = 1e-4) -> Comparison:
    """Squeeze film with a top pressure (1e10 Pa) that keeps the whole film positive: the
    full-film closed form, within 1 %, under either cavitation condition."""
    from crankfilm.dynamics.piston import skirt_film
    from crankfilm.film.journal import Grid

    par = _piston_params(Grid(96, 48), cavitation)
    film = skirt_film(par, np.zeros(2), np.array([edot, edot]), 0.0, par.skirt_length, 1e10)
    if film.solution.cavitated.sum():
        raise RuntimeError("the squeeze film cavitated; the closed form does not apply")
    return Comparison("Squeeze film", f"skirt, {cavitation}, uncavitated", "lateral force",
                      film.force, sleeve_squeeze_force(par, edot), 0.01, "rel", SLEEVE, "N")


def concentric_sliding_film(p_top: float) -> list[Comparison]:
    """Concentric skirt sliding at 3 m/s over 0.8 L_p with a top pressure ``p_top``: the
    friction is μ V_p A / C + π R C p_top and the flow past the top is the Couette plus the
    Poiseuille flow, both to 1e-9."""
    from crankfilm.dynamics.piston import skirt_film
    from crankfilm.film.journal import Grid

    par = _piston_params(Grid(36, 20), "reynolds")
    R, C, mu = par.radius, par.clearance, par.viscosity
    v_p, l_p = 3.0, 0.8 * par.skirt_length
    film = skirt_film(par, np.zeros(2), np.zeros(2), v_p, l_p, p_top)
    area = 2 * np.pi * R * l_p
    q = 2 * np.pi * R * (v_p * C / 2 + C**3 * p_top / (12 * mu * l_p))
    case = f"skirt, V_p = 3 m/s, p_top = {p_top / 1e6:g} MPa"
    return [
        Comparison("Sliding film", case, "friction force", film.friction,
                   -(mu * v_p * area / C + np.pi * R * C * p_top), 1e-9, "rel",
                   "τ = μ V_p / C − (C/2) ∂p/∂x′, linear pressure drop", "N"),
        Comparison("Sliding film", case, "flow past the top", film.q_top, q, 1e-9, "rel",
                   "Couette V_p C/2 plus Poiseuille C³ Δp / (12 μ l_p) per unit width",
                   "m³/s"),
    ]


# --------------------------------------------------------------------------------------
# the mechanism: work balance


def work_balance(points: int = 20000) -> list[Comparison]:
    """Work balance of the baseline mechanism, all to a relative 1e-5.

    * crank work ∮ T dφ of the gas force alone (massless piston and rod) against the area
      of the p–V loop;
    * the same with the real masses (inertia does no net work over a cycle);
    * the mean gas power on the piston, ⟨−(p − p_case) A_p V_p⟩, against −W_ind N.
    """
    from crankfilm import adapters
    from crankfilm.config import load_case
    from crankfilm.mechanism import kinematics as kin
    from crankfilm.mechanism.gas import indicated_work
    from crankfilm.mechanism.loads import crank_torque, mechanism_loads

    base = load_case(None)
    massless = dataclasses.replace(
        base, piston=dataclasses.replace(base.piston, mass=0.0),
        rod=dataclasses.replace(base.rod, mass=0.0, inertia=0.0))
    pressure = adapters.cylinder_pressure(base)
    loop = -indicated_work(pressure, points=points)
    phi = np.linspace(0, 2 * np.pi, points + 1)
    works = []
    for case in (massless, base):
        f = mechanism_loads(phi, pressure.p(phi), adapters.mechanism(case))
        works.append(float(np.trapezoid(crank_torque(phi, f.S_x, f.S_y, case.crank.radius), phi)))
    phi_open = np.linspace(0, 2 * np.pi, points, endpoint=False)
    gauge = pressure.p(phi_open) - base.operating.case_pressure
    v_p = kin.motion(phi_open, adapters.slider_crank(base)).v_P
    mean_power = float(np.mean(-gauge * base.piston.area * v_p))
    rev_per_s = base.operating.speed / (2 * np.pi)
    src = "area of the p–V loop, −∮ p dV"
    return [
        Comparison("Work balance", "gas force only (massless piston and rod)",
                   "crank work per cycle", works[0], loop, 1e-5, "rel", src, "J"),
        Comparison("Work balance", "baseline masses", "crank work per cycle", works[1], loop,
                   1e-5, "rel", src + " (inertia does no net work)", "J"),
        Comparison("Work balance", "baseline", "mean gas power on the piston", mean_power,
                   loop * rev_per_s, 1e-5, "rel", "−W_ind N, N in rev/s", "W"),
    ]


# --------------------------------------------------------------------------------------
# dynamics


def gyroscopic_precession(steps: int = 720) -> Comparison:
    """A free spinning rotor (baseline shaft, no bearings) given a tilt rate precesses
    forward at Ω = ω I_p / I_t (relative 2e-3), over two revolutions at 360 steps each."""
    from crankfilm.dynamics import crankshaft as cs
    from crankfilm.dynamics.journal import FilmOptions

    par = cs.CrankshaftParams(mass=0.8, transverse_inertia=6e-4, polar_inertia=1.9e-4,
                              pin_height=0.072, omega=373.85, bearings=(), unbalances=(),
                              films=FilmOptions(viscosity=5e-3))
    omega_n = par.omega * par.polar_inertia / par.transverse_inertia
    dt = 2 * np.pi / (par.omega * 360)
    state = dataclasses.replace(cs.at_rest(par), v=np.array([0.0, 0.0, 0.05, 0.0]))
    angle = []
    for _ in range(steps):
        state, _, _ = cs.step_crankshaft(par, state, dt, (0.0, 0.0))
        da, db = state.v[2:]
        angle.append(np.arctan2(-da, db))  # direction of the axis' motion in the X-Y plane
    slope = float(np.polyfit(dt * np.arange(1, steps + 1), np.unwrap(angle), 1)[0])
    return Comparison("Rotor", "free rotor, I_p / I_t = 0.317", "precession rate", slope,
                      omega_n, 2e-3, "rel", "gyroscopic rotor: Ω = ω I_p / I_t", "rad/s")


ORBIT_BEARING = dict(radius=8e-3, length=19.5e-3, clearance=11e-6)


def rotating_load(scale: float = 1.0):
    """A compressor-like load on one journal: a rotating part, a second harmonic and a
    steady part [N], every 2° of crank angle."""
    from crankfilm.dynamics.orbit import LoadTable

    deg = np.arange(0.0, 360.0, 2.0)
    ph = np.radians(deg)
    w = np.stack([600 * np.cos(ph) + 200 * np.cos(2 * ph), -800 * np.sin(ph) - 300], axis=-1)
    return LoadTable(deg, scale * w)


def constant_load_orbit(model: str, feed: str, mass: float,
                        load: float = 300.0) -> list[Comparison]:
    """A journal (main bearing, 36 x 12, 180 steps) under a constant load marched from rest
    settles where the steady solver puts it: eccentricity ratio within 1 %, attitude angle
    within 1°."""
    from crankfilm.dynamics.orbit import LoadTable, solve_orbit
    from crankfilm.film import steady
    from crankfilm.film.journal import Grid, JournalBearing

    b, grid = JournalBearing(**ORBIT_BEARING), Grid(36, 12)
    eq = steady.equilibrium(b, OMEGA, MU, load, model, "reynolds", feed, grid)
    res = solve_orbit(b, OMEGA, MU, LoadTable.constant((0.0, -load)), model, "reynolds", feed,
                      grid, steps=180, mass=mass, tol=1e-4)
    if not res.periodic.converged:
        raise RuntimeError(f"constant-load orbit did not settle: {res.periodic}")
    x, y = res.position[-1]
    e = float(np.hypot(x, y))
    attitude = float(np.degrees(np.arccos(-y / e)))  # between the load (−Y) and the centres
    case = f"{model}, feed {feed}, journal mass {mass:g} kg, {load:g} N"
    src = "steady equilibrium (crankfilm.film.steady.equilibrium)"
    return [
        Comparison("Constant-load orbit", case, "eccentricity ratio", e / b.clearance,
                   eq.eccentricity, 0.01, "rel", src),
        Comparison("Constant-load orbit", case, "attitude angle", attitude, eq.attitude_deg,
                   1.0, "abs", src, "deg"),
    ]


def rotating_load_balance() -> Comparison:
    """Over a periodic orbit under :func:`rotating_load` (finite, 36 x 12, 180 steps, a
    2 kg journal) the cycle-mean film force balances the mean load within 1 % of it: the
    mean of m q̈ over a period vanishes."""
    from crankfilm.dynamics.orbit import solve_orbit
    from crankfilm.film.journal import Grid, JournalBearing

    res = solve_orbit(JournalBearing(**ORBIT_BEARING), OMEGA, MU, rotating_load(), "finite",
                      grid=Grid(36, 12), steps=180, mass=2.0)
    if not res.periodic.converged:
        raise RuntimeError(f"rotating-load orbit not periodic: {res.periodic}")
    mean_load = res.load.mean(axis=0)
    imbalance = float(np.hypot(*(res.force.mean(axis=0) + mean_load)) / np.hypot(*mean_load))
    return Comparison("Rotating-load orbit", "finite, 2 kg journal, periodic orbit",
                      "mean film force + mean load, relative to the mean load", imbalance, 0.0,
                      0.01, "abs", "periodicity: the cycle mean of m q̈ is zero")


@dataclass(frozen=True)
class MarchCheck:
    """The shooting solver's piston orbit against a long plain march (see
    :func:`long_plain_march`)."""

    rows: list[Comparison]
    run: object
    revolutions: int
    changes: np.ndarray


def long_plain_march(grid: str = "24x12", steps: int = 180,
                     max_revolutions: int = 4000) -> MarchCheck:
    """The piston's attracting orbit by Newton shooting against plain marching from rest.

    The march (the paper's procedure: concentric at rest, revolution after revolution)
    stops when the orbit changes by less than 1e-6 C_p between two revolutions. Compared:
    the orbit (top and bottom, largest difference, within 2e-3 C_p), the cycle-mean power
    and leakage (relative 5e-3), and the largest Floquet multiplier against the march's
    late decay ratio per revolution (within 0.01).
    """
    from crankfilm import adapters
    from crankfilm.config import load_case
    from crankfilm.dynamics.piston import PistonState, piston_cycle
    from crankfilm.dynamics.piston_orbit import periodic_piston, piston_run

    case = load_case(None, [f"numerics.piston_grid={grid}", f"numerics.steps_per_cycle={steps}"])
    par = adapters.piston_params(case)
    inputs = adapters.cycle_inputs(case, steps)
    res, revs = periodic_piston(par, inputs)
    run = piston_run(par, inputs, res, revs)
    carry, prev, changes = (PistonState.at_rest(), None), None, []
    orbit = out = None
    for _ in range(max_revolutions):
        carry, orbit, out = piston_cycle(par, inputs, *carry)
        if prev is not None:
            changes.append(float(np.abs(orbit - prev).max()))
            if changes[-1] < 1e-6:
                break
        prev = orbit
    shot = np.stack([run.outputs["e_top"], run.outputs["e_bottom"]], -1) / par.clearance
    late = np.array(changes[-40:])
    ratio = float(np.exp(np.polyfit(np.arange(late.size), np.log(late), 1)[0]))
    case_name = f"baseline piston, {grid}, {steps} steps, march of {len(changes) + 1} revolutions"
    src = "plain march from concentric at rest until the orbit changes < 1e-6 C_p"
    rows = [
        Comparison("Periodic solver", case_name, "orbit (top and bottom), largest difference",
                   float(np.abs(shot - orbit).max()), 0.0, 2e-3, "abs", src, "C_p"),
        Comparison("Periodic solver", case_name, "cycle-mean friction power", run.power,
                   float(np.mean(out["power"])), 5e-3, "rel", src, "W"),
        Comparison("Periodic solver", case_name, "cycle-mean leakage", run.leakage,
                   float(np.mean(out["q_top"])), 5e-3, "rel", src, "m³/s"),
        Comparison("Periodic solver", case_name, "largest Floquet multiplier",
                   run.max_multiplier, ratio, 0.01, "abs",
                   "late decay ratio of the march's orbit change per revolution"),
    ]
    return MarchCheck(rows, run, len(changes) + 1, np.array(changes))
