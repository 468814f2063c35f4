"""
Piston orbit (the paper's Fig. 3)
=================================

The ringless piston alone on its oil film, on its attracting periodic orbit: the lateral
position of the skirt axis at the piston top, at the pin, at the skirt boundary (the end
of the wetted length) and at the bottom, over one revolution, as fractions of the
clearance C_p = 4 µm. The thin grey lines are the top and bottom positions over each
revolution the shooting solver integrated to find the orbit (the first from the
concentric position at rest, then one per Newton iterate); the last ones lie under the
orbit's own top and bottom lines.

Between about 80° and 280° of crank angle the skirt runs out of the bore: the boundary and
bottom positions branch apart there. The top runs close to the thrust side, the bottom
near the axis, as Kim & Han describe. The run uses coarse numerics, a 24 x 10 skirt grid
and 180 steps per revolution (the defaults are 36 x 20 and 360); ``crankfilm piston``
runs the same at the default numerics.
"""

import matplotlib.pyplot as plt

import crankfilm
from crankfilm.results.datasets import piston_dataset

case = crankfilm.load_case(None, ["numerics.piston_grid=24x10", "numerics.steps_per_cycle=180"])
run = crankfilm.run_piston(case)
ds = piston_dataset(run, case)
c_p = case.piston.clearance
print(f"converged: {run.converged}, largest Floquet multiplier {run.max_multiplier:.4f}")
print(f"friction power {run.power:.2f} W, leakage {run.leakage * 3.6e9:.2f} cm³/h")

fig, ax = plt.subplots(figsize=(7, 4), layout="constrained")
deg = ds["crank_angle"]
steps = len(deg)
history = run.history.reshape(run.cycles, steps, 2)  # (e_top, e_bottom) / C_p per revolution
for rev in history:
    ax.plot(deg, rev[:, 0], color="0.6", lw=0.6)
    ax.plot(deg, rev[:, 1], color="0.6", lw=0.6)
ax.plot([], [], color="0.6", lw=0.6, label="solver revolutions (top, bottom)")
for name in ("top", "pin", "boundary", "bottom"):
    ax.plot(deg, ds["piston_offset"].sel(skirt_point=name) / c_p, label=name)
ax.axhline(1, color="k", lw=0.8)
ax.axhline(-1, color="k", lw=0.8)
ax.text(2, 1.02, "bore wall (thrust side)", fontsize=7, va="bottom")
ax.text(2, -1.02, "bore wall", fontsize=7, va="top")
ax.set(xlabel="crank angle φ [deg]", ylabel="lateral offset e / C_p [-] (+: thrust side)",
       xlim=(0, 360),
       title="Piston orbit on its attracting periodic orbit (C_p = 4 µm)")
ax.legend(ncol=3, fontsize=8, loc="lower center")
plt.show()
