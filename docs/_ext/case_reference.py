"""The case-file reference, generated from the case schema (one row per field).

:func:`field_rows` is the only place that reads the schema; the page layout is in
:func:`markdown`.
"""

from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass

from crankfilm.config import case as schema

_PROBES = (1e300, -1e300)  # values outside every range: the validator then states it


@dataclass(frozen=True)
class FieldRow:
    """One case-file field as the reference shows it."""

    section: str
    name: str
    description: str
    unit: str
    default: str
    allowed: str
    source: str


def _allowed(meta: dict) -> str:
    """The allowed values, in the validator's own words."""
    check = meta.get("check")
    if check is None:
        return "a file path (relative to the case file)"
    whys = []
    probes = {"grid": ((1, 1), (9, 9)), "text": ("",), "int": _PROBES}.get(meta["kind"],
                                                                         _PROBES)
    for v in probes:
        try:
            why = check(v)
        except TypeError:
            why = None
        if why and why not in whys:
            whys.append(why)
    # "must be in [1, 500] mm" says more than "must be positive": keep the range alone
    ranges = [w for w in whys if w.startswith("must be in")]
    whys = ranges or whys
    text = "; ".join(w.removesuffix(" (physical range)") for w in whys) or "any"
    return text.removeprefix("must be in ").replace("must be at least ", "≥ ")


def _baseline_lines() -> dict[tuple[str, str], tuple[str, str]]:
    """``(section, field) -> (value text, comment)`` of the shipped baseline case."""
    out: dict[tuple[str, str], tuple[str, str]] = {}
    section, last = "", None
    for line in schema.baseline_text().splitlines():
        cont = re.match(r"\s{20,}#\s*(.*)$", line)  # a comment continued on its own line
        if cont and last is not None:
            value, comment = out[last]
            out[last] = (value, f"{comment} {cont.group(1).strip()}")
            continue
        head = re.match(r"\s*\[\[?([a-z_]+)\]?\]", line)
        if head:
            section = head.group(1)
            continue
        m = re.match(r"\s*([a-z_]+)\s*=\s*(\"[^\"]*\"|[^#\s]+)\s*(?:#\s*(.*))?$", line)
        if m and (section, m.group(1)) not in out:
            last = (section, m.group(1))
            out[last] = (m.group(2).strip('"'), (m.group(3) or "").strip())
    return out


def _source(comment: str, section: str) -> str:
    if not comment:
        return "not set in the baseline"
    if section == "numerics":
        return "solver setting"
    word = comment.split(" ", 1)[0].rstrip(":,")
    return comment if word in ("paper", "representative") else "representative"


def field_rows() -> list[FieldRow]:
    """Every field of every section, in file order."""
    base = _baseline_lines()
    rows = []
    for section, cls in schema.SECTIONS.items():
        for f in dataclasses.fields(cls):
            meta = f.metadata
            value, comment = base.get((section, f.name), ("", ""))
            if f.default is not dataclasses.MISSING:
                default = "baseline value" if f.default is None else _show(f.default, meta)
            else:
                default = "required"
            if value:
                default += f" (baseline: `{value}`)" if default != "required" else (
                    f"; baseline `{value}`")
            rows.append(FieldRow(section, f.name, meta.get("doc", ""),
                                 _unit(meta),
                                 default, _allowed(meta), _source(comment, section)))
    return rows


def _unit(meta: dict) -> str:
    if meta.get("kind") == "quantity":
        return meta.get("show") or "–"
    return {"grid": "nodes", "int": "–", "text": "text", "path": "path"}[meta["kind"]]


def _show(v, meta) -> str:
    if meta.get("kind") == "grid":
        return f"`{v[0]}x{v[1]}`"
    if isinstance(v, float) and meta.get("show"):
        from crankfilm.units import registry

        shown = registry().Quantity(v, meta["unit"]).to(meta["show"]).magnitude
        return f"`{shown:g} {meta['show']}`"
    return f"`{v}`"


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def markdown() -> str:
    """The field tables of the case-file reference page, one table per section."""
    rows = field_rows()
    out = []
    for section in schema.SECTIONS:
        head = f"[[{section}]]" if section == "eccentric_masses" else f"[{section}]"
        out += [f"### `{head}`", "",
                "| field | meaning | unit | default | allowed | source |",
                "|---|---|---|---|---|---|"]
        for r in (r for r in rows if r.section == section):
            out.append("| " + " | ".join(_cell(c) for c in (
                f"`{r.name}`", r.description, r.unit, r.default, r.allowed, r.source)) + " |")
        out.append("")
    return "\n".join(out)
