"""The case-file reference, generated from the case schema (:func:`crankfilm.config.field_table`).

:func:`markdown` lays out the schema's own rows; the only addition is each required
field's value in the shipped baseline (from :func:`crankfilm.config.load_case`).
"""

from __future__ import annotations

import dataclasses

from crankfilm.config import field_table, load_case
from crankfilm.config.fields import format_value
from crankfilm.config.schema import SECTIONS


def _baseline_values() -> dict[tuple[str, str], str]:
    """``(section, field) -> value as written in a file`` of the baseline (first eccentric
    mass for the ``eccentric_masses`` fields)."""
    case = load_case(None)
    out = {}
    for section in SECTIONS:
        obj = getattr(case, section)
        obj = obj[0] if section == "eccentric_masses" else obj
        for f in dataclasses.fields(obj):
            value = getattr(obj, f.name)
            out[section, f.name] = "" if value is None else format_value(f.metadata, value)
    return out


def _cell(text: str) -> str:
    return str(text).replace("|", "\\|")


def markdown() -> str:
    """One table per case section: field, meaning, unit, default, allowed range, source."""
    baseline = _baseline_values()
    out = []
    for section in SECTIONS:
        head = f"[[{section}]]" if section == "eccentric_masses" else f"[{section}]"
        out += [f"### `{head}`", "",
                "| field | meaning | unit | default | allowed | source |",
                "|---|---|---|---|---|---|"]
        for r in (r for r in field_table() if r["section"] == section):
            if r["default"]:
                default = f"`{r['default']}`"
            else:
                value = baseline[section, r["field"]]
                default = f"required (baseline: `{value}`)" if value else "not set"
            out.append("| " + " | ".join(_cell(c) for c in (
                f"`{r['field']}`", r["description"], r["show"] or "–", default, r["range"],
                r["source"] or "–")) + " |")
        out.append("")
    return "\n".join(out)
