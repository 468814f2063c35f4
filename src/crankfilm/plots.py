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

__all__ = ["loads_figure", "new_figure", "piston_orbit_figure"]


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


def piston_orbit_figure(history_deg: ArrayLike, e_top: ArrayLike, e_bottom: ArrayLike,
                        l_p: ArrayLike, pin: float, skirt_length: float, clearance: float,
                        title: str = "", extrapolated: tuple = ()) -> Figure:
    """Piston secondary motion at four locations against crank angle (paper Fig. 3).

    Parameters
    ----------
    history_deg
        Crank angle since the start of the run [deg], every step of every cycle.
    e_top, e_bottom
        Skirt-axis displacement at the top and the bottom at those angles [m].
    l_p
        Engaged length over one cycle [m] (tiled over the cycles).
    pin, skirt_length, clearance
        a_pin, L_p and C_p [m].
    extrapolated
        Cycles after which the start state was extrapolated (marked on the plot).

    Returns
    -------
    matplotlib.figure.Figure
        e/C_p at the top, the pin, the skirt boundary x' = l_p and the bottom.
    """
    deg = np.asarray(history_deg, dtype=float)
    et, eb = np.asarray(e_top, dtype=float), np.asarray(e_bottom, dtype=float)
    lp = np.resize(np.asarray(l_p, dtype=float), deg.size)

    def at(x):
        return (et + (eb - et) * x / skirt_length) / clearance

    fig = new_figure(11.0, 4.2)
    ax = fig.subplots()
    ax.plot(deg, at(0.0), label="top")
    ax.plot(deg, at(pin), label="pin")
    ax.plot(deg, at(lp), label="skirt boundary (x′ = l_p)", ls="--")
    ax.plot(deg, at(skirt_length), label="bottom")
    ax.axhline(0.0, color="0.6", lw=0.6)
    cycles = int(round(deg[-1] / 360.0))
    for c in range(1, cycles):
        ax.axvline(360.0 * c, color="0.85", lw=0.6)
    for i, c in enumerate(extrapolated):
        ax.axvline(360.0 * c, color="k", lw=0.8, ls=":",
                   label="cycle-start extrapolation" if i == 0 else None)
    ax.set(xlabel="crank angle since start φ [deg]", ylabel="eccentricity ratio e / C_p [-]",
           title=title or "piston secondary motion, converging from rest")
    ax.set_xlim(0, deg[-1])
    ax.legend(loc="best", fontsize="small")
    ax.grid(alpha=0.3)
    return fig
