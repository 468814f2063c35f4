"""
Barrel-shaped skirt: orbit, friction and the slow multiplier
=============================================================

A straight skirt translated sideways keeps its film thickness the same along the
piston: the axial pressure drop is then linear and carries no side force, so the
piston's lateral mode has (almost) no film stiffness and its cycle map a multiplier close
to 1 (Theory, "Time integration"). Real compressor pistons are barrel-shaped: the skirt's
radius falls off parabolically from a crown. The film then converges and diverges along
the skirt, which builds a restoring wedge pressure when the piston moves sideways.

Here the baseline piston is run to its attracting periodic orbit with a crown at the pin
and crown heights of 0 (the paper's straight skirt) to 3 µm, on a coarse grid. The plots
show the piston-top orbit, and the friction power and the largest (slow) Floquet
multiplier against the crown height.
"""

import dataclasses

import matplotlib.pyplot as plt
import numpy as np

import crankfilm
from crankfilm import adapters
from crankfilm.dynamics.piston_orbit import periodic_piston, piston_run
from crankfilm.film.journal import Grid
from crankfilm.film.rough import SkirtProfile

case = crankfilm.load_case(None, ["numerics.steps_per_cycle=120"])
base = dataclasses.replace(adapters.piston_params(case), grid=Grid(12, 8))
inputs = adapters.cycle_inputs(case, 120)
c_p, length = base.clearance, base.skirt_length

crowns = [0.0, 0.5e-6, 1.0e-6, 2.0e-6, 3.0e-6]
runs = []
for crown in crowns:
    profile = SkirtProfile(crown_height=crown, crown_position=base.pin, skirt_length=length)
    par = dataclasses.replace(base, profile=profile)
    result, revs = periodic_piston(par, inputs, case.numerics.orbit_tolerance,
                                   case.numerics.max_cycles)
    run = piston_run(par, inputs, result, revs)
    runs.append(run)
    print(f"crown {crown * 1e6:.1f} um: converged {run.converged}, "
          f"|lambda|max {run.max_multiplier:.4f}, power {run.power:.2f} W, "
          f"smallest film {run.min_film * 1e6:.2f} um, {run.cycles} revolutions")

fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
deg = np.degrees(inputs.phi)
for crown, run in zip(crowns, runs, strict=True):
    ax.plot(deg, run.outputs["e_top"] / c_p, label=f"{crown * 1e6:.1f} µm")
ax.axhline(1, color="k", lw=0.8)
ax.text(2, 0.98, "bore wall (thrust side)", fontsize=7, va="top")
ax.set(xlabel="crank angle φ [deg]", ylabel="piston-top offset e_top / C_p [-] (+: thrust side)",
       xlim=(0, 360), title="Piston-top orbit by crown height")
ax.legend(title="crown", fontsize=8)
heights = np.array(crowns) * 1e6
bx.plot(heights, [r.power for r in runs], "o-", color="C0")
bx.set(xlabel="crown height [µm]", ylabel="friction power [W]",
       title="Friction power and slow multiplier")
cx = bx.twinx()
cx.plot(heights, [r.max_multiplier for r in runs], "s--", color="C3")
cx.set_ylabel("largest |Floquet multiplier|", color="C3")
plt.show()
