"""Draw the sketch of the mechanism, its frames and its films (``docs/_static/mechanism.svg``).

Run it from the repository root after a change to the figure::

    python docs/_ext/mechanism_sketch.py

The sizes are the baseline case's [mm] (crank radius 9, rod 36, piston 22 x 20, pin 10
below the top, bearings at 54 and 30 mm above the centre of mass O); the clearances (4 and
11 µm) are drawn 1.3 mm wide, 100 to 300 times too large, or they would not show.
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Arc, Circle, FancyArrowPatch, Polygon, Rectangle  # noqa: E402

OUT = Path(__file__).resolve().parents[1] / "_static" / "mechanism.svg"
R_CRANK, ROD, PISTON_R, SKIRT, PIN_BELOW_TOP = 9.0, 36.0, 11.0, 20.0, 10.0
BORE_TOP, BORE_LEN = 55.0, 28.52  # piston top at TDC, bore length from there [mm]
GAP = 1.3  # drawn clearance [mm], exaggerated
PHI = np.radians(55.0)  # crank angle of the top view
FILM = "#3a8fd6"  # oil films
METAL = "#d9d9d9"
WALL = "#9e9e9e"


def _arrow(ax, start, end, text, offset=(0, 0), **kw):
    ax.add_patch(FancyArrowPatch(start, end, arrowstyle="-|>", mutation_scale=12,
                                 color=kw.pop("color", "k"), lw=1.2, **kw))
    ax.annotate(text, end, xytext=offset, textcoords="offset points", fontsize=11,
                fontweight="bold", ha="center", va="center")


def _label(ax, text, target, where, color="k"):
    ax.annotate(text, target, xytext=where, fontsize=8.5, color=color, ha="center",
                va="center", arrowprops={"arrowstyle": "-", "lw": 0.7, "color": color,
                                         "shrinkA": 2, "shrinkB": 1})


def _bore(ax, y0):
    """Cylinder bore along X at lateral/vertical position y0, with its head."""
    x0, x1 = BORE_TOP - BORE_LEN, BORE_TOP + 1.5
    rb = PISTON_R + GAP
    for s in (1, -1):
        ax.add_patch(Rectangle((x0, y0 + s * rb), x1 - x0, s * 3.0, fc=WALL, ec="k", lw=0.8))
    ax.add_patch(Rectangle((x1, y0 - rb - 3), 3.0, 2 * rb + 6, fc=WALL, ec="k", lw=0.8))


def _piston(ax, x_pin, y_axis):
    """Piston skirt (top towards +X), its film to the bore and its pin."""
    top = x_pin + PIN_BELOW_TOP
    rb = PISTON_R + GAP
    ax.add_patch(Rectangle((top - SKIRT, y_axis - rb), SKIRT, 2 * rb, fc=FILM, ec="none",
                           alpha=0.55))
    ax.add_patch(Rectangle((top - SKIRT, y_axis - PISTON_R), SKIRT, 2 * PISTON_R, fc=METAL,
                           ec="k", lw=1.0))
    ax.add_patch(Circle((x_pin, y_axis), 2.2, fc="white", ec="k", lw=1.0, zorder=4))


def _rod(ax, c, p):
    d = np.subtract(p, c)
    n = np.array([-d[1], d[0]]) / np.hypot(*d)
    pts = [c + 2.6 * n, p + 1.8 * n, p - 1.8 * n, c - 2.6 * n]
    ax.add_patch(Polygon(pts, closed=True, fc="#b7c7d9", ec="k", lw=1.0, zorder=3))


def top_view(ax):
    """X-Y plane at the crank-pin height, looking down the shaft (+Z towards the reader)."""
    c = R_CRANK * np.array([np.cos(PHI), np.sin(PHI)])
    x_pin = c[0] + np.sqrt(ROD**2 - c[1] ** 2)
    _bore(ax, 0.0)
    _piston(ax, x_pin, GAP * 0.6)  # pressed towards the thrust side, +Y
    # shaft journal under the crank, the crank web and the crank pin (eccentric)
    ax.add_patch(Circle((0, 0), 8.0, fc=METAL, ec="k", lw=1.0, ls="--"))
    ax.add_patch(Circle(c, 5.5, fc="#c9c9c9", ec="k", lw=1.0, zorder=2))
    _rod(ax, c, (x_pin, GAP * 0.6))
    ax.add_patch(Circle(c, 1.0, fc="k", zorder=5))
    ax.add_patch(Circle((0, 0), 0.8, fc="k", zorder=5))
    ax.plot([0, c[0]], [0, c[1]], "k-", lw=1.0, zorder=5)
    ax.plot([0, 14], [0, 0], "k:", lw=0.8)
    ax.add_patch(Arc((0, 0), 8, 8, theta1=0, theta2=np.degrees(PHI), lw=1.2, zorder=6))
    ax.text(4.6, 0.6, "φ", fontsize=11, zorder=6)
    ax.add_patch(Arc((0, 0), 30, 30, theta1=100, theta2=170, lw=1.0))
    ax.add_patch(FancyArrowPatch((15 * np.cos(np.radians(165)), 15 * np.sin(np.radians(165))),
                                 (15 * np.cos(np.radians(172)), 15 * np.sin(np.radians(172))),
                                 arrowstyle="-|>", mutation_scale=10, lw=1.0))
    ax.text(-14, 13, "ω", fontsize=11)
    # frame
    _arrow(ax, (-22, -20), (-10, -20), "X", (8, 0))
    _arrow(ax, (-22, -20), (-22, -8), "Y", (0, 8))
    ax.add_patch(Circle((-22, -20), 1.0, fc="white", ec="k", lw=1.0, zorder=5))
    ax.add_patch(Circle((-22, -20), 0.3, fc="k", zorder=6))
    ax.annotate("Z", (-22, -20), xytext=(-14, -2), textcoords="offset points", fontsize=11,
                fontweight="bold")
    # labels
    _label(ax, "crank pin C\n(eccentric)", c + (0.0, 4.0), (-6, 22))
    _label(ax, "connecting rod", (c + (x_pin, 0)) / 2 + (0, 1.5), (17, 22))
    _label(ax, "piston pin P", (x_pin, 0.6 * GAP + 1.5), (x_pin - 4, 22))
    _label(ax, "piston skirt film\n(clearance $C_p$)", (x_pin + 6, -PISTON_R - 0.4 * GAP),
           (x_pin + 2, -23), color=FILM)
    _label(ax, "cylinder bore", (BORE_TOP - 6, PISTON_R + GAP + 2.5), (BORE_TOP - 4, 22))
    _label(ax, "main journal\n(below the crank)", (-5.6, -5.6), (-12, -31))
    ax.text(BORE_TOP + 5.5, 0, "head", rotation=90, va="center", fontsize=8.5)
    ax.text(x_pin - 2, PISTON_R + GAP + 3.8, "+Y: thrust side", fontsize=8.5, ha="center")
    ax.set_title("(a) top view: X–Y plane at the crank pin, φ ≈ 55°", fontsize=10)
    ax.set(xlim=(-30, 62), ylim=(-38, 30))


def _bearing(ax, z_mid, length, radius, name, where):
    """A journal bearing around the vertical shaft: bushing walls with the film inside."""
    z0 = z_mid - length / 2
    for s in (1, -1):
        ax.add_patch(Rectangle((s * radius, z0), s * GAP, length, fc=FILM, ec="none",
                               alpha=0.55))
        ax.add_patch(Rectangle((s * (radius + GAP), z0), s * 5.0, length, fc=WALL, ec="k",
                               lw=0.8, hatch="////"))
    ax.plot([-radius - 8, radius + 8], [z_mid, z_mid], "k-.", lw=0.6)
    _label(ax, name, (-radius - 0.5 * GAP, z_mid + length / 4), where, color=FILM)


def side_view(ax):
    """X-Z plane through the shaft axis at φ = 0 (crank pin on +X, piston at TDC)."""
    z_pin = 72.0
    # shaft: sub journal (radius 7), main journal (radius 8), crank web, eccentric pin
    ax.add_patch(Rectangle((-7, -6), 14, 50, fc=METAL, ec="k", lw=1.0))
    ax.add_patch(Rectangle((-8, 44), 16, 21, fc=METAL, ec="k", lw=1.0))
    ax.add_patch(Rectangle((-12, 65), 21 + 5.5, 3.5, fc="#c9c9c9", ec="k", lw=1.0))
    ax.add_patch(Rectangle((R_CRANK - 5.5, 68.5), 11, 8, fc="#c9c9c9", ec="k", lw=1.0))
    ax.plot([0, 0], [-10, 80], "k-.", lw=0.6)
    ax.plot([R_CRANK, R_CRANK], [66, 80], "k-.", lw=0.6)
    _bearing(ax, 54.0, 19.5, 8.0, "main bearing film\n(clearance $C_1$, height $z_1$)",
             (-33, 66))
    _bearing(ax, 30.0, 23.3, 7.0, "sub bearing film\n(clearance $C_2$, height $z_2$)",
             (-33, 18))
    # rotor (dashed) around the centre of mass O
    ax.add_patch(Rectangle((-20, -10), 40, 20, fc="none", ec="grey", lw=0.9, ls="--"))
    ax.text(21, -8, "rotor", color="grey", fontsize=8.5)
    ax.add_patch(Circle((0, 0), 1.0, fc="k", zorder=5))
    ax.annotate("O", (0, 0), xytext=(5, 4), textcoords="offset points", fontsize=10)
    # rod, piston at TDC, bore
    x_pin = R_CRANK + ROD
    _bore(ax, z_pin)
    _piston(ax, x_pin, z_pin)
    _rod(ax, np.array([R_CRANK, z_pin]), np.array([x_pin, z_pin]))
    _label(ax, "crank / eccentric", (R_CRANK + 4, 76.5), (-2, 92))
    _label(ax, "crankshaft", (-3.5, 36), (-30, 40))
    _label(ax, "piston skirt film", (x_pin + 4, z_pin + PISTON_R + 0.5 * GAP), (x_pin, 92),
           color=FILM)
    ax.add_patch(Arc((0, 82), 12, 4, theta1=200, theta2=340, lw=1.0))
    ax.add_patch(FancyArrowPatch((5.0, 81.4), (5.9, 81.8), arrowstyle="-|>", mutation_scale=10,
                                 lw=1.0))
    ax.text(7.5, 82.5, "ω about +Z", fontsize=8.5)
    # frame: Y = Z x X points into the page
    _arrow(ax, (38, 8), (50, 8), "X", (8, 0))
    _arrow(ax, (38, 8), (38, 20), "Z", (0, 8))
    ax.add_patch(Circle((38, 8), 1.1, fc="white", ec="k", lw=1.0, zorder=5))
    ax.plot([37.3, 38.7], [7.3, 8.7], "k-", lw=0.9, zorder=6)
    ax.plot([37.3, 38.7], [8.7, 7.3], "k-", lw=0.9, zorder=6)
    ax.annotate("Y", (38, 8), xytext=(-14, -3), textcoords="offset points", fontsize=11,
                fontweight="bold")
    ax.set_title("(b) side view: X–Z plane through the shaft axis, φ = 0 (TDC)", fontsize=10)
    ax.set(xlim=(-45, 62), ylim=(-14, 98))


def main(out: Path = OUT) -> Path:
    """Draw both views and write them to ``out`` (SVG, text as paths)."""
    plt.rcParams.update({"svg.hashsalt": "crankfilm", "svg.fonttype": "path",
                         "font.size": 9})
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 5.2), layout="constrained",
                               gridspec_kw={"width_ratios": [92 / 68, 107 / 112]})
    top_view(a)
    side_view(b)
    for ax in (a, b):
        ax.set_aspect("equal")
        ax.axis("off")
    fig.text(0.5, 0.005, "Sizes of the baseline case; clearances drawn 100 to 300 times too "
             "large. Films in blue.", ha="center", fontsize=8.5, color="0.3")
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, metadata={"Date": None})
    plt.close(fig)
    return out


if __name__ == "__main__":
    print(main(Path(sys.argv[1]) if len(sys.argv) > 1 else OUT))
