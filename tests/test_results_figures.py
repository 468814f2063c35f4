"""Figures written by :func:`crankfilm.results.plots.save_figure`: savefig's image, one draw."""

from __future__ import annotations

import matplotlib as mpl
import numpy as np
import xarray as xr
from PIL import Image

from crankfilm.results import plots


def _orbit_dataset(clearance: float = 11e-6) -> xr.Dataset:
    """A circular journal-centre orbit off centre, in both bearings."""
    t = np.linspace(0, 2 * np.pi, 90, endpoint=False)
    xy = np.stack([0.3 + 0.05 * np.cos(t), -0.2 + 0.05 * np.sin(t)]) * clearance
    ecc = np.broadcast_to(xy, (2, 1, 2, t.size)).copy()
    return xr.Dataset(
        {"eccentricity": (("bearing", "location", "axis", "crank_angle"), ecc),
         "bearing_clearance": (("bearing",), [clearance, clearance])},
        coords={"bearing": ["main", "sub"], "location": ["centre"], "axis": ["x", "y"]})


def _loads():
    phi = np.linspace(0.0, 359.0, 360)
    return plots.loads_figure(phi, 1e-5 * (1.5 + np.cos(np.radians(phi))),
                              1e6 * (1.2 + np.sin(np.radians(phi))),
                              {"T_x": 100 * np.sin(np.radians(phi))}, title="loads")


FIGURES = {"loads": _loads,
           # equal aspect, insets, a legend outside the axes: the layout's hard cases
           "bearing orbits": lambda: plots.bearing_orbits({"finite": _orbit_dataset()},
                                                          title="orbits")}


def test_save_figure_writes_the_bytes_savefig_writes(tmp_path):
    for name, make in FIGURES.items():
        plots.save_figure(make(), tmp_path / "fast.png", dpi=120)
        make().savefig(tmp_path / "savefig.png", dpi=120)
        assert (tmp_path / "fast.png").read_bytes() == (tmp_path / "savefig.png").read_bytes(), \
            name


def test_save_figure_writes_at_the_dpi_asked_and_leaves_the_figure_as_it_was(tmp_path):
    fig = _loads()
    size = tuple(fig.get_size_inches())
    plots.save_figure(fig, tmp_path / "f.png", dpi=50)
    assert Image.open(tmp_path / "f.png").size == (round(50 * size[0]), round(50 * size[1]))
    assert fig.dpi == 100.0
    assert tuple(fig.get_size_inches()) == size


def test_save_figure_follows_a_tight_box_setting_as_savefig_does(tmp_path):
    with mpl.rc_context({"savefig.bbox": "tight"}):
        plots.save_figure(_loads(), tmp_path / "fast.png", dpi=60)
        _loads().savefig(tmp_path / "savefig.png", dpi=60)
    width, _ = _loads().get_size_inches()
    tight = Image.open(tmp_path / "fast.png").size
    assert tight == Image.open(tmp_path / "savefig.png").size
    assert tight[0] != round(60 * width)  # the box was cut to the drawing
