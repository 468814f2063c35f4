"""Figures: functions that take data and return a matplotlib Figure.

Figures are built on the object-oriented API with the Agg canvas, so nothing touches
pyplot's global state and no display is needed. Save with ``fig.savefig(path)``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["loads_figure", "new_figure"]


def new_figure(width: float = 11.0, height: float = 4.0) -> Figure:
    """A Figure on its own Agg canvas, detached from pyplot [inches]."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def loads_figure(
    crank_angle_deg: ArrayLike,
    volume: ArrayLike,
    p_cyl: ArrayLike,
    loads: dict[str, ArrayLike],
    title: str = "",
) -> Figure:
    """The p–V diagram and the mechanism loads against crank angle.

    Parameters
    ----------
    crank_angle_deg
        Crank angle [deg].
    volume
        Cylinder volume at those angles [m³].
    p_cyl
        Cylinder pressure [Pa].
    loads
        Curves to draw against crank angle, label → force [N] (e.g. ``T_x``, ``S_y``).
    title
        Figure title, e.g. the case name.

    Returns
    -------
    matplotlib.figure.Figure
        Three panels: p–V loop, p against φ, loads against φ.
    """
    phi = np.asarray(crank_angle_deg, dtype=float)
    v_cm3 = np.asarray(volume, dtype=float) * 1e6
    p_mpa = np.asarray(p_cyl, dtype=float) * 1e-6
    fig = new_figure(13.0, 4.2)
    ax_pv, ax_p, ax_f = fig.subplots(1, 3)
    # Close the loop visually: repeat the first point.
    ax_pv.plot(np.r_[v_cm3, v_cm3[:1]], np.r_[p_mpa, p_mpa[:1]], color="C0")
    ax_pv.set(xlabel="cylinder volume V [cm³]", ylabel="cylinder pressure p [MPa]",
              title="p–V diagram")
    ax_p.plot(phi, p_mpa, color="C0")
    ax_p.set(xlabel="crank angle φ [deg]", ylabel="cylinder pressure p [MPa]",
             title="cylinder pressure")
    for label, values in loads.items():
        ax_f.plot(phi, np.asarray(values, dtype=float), label=label)
    ax_f.axhline(0.0, color="0.6", lw=0.6)
    ax_f.set(xlabel="crank angle φ [deg]", ylabel="force [N]",
             title="pin forces (T on piston, S on crankshaft)")
    ax_f.legend(loc="best", fontsize="small")
    for ax in (ax_p, ax_f):
        ax.set_xlim(phi.min(), phi.max())
        ax.set_xticks(np.arange(0, 361, 90))
        ax.grid(alpha=0.3)
    ax_pv.grid(alpha=0.3)
    if title:
        fig.suptitle(title)
    return fig
