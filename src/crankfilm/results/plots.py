"""Figures: functions that take data and return a matplotlib Figure.

Figures are built on the object-oriented API with the Agg canvas, so nothing touches
pyplot's global state and no display is needed. Save with
``write_atomic(path, lambda p: save_figure(fig, p))`` (:mod:`crankfilm.results.files`), so
that an interrupted save leaves no half-written image; ``fig.savefig(p)`` writes the same
image, drawing the figure twice.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from crankfilm.units import M_TO_UM

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["bearing_orbits", "loads_figure", "new_figure", "piston_orbit_comparison",
           "piston_orbit_figure", "piston_orbits", "run_loads", "save_figure", "trend_figure"]


def new_figure(width: float = 11.0, height: float = 4.0) -> Figure:
    """A Figure on its own Agg canvas, detached from pyplot [inches]."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def save_figure(fig: Figure, path: str | os.PathLike, dpi: float = 120.0) -> None:
    """Write ``fig`` to ``path`` at ``dpi`` [1/inch]: the image ``fig.savefig(path,
    dpi=dpi)`` writes, byte for byte, at less cost for a PNG.

    ``savefig`` of a figure with a layout engine (every :func:`new_figure`) draws it twice:
    once, not rendered, to lay it out, then for the file. A PNG is written here by the Agg
    canvas itself, whose one draw lays the figure out (constrained layout) and renders it.
    Other formats, a figure on another canvas, or ``savefig.*`` settings that change the
    image (a tight box, transparency, other colours) go through ``savefig``.
    """
    import matplotlib as mpl
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    rc = mpl.rcParams
    plain = (rc["savefig.bbox"] is None and not rc["savefig.transparent"]
             and rc["savefig.facecolor"] == "auto" and rc["savefig.edgecolor"] == "auto")
    if (not plain or Path(path).suffix.lower() != ".png"
            or type(fig.canvas) is not FigureCanvasAgg):
        fig.savefig(path, dpi=dpi)
        return
    old = fig.dpi
    fig.set_dpi(dpi)  # as savefig does, for the time of the save
    try:
        fig.canvas.print_png(path)
    finally:
        fig.set_dpi(old)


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


def piston_orbit_figure(crank_angle_deg: ArrayLike, e_top: ArrayLike, e_bottom: ArrayLike,
                        l_p: ArrayLike, pin: float, skirt_length: float, clearance: float,
                        title: str = "", revolutions: ArrayLike | None = None) -> Figure:
    """Piston secondary motion at four locations over the periodic orbit (paper Fig. 3).

    Parameters
    ----------
    crank_angle_deg
        Crank angle over one revolution [deg].
    e_top, e_bottom
        Skirt-axis displacement at the top and the bottom over the orbit [m].
    l_p
        Engaged length over the orbit [m].
    pin, skirt_length, clearance
        a_pin, L_p and C_p [m].
    revolutions
        Optional e_top [m] of every revolution the solver integrated, shape
        (revolutions, steps): drawn faintly behind the orbit.

    Returns
    -------
    matplotlib.figure.Figure
        e/C_p at the top, the pin, the skirt boundary x' = l_p and the bottom.
    """
    deg = np.asarray(crank_angle_deg, dtype=float)
    et, eb = np.asarray(e_top, dtype=float), np.asarray(e_bottom, dtype=float)
    lp = np.asarray(l_p, dtype=float)

    def at(x):
        return (et + (eb - et) * x / skirt_length) / clearance

    fig = new_figure(11.0, 4.2)
    ax = fig.subplots()
    if revolutions is not None:
        for i, rev in enumerate(np.atleast_2d(np.asarray(revolutions, dtype=float))):
            ax.plot(deg, rev / clearance, color="0.8", lw=0.6,
                    label="top, revolutions integrated by the solver" if i == 0 else None)
    ax.plot(deg, at(0.0), label="top")
    ax.plot(deg, at(pin), label="pin")
    ax.plot(deg, at(lp), label="skirt boundary (x′ = l_p)", ls="--")
    ax.plot(deg, at(skirt_length), label="bottom")
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set(xlabel="crank angle φ [deg]", ylabel="eccentricity ratio e / C_p [-]",
           title=title or "piston secondary motion on its periodic orbit")
    ax.set_xlim(0, 360)
    ax.set_xticks(np.arange(0, 361, 60))
    ax.legend(loc="best", fontsize="small")
    ax.grid(alpha=0.3)
    return fig


def piston_orbits(ds, title: str = "") -> Figure:
    """Fig. 3 from a result dataset (``piston.nc`` or ``result.nc``)."""
    a = ds.attrs
    n = ds.sizes["crank_angle"]
    off = ds["piston_offset"]
    hist = ds["history_piston_offset"].sel(skirt_end="top").values
    return piston_orbit_figure(
        ds["crank_angle"].values, off.sel(skirt_point="top").values,
        off.sel(skirt_point="bottom").values, ds["piston_l_p"].values,
        float(a["piston.pin_below_top"]), float(a["piston.skirt_length"]),
        float(a["piston.clearance"]), title=title, revolutions=hist.reshape(-1, n),
    )


def bearing_orbits(datasets: dict, title: str = "", zoom: bool = True) -> Figure:
    """Crankshaft orbits at the main and sub-bearing centres (paper Fig. 4 style), one curve
    per labelled result dataset of the converged cycle, as journal-centre offsets [µm].

    Parameters
    ----------
    datasets
        Label -> result dataset; labels starting with ``short`` are drawn dashed.
    title
        Figure title.
    zoom
        Zoom each panel to its orbits, the whole clearance circle in an inset (a box marks
        the zoomed view); otherwise the panel spans the largest clearance circle.

    Returns
    -------
    matplotlib.figure.Figure
        Two panels, main and sub bearing; each clearance circle (one per clearance) dashed.
    """
    from matplotlib.patches import Rectangle

    fig = new_figure(12.0, 6.4 if zoom else 5.2)
    axes = fig.subplots(1, 2)
    for ax, name in zip(axes, ("main", "sub"), strict=True):
        orbits = [(label, *_centre_um(ds, name)) for label, ds in datasets.items()]
        _draw_orbits(ax, orbits, marker=True)
        half = 1.05 * max(c for *_, c in orbits)
        radii = ", ".join(f"{c:g}" for c in sorted({round(c, 3) for *_, c in orbits}))
        if zoom:
            lo, hi = _zoom_window(orbits)
            # a free strip above the orbits (a third of the panel) for the inset and notes
            top = hi[1] + 0.5 * (hi[1] - lo[1])
            ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], top))
            inset = ax.inset_axes((0.66, 0.665, 0.33, 0.33))
            inset.set_label("whole clearance")
            _draw_orbits(inset, orbits, marker=False)
            # where the zoomed panel lies inside the whole clearance
            inset.add_patch(Rectangle(lo, hi[0] - lo[0], top - lo[1], fill=False,
                                      edgecolor="0.2", lw=0.8))
            inset.set(xlim=(-half, half), ylim=(-half, half), xticks=[], yticks=[],
                      aspect="equal")
            note = "\ninset: the whole clearance,\nthe box: this view"
        else:
            ax.set(xlim=(-half, half), ylim=(-half, half))
            note = ""
        ax.text(0.02, 0.98, f"clearance circle{'s' if ',' in radii else ''} (dashed):\n"
                f"C = {radii} µm\n+: bearing centre{note}", transform=ax.transAxes,
                va="top", fontsize="x-small")
        ax.set_aspect("equal")
        ax.set(xlabel="journal-centre offset x [µm]", ylabel="journal-centre offset y [µm]",
               title=f"{name} bearing centre")
        ax.grid(alpha=0.3)
    axes[1].legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize="x-small")
    if title:
        fig.suptitle(title)
    return fig


def _centre_um(ds, name: str) -> tuple[np.ndarray, np.ndarray, float]:
    """x, y of one bearing's journal centre over the orbit, and its clearance [µm]."""
    c = float(ds["bearing_clearance"].sel(bearing=name)) * M_TO_UM
    centre = ds["eccentricity"].sel(bearing=name, location="centre") * M_TO_UM
    return centre.sel(axis="x").values, centre.sel(axis="y").values, c


def _draw_orbits(ax, orbits, marker: bool) -> None:
    """Each orbit closed on itself, its clearance circle dashed grey, the bearing centre as
    a cross. One colour per study point, the short model dashed (labels ``<model>, <point>``
    or ``<model>``), so that the two models of a point stay together yet apart."""
    t = np.linspace(0, 2 * np.pi, 361)
    for c in sorted({round(c, 3) for *_, c in orbits}):
        ax.plot(c * np.cos(t), c * np.sin(t), color="0.5", lw=0.8, ls=(0, (4, 3)))
    points = [_point_of(label) for label, *_ in orbits]
    colour = {p: f"C{i}" for i, p in enumerate(dict.fromkeys(points))}
    for (label, x, y, _), point in zip(orbits, points, strict=True):
        ls = "--" if str(label).startswith("short") else "-"
        col = colour[point] if any(points) else None
        line, = ax.plot(np.r_[x, x[:1]], np.r_[y, y[:1]], ls=ls, lw=1.2 if marker else 0.8,
                        color=col, label=label if marker else None)
        if marker:  # where the revolution ends (and starts again)
            ax.plot(x[-1], y[-1], "o", color=line.get_color(), ms=3)
    ax.plot(0, 0, "+", color="0.3", ms=6)


def _point_of(label: str) -> str:
    """The study point of an orbit's label ``<model>, <point>`` (``""``: none)."""
    head, _, rest = str(label).partition(", ")
    return rest if head in ("finite", "short") else str(label)


def _zoom_window(orbits) -> tuple[tuple[float, float], tuple[float, float]]:
    """A square window around every orbit, with a margin [µm] (where the orbits lie in the
    clearance is the inset's to show): lower left and upper right corners."""
    xs = np.concatenate([x for _, x, _, _ in orbits])
    ys = np.concatenate([y for _, _, y, _ in orbits])
    mid = np.array([xs.max() + xs.min(), ys.max() + ys.min()]) / 2
    half = 0.6 * max(np.ptp(xs), np.ptp(ys), 1e-3)
    return (mid[0] - half, mid[1] - half), (mid[0] + half, mid[1] + half)


def run_loads(ds, title: str = "") -> Figure:
    """Crank-pin force, bearing film forces and friction powers against crank angle."""
    deg = ds["crank_angle"].values
    fig = new_figure(13.0, 4.2)
    ax_s, ax_f, ax_w = fig.subplots(1, 3)
    for axis in ("x", "y"):
        ax_s.plot(deg, ds["piston_pin_force"].sel(axis=axis), label=f"S_{axis}")
    ax_s.set(xlabel="crank angle φ [deg]", ylabel="force [N]", title="crank-pin force on shaft")
    for name in ("main", "sub"):
        f = ds["film_force"].sel(bearing=name)
        ax_f.plot(deg, np.hypot(f.sel(axis="x"), f.sel(axis="y")), label=f"{name} bearing")
        ax_w.plot(deg, ds["bearing_power"].sel(bearing=name), label=f"{name} bearing")
    ax_w.plot(deg, ds["piston_power"], label="piston")
    ax_f.set(xlabel="crank angle φ [deg]", ylabel="|F| [N]", title="bearing film force")
    ax_w.set(xlabel="crank angle φ [deg]", ylabel="power [W]", title="friction power")
    for ax in (ax_s, ax_f, ax_w):
        ax.set_xlim(0, 360)
        ax.set_xticks(np.arange(0, 361, 90))
        ax.grid(alpha=0.3)
        ax.legend(loc="best", fontsize="small")
    if title:
        fig.suptitle(title)
    return fig


def piston_orbit_comparison(datasets: dict, title: str = "") -> Figure:
    """Converged-cycle piston motion at the top, pin, skirt boundary and bottom, one curve
    per labelled result dataset (paper Fig. 5 style)."""
    fig = new_figure(12.0, 6.0)
    axes = fig.subplots(2, 2, sharex=True).ravel()
    where = (("top", "top"), ("pin", "pin"), ("skirt boundary", "boundary"),
             ("bottom", "bottom"))
    for ax, (name, point) in zip(axes, where, strict=True):
        for label, ds in datasets.items():
            c = float(ds.attrs["piston.clearance"])
            ax.plot(ds["crank_angle"], ds["piston_offset"].sel(skirt_point=point) / c,
                    label=label)
        ax.set(title=name, ylabel="e / C_p [-]")
        ax.grid(alpha=0.3)
        ax.set_xlim(0, 360)
        ax.set_xticks(np.arange(0, 361, 90))
    for ax in axes[2:]:
        ax.set_xlabel("crank angle φ [deg]")
    axes[0].legend(loc="best", fontsize="small")
    if title:
        fig.suptitle(title)
    return fig


def trend_figure(tables: dict, field: str, x_scale: float, xlabel: str,
                 quantities: list[tuple[str, str]], title: str = "") -> Figure:
    """Cycle-mean results against a varied field, one line per labelled table.

    Parameters
    ----------
    tables
        Label (e.g. bearing model) → table with one row per case (``sweep.csv`` rows).
    field
        Column of the varied field (SI values), drawn as ``value * x_scale``.
    xlabel
        Axis label with units.
    quantities
        ``(column, axis label)`` per panel.
    """
    fig = new_figure(5.0 * len(quantities), 4.0)
    axes = np.atleast_1d(fig.subplots(1, len(quantities)))
    for ax, (col, ylabel) in zip(axes, quantities, strict=True):
        for label, t in tables.items():
            ax.plot(np.asarray(t[field], dtype=float) * x_scale, t[col], "o-", label=label)
        ax.set(xlabel=xlabel, ylabel=ylabel)
        ax.grid(alpha=0.3)
        ax.legend(loc="best", fontsize="small")
    if title:
        fig.suptitle(title)
    return fig
