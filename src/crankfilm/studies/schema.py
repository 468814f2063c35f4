"""The shape of a sweep file, as a pydantic model: its keys, its lists and its tables.

The first pass of :func:`crankfilm.studies.spec.parse_sweep`. Each problem is one
:class:`~crankfilm.errors.InputError` (``field = value: why``); :func:`read_shape` lists
them all and keeps the sound part of the file for the later passes, which judge the
values against the case.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Annotated, Any

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, ValidationError
from pydantic_core import PydanticCustomError

from crankfilm.config import BASELINE_NAME
from crankfilm.constants import BEARING_MODELS
from crankfilm.errors import InputError

__all__ = ["TOP_KEYS", "SweepFile", "is_scalar", "overlaps", "raw_tables", "read_shape"]

#: The keys of a sweep file.
TOP_KEYS = ("base", "bearing_models", "vary", "vary_together", "set")


def _why(why: str, shown: Any) -> PydanticCustomError:
    """A shape problem: ``why`` is the message, ``shown`` the value it names."""
    return PydanticCustomError("sweep", "{why}", {"why": why, "shown": shown})


def is_scalar(value: Any) -> bool:
    """Whether ``value`` is one TOML scalar a case field can take: text or a number."""
    return isinstance(value, str | int | float) and not isinstance(value, bool)


def _values(example: str, what: str) -> Callable[[Any], tuple[Any, ...]]:
    def check(values: Any) -> tuple[Any, ...]:
        if not isinstance(values, list):
            raise _why(f"must be a list of values, e.g. {example}", values)
        if not values:
            raise _why(f"must list at least one value, e.g. {example}", "[]")
        bad = [v for v in values if not is_scalar(v)]
        if bad:
            raise _why(f"each value must be {what}", bad[0])
        return tuple(values)

    return check


def _models(values: Any) -> tuple[str, ...] | None:
    if values is None:
        return None
    listed = _values('["finite", "short"]', f"a model name: {', '.join(BEARING_MODELS)}")(values)
    unknown = [m for m in listed if m not in BEARING_MODELS]
    if unknown:
        raise _why(f"unknown bearing model; allowed: {', '.join(BEARING_MODELS)}", unknown[0])
    if len(set(listed)) != len(listed):
        raise _why("names a model twice", list(listed))
    return listed


def _table(section: str) -> Callable[[Any], dict]:
    def check(t: Any) -> dict:
        if not isinstance(t, dict):
            raise _why(f'must be a table: [{section}] with "section.field" = ... lines', t)
        return t

    return check


def _base(base: Any) -> str | None:
    if base is not None and (not isinstance(base, str) or not base.strip()):
        raise _why(f'must be "{BASELINE_NAME}" or a case file path (quoted text)', base)
    return base


Values = Annotated[tuple[Any, ...],
                   BeforeValidator(_values('["7 um", "11 um"]',
                                           'text with a unit ("7 um") or a number'))]


class SweepFile(BaseModel):
    """The shape of a sweep file; the values are judged against the case afterwards."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    base: Annotated[str | None, BeforeValidator(_base)] = None
    bearing_models: Annotated[tuple[str, ...] | None, BeforeValidator(_models)] = None
    vary: Annotated[dict[str, Values], BeforeValidator(_table("vary"))] = Field(
        default_factory=dict)
    vary_together: Annotated[dict[str, Values], BeforeValidator(_table("vary_together"))] = (
        Field(default_factory=dict))
    fixed: Annotated[dict[str, Any], BeforeValidator(_table("set"))] = Field(
        default_factory=dict, alias="set")


def _as_problem(err: Mapping[str, Any]) -> InputError:
    field = ".".join(str(p) for p in err["loc"])
    if err["type"] == "sweep":
        return InputError(field, err["ctx"]["shown"], err["ctx"]["why"])
    value = err.get("input")
    if err["type"] == "extra_forbidden":
        return InputError(field, "[...]" if isinstance(value, dict) else value,
                          f"unknown sweep key; a sweep file has {', '.join(TOP_KEYS)}")
    return InputError(field, value, err["msg"])


def read_shape(raw: Mapping[str, Any]) -> tuple[SweepFile, list[InputError], bool]:
    """(the file's valid part, its shape problems, whether ``base`` is sound).

    Every entry with a problem is dropped and the rest validated again, so that the later
    passes still judge what is sound.
    """
    problems: list[InputError] = []
    data = dict(raw)
    base_ok = True
    while True:
        try:
            return SweepFile.model_validate(data), problems, base_ok
        except ValidationError as exc:
            for err in exc.errors():
                problems.append(_as_problem(err))
                top, *inner = err["loc"]
                base_ok = base_ok and top != "base"
                if inner and isinstance(data.get(top), dict):
                    data[top] = {k: v for k, v in data[top].items() if k != inner[0]}
                else:
                    data.pop(top, None)


def raw_tables(raw: Mapping[str, Any]) -> dict[str, dict]:
    """The ``[vary]``, ``[vary_together]`` and ``[set]`` tables as written (``{}`` if not a
    table)."""
    return {k: raw[k] if isinstance(raw.get(k), dict) else {}
            for k in ("vary", "vary_together", "set")}


def overlaps(tables: dict[str, dict]) -> list[InputError]:
    """A field in two tables: each field is varied, varied together or set, once."""
    vary, together, fixed = tables["vary"], tables["vary_together"], tables["set"]
    return ([InputError(f"set.{k}", fixed[k], "is also in [vary]; a field is either varied "
                        "or set") for k in vary.keys() & fixed.keys()]
            + [InputError(f"vary_together.{k}", together[k], "is also in [vary] or [set]; "
                          "a field appears once")
               for k in together.keys() & (vary.keys() | fixed.keys())])
