"""
Steady bearing map: finite against short, with Raimondi–Boyd's table
====================================================================

The steady, aligned journal bearing at eccentricity ratios ε from 0.1 to 0.9: the
Sommerfeld number S, the attitude angle and the friction variable (R/C) f, for the
finite (2-D Reynolds) model and the short-bearing model, at L/D = 1 (close to the main
bearing's 19.5 / 16 = 1.22) and at L/D = 1/2: the two proportions Raimondi & Boyd (1958)
tabulated. Their published points (the table crankfilm ships and validates against,
read with :func:`crankfilm.validation.raimondi_boyd_table`) are drawn as open markers.
Ocvirk's closed forms are drawn for the short model. Both models use Reynolds
cavitation with the oil fed at zero pressure on the line of largest film, as Raimondi &
Boyd assume.

The grid is coarse (48 x 12 nodes; the default grid is finer) so the example runs in a
few seconds; even so the finite model meets the published points within about 1 % in S,
attitude and friction. The validation page makes the same comparison on the default grid.

A finite bearing carries less load than the short-bearing approximation predicts (a
larger S at the same ε), and the gap closes as the bearing gets shorter.
"""

import matplotlib.pyplot as plt
import numpy as np

import crankfilm
from crankfilm.film.steady import dimensionless, ocvirk
from crankfilm.validation import raimondi_boyd_table

eps = np.linspace(0.1, 0.9, 9)
grid = crankfilm.Grid(48, 12)
published = [r for r in raimondi_boyd_table() if r["eps"] <= 0.9]
keys = ("sommerfeld", "attitude_deg", "friction_variable")
fig, axes = plt.subplots(1, 3, figsize=(11, 3.8), layout="constrained")
for l_over_d, color in ((1.0, "C0"), (0.5, "C1")):
    for model, style in (("finite", "-"), ("short", "--")):
        rows = [dimensionless(l_over_d, e, model, "reynolds", "hmax", grid) for e in eps]
        for ax, key in zip(axes, keys, strict=True):
            ax.plot(eps, [r[key] for r in rows], style, color=color,
                    label=f"{model}, L/D = {l_over_d:g}")
    oc = [ocvirk(l_over_d, e) for e in eps]
    axes[0].plot(eps, [o["sommerfeld"] for o in oc], ":", color="k", lw=1)
    axes[1].plot(eps, [o["attitude_deg"] for o in oc], ":", color="k", lw=1)
    table = [r for r in published if r["l_over_d"] == l_over_d]
    for ax, key in zip(axes, keys, strict=True):
        ax.plot([r["eps"] for r in table], [r[key] for r in table], "o", mfc="none",
                color=color, ms=6, label=f"Raimondi & Boyd, L/D = {l_over_d:g}")
axes[0].plot([], [], ":", color="k", lw=1, label="Ocvirk closed form (short)")
axes[0].set(xlabel="eccentricity ratio ε [-]", ylabel="Sommerfeld number S [-]",
            yscale="log", title="Load (as Sommerfeld number)")
axes[1].set(xlabel="eccentricity ratio ε [-]", ylabel="attitude angle [deg]",
            title="Attitude angle")
axes[2].set(xlabel="eccentricity ratio ε [-]", ylabel="friction variable (R/C) f [-]",
            yscale="log", title="Friction")
axes[0].legend(fontsize=7)
fig.suptitle("Steady journal bearing: finite and short models against Raimondi & Boyd (1958)")
plt.show()
