"""The tests the paper's findings are judged by, as pure functions on arrays.

Each returns what a verdict needs and what its margin says: a trend's steps
(:func:`steps`), the departure from a least-squares straight line (:func:`straight_line`)
and the spread of a quantity that should stay constant (:func:`spread`); :func:`trend`
puts a trend's verdict, margin and reason into words.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["LINE_TOLERANCE", "SPREAD_TOLERANCE", "LineFit", "Spread", "Steps", "fmt",
           "spread", "steps", "straight_line", "trend", "trends"]

#: Largest departure from the least-squares straight line, as a fraction of the
#: quantity's range over the study, that still reads as "almost linear" (and beyond which
#: a trend reads as "nonlinear") [-]. The range is what a figure of the trend spans, so a
#: departure under 1/20 of it is not seen on the plot; unlike a fraction of the mean it
#: does not depend on an offset of the quantity (a large intercept would hide any curve).
LINE_TOLERANCE = 0.05
#: Largest spread (max − min over mean) of a product that a proportionality keeps
#: constant, e.g. leakage·μ for "in inverse proportion to μ" [-].
SPREAD_TOLERANCE = 0.15


def _floats(values) -> np.ndarray:
    return np.asarray(values, dtype=float)


@dataclass(frozen=True)
class Steps:
    """The steps of a trend between neighbouring study points.

    Attributes
    ----------
    deltas : ndarray, shape (n - 1,)
        ``values[k + 1] - values[k]``, in the values' unit.
    sign : int
        The direction the trend should go: +1 (rise), -1 (fall).
    """

    deltas: np.ndarray
    sign: int

    @property
    def right(self) -> np.ndarray:
        """Which steps go the expected way, strictly (bool, a NaN step never does)."""
        return self.sign * self.deltas > 0

    @property
    def holds(self) -> bool:
        """Every step goes the expected way (and there is at least one step)."""
        return bool(self.deltas.size and np.all(self.right))

    @property
    def weakest(self) -> int:
        """Index of the step furthest from (or least along) the expected way; a step
        without a result (NaN) first. -1 without steps."""
        if not self.deltas.size:
            return -1
        along = np.where(np.isfinite(self.deltas), self.sign * self.deltas, -np.inf)
        return int(np.argmin(along))

    def wrong(self) -> list[int]:
        """Indices of the steps that do not go the expected way."""
        return [int(k) for k in np.flatnonzero(~self.right)]


def steps(values, sign: int) -> Steps:
    """The steps of ``values`` (ordered along the study), expected to rise (``sign`` +1)
    or fall (-1) at every one.

    Parameters
    ----------
    values : array_like, shape (n,)
        The quantity at each study point, in order of the varied field.
    sign : int
        +1: the paper says it rises; -1: it falls.

    Returns
    -------
    Steps
    """
    return Steps(np.diff(_floats(values)), int(sign))


@dataclass(frozen=True)
class LineFit:
    """A least-squares straight line ``y ≈ slope·x + intercept`` and how far the data
    depart from it.

    Attributes
    ----------
    slope, intercept : float
        In the units of y per x, and of y.
    residuals : ndarray, shape (n,)
        ``y - (slope·x + intercept)``, in y's unit.
    departure : float
        Largest ``abs(residual)`` over the range (max − min) of y [-]; NaN when y has no
        range or a point has no result.
    """

    slope: float
    intercept: float
    residuals: np.ndarray
    departure: float

    @property
    def worst(self) -> int:
        """Index of the point furthest from the line (-1 when there is none)."""
        r = np.abs(self.residuals)
        return int(np.nanargmax(r)) if np.any(np.isfinite(r)) else -1


def straight_line(x, y) -> LineFit:
    """Fit ``y`` against ``x`` by least squares with a straight line (intercept free:
    linear, not proportional) and measure the largest departure from it.

    Parameters
    ----------
    x, y : array_like, shape (n,)
        The varied field and the quantity, n >= 2.

    Returns
    -------
    LineFit
    """
    x, y = _floats(x), _floats(y)
    if x.size < 2 or not np.all(np.isfinite(x) & np.isfinite(y)):
        return LineFit(np.nan, np.nan, np.full(y.shape, np.nan), np.nan)
    slope, intercept = np.polyfit(x, y, 1)
    res = y - (slope * x + intercept)
    span = float(np.ptp(y))
    return LineFit(float(slope), float(intercept), res,
                   float(np.max(np.abs(res)) / span) if span > 0 else np.nan)


@dataclass(frozen=True)
class Spread:
    """How far a quantity that should stay constant varies over the study.

    Attributes
    ----------
    values : ndarray, shape (n,)
    relative : float
        (max − min) / mean [-]; NaN when a point has no result.
    outlier : int
        Index of the point furthest from the median of the others (-1 when there is none).
    off : float
        That point's departure from the median of the others, over that median [-].
    """

    values: np.ndarray
    relative: float
    outlier: int
    off: float


def spread(values) -> Spread:
    """The spread of ``values`` and the point that breaks the constancy most.

    Each point is set against the median of the other points (so that one point off the
    rest does not drag the reference towards itself).

    Parameters
    ----------
    values : array_like, shape (n,)

    Returns
    -------
    Spread
    """
    v = _floats(values)
    if v.size < 2 or not np.all(np.isfinite(v)):
        return Spread(v, np.nan, -1, np.nan)
    others = np.array([np.median(np.delete(v, k)) for k in range(v.size)])
    off = (v - others) / others
    k = int(np.argmax(np.abs(off)))
    return Spread(v, float(np.ptp(v) / v.mean()), k, float(off[k]))


def fmt(values, unit="") -> str:
    """``values`` as text for a finding (its ``ours`` in findings.json); a value that is not
    a finite number (a run without the result) is ``no result``, never ``nan``."""
    return ", ".join(f"{v:.4g}" if np.isfinite(v) else "no result" for v in values) + (
        f" {unit}" if unit else "")


def trend(name: str, at: list[str], values, unit: str, sign: int) -> tuple[bool, str, str]:
    """A trend judged step by step, in words.

    Parameters
    ----------
    name : str
        What the values are (``"main power"``).
    at : list of str
        The study points, labelled (``"C = 7 µm"``), in order.
    values : array_like, shape (len(at),)
        The quantity at each point, in ``unit``.
    unit : str
    sign : int
        +1: expected to rise at every step; -1: to fall.

    Returns
    -------
    holds : bool
    margin : str
        How many steps go the expected way, and the weakest step with its points.
    reason : str
        Each step that does not, with its size ("" when every step does).
    """
    st = steps(values, sign)
    verb, back = ("rise", "falls") if sign > 0 else ("fall", "rises")
    u = f" {unit}" if unit else ""
    k = st.weakest
    if k < 0:
        return False, f"{name}: no step", f"{name}: fewer than two points"
    margin = (f"{name} {int(st.right.sum())} of {st.deltas.size} steps {verb} "
              f"(weakest {st.deltas[k]:+.3g}{u}, {at[k]} → {at[k + 1]})")
    reason = "; ".join(
        f"{name} {back} by {abs(st.deltas[j]):.3g}{u} from {at[j]} to {at[j + 1]}"
        if np.isfinite(st.deltas[j]) else f"{name}: no result at {at[j]} or {at[j + 1]}"
        for j in st.wrong())
    return st.holds, margin, reason


def trends(parts: list[tuple[str, list[str], object, str, int]]) -> tuple[bool, str, str]:
    """Several trends that must all hold: (holds, margins, reasons) joined."""
    got = [trend(*p) for p in parts]
    return (all(g[0] for g in got), "; ".join(g[1] for g in got),
            "; ".join(g[2] for g in got if g[2]))
