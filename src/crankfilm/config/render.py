"""Case text: the shipped baseline, and a resolved case written back as commented TOML
(``crankfilm case show``)."""

from __future__ import annotations

import dataclasses
import json
from importlib import resources

from crankfilm.config.fields import format_value
from crankfilm.config.schema import SECTIONS, Case

__all__ = ["BASELINE_NAME", "baseline_text", "case_to_text", "feed_tables", "field_lines"]

#: Name of the shipped baseline case (what ``load_case(None)`` loads).
BASELINE_NAME = "baseline"


def baseline_text() -> str:
    """The commented TOML text of the baseline case shipped with crankfilm."""
    return resources.files("crankfilm.config").joinpath("data/baseline.toml").read_text("utf-8")


def field_lines(obj: object) -> list[str]:
    """``field = value  # description`` lines of one section object, values in shown units."""
    lines = []
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if value is None:
            lines.append(f"# {f.name} = (not set)  # {f.metadata['doc']}")
            continue
        if f.metadata["kind"] == "feeds" and value.items:
            continue  # tables after the section's fields (feed_tables)
        lhs = f"{f.name} = {format_value(f.metadata, value)}"
        lines.append(f"{lhs:<40} # {f.metadata['doc']}")
    return lines


def feed_tables(section: str, obj: object) -> list[str]:
    """The ``[[section.feeds]]`` tables of a bearing's feeds list ([] for none)."""
    feeds = getattr(obj, "feeds", None)
    if feeds is None or not feeds.items:
        return []
    return [f"# {section}.feeds: {len(feeds.items)} oil feed(s)", *feeds.toml_lines(section)]


def case_to_text(case: Case) -> str:
    """The resolved case as TOML, values in readable units, one comment per field.

    The text loads back with :func:`crankfilm.config.load_case` to the same case (to 10
    significant digits).
    """
    lines = [f"# crankfilm case {case.name!r}, resolved (all defaults and overrides applied)",
             f"name = {json.dumps(case.name, ensure_ascii=False)}"]
    for section in SECTIONS:
        obj = getattr(case, section)
        for o in obj if section == "eccentric_masses" else [obj]:
            lines.append("")
            lines.append(f"[[{section}]]" if section == "eccentric_masses" else f"[{section}]")
            lines += field_lines(o)
            lines += feed_tables(section, o)
    return "\n".join(lines) + "\n"
