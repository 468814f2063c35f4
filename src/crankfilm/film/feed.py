"""Oil feeds of a journal bearing: where the film is supplied, and at what pressure.

A bearing takes any number of feeds (a :class:`FeedSet`), each one of

* :class:`AxialGroove`: a groove fixed in the bearing along its whole length, centred at
  ``angle`` (from +X in the direction of rotation, the film's θ) and ``width`` wide;
* :class:`CircumferentialGroove`: a groove around the whole bearing at axial ``position``
  (from the mid-plane), ``width`` long: it splits the film in two;
* :class:`JournalHole`: a hole (or slot) in the journal, at ``angle`` on the journal and
  axial ``position``, turning with it at ω (:meth:`FeedSet.turned` puts it where the
  journal has turned to);
* :class:`HmaxLine`: a line along the whole length at the largest film thickness,
  following the journal (Raimondi & Boyd's supply).

The nodes a feed covers (at least the nearest one) are held at its supply pressure, gauge,
relative to the crankcase (default 0: the crankcase). Where two feeds cover a node, the
higher supply pressure holds it.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, replace

import numpy as np

from crankfilm.constants import FEEDS
from crankfilm.errors import InputError

__all__ = ["AxialGroove", "CircumferentialGroove", "Feed", "FeedSet", "HmaxLine",
           "JournalHole", "as_feed"]

_TINY = 1e-12


def _check_pressure(pressure: float) -> None:
    if not np.isfinite(pressure) or pressure < 0.0:
        raise InputError("supply pressure", pressure,
                         "must be a gauge pressure >= 0 (the crankcase is 0)")


def _check_angle(angle: float, what: str) -> None:
    if not np.isfinite(angle):
        raise InputError(f"{what} angle", angle, "must be finite")


def _signed(d: np.ndarray) -> np.ndarray:
    """Angles wrapped to (-π, π] [rad]."""
    return np.angle(np.exp(1j * d))


@dataclass(frozen=True)
class AxialGroove:
    """An axial groove fixed in the bearing, along its whole length.

    Attributes
    ----------
    angle : float
        Groove centre, from +X in the direction of rotation [rad].
    width : float
        Groove width [rad] (0: one node line).
    pressure : float
        Supply pressure, gauge [Pa].
    """

    angle: float
    width: float = 0.0
    pressure: float = 0.0

    def __post_init__(self) -> None:
        _check_angle(self.angle, "groove")
        if not np.isfinite(self.width) or not 0.0 <= self.width < 2 * np.pi:
            raise InputError("groove width", self.width, "must be in [0, 2π)")
        _check_pressure(self.pressure)

    def cover(self, theta: np.ndarray, zeta: np.ndarray, radius: float,
              state) -> np.ndarray:
        """Nodes within the groove's width, its edges included (at least the nearest
        node line), shape (n_theta, len(zeta))."""
        d = _signed(theta - self.angle)
        cols = np.abs(d) <= 0.5 * self.width + _TINY
        cols[np.argmin(np.abs(d))] = True
        return np.repeat(cols[:, None], zeta.size, axis=1)


@dataclass(frozen=True)
class CircumferentialGroove:
    """A groove around the whole circumference, splitting the film axially.

    Attributes
    ----------
    position : float
        Axial centre of the groove from the bearing's mid-plane [m].
    width : float
        Axial width [m] (0: one node ring).
    pressure : float
        Supply pressure, gauge [Pa].
    """

    position: float = 0.0
    width: float = 0.0
    pressure: float = 0.0

    def __post_init__(self) -> None:
        if not np.isfinite(self.position):
            raise InputError("circumferential groove position", self.position,
                             "must be finite")
        if not np.isfinite(self.width) or self.width < 0.0:
            raise InputError("circumferential groove width", self.width, "must be >= 0")
        _check_pressure(self.pressure)

    def cover(self, theta: np.ndarray, zeta: np.ndarray, radius: float,
              state) -> np.ndarray:
        """Nodes within the groove's width, its edges included (at least the nearest
        node ring), shape (n_theta, len(zeta))."""
        d = zeta - self.position
        rows = np.abs(d) <= 0.5 * self.width + _TINY * max(1.0, abs(self.width))
        rows[np.argmin(np.abs(d))] = True
        return np.repeat(rows[None, :], theta.size, axis=0)


@dataclass(frozen=True)
class JournalHole:
    """A feed hole or slot in the journal, turning with it.

    Attributes
    ----------
    angle : float
        Film angle θ of the hole's centre, from +X in the direction of rotation [rad],
        where the journal is now (:meth:`FeedSet.turned` turns it with the journal).
    position : float
        Axial centre from the bearing's mid-plane [m].
    width : float
        Extent around the journal surface [m] (a round hole: its diameter).
    length : float
        Axial extent [m] (a round hole: its diameter).
    pressure : float
        Supply pressure, gauge [Pa].
    round : bool
        True: an elliptical (round) footprint; False: a rectangular slot.
    """

    angle: float = 0.0
    position: float = 0.0
    width: float = 0.0
    length: float = 0.0
    pressure: float = 0.0
    round: bool = True

    def __post_init__(self) -> None:
        _check_angle(self.angle, "journal hole")
        for name in ("position", "width", "length"):
            v = getattr(self, name)
            if not np.isfinite(v) or (name != "position" and v < 0.0):
                raise InputError(f"journal hole {name}", v,
                                 "must be finite" + ("" if name == "position" else " and >= 0"))
        _check_pressure(self.pressure)

    def cover(self, theta: np.ndarray, zeta: np.ndarray, radius: float,
              state) -> np.ndarray:
        """Nodes the hole's footprint covers (at least the nearest), shape
        (n_theta, len(zeta))."""
        u = radius * _signed(theta - self.angle)[:, None]  # arc distance [m]
        v = (zeta - self.position)[None, :]
        a, b = 0.5 * self.width, 0.5 * self.length
        if self.round:
            inside = (u * u) * b * b + (v * v) * a * a <= (a * b) ** 2 * (1 + 1e-12)
        else:
            inside = (np.abs(u) <= a * (1 + 1e-12)) & (np.abs(v) <= b * (1 + 1e-12))
        i, j = np.argmin(np.abs(u[:, 0])), np.argmin(np.abs(v[0]))
        inside = inside.copy()
        inside[i, j] = True
        return inside


@dataclass(frozen=True)
class HmaxLine:
    """A supply line along the whole length at the largest film thickness.

    Attributes
    ----------
    pressure : float
        Supply pressure, gauge [Pa].
    """

    pressure: float = 0.0

    def __post_init__(self) -> None:
        _check_pressure(self.pressure)

    def angle_at(self, state) -> float:
        """Film angle of the largest film at the bearing centre [rad]."""
        return float(np.arctan2(-state.y, -state.x)) if (state.x or state.y) else np.pi

    def cover(self, theta: np.ndarray, zeta: np.ndarray, radius: float,
              state) -> np.ndarray:
        """The node line nearest to the largest film, shape (n_theta, len(zeta))."""
        dth = 2 * np.pi / theta.size
        i = int(np.rint((self.angle_at(state) % (2 * np.pi)) / dth)) % theta.size
        out = np.zeros((theta.size, zeta.size), dtype=bool)
        out[i, :] = True
        return out


FEED_TYPES = (AxialGroove, CircumferentialGroove, JournalHole, HmaxLine)


@dataclass(frozen=True)
class FeedSet:
    """The feeds of one journal film (empty: fed only through its edges).

    Attributes
    ----------
    items : tuple
        The feeds, each an :class:`AxialGroove`, :class:`CircumferentialGroove`,
        :class:`JournalHole` or :class:`HmaxLine`.
    """

    items: tuple = ()

    def __post_init__(self) -> None:
        for it in self.items:
            if not isinstance(it, FEED_TYPES):
                raise InputError("feed", it, "must be an axial or circumferential groove, "
                                 "a journal hole or the hmax line")

    @property
    def empty(self) -> bool:
        """True with no feed."""
        return not self.items

    @property
    def rotation_invariant(self) -> bool:
        """True when turning the line of centres turns the feeds with it (none, the hmax
        line, circumferential grooves): a steady film can then be solved on the X axis."""
        return all(isinstance(it, HmaxLine | CircumferentialGroove) for it in self.items)

    @property
    def turns(self) -> bool:
        """True when a feed turns with the journal (no steady film exists)."""
        return any(isinstance(it, JournalHole) for it in self.items)

    @property
    def pressure(self) -> float:
        """The highest supply pressure of the feeds, gauge [Pa] (0 without a feed)."""
        return max((it.pressure for it in self.items), default=0.0)

    @property
    def kind(self) -> str:
        """``"none"``, ``"hmax"`` (only the hmax line), ``"groove"`` (one axial groove) or
        ``"feeds"`` (anything else): the names the single-feed options use."""
        if self.empty:
            return "none"
        if len(self.items) == 1:
            it = self.items[0]
            if isinstance(it, HmaxLine):
                return "hmax"
            if isinstance(it, AxialGroove):
                return "groove"
        return "feeds"

    def held(self, theta: np.ndarray, zeta: np.ndarray, radius: float,
             state) -> tuple[np.ndarray, np.ndarray]:
        """Interior nodes held by a feed and their supply pressures.

        Parameters
        ----------
        theta : ndarray, shape (n_theta,)
            Node angles [rad].
        zeta : ndarray, shape (n_axial + 1,)
            Axial node positions from the mid-plane [m], edges included.
        radius : float
            Journal radius [m].
        state : JournalState
            The journal's position (where the hmax line lies).

        Returns
        -------
        held : ndarray of bool, shape (n_theta, n_axial - 1)
        pressure : ndarray, shape (n_theta, n_axial - 1)
            Supply pressure of each held node, 0 elsewhere [Pa].
        """
        inner = zeta[1:-1]
        held = np.zeros((theta.size, inner.size), dtype=bool)
        p = np.zeros(held.shape)
        for it in self.items:
            c = it.cover(theta, inner, radius, state)
            p = np.where(c, np.maximum(p, it.pressure), p)  # p is 0 where none held yet
            held |= c
        return held, p

    def describe(self) -> str:
        """The feeds in words, angles in degrees, lengths in mm, pressures gauge in MPa."""
        if self.empty:
            return "none"
        return "; ".join(_describe(it) for it in self.items)

    def frozen_at(self, state) -> FeedSet:
        """The feeds with the hmax line held where ``state`` puts it (an axial groove of
        no width), for a step whose film must not jump within its Newton iteration."""
        return FeedSet(tuple(AxialGroove(it.angle_at(state), 0.0, it.pressure)
                             if isinstance(it, HmaxLine) else it for it in self.items))

    def turned(self, turn: float) -> FeedSet:
        """The feeds with every journal hole turned on by ``turn`` [rad] with the journal
        (grooves and the hmax line belong to the bearing and stay)."""
        if not self.turns or turn == 0.0:
            return self
        return FeedSet(tuple(replace(it, angle=it.angle + turn)
                             if isinstance(it, JournalHole) else it for it in self.items))



def _describe(it) -> str:
    p = f"at {it.pressure / 1e6:g} MPa"
    if isinstance(it, AxialGroove):
        return (f"axial groove at {np.degrees(it.angle):g} deg, {np.degrees(it.width):g} deg "
                f"wide, {p}")
    if isinstance(it, CircumferentialGroove):
        return (f"circumferential groove at {it.position * 1e3:g} mm, {it.width * 1e3:g} mm "
                f"wide, {p}")
    if isinstance(it, JournalHole):
        shape = "hole" if it.round else "slot"
        return (f"journal {shape} at {np.degrees(it.angle):g} deg, {it.position * 1e3:g} mm, "
                f"{it.width * 1e3:g} x {it.length * 1e3:g} mm, {p}")
    return f"hmax {p}"


@dataclass(frozen=True)
class Feed:
    """One feed by name, as the single-feed options give it (kept for them).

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
        if self.pressure > 0.0 and self.kind == "none":
            raise InputError("supply pressure", self.pressure, "needs a feed (hmax or groove)")
        self.feeds()  # the feed's own checks

    def feeds(self) -> FeedSet:
        """This feed as a :class:`FeedSet`."""
        if self.kind == "none":
            return FeedSet()
        if self.kind == "hmax":
            return FeedSet((HmaxLine(self.pressure),))
        return FeedSet((AxialGroove(self.angle, self.width, self.pressure),))


def as_feed(feed) -> FeedSet:
    """A :class:`FeedSet` from a feed set, a :class:`Feed`, a feed's name (``"none"``,
    ``"hmax"``), one feed, or a sequence of feeds."""
    if isinstance(feed, FeedSet):
        return feed
    if isinstance(feed, Feed):
        return feed.feeds()
    if isinstance(feed, FEED_TYPES):
        return FeedSet((feed,))
    if isinstance(feed, str):
        if feed == "groove":
            raise InputError("feed", feed, "a groove needs its angle: pass a Feed")
        return Feed(kind=feed).feeds()
    if isinstance(feed, Iterable):
        return FeedSet(tuple(feed))
    raise InputError("feed", feed, "must be a feed, a list of feeds, none or hmax")
