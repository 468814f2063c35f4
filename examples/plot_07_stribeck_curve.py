"""
Stribeck curve of a rough journal bearing
=========================================

A steady, aligned journal bearing (20 mm journal, 15 mm long, 10 µm clearance, oil of
10 mPa s) under 150 N, swept in speed. The journal and bushing are rough (composite
σ = 0.3 µm, σβη = 0.04, σ/β = 0.001, isotropic; E′ of nodular on grey cast iron;
μ_b = 0.1): where the film cannot carry the load, the asperities do (Greenwood–Tripp),
with boundary friction, and the film flows by Patir & Cheng's average-flow model.

Against the Hersey number μN/P the friction coefficient f = (T_f/R)/W falls from the
boundary value μ_b through the mixed regime to a minimum near h_min/σ ≈ 3, then rises
in the hydrodynamic regime (Petroff's f ∝ μN/P). The slip speed of the boundary
friction is set to 10 µm/s: at the default (10 mm/s, chosen for the piston's reversals)
the slowest points here, sliding at 0.2 mm/s, would be inside its regularisation.
"""


import matplotlib.pyplot as plt
import numpy as np

from crankfilm.film.journal import Grid, JournalBearing
from crankfilm.film.rough import Roughness, composite_modulus
from crankfilm.film.steady import equilibrium

surface = Roughness(0.3e-6, density_radius=0.04, asperity_ratio=0.001, pattern_ratio=1.0,
                    modulus=composite_modulus(170e9, 0.28, 110e9, 0.26),
                    boundary_friction=0.1, slip_speed=1e-5)
bearing = JournalBearing(radius=0.01, length=0.015, clearance=10e-6, surface=surface)
mu, load, grid = 0.01, 150.0, Grid(36, 12)
P = load / (2 * bearing.radius * bearing.length)
speeds = np.geomspace(0.003, 100.0, 24)  # [rev/s]
rows = [equilibrium(bearing, 2 * np.pi * n, mu, load, grid=grid) for n in speeds]
f = np.array([r.friction_coefficient for r in rows])
share = np.array([r.contact_load_N / load for r in rows])
lam = np.array([r.film.loads.min_film_parameter for r in rows])

fig, axes = plt.subplots(1, 2, figsize=(10, 3.8), layout="constrained")
hersey = mu * speeds / P
axes[0].loglog(hersey, f, "-o", ms=4, label="rough (mixed lubrication)")
axes[0].axhline(surface.boundary_friction, color="k", ls=":", lw=1, label="μ_b")
axes[0].set(xlabel="Hersey number μN/P [-]", ylabel="friction coefficient f [-]",
            title="Stribeck curve")
axes[0].legend()
axes[1].semilogx(hersey, share, "-o", ms=4, label="share of the load on the asperities")
ax2 = axes[1].twinx()
ax2.semilogx(hersey, lam, "-s", ms=3, color="C1", label="h_min/σ")
ax2.set_ylabel("film parameter h_min/σ [-]", color="C1")
axes[1].set(xlabel="Hersey number μN/P [-]", ylabel="contact load / load [-]",
            title="Asperity load share and film parameter")
fig.suptitle("Rough journal bearing (R = 10 mm, L = 15 mm, C = 10 µm) under 150 N, "
             "swept in speed")
handles = axes[1].get_legend_handles_labels()[0] + ax2.get_legend_handles_labels()[0]
axes[1].legend(handles=handles, loc="center right", fontsize=8)
k = int(np.argmin(f))
print(f"f at the slowest point: {f[0]:.4f} (μ_b = {surface.boundary_friction})")
print(f"minimum f = {f[k]:.5f} at μN/P = {hersey[k]:.3g} (h_min/σ = {lam[k]:.2f})")
plt.show()
