"""
A coupled run and its result dataset
====================================

The whole mechanism: the piston on its film, then the crankshaft in its two journal
bearings under the piston's pin forces, each on its attracting periodic orbit. This is
what ``crankfilm run`` does; here it runs on coarse numerics (an 18 x 10 skirt grid,
36 x 12 bearing grids, 180 steps per revolution; the defaults are 36 x 20, 72 x 24 and
360) with the short-bearing model, so it takes about ten seconds. The result is an
:class:`xarray.Dataset` over crank angle, with units on every variable and the case in
its attributes; ``crankfilm run`` writes it as ``result.nc``. The figure shows the
journal orbits at the centres of both bearings.
"""

import json

import matplotlib.pyplot as plt

import crankfilm

case = crankfilm.load_case(None, ["numerics.piston_grid=18x10", "numerics.bearing_grid=36x12",
                                  "numerics.steps_per_cycle=180"])
sim = crankfilm.simulate(case, bearing_model="short")
print(json.dumps(sim.summary, indent=1))

# %%
# The dataset: every state, load, power and flow over the periodic orbit.
ds = sim.dataset
print(ds)

# %%
# Orbits of the journal centres, as fractions of each bearing's clearance: inside the
# clearance circle (left) and zoomed to the orbits (right); the dot marks φ = 0.
fig, (ax, zx) = plt.subplots(1, 2, figsize=(10, 4.8), layout="constrained")
xs, ys = [0.0], [0.0]  # the zoom keeps the bearing centre in view
for bearing in ("main", "sub"):
    e = ds["eccentricity"].sel(bearing=bearing, location="centre")
    c = float(ds["bearing_clearance"].sel(bearing=bearing))
    x, y = e.sel(axis="x") / c, e.sel(axis="y") / c
    label = f"{bearing} bearing (C = {c * 1e6:.0f} µm)"
    xs += [float(x.min()), float(x.max())]
    ys += [float(y.min()), float(y.max())]
    for a in (ax, zx):
        line, = a.plot(x, y, label=label)
        a.plot(x[0], y[0], "o", color=line.get_color(), ms=4)
ax.add_patch(plt.Circle((0, 0), 1, fill=False, color="k", lw=0.8))
for a in (ax, zx):
    a.plot(0, 0, "+", color="k")
    a.set(xlabel="journal centre X / C [-]", ylabel="journal centre Y / C [-]", aspect="equal")
ax.set(xlim=(-1.05, 1.05), ylim=(-1.05, 1.05), title="In the clearance circle (|e| = C)")
pad = 0.1 * max(max(xs) - min(xs), max(ys) - min(ys))
zx.set(xlim=(min(xs) - pad, max(xs) + pad), ylim=(min(ys) - pad, max(ys) + pad),
       title="Zoomed to the orbits (+: bearing centre)")
ax.legend(loc="upper right", fontsize=8)
fig.suptitle("Journal-centre orbits at the bearing centres, short-bearing model, coarse grid")
plt.show()
