"""
Steady bearing map: finite against short
========================================

The steady, aligned journal bearing at eccentricity ratios ε from 0.1 to 0.9: the
Sommerfeld number S, the attitude angle and the friction variable (R/C) f, for the
finite (2-D Reynolds) model and the short-bearing model, at the main bearing's
proportions (L/D = 19.5 / 16 = 1.22) and at L/D = 1/2. Ocvirk's closed forms are drawn
for the short model. Both models use Reynolds cavitation and no oil feed, on a coarse
grid (48 x 12 nodes).

A finite bearing carries less load than the short-bearing approximation predicts (a
larger S at the same ε), and the gap closes as the bearing gets shorter.
"""

import matplotlib.pyplot as plt
import numpy as np

import crankfilm
from crankfilm.film.steady import dimensionless, ocvirk

eps = np.linspace(0.1, 0.9, 9)
grid = crankfilm.Grid(48, 12)
fig, axes = plt.subplots(1, 3, figsize=(11, 3.6), layout="constrained")
for l_over_d, color in ((19.5 / 16, "C0"), (0.5, "C1")):
    for model, style in (("finite", "-o"), ("short", "--s")):
        rows = [dimensionless(l_over_d, e, model, "reynolds", "none", grid) for e in eps]
        label = f"{model}, L/D = {l_over_d:.2f}"
        axes[0].semilogy(eps, [r["sommerfeld"] for r in rows], style, color=color,
                         label=label, ms=4)
        axes[1].plot(eps, [r["attitude_deg"] for r in rows], style, color=color, ms=4)
        axes[2].semilogy(eps, [r["friction_variable"] for r in rows], style, color=color,
                         ms=4)
    oc = [ocvirk(l_over_d, e) for e in eps]
    axes[0].semilogy(eps, [o["sommerfeld"] for o in oc], ":", color="k", lw=1)
    axes[1].plot(eps, [o["attitude_deg"] for o in oc], ":", color="k", lw=1)
axes[0].plot([], [], ":", color="k", lw=1, label="Ocvirk closed form")
axes[0].set(xlabel="eccentricity ratio ε", ylabel="Sommerfeld number S")
axes[1].set(xlabel="eccentricity ratio ε", ylabel="attitude angle [deg]")
axes[2].set(xlabel="eccentricity ratio ε", ylabel="friction variable (R/C) f")
axes[0].legend(fontsize=7)
fig.suptitle("Steady journal bearing: finite and short models")
plt.show()
