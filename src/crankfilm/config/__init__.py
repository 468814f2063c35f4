"""Configuration: the case schema, loading and ``--set``, cross-field rules, rendering.

May import :mod:`crankfilm.mechanism` (pure geometry for its rules) and the leaf modules;
never the films, the dynamics or anything above.

- :mod:`~crankfilm.config.schema`: the sections (frozen SI dataclasses) and their fields'
  metadata, validated by pydantic;
- :mod:`~crankfilm.config.rules`: the rules that tie fields together (geometry, shaft,
  sizes, gas and CoolProp);
- :mod:`~crankfilm.config.feeds`: a bearing's list of oil feeds (tables, the one-line
  text of ``--set`` and sweep files), as plain SI data;
- :mod:`~crankfilm.config.load`: TOML, ``--set`` overrides, :func:`load_case`;
- :mod:`~crankfilm.config.render`: the baseline text and ``case show``;
- :mod:`~crankfilm.config.tables`: the crank-angle CSV tables (pressure, loads);
- :mod:`~crankfilm.config.quantity`, :mod:`~crankfilm.config.limits`: the strict quantity
  grammar and the size limits.

The names this package exports are imported on first use (as in :mod:`crankfilm`): importing
one light module of it (``limits``, ``quantity``) does not build the case schema.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from crankfilm.config.load import apply_overrides, load_case, validate
    from crankfilm.config.render import BASELINE_NAME, baseline_text, case_to_text
    from crankfilm.config.rules import clearance_problem, feed_kind
    from crankfilm.config.schema import (
        SECTIONS,
        Bearing,
        Case,
        Crank,
        Crankshaft,
        EccentricMass,
        Gas,
        Numerics,
        Oil,
        Operating,
        Piston,
        Rod,
        field_check,
        field_table,
    )
    from crankfilm.constants import MAX_CLEARANCE_RATIO

#: Public name -> module that defines it.
_API = {
    **dict.fromkeys(("apply_overrides", "load_case", "validate"), "crankfilm.config.load"),
    **dict.fromkeys(("BASELINE_NAME", "baseline_text", "case_to_text"),
                    "crankfilm.config.render"),
    **dict.fromkeys(("clearance_problem", "feed_kind"), "crankfilm.config.rules"),
    **dict.fromkeys(("SECTIONS", "Bearing", "Case", "Crank", "Crankshaft", "EccentricMass",
                     "Gas", "Numerics", "Oil", "Operating", "Piston", "Rod", "field_check",
                     "field_table"), "crankfilm.config.schema"),
    "MAX_CLEARANCE_RATIO": "crankfilm.constants",
}

__all__ = [
    "BASELINE_NAME",
    "MAX_CLEARANCE_RATIO",
    "SECTIONS",
    "Bearing",
    "Case",
    "Crank",
    "Crankshaft",
    "EccentricMass",
    "Gas",
    "Numerics",
    "Oil",
    "Operating",
    "Piston",
    "Rod",
    "apply_overrides",
    "baseline_text",
    "case_to_text",
    "clearance_problem",
    "field_check",
    "feed_kind",
    "field_table",
    "load_case",
    "validate",
]


def __getattr__(name: str) -> Any:
    if name in _API:
        value = getattr(importlib.import_module(_API[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'crankfilm.config' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
