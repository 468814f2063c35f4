"""
A coupled run and its result dataset
====================================

The whole mechanism: the piston on its film, then the crankshaft in its two journal
bearings under the piston's pin forces, each on its attracting periodic orbit. This is
what ``crankfilm run`` does; here it runs on coarse grids with the short-bearing model, so
it takes a few seconds. The result is an :class:`xarray.Dataset` over crank angle, with
units on every variable and the case in its attributes; ``crankfilm run`` writes it as
``result.nc``. The figure shows the journal orbits at the centres of both bearings.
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
# Orbits of the journal centres, as fractions of each bearing's clearance.
fig, ax = plt.subplots(figsize=(5, 5), layout="constrained")
for bearing in ("main", "sub"):
    e = ds["eccentricity"].sel(bearing=bearing, location="centre")
    c = float(ds["bearing_clearance"].sel(bearing=bearing))
    ax.plot(e.sel(axis="x") / c, e.sel(axis="y") / c, label=f"{bearing} bearing")
ax.add_patch(plt.Circle((0, 0), 1, fill=False, color="k", lw=0.8))
ax.set(xlabel="X / C", ylabel="Y / C", aspect="equal", xlim=(-1.05, 1.05),
       ylim=(-1.05, 1.05), title="Journal orbits, short bearings")
ax.legend()
plt.show()
