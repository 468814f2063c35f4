"""
Design trade-off: friction power against leakage
================================================

A tighter piston clearance C_p seals better but rubs more; a thicker oil does both. Each
point is the piston on its attracting periodic orbit at one C_p (3, 4, 5 µm) and one oil
viscosity μ (3, 5, 10 mPa·s): its cycle-mean friction power against its cycle-mean oil
leakage past the piston top. Lines join equal C_p and equal μ, so the figure reads as a
design chart: moving along a line of constant μ trades leakage for power at the rate the
clearance sets. The piston runs alone (it does not feel the crankshaft's micron motion).

To keep the gallery quick each run uses coarse numerics: an 18 x 10 skirt grid and 90
time steps per revolution (the defaults are 36 x 20 and 360). Against 180 steps they move
power and leakage by under 1 %; the skirt grid cannot go coarser: with 8 axial nodes the
point at C_p = 3 µm, μ = 5 mPa·s lands on 12.3 W and 1.1 cm³/h instead of 13.5 W and
1.6 cm³/h.
"""

import matplotlib.pyplot as plt
import numpy as np

import crankfilm

clearances_um = [3.0, 4.0, 5.0]
viscosities = [3.0, 5.0, 10.0]
coarse = ["numerics.piston_grid=18x10", "numerics.steps_per_cycle=90"]
power = np.zeros((len(clearances_um), len(viscosities)))
leakage = np.zeros_like(power)
for i, c in enumerate(clearances_um):
    for j, mu in enumerate(viscosities):
        case = crankfilm.load_case(None, [*coarse, f"piston.clearance={c} um",
                                          f"oil.viscosity={mu} mPa*s"])
        run = crankfilm.run_piston(case)
        power[i, j], leakage[i, j] = run.power, run.leakage * 3.6e9  # W, cm³/h
        print(f"C_p = {c} um, mu = {mu} mPa*s: {power[i, j]:.2f} W, "
              f"{leakage[i, j]:.2f} cm3/h, largest multiplier {run.max_multiplier:.3f}")

fig, ax = plt.subplots(figsize=(6.5, 4.5), layout="constrained")
for i, c in enumerate(clearances_um):
    ax.plot(leakage[i], power[i], "-o", label=f"C_p = {c:g} µm")
for j, mu in enumerate(viscosities):
    ax.plot(leakage[:, j], power[:, j], ":", color="grey")
    ax.annotate(f"μ = {mu:g} mPa·s", (leakage[-1, j], power[-1, j]), fontsize=8,
                xytext=(4, 0), textcoords="offset points")
ax.set(xscale="log", xlabel="piston oil leakage [cm³/h]", ylabel="piston friction power [W]",
       title="Piston: friction power against leakage over C_p and μ")
ax.legend()
plt.show()
