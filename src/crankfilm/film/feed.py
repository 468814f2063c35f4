"""Oil feed of a journal bearing: where the film is supplied, and at what pressure.

* ``"none"``: no feed (the film takes oil only through its edges, at their pressure);
* ``"hmax"``: a line along the whole length at the maximum film thickness, following the
  journal (Raimondi & Boyd's supply);
* ``"groove"``: an axial groove fixed in the bearing, centred at ``angle`` (measured
  from +X in the direction of rotation, the film's θ) and ``width`` wide, along the whole
  length; the nodes it covers (at least the nearest one) are held at the supply pressure.

The supply pressure is gauge, relative to the crankcase (default 0: the crankcase).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crankfilm.constants import FEEDS
from crankfilm.errors import InputError


@dataclass(frozen=True)
class Feed:
    """Feed condition of a journal film.

    Attributes
    ----------
    kind : {"none", "hmax", "groove"}
    angle : float
        Groove centre [rad] (groove only).
    width : float
        Groove width [rad] (groove only; 0 = one node line).
    pressure : float
        Supply pressure, gauge [Pa].
    """

    kind: str = "hmax"
    angle: float = 0.0
    width: float = 0.0
    pressure: float = 0.0

    def __post_init__(self) -> None:
        if self.kind not in FEEDS:
            raise InputError("feed", self.kind, f"must be one of {', '.join(FEEDS)}")
        if not np.isfinite(self.angle):
            raise InputError("groove angle", self.angle, "must be finite")
        if not np.isfinite(self.width) or not 0.0 <= self.width < 2 * np.pi:
            raise InputError("groove width", self.width, "must be in [0, 2π)")
        if not np.isfinite(self.pressure) or self.pressure < 0.0:
            raise InputError("supply pressure", self.pressure,
                             "must be a gauge pressure >= 0 (the crankcase is 0)")
        if self.pressure > 0.0 and self.kind == "none":
            raise InputError("supply pressure", self.pressure, "needs a feed (hmax or groove)")

    def mask(self, grid, state) -> np.ndarray:
        """Interior nodes held at the supply pressure, shape (n_theta, n_axial - 1)."""
        held = np.zeros((grid.n_theta, grid.n_axial - 1), dtype=bool)
        if self.kind == "hmax":
            return feed_line_mask(grid, state)
        if self.kind == "groove":
            d = np.angle(np.exp(1j * (grid.theta - self.angle)))  # signed, in (-π, π]
            cols = np.abs(d) <= 0.5 * self.width + 1e-12
            cols[np.argmin(np.abs(d))] = True
            held[cols, :] = True
        return held


def feed_line_mask(grid, state) -> np.ndarray:
    """Interior nodes on the line of maximum film thickness (Raimondi & Boyd's oil feed).

    The feed line is the circumferential node nearest to the direction opposite to the
    journal offset at the bearing centre.
    """
    angle = np.arctan2(-state.y, -state.x) if (state.x or state.y) else np.pi
    i = int(np.rint((angle % (2 * np.pi)) / grid.dtheta)) % grid.n_theta
    held = np.zeros((grid.n_theta, grid.n_axial - 1), dtype=bool)
    held[i, :] = True
    return held


def as_feed(feed: str | Feed) -> Feed:
    """A :class:`Feed` from a feed or its kind's name (``"none"``, ``"hmax"``)."""
    if isinstance(feed, Feed):
        return feed
    if feed == "groove":
        raise InputError("feed", feed, "a groove needs its angle: pass a Feed")
    return Feed(kind=str(feed))
