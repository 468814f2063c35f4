"""The kinds of case field: metadata for docs and rendering, and the pydantic type that
validates the raw (TOML or ``--set``) form into SI.

A field is declared with one of :func:`quantity`, :func:`number`, :func:`whole`,
:func:`choice`, :func:`text`, :func:`grid`, :func:`path`; its metadata (the dataclass
field's ``metadata``) holds ``kind``, ``unit`` (SI, as stored), ``show`` (the unit of
files and ``case show``), ``span`` (the allowed range, as text), ``doc``, ``source``
(``paper``: stated in Kim & Han 2004; ``representative``: chosen for a small refrigerator
compressor), ``type`` (a function returning the pydantic type: :func:`field_type`) and
``check`` (``check(si_value) -> why | None``). The pydantic types are built on first use:
a quantity's SI bounds need pint, slow to import. :func:`section` makes a class of such
fields a frozen dataclass that pydantic validates once :func:`resolve_types` has typed its
fields. Units go through the strict grammar of :mod:`crankfilm.config.quantity`; ranges are
``Field`` constraints; :func:`why` puts pydantic's errors in our words.
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass
from functools import cache, partial
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import (
    AfterValidator,
    BeforeValidator,
    ConfigDict,
    Field,
    PlainValidator,
    TypeAdapter,
    ValidationError,
    ValidationInfo,
)
from pydantic_core import PydanticCustomError

from crankfilm.config.feeds import FeedList, parse_feeds
from crankfilm.config.quantity import parse_quantity
from crankfilm.errors import InputError
from crankfilm.units import registry

__all__ = ["choice", "fail", "feed_list", "field_type", "format_value", "grid", "number", "path",
           "quantity", "resolve_types", "section", "si_text", "text", "validate_field", "whole",
           "why"]

_MISSING = dataclasses.MISSING
#: Fewest grid nodes in each direction the film solvers take.
GRID_MIN_NODES = 4
#: Largest whole number a field takes.
_WHOLE_MAX = 10**12


def fail(why: str, shown: Any = None, at: str = "") -> PydanticCustomError:
    """A pydantic error that carries our own words (and the value as the user wrote it);
    ``at``: the place within the field (``[1].width`` of a list of feeds)."""
    return PydanticCustomError("crankfilm", "{why}", {"why": why, "shown": shown, "at": at})


# --------------------------------------------------------------------------------------
# converters from the raw (TOML or --set) form


def _to_si(value: Any, unit: str, show: str = "") -> float:
    try:
        return parse_quantity(value, unit or "dimensionless", "", show)
    except InputError as exc:
        raise fail(exc.why, exc.value) from None


def _whole(value: Any) -> Any:
    # --set gives text: "360" is a whole number; the strict int type refuses the rest.
    if isinstance(value, str) and len(value) <= 16:
        try:
            return int(value.strip())
        except ValueError:
            pass
    return value


def _grid_text(value: Any) -> tuple[str, str]:
    parts = value.lower().replace(" ", "").split("x") if isinstance(value, str) else []
    if len(parts) != 2 or not all(p.isdigit() and p.isascii() and len(p) <= 9 for p in parts):
        raise fail('must be two whole numbers like "72x24"')
    return parts[0], parts[1]


def _grid_even(grid: tuple[int, int]) -> tuple[int, int]:
    # The film solver's rule (crankfilm.film.journal.Grid).
    if grid[0] < 8 or grid[0] % 2:
        raise fail("needs an even number of circumferential nodes, at least 8")
    return grid


def _feeds(value: Any) -> FeedList:
    try:
        return parse_feeds(value)
    except InputError as exc:
        raise fail(exc.why, exc.value, exc.field) from None


def _file_path(value: Any, info: ValidationInfo) -> Path | None:
    if value is None:
        return None
    if not isinstance(value, str) or not value.strip():
        raise fail("must be a file path (quoted text)")
    p = Path(value).expanduser()
    base = (info.context or {}).get("base_dir")
    return base / p if not p.is_absolute() and base is not None else p


# --------------------------------------------------------------------------------------
# the field kinds: metadata + the pydantic type


def _field(kind: str, doc: str, source: str, ann: Any, default: Any = _MISSING, **md: Any):
    # ``ann``: the pydantic type, or a partial that builds it. "type" is built on first use
    # (field_type): a quantity's SI bounds need pint, which costs tenths of a second, and
    # most imports of the schema validate nothing.
    md = {"kind": kind, "unit": "", "show": "", "span": "", "doc": doc, "source": source,
          "type": cache(ann if isinstance(ann, partial) else lambda: ann),
          **md}
    md["check"] = partial(_check, md)
    return dataclasses.field(default=default, metadata=md)


def field_type(md: dict[str, Any]) -> Any:
    """The pydantic type (an ``Annotated``) of the field whose metadata is ``md``."""
    return md["type"]()


def _si_bound(x: float, show: str, unit: str) -> float:
    return float(registry().Quantity(x, show).to(unit).magnitude)


def _quantity_type(unit: str, show: str, rng: tuple[float, float], positive: bool) -> Any:
    lo, hi = (_si_bound(x, show, unit) for x in rng)
    # pydantic applies the metadata in order: the text becomes SI, then the inner float
    # type checks gt=0 (so a negative size reads "must be positive"), then the range.
    # Bounds converted to SI may be off in the last bit: compare with a relative margin.
    return Annotated[float, Field(allow_inf_nan=False, **({"gt": 0.0} if positive else {})),
                     BeforeValidator(partial(_to_si, unit=unit, show=show)),
                     Field(ge=lo - 1e-12 * abs(lo), le=hi + 1e-12 * abs(hi))]


def quantity(unit: str, show: str, rng: tuple[float, float], doc: str, source: str, *,
             positive: bool = True, default: Any = _MISSING, unset: str = ""):
    """A dimensional field: text with a unit, stored in SI ``unit``, shown in ``show``.

    ``rng`` is the physical range [``show``] the models are meant for (generous bounds: a
    value outside is a typo or a unit mistake, such as mm for um); ``positive`` refuses
    values <= 0 first. An optional field (``default=None``) says in ``unset`` what its
    absence means (the field table's default column).
    """
    ann = partial(_quantity_type, unit, show, rng, positive)
    return _field("quantity", doc, source, ann, default, unit=unit, show=show,
                  span=f"[{rng[0]:g}, {rng[1]:g}] {show}", positive=positive,
                  non_negative=rng[0] == 0.0, unset=unset)


def number(rng: tuple[float, float], doc: str, source: str, *, open_lo: bool = False,
           open_hi: bool = False, default: Any = _MISSING, span: str = ""):
    """A dimensionless number within ``rng`` (ends open or closed).

    ``span`` words the range where ``rng`` reads badly as decimals (``"[1/9, 9]"``); the
    closed ends then take a relative margin of 1e-9, so that a value written to ten
    digits (``0.1111111111``) is inside.
    """
    lo, hi = rng
    if span:
        lo, hi = (lo if open_lo else lo - 1e-9 * abs(lo)), (hi if open_hi else hi + 1e-9 * abs(hi))
    bounds = {"gt" if open_lo else "ge": lo, "lt" if open_hi else "le": hi}
    ann = Annotated[float, BeforeValidator(partial(_to_si, unit="")), Field(**bounds)]
    span = span or f"{'(' if open_lo else '['}{lo:g}, {hi:g}{')' if open_hi else ']'}"
    return _field("quantity", doc, source, ann, default, span=span)


def whole(at_least: int, doc: str, source: str, default: Any = _MISSING):
    """A whole number, at least ``at_least``."""
    ann = Annotated[int, Field(strict=True, ge=-_WHOLE_MAX, le=_WHOLE_MAX), BeforeValidator(_whole),
                    Field(ge=at_least)]
    return _field("int", doc, source, ann, default, span=f">= {at_least}")


def choice(choices: tuple[str, ...], doc: str, source: str, default: Any = _MISSING):
    """One of the texts ``choices``."""
    return _field("text", doc, source, Literal[choices], default, choices=choices,
                  span=", ".join(choices))


def text(doc: str, source: str):
    """Non-empty text."""
    return _field("text", doc, source, Annotated[str, Field(strict=True, pattern=r"\S")],
                  span="non-empty text")


def grid(doc: str, default: tuple[int, int]):
    """Nodes (circumferential, axial) written ``"72x24"``."""
    node = Annotated[int, Field(ge=GRID_MIN_NODES)]
    ann = Annotated[tuple[node, node], BeforeValidator(_grid_text), AfterValidator(_grid_even)]
    return _field("grid", doc, "representative", ann, default,
                  span=f">= {GRID_MIN_NODES} each, circumferential even and >= 8")


def path(doc: str):
    """A file path, relative to the case file."""
    return _field("path", doc, "", Annotated[Path | None, BeforeValidator(_file_path)], None,
                  span="a file; relative to the case file")


def feed_list(doc: str, source: str):
    """A list of oil feeds (:mod:`crankfilm.config.feeds`): tables, or the one-line text;
    optional (None: absent from the file)."""
    return _field("feeds", doc, source, Annotated[FeedList | None, PlainValidator(_feeds)],
                  None, span="tables or one-line text (see Oil feeds)",
                  unset="feed, groove_*, supply_pressure")


def section(cls: type) -> type:
    """A frozen dataclass whose fields pydantic validates by their metadata's ``type``
    (once :func:`resolve_types` has put the types on the fields)."""
    cls = dataclass(frozen=True)(cls)
    cls.__pydantic_config__ = ConfigDict(extra="forbid")
    return cls


def resolve_types(cls: type) -> None:
    """Give each field of the section ``cls`` its pydantic type (before pydantic reads it)."""
    for f in dataclasses.fields(cls):
        f.type = field_type(f.metadata)


# --------------------------------------------------------------------------------------
# the words of a pydantic error


def why(md: dict[str, Any], err: dict[str, Any]) -> str:
    """What is wrong, in our words, for the pydantic error ``err`` of the field ``md``."""
    t, ctx, kind = err["type"], err.get("ctx") or {}, md["kind"]
    if t == "crankfilm":
        return ctx["why"]
    if kind == "quantity" and t in ("greater_than", "greater_than_equal", "less_than",
                                    "less_than_equal"):
        if md.get("positive") and t == "greater_than" and ctx.get("gt") == 0.0:
            return "must be positive"
        if md.get("non_negative") and t == "greater_than_equal" and ctx.get("ge") == 0.0:
            return "must not be negative"
        return f"must be in {md['span']}" + (" (physical range)" if md["show"] else "")
    if kind == "int":
        if t in ("greater_than_equal", "less_than_equal") and abs(
                ctx.get("ge", ctx.get("le", 0))) == _WHOLE_MAX:
            return "must be a whole number below 10^12"
        return f"must be at least {ctx['ge']}" if t == "greater_than_equal" else \
            "must be a whole number"
    if kind == "grid" and t == "greater_than_equal":
        return f"needs at least {GRID_MIN_NODES} nodes in each direction"
    if kind == "text":
        if t == "literal_error" and isinstance(err.get("input"), str):
            return f"must be one of {md['span']}"
        return "must not be empty" if t == "string_pattern_mismatch" else \
            "must be text (quoted)"
    return err["msg"]  # pragma: no cover - every error of the kinds above is worded


_ADAPTERS: dict[int, TypeAdapter] = {}


def _adapter(md: dict[str, Any]) -> TypeAdapter:
    key = id(md["type"])
    if key not in _ADAPTERS:
        _ADAPTERS[key] = TypeAdapter(field_type(md))
    return _ADAPTERS[key]


def si_text(md: dict[str, Any], value: Any) -> Any:
    """A value as exact SI text (the raw form that validates back to ``value``)."""
    kind = md["kind"]
    if kind == "quantity":
        return f"{float(value)!r} {md['unit']}" if md["unit"] else value
    if kind == "grid":
        return f"{value[0]}x{value[1]}"
    if kind == "path":
        return None if value is None else str(value)
    if kind == "feeds":
        return None if value is None else value.raw()
    return value


def _affine(show: str, unit: str) -> tuple[float, float]:
    # SI = a * shown + b; b is non-zero only for offset units such as degC.
    b = parse_quantity(f"0 {show}", unit, show)
    return parse_quantity(f"1 {show}", unit, show) - b, b


def format_value(md: dict[str, Any], value: Any) -> str:
    """A value as it is written in a case file (TOML right-hand side), in the unit shown."""
    kind = md["kind"]
    if kind == "quantity":
        if not md["unit"]:
            return f"{value:.10g}"
        a, b = _affine(md["show"], md["unit"])
        return json.dumps(f"{(value - b) / a:.10g} {md['show']}", ensure_ascii=False)
    if kind == "grid":
        return json.dumps(f"{value[0]}x{value[1]}", ensure_ascii=False)
    if kind == "int":
        return str(value)
    if kind == "feeds":  # the one-line text (case show writes tables: render.py)
        return json.dumps(value.text(), ensure_ascii=False)
    return json.dumps(str(value), ensure_ascii=False)


def validate_field(md: dict[str, Any], raw: Any, context: dict | None = None) -> Any:
    """The value of one field from its raw form (raises pydantic's ValidationError)."""
    return _adapter(md).validate_python(raw, context=context)


def _check(md: dict[str, Any], value: Any) -> str | None:
    # Kept in the metadata as "check": why the SI ``value`` breaks the field's rules, or None.
    if md["kind"] == "path":
        return None
    if isinstance(value, float) and not math.isfinite(value):
        return "not a finite number"
    try:
        validate_field(md, si_text(md, value))
    except ValidationError as exc:
        return why(md, exc.errors()[0])
    return None
