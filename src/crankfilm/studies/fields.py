"""Case fields as a sweep names them: ``section.field`` (``eccentric_masses.NAME.field``).

What a sweep may vary or set, the ``section.field=value`` override text of an entry, a
field's value in a resolved case and its SI unit.
"""

from __future__ import annotations

import dataclasses
import tomllib
from pathlib import Path
from typing import Any

from crankfilm.config import SECTIONS, Case
from crankfilm.errors import InputError

__all__ = ["field_unit", "field_value", "key_problem", "mass_names", "override", "value_text"]


def value_text(value: Any) -> str:
    """A TOML scalar as the right-hand side of a ``section.field=value`` override."""
    return repr(value) if isinstance(value, float) else str(value)


def _spec(key: str) -> dataclasses.Field:
    parts = key.split(".")
    return next(f for f in dataclasses.fields(SECTIONS[parts[0]]) if f.name == parts[-1])


def override(key: str, value: Any, base_dir: Path | None) -> str:
    """The ``section.field=value`` text of a sweep entry; file paths relative to the sweep."""
    text = value_text(value)
    if _spec(key).metadata.get("kind") == "path" and base_dir is not None and text.strip():
        p = Path(text).expanduser()
        text = str(p if p.is_absolute() else (base_dir / p).resolve())
    return f"{key}={text}"


def key_problem(key: str, masses: list[str]) -> str | None:
    """Why ``key`` is not a case field a sweep may set, or None if it is one.

    ``masses`` are the names of the base case's eccentric masses.
    """
    parts = key.split(".")
    section = parts[0]
    if section not in SECTIONS:
        return (f"not a case field: unknown section {section!r}; sections are "
                f"{', '.join(SECTIONS)}")
    if section == "eccentric_masses":
        if len(parts) != 3:
            return "eccentric masses are set as eccentric_masses.NAME.field"
        if parts[1] not in masses and not (parts[1].isdigit() and int(parts[1]) < len(masses)):
            return (f"no eccentric mass {parts[1]!r} in the base case; it has "
                    f"{', '.join(masses) or 'none'}")
    elif len(parts) != 2 or not all(parts):
        return "expected a dotted case field, section.field (e.g. main_bearing.clearance)"
    fields = [f.name for f in dataclasses.fields(SECTIONS[section])]
    if parts[-1] not in fields:
        return f"not a case field; {section} has {', '.join(fields)}"
    if key == "numerics.bearing_model":
        return 'name the models in bearing_models = ["finite", "short"] instead'
    return None


def field_value(case: Case, key: str) -> Any:
    """The value of the dotted case field ``key`` in ``case``: SI float, int or text."""
    parts = key.split(".")
    obj: Any = getattr(case, parts[0])
    if parts[0] == "eccentric_masses":
        obj = next((m for i, m in enumerate(obj) if parts[1] in (m.name, str(i))))
    v = getattr(obj, parts[-1])
    if isinstance(v, tuple):
        return "x".join(str(x) for x in v)
    if v is None or isinstance(v, Path):
        return "" if v is None else str(v)
    return v if isinstance(v, int | float | str) else str(v)  # a feeds list: its text


def field_unit(key: str) -> str:
    """SI unit of the dotted case field ``key`` ("" when dimensionless or not a quantity)."""
    f = _spec(key)
    return f.metadata.get("unit", "") if f.metadata.get("kind") == "quantity" else ""


def mass_names(base_path: Path | None, problems: list[InputError]) -> list[str] | None:
    """Names of the base case's eccentric masses, from its raw TOML (None if unreadable,
    with the reason added to ``problems``)."""
    from crankfilm.config import baseline_text
    from crankfilm.textfiles import read_text

    try:
        text = baseline_text() if base_path is None else read_text(base_path, "base",
                                                                   "case file")
        raw = tomllib.loads(text)
    except InputError as exc:
        problems.append(exc)
        return None
    except (tomllib.TOMLDecodeError, RecursionError) as exc:
        problems.append(InputError("base", str(base_path), "not a readable case file: "
                                   f"{exc or 'nested too deeply'}"))
        return None
    entries = raw.get("eccentric_masses", [])
    return [str(e.get("name")) for e in entries if isinstance(e, dict)] if isinstance(
        entries, list) else []
