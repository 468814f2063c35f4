"""Validation of the dynamics: the mechanism's work balance, a gyroscopic rotor, journal
orbits under constant and rotating loads, and the shooting solver against a plain march."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from crankfilm.validation.common import MU, OMEGA, Comparison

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
    from crankfilm.dynamics.piston_orbit import periodic_piston, piston_run, plain_march

    case = load_case(None, [f"numerics.piston_grid={grid}", f"numerics.steps_per_cycle={steps}",
                            "piston.roughness=0 um"])  # a check of the solver: smooth skirt
    par = adapters.piston_params(case)
    inputs = adapters.cycle_inputs(case, steps)
    res, revs = periodic_piston(par, inputs)
    run = piston_run(par, inputs, res, revs)
    orbit, out, changes, revolutions = plain_march(par, inputs, max_revolutions)
    shot = np.stack([run.outputs["e_top"], run.outputs["e_bottom"]], -1) / par.clearance
    late = np.array(changes[-40:])
    ratio = float(np.exp(np.polyfit(np.arange(late.size), np.log(late), 1)[0]))
    case_name = (f"baseline piston (smooth skirt), {grid}, {steps} steps, march of "
                 f"{revolutions} revolutions")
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
    return MarchCheck(rows, run, revolutions, changes)
