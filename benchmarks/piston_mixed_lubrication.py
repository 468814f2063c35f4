"""The baseline piston with rough surfaces (mixed lubrication): orbit, multipliers, power split.

Run: ``python benchmarks/piston_mixed_lubrication.py [--set key=value ...]`` (e.g.
``--set numerics.cavitation=jfo`` or ``--set "oil.viscosity=1.5 mPa*s"``). The skirt gets
the representative roughness: σ = 0.3 µm composite, σβη = 0.04, σ/β = 0.001, γ = 1,
E′ of two cast-iron surfaces (E = 110 GPa, ν = 0.26 each: 59 GPa), μ_b = 0.1, equally
rough surfaces. Prints whether an attracting orbit was found, its multipliers, the
friction power split (hydrodynamic, boundary), the smallest h/σ, the contact fraction and
the wall time.
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import numpy as np

from crankfilm import adapters
from crankfilm.config import load_case
from crankfilm.dynamics.piston_orbit import periodic_piston, piston_run
from crankfilm.errors import SolverError
from crankfilm.film.rough import Roughness, composite_modulus


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--set", action="append", default=[], dest="sets")
    args = ap.parse_args()
    case = load_case(None, args.sets)
    surface = Roughness(sigma=0.3e-6, density_radius=0.04, asperity_ratio=0.001,
                        pattern_ratio=1.0, modulus=composite_modulus(110e9, 0.26, 110e9, 0.26),
                        boundary_friction=0.1, variance_ratio=0.0)
    par = dataclasses.replace(adapters.piston_params(case), surface=surface)
    n = case.numerics
    inputs = adapters.cycle_inputs(case, n.steps_per_cycle)
    print(f"baseline {' '.join(args.sets)}: grid {par.grid.n_theta}x{par.grid.n_axial}, "
          f"{n.steps_per_cycle} steps, cavitation {par.cavitation}, E' = "
          f"{surface.modulus / 1e9:.1f} GPa")
    t = time.perf_counter()
    try:
        result, revs = periodic_piston(par, inputs, n.orbit_tolerance, n.max_cycles)
    except SolverError as exc:
        print(f"  failed after {time.perf_counter() - t:.0f} s: {exc}")
        return
    run = piston_run(par, inputs, result, revs)
    wall = time.perf_counter() - t
    print(f"  converged {run.converged} ({run.cycles} revolutions, {wall:.1f} s)")
    print(f"  |multipliers| {np.array2string(np.abs(run.multipliers), precision=4)}")
    print(f"  friction power {run.power:.3f} W = hydrodynamic "
          f"{run.power - run.contact_power:.3f} W + boundary {run.contact_power:.4f} W")
    print(f"  smallest h/sigma {run.min_film_parameter:.3f}, contact fraction "
          f"{run.contact_fraction:.3f}, largest contact force {run.max_contact_force:.3g} N")
    print(f"  how: {run.message}")


if __name__ == "__main__":
    main()
