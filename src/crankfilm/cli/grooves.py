"""``--groove ANGLE:WIDTH[:PRESSURE]``: the axial grooves of ``crankfilm bearing``."""

from __future__ import annotations

from typing import TYPE_CHECKING

from crankfilm.errors import InputError

if TYPE_CHECKING:
    from crankfilm.film.feed import AxialGroove, FeedSet

#: What a ``--groove`` value reads like.
GROOVE_FORM = "ANGLE:WIDTH[:PRESSURE], e.g. 90deg:20deg or -90deg:20deg:0.1MPa"


def grooves_feed(texts: list[str], kind: str | None, angle: str | None,
                 width: str | None, pressure: float) -> FeedSet:
    """The axial grooves of the ``--groove`` options as a feed set (θ = 3π/2 + angle).

    Parameters
    ----------
    texts
        The ``--groove`` values, ``ANGLE:WIDTH[:PRESSURE]``.
    kind, angle, width
        ``--feed``, ``--groove-angle``, ``--groove-width`` as given (None: not given);
        any given is refused, the grooves being the feed.
    pressure
        ``--supply-pressure`` [Pa]: the supply of a groove that gives none.
    """
    from crankfilm.film.feed import FeedSet

    for opt, v in (("--feed", kind), ("--groove-angle", angle), ("--groove-width", width)):
        if v is not None:
            raise InputError(opt, v, "cannot be given with --groove: give each groove as "
                             "--groove " + GROOVE_FORM.split(", e.g.")[0])
    return FeedSet(tuple(_groove(text, pressure) for text in texts))


def _groove(text: str, default_pressure: float) -> AxialGroove:
    """One ``--groove ANGLE:WIDTH[:PRESSURE]`` as an :class:`AxialGroove` [rad, rad, Pa]."""
    import numpy as np

    from crankfilm.config.quantity import parse_quantity
    from crankfilm.film.feed import AxialGroove

    parts = str(text).split(":")
    if len(parts) not in (2, 3) or not all(v.strip() for v in parts):
        raise InputError("--groove", text, f"must read {GROOVE_FORM}")
    # (name, unit, allowed range as (lo, hi, hi included), shown)
    spec = (("ANGLE", "rad", (-2 * np.pi, 2 * np.pi, True), "[-360 deg, 360 deg]"),
            ("WIDTH", "rad", (0.0, 2 * np.pi, False), "[0 deg, 360 deg)"),
            ("PRESSURE", "Pa", (0.0, 50e6, True), "[0, 50 MPa] (above the crankcase)"))
    values = []
    for part, (name, unit, (lo, hi, closed), shown) in zip(parts, spec, strict=False):
        try:
            v = parse_quantity(part.strip(), unit, "--groove")
        except InputError as exc:  # (an angle is a pure number to the parser)
            why = ("not an angle, e.g. 90deg" if unit == "rad" and "dimension" in exc.why
                   else exc.why)
            raise InputError("--groove", text, f"{name} {part.strip()}: {why}") from None
        if not (lo <= v <= hi and (closed or v < hi)):
            raise InputError("--groove", text, f"{name} must be in {shown}")
        values.append(v)
    a, w, *p = values
    return AxialGroove(1.5 * np.pi + a, w, p[0] if p else default_pressure)
