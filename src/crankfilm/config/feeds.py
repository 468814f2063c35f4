"""A bearing's list of oil feeds in a case: the case-file tables, the one-line text of
``--set`` and sweep files, and the checks of each feed.

In a case file each feed is a table of ``[[main_bearing.feeds]]`` (or
``[[sub_bearing.feeds]]``) with a ``type`` and its fields (:data:`TYPES`)::

    [[main_bearing.feeds]]
    type = "axial_groove"     # fixed in the bearing, along its whole length
    angle = "90 deg"          # centre, from the bearing's +X axis in the direction of rotation
    width = "20 deg"          # around the bearing
    pressure = "0.05 MPa"     # gauge; optional, default 0 (the crankcase)

    [[main_bearing.feeds]]
    type = "journal_hole"     # in the journal, turning with it
    angle = "0 deg"           # on the journal at crank angle 0, from +X
    position = "0 mm"         # axial, from the bearing's mid-plane; optional, default 0
    diameter = "3 mm"

The one-line text (``--set``, sweep files) writes the same list as items separated by
``;``, each its type and then its values, in the order of :data:`TYPES` or named::

    axial_groove 90deg 20deg 0.05MPa; journal_hole 0deg 0mm 3mm
    axial_groove angle=90deg width=20deg; hmax

``none`` (or an empty list of tables) is no feed. Both forms go through the same checks,
each problem naming its place: ``[1].width`` (the second feed's width; the caller puts
``main_bearing.feeds`` before it). The configuration holds plain SI data
(:class:`FeedSpec`, :class:`FeedList`); :func:`crankfilm.adapters.feed` builds the film's
feeds from it.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Any

from crankfilm.config.quantity import parse_quantity
from crankfilm.errors import InputError

__all__ = ["MAX_FEEDS", "TYPES", "FeedList", "FeedSpec", "parse_feeds", "placement_problems",
           "short_problem"]

#: Most feeds one bearing takes (more is a typo or a runaway generated list).
MAX_FEEDS = 64
#: Longest one-line feed text [characters].
MAX_TEXT = 4000


@dataclass(frozen=True)
class _Q:
    """One feed field: SI unit, the unit shown, its SI value of one shown unit, range
    [shown], words; ``below``: the upper end excluded (a groove narrower than the circle)."""

    unit: str
    show: str
    scale: float
    lo: float
    hi: float
    doc: str
    below: bool = False


_DEG = math.pi / 180.0
_GROOVE_ANGLE = _Q("rad", "deg", _DEG, -360, 360, "groove centre, from the bearing's +X "
                   "axis in the direction of rotation")
_HOLE_ANGLE = _Q("rad", "deg", _DEG, -360, 360, "centre on the journal at crank angle 0, "
                 "from +X in the direction of rotation")
_POSITION = _Q("m", "mm", 1e-3, -1000, 1000, "axial centre from the bearing's mid-plane "
               "(inside the bearing)")
_PRESSURE = _Q("Pa", "MPa", 1e6, 0, 50, "supply pressure, gauge (above the crankcase)")

#: Feed type -> its fields in the order the one-line text takes them.
TYPES: dict[str, dict[str, _Q]] = {
    "axial_groove": {"angle": _GROOVE_ANGLE,
                     "width": _Q("rad", "deg", _DEG, 0, 360, "width around the bearing",
                                 below=True),
                     "pressure": _PRESSURE},
    "circumferential_groove": {"position": _POSITION,
                               "width": _Q("m", "mm", 1e-3, 0, 2000, "axial width"),
                               "pressure": _PRESSURE},
    "journal_hole": {"angle": _HOLE_ANGLE, "position": _POSITION,
                     "diameter": _Q("m", "mm", 1e-3, 0, 500, "hole diameter"),
                     "pressure": _PRESSURE},
    "journal_slot": {"angle": _HOLE_ANGLE, "position": _POSITION,
                     "width": _Q("m", "mm", 1e-3, 0, 1000, "extent around the journal "
                                 "surface (arc length)"),
                     "length": _Q("m", "mm", 1e-3, 0, 2000, "axial extent"),
                     "pressure": _PRESSURE},
    "hmax": {"pressure": _PRESSURE},
}
#: Fields a feed may leave out, and what their absence means [SI].
DEFAULTS = {"position": 0.0, "pressure": 0.0}
_TYPE_LIST = ", ".join(TYPES)
#: Each type in words, with its article.
_WORDS = {"axial_groove": "an axial groove", "circumferential_groove": "a circumferential "
          "groove", "journal_hole": "a journal hole", "journal_slot": "a journal slot",
          "hmax": "the hmax line"}


@dataclass(frozen=True)
class FeedSpec:
    """One feed of a case, in SI; the fields its type does not take are None.

    Attributes
    ----------
    type : str
        One of :data:`TYPES`.
    angle : float or None
        Axial groove: centre from the bearing's +X axis in the direction of rotation;
        journal hole or slot: centre on the journal at crank angle 0 [rad].
    position : float or None
        Axial centre from the bearing's mid-plane [m].
    width : float or None
        Axial groove: around the bearing [rad]; circumferential groove: axial [m]; journal
        slot: around the journal surface [m].
    diameter : float or None
        Journal hole [m].
    length : float or None
        Journal slot, axial [m].
    pressure : float
        Supply pressure, gauge [Pa].
    """

    type: str
    angle: float | None = None
    position: float | None = None
    width: float | None = None
    diameter: float | None = None
    length: float | None = None
    pressure: float = 0.0

    def values(self) -> dict[str, float]:
        """The fields its type takes, in :data:`TYPES` order [SI]."""
        return {name: getattr(self, name) for name in TYPES[self.type]}

    def text(self) -> str:
        """The feed as one item of the one-line text (named values, shown units)."""
        parts = [self.type] + [f"{k}={_shown(v, TYPES[self.type][k], '')}"
                               for k, v in self.values().items()
                               if not (k == "pressure" and v == 0.0)]
        return " ".join(parts)


@dataclass(frozen=True)
class FeedList:
    """The feeds of one bearing as a case gives them (empty: no feed).

    Attributes
    ----------
    items : tuple of FeedSpec
    """

    items: tuple[FeedSpec, ...] = ()

    def __len__(self) -> int:
        return len(self.items)

    def __iter__(self):
        return iter(self.items)

    def __str__(self) -> str:
        return self.text()

    def text(self) -> str:
        """The one-line text (``none`` for no feed), values to 10 significant digits."""
        return "; ".join(it.text() for it in self.items) or "none"

    def raw(self) -> list[dict[str, str]]:
        """The case-file tables, every value as exact SI text (loads back to ``self``)."""
        return [{"type": it.type, **{k: f"{v!r} {TYPES[it.type][k].unit}"
                                     for k, v in it.values().items()}} for it in self.items]

    def toml_lines(self, section: str) -> list[str]:
        """``[[section.feeds]]`` tables of the feeds, values in shown units, commented."""
        lines: list[str] = []
        for it in self.items:
            lines += ["", f"[[{section}.feeds]]", f'type = "{it.type}"']
            for k, v in it.values().items():
                q = TYPES[it.type][k]
                lhs = f'{k} = "{_shown(v, q)}"'
                lines.append(f"{lhs:<40} # {q.doc}")
        return lines


def _shown(value: float, q: _Q, space: str = " ") -> str:
    return f"{value / q.scale:.10g}{space}{q.show}"


# --------------------------------------------------------------------------------------
# the tables


def _range_problem(v: float, q: _Q) -> str | None:
    lo, hi = q.lo * q.scale, q.hi * q.scale
    if q.lo == 0.0 and v < 0.0:
        return "must not be negative"
    # a relative margin: a bound written in other units may be off in the last bit
    if q.below and v >= hi * (1.0 - 1e-12):
        return f"must be below {q.hi:g} {q.show}"
    if v < lo - 1e-12 * abs(lo) or v > hi + 1e-12 * abs(hi):
        return f"must be in [{q.lo:g}, {q.hi:g}] {q.show} (physical range)"
    return None


def _value(raw: Any, q: _Q, at: str) -> float:
    v = parse_quantity(raw, q.unit, at, q.show)  # names ``at`` in its InputError
    if (why := _range_problem(v, q)) is not None:
        raise InputError(at, raw, why)
    return v


def _feed(table: Any, i: int) -> FeedSpec:
    at = f"[{i}]"
    if not isinstance(table, dict):
        raise InputError(at, table, 'must be a feed table with a type, e.g. {type = '
                         '"axial_groove", angle = "90 deg", width = "20 deg"}')
    kind = table.get("type")
    if kind is None:
        raise InputError(f"{at}.type", "<missing>", f"required: the feed's type, one of "
                         f"{_TYPE_LIST}")
    if kind not in TYPES:
        raise InputError(f"{at}.type", kind, f"unknown feed type; expected one of {_TYPE_LIST}")
    specs = TYPES[kind]
    for name in table:
        if name != "type" and name not in specs:
            raise InputError(f"{at}.{name}", table[name], f"not a field of {_WORDS[kind]}; it "
                             f"takes {', '.join(specs)}")
    values = {}
    for name, q in specs.items():
        if name in table:
            values[name] = _value(table[name], q, f"{at}.{name}")
        elif name in DEFAULTS:
            values[name] = DEFAULTS[name]
        else:
            raise InputError(f"{at}.{name}", "<missing>", f"required for {_WORDS[kind]}: {q.doc} "
                             f"[{q.show}]")
    return FeedSpec(kind, **values)


# --------------------------------------------------------------------------------------
# the one-line text

_NUMBER = r"[-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d{1,3})?"
# A value: ``name=`` (optional), a number, a unit without spaces (not the next value's
# name), then a space or a comma.
_VALUE = re.compile(rf"\s*(?:([A-Za-z_]\w*)\s*=\s*)?({_NUMBER}(?:\s*(?![A-Za-z_]\w*\s*=)"
                    r"[A-Za-z_µμ°][^\s,;=]*)?)\s*(?:,|(?=\s)|$)")
_TYPE = re.compile(r"\s*([A-Za-z_]\w*)")
_NOT_FINITE = re.compile(r"\s*(?:([A-Za-z_]\w*)\s*=\s*)?([-+]?(?:nan|inf(?:inity)?|∞)\S*)",
                         re.IGNORECASE)


def _item_table(text: str, i: int) -> dict[str, str]:
    """The table of one item of the one-line text (values as written)."""
    at, shown = f"[{i}]", text.strip()
    m = _TYPE.match(text)
    if m is None:
        raise InputError(at, shown, f"must start with a feed type: {_TYPE_LIST}")
    kind, rest = m.group(1), text[m.end():]
    if kind not in TYPES:
        raise InputError(at, shown, f"unknown feed type {kind!r}; expected {_TYPE_LIST}")
    names = list(TYPES[kind])
    table, pos, named = {"type": kind}, 0, False
    while rest.strip():
        v = _VALUE.match(rest)
        if v is None:
            if (bad := _NOT_FINITE.match(rest)) and (bad.group(1) or pos < len(names)):
                raise InputError(f"{at}.{bad.group(1) or names[pos]}", bad.group(2),
                                 "not a finite number")
            raise InputError(at, shown, f"cannot read {rest.strip()!r}: {_WORDS[kind]} takes "
                             f"{', '.join(names)}, as quantities in that order (90deg 3mm) "
                             "or named (width=20deg)")
        name = v.group(1)
        if name is None:
            if named:
                raise InputError(at, shown, "a value in order after a named one: name it")
            if pos == len(names):
                raise InputError(at, shown, f"too many values: {_WORDS[kind]} takes "
                                 f"{', '.join(names)}")
            name, pos = names[pos], pos + 1
        elif name not in names:
            raise InputError(f"{at}.{name}", v.group(2), f"not a field of {_WORDS[kind]}; it "
                             f"takes {', '.join(names)}")
        named = named or v.group(1) is not None
        if name in table:
            raise InputError(f"{at}.{name}", v.group(2), "given twice")
        table[name] = v.group(2).strip()
        rest = rest[v.end():]
    return table


def feed_tables(text: str) -> list[dict[str, str]]:
    """The tables of the one-line text ``text`` (``none``: no feed), values as written.

    Raises
    ------
    InputError
        Naming the item (``[1]``) and what is wrong with it.
    """
    if len(text) > MAX_TEXT:
        raise InputError("", f"{text[:37]}...", f"longer than {MAX_TEXT} characters")
    if text.strip().lower() == "none":
        return []
    items = text.split(";")
    if len(items) > 1 and not items[-1].strip():
        items.pop()  # a trailing ";"
    if not text.strip():
        raise InputError("", text, 'no feed given: write "none" for no feed, or feeds such '
                         'as "axial_groove 90deg 20deg; journal_hole 0deg 0mm 3mm"')
    for i, item in enumerate(items):
        if not item.strip():
            raise InputError(f"[{i}]", text.strip(), "an empty feed between ';'")
    return [_item_table(item, i) for i, item in enumerate(items)]


def parse_feeds(raw: Any) -> FeedList:
    """The feeds from their raw form: a list of tables, the one-line text, or a FeedList.

    Raises
    ------
    InputError
        Its ``field`` the place in the list (``[1].width``; ``""`` for the whole list).
    """
    if isinstance(raw, FeedList):
        return raw
    if isinstance(raw, str):
        tables = feed_tables(raw)
    elif isinstance(raw, list | tuple):
        tables = list(raw)
    else:
        raise InputError("", raw, "must be [[...feeds]] tables, or a text such as "
                         '"axial_groove 90deg 20deg; journal_hole 0deg 0mm 3mm"')
    if len(tables) > MAX_FEEDS:
        raise InputError("", f"{len(tables)} feeds", f"at most {MAX_FEEDS} feeds per bearing")
    return FeedList(tuple(_feed(t, i) for i, t in enumerate(tables)))


# --------------------------------------------------------------------------------------
# the checks against the bearing and the model


def placement_problems(feeds: FeedList, length: float, radius: float
                       ) -> list[tuple[str, str, str]]:
    """``(place, value shown, why)`` of each feed outside the bearing of ``length`` and
    journal ``radius`` [m], or too large for it (a feed leaves some of the film)."""
    out = []
    for i, it in enumerate(feeds):
        q = TYPES[it.type]
        if it.position is not None and abs(it.position) >= 0.5 * length:
            out.append((f"[{i}].position", _shown(it.position, q["position"]),
                        f"must lie inside the bearing: |position| < L/2 = "
                        f"{_mm(0.5 * length)}"))
        axial = {"circumferential_groove": "width", "journal_hole": "diameter",
                 "journal_slot": "length"}.get(it.type)
        if axial and getattr(it, axial) >= length:
            out.append((f"[{i}].{axial}", _shown(getattr(it, axial), q[axial]),
                        f"must be below the bearing length L = {_mm(length)} (the "
                        "feed leaves some of the film)"))
        around = {"journal_hole": "diameter", "journal_slot": "width"}.get(it.type)
        if around and getattr(it, around) >= 2 * math.pi * radius:
            out.append((f"[{i}].{around}", _shown(getattr(it, around), q[around]),
                        f"must be below the journal's circumference 2πR = "
                        f"{_mm(2 * math.pi * radius)}"))
    return out


def _mm(x: float) -> str:
    return f"{x * 1e3:.4g} mm"


def short_problem(feeds: FeedList) -> tuple[int, str] | None:
    """``(index, why)`` of the first feed the short bearing model cannot take, or None:
    it takes the line at h_max at the crankcase pressure (what its film has anyway) and
    nothing else (its film is open at its edges only)."""
    for i, it in enumerate(feeds):
        if it.type != "hmax" or it.pressure > 0.0:
            return i, ("the short bearing model takes no groove, hole, slot or supply "
                       "pressure (its film is open at its edges only; it takes hmax at 0 "
                       "MPa)")
    return None

