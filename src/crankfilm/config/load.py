"""Loading a case: TOML in, ``--set`` overrides, validation, a frozen SI :class:`Case` out.

Validation runs before any work and collects every problem into one
:class:`~crankfilm.errors.CaseError`, each line ``section.field = value: why`` with the
value as the user wrote it: first pydantic's per-field validation
(:func:`~crankfilm.config.schema.case_adapter`, its errors put in our words by
:func:`crankfilm.config.fields.why`), then the rules that tie fields together
(:mod:`crankfilm.config.rules`), on the fields that passed.
"""

from __future__ import annotations

import dataclasses
import tomllib
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from crankfilm.config import rules
from crankfilm.config.fields import si_text, validate_field, why
from crankfilm.config.render import BASELINE_NAME, baseline_text
from crankfilm.config.schema import SECTIONS, Case, case_adapter
from crankfilm.errors import CaseError, InputError
from crankfilm.textfiles import read_text

__all__ = ["apply_overrides", "load_case", "validate"]


def _read_raw(path: str | Path | None) -> tuple[dict, str, Path | None]:
    if path is None:
        text, name, base = baseline_text(), BASELINE_NAME, None
    else:
        p = Path(path)
        text, name, base = read_text(p, "CASE", "case file"), p.stem, p.resolve().parent
    try:
        return tomllib.loads(text), name, base
    except tomllib.TOMLDecodeError as exc:
        raise InputError("CASE", str(path or BASELINE_NAME), f"not valid TOML: {exc}") from None
    except RecursionError:  # tomllib recurses once per level of nested arrays or tables
        raise InputError("CASE", str(path), "not valid TOML for a case: nested too deeply"
                         ) from None


def _fields(section: str) -> dict[str, dataclasses.Field]:
    return {f.name: f for f in dataclasses.fields(SECTIONS[section])}


def _mass_entry(raw: dict, label: str) -> dict | None:
    entries = raw.get("eccentric_masses", [])
    return next((e for i, e in enumerate(entries)
                 if isinstance(e, dict) and label in (e.get("name"), str(i))), None)


def _set_one(raw: dict, item: str) -> InputError | None:
    """Write one ``section.field=value`` text into the raw TOML dict, or say why not."""
    key, sep, value = item.partition("=")
    key, value = key.strip(), value.strip()
    parts = key.split(".")
    if not sep or len(parts) not in (2, 3) or not all(parts):
        return InputError("--set", item, 'expected section.field=value, e.g. '
                          '"piston.clearance=5 um"')
    section = parts[0]
    if section not in SECTIONS or (len(parts) == 3) != (section == "eccentric_masses"):
        return InputError("--set", item, f"unknown section {section!r}; expected "
                          f"{', '.join(SECTIONS)} (eccentric masses as "
                          "eccentric_masses.NAME.field)")
    name, spec = parts[-1], _fields(section)
    if name not in spec:
        return InputError(key, value, f"unknown field; {section} has {', '.join(spec)}")
    if spec[name].metadata["kind"] == "path" and value:
        value = str(Path(value).expanduser().resolve())  # relative to where --set was typed
    if section == "eccentric_masses":
        target = _mass_entry(raw, parts[1])
        if target is None:
            known = [e.get("name") for e in raw.get(section, []) if isinstance(e, dict)]
            return InputError(key, value, f"no eccentric mass {parts[1]!r}; have "
                              f"{', '.join(map(str, known)) or 'none'}")
        target[name] = value
    elif isinstance(table := raw.setdefault(section, {}), dict):
        table[name] = value
    return None


def _mass_label(i: int, entry: Any) -> str:
    name = entry.get("name") if isinstance(entry, dict) else None
    if isinstance(name, str) and name.strip() and "." not in name:
        return f"eccentric_masses.{name}"
    return f"eccentric_masses.{i}"


def _problem(err: dict[str, Any], raw: dict) -> InputError:
    """One pydantic error of the raw case ``raw`` as ``section.field = value: why``."""
    loc, kind = err["loc"], err["type"]
    head = str(loc[0])
    if head == "name":
        return InputError("name", raw.get("name"), "must be non-empty text")
    if head not in SECTIONS:
        value = raw.get(head)
        return InputError(head, "[...]" if isinstance(value, dict) else value,
                          f"unknown section; expected {', '.join(SECTIONS)}")
    if head == "eccentric_masses":
        if len(loc) == 1:
            return InputError(head, raw[head], "must be [[eccentric_masses]] tables")
        table = raw[head][loc[1]]
        prefix, rest = _mass_label(loc[1], table), loc[2:]
    else:
        table, prefix, rest = raw.get(head), head, loc[1:]
    if not rest:
        if kind == "missing":
            return InputError(prefix, "<missing>", "required section")
        return InputError(prefix, table, "must be a table of fields")
    name, spec = str(rest[0]), _fields(head)
    where = f"{prefix}.{name}"
    if name not in spec:
        return InputError(where, table[name], f"unknown field; {head} has {', '.join(spec)}")
    md = spec[name].metadata
    if kind == "missing":
        hint = f" [{md['show']}]" if md["show"] else ""
        return InputError(where, "<missing>", f"required: {md['doc']}{hint}")
    ctx = err.get("ctx") or {}
    shown = ctx.get("shown")
    return InputError(where + ctx.get("at", ""), table[name] if shown is None else shown,
                      why(md, err))


def _problems(exc: ValidationError, raw: dict) -> list[InputError]:
    """Every field's first problem, in the order pydantic found them."""
    found: dict[str, InputError] = {}
    for err in exc.errors():
        p = _problem(err, raw)
        found.setdefault(p.field, p)
    return list(found.values())


def _partial_values(raw: dict, bad: set[str], context: dict) -> dict[str, Any]:
    """SI values of the fields that passed, for the rules (when some did not)."""
    values: dict[str, Any] = {}
    for section, cls in SECTIONS.items():
        table = raw.get(section, {})
        if section == "eccentric_masses":
            entries = table if isinstance(table, list) else []
            values[section] = [{"name": e.get("name")} if isinstance(e, dict) and
                               isinstance(e.get("name"), str) else {} for e in entries]
            continue
        values[section] = vals = {}
        if not isinstance(table, dict) or section in bad:
            continue
        for f in dataclasses.fields(cls):
            if f"{section}.{f.name}" in bad:
                continue
            if f.name in table:
                vals[f.name] = validate_field(f.metadata, table[f.name], context)
            elif f.default is not dataclasses.MISSING:
                vals[f.name] = f.default
    return values


def _case_values(case: Case) -> dict[str, Any]:
    values: dict[str, Any] = {}
    for section in SECTIONS:
        obj = getattr(case, section)
        items = obj if section == "eccentric_masses" else [obj]
        tables = [{f.name: getattr(o, f.name) for f in dataclasses.fields(o)} for o in items]
        values[section] = tables if section == "eccentric_masses" else tables[0]
    return values


def _shown(raw: dict) -> dict[str, str]:
    """Dotted field -> the value as written, for every field the raw case has."""
    shown = {}
    for section in SECTIONS:
        table = raw.get(section)
        if section == "eccentric_masses":
            tables = [(_mass_label(i, e), e) for i, e in enumerate(table or [])]
        else:
            tables = [(section, table)]
        for prefix, t in tables:
            for k, v in (t.items() if isinstance(t, dict) else ()):
                shown[f"{prefix}.{k}"] = str(v)
            feeds = t.get("feeds") if isinstance(t, dict) else None
            for i, f in enumerate(feeds if isinstance(feeds, list) else ()):
                for k, v in (f.items() if isinstance(f, dict) else ()):
                    shown[f"{prefix}.feeds[{i}].{k}"] = str(v)
    return shown


def _from_raw(raw: dict, overrides: Iterable[str], name: str, base_dir: Path | None) -> Case:
    problems = [p for item in overrides if (p := _set_one(raw, item)) is not None]
    raw.setdefault("name", name)
    context = {"base_dir": base_dir}
    case = None
    try:
        case = case_adapter().validate_python(raw, context=context)
    except ValidationError as exc:
        problems += _problems(exc, raw)
    # a problem at main_bearing.feeds[1].width is one of the field main_bearing.feeds
    bad = {f for p in problems for f in (p.field, p.field.split("[")[0])}
    values = _case_values(case) if case is not None else _partial_values(raw, bad, context)
    problems += rules.check(values, bad, _shown(raw))
    if problems:
        shown_name = raw["name"] if "name" not in bad else name
        raise CaseError(problems, shown_name)
    return case


def load_case(path: str | Path | None = None, overrides: Iterable[str] | None = ()) -> Case:
    """Read, override and validate a case file.

    Parameters
    ----------
    path
        TOML case file; None loads the shipped baseline. A relative ``gas.table`` path is
        taken relative to the case file.
    overrides
        ``section.field=value`` texts applied before validation, e.g.
        ``"piston.clearance=5 um"`` or ``"eccentric_masses.balancer.angle=170 deg"``;
        None for none.

    Returns
    -------
    Case
        The validated case in SI units.

    Raises
    ------
    CaseError
        Listing every problem, one ``section.field = value: why`` per line.
    InputError
        If the file is missing or is not TOML.
    """
    raw, name, base = _read_raw(path)
    return _from_raw(raw, overrides or (), name, base)


def _to_raw(case: Case) -> dict:
    """``case`` in raw form, every value as exact SI text."""
    raw: dict[str, Any] = {"name": case.name}
    for section in SECTIONS:
        obj = getattr(case, section)
        items = obj if section == "eccentric_masses" else [obj]
        tables = [{f.name: si_text(f.metadata, v) for f in dataclasses.fields(o)
                   if (v := getattr(o, f.name)) is not None} for o in items]
        raw[section] = tables if section == "eccentric_masses" else tables[0]
    return raw


def apply_overrides(case: Case, overrides: Iterable[str]) -> Case:
    """A copy of ``case`` with ``section.field=value`` overrides applied and validated.

    Parameters
    ----------
    case
        Starting case.
    overrides
        Texts as for :func:`load_case`, e.g. ``["oil.viscosity=8 mPa*s"]``.

    Raises
    ------
    CaseError
        If an override is malformed or the result breaks a rule.
    """
    return _from_raw(_to_raw(case), overrides, case.name, None)


def validate(case: Case) -> None:
    """Check a :class:`Case` built in code against every rule of the case files.

    Raises
    ------
    CaseError
        Listing every problem.
    """
    _from_raw(_to_raw(case), (), case.name, None)
