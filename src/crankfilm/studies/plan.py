"""What a study is: the fields it varies, the films it runs under, the figures it feeds.

A leaf of :mod:`crankfilm.studies`' reproduction: :mod:`~crankfilm.studies.reproduce`
(the paper's studies), :mod:`~crankfilm.studies.cavitation` (the same under other
cavitation conditions) and :mod:`~crankfilm.studies.mixed` (mixed lubrication) build
their plans from it.
"""

from __future__ import annotations

from dataclasses import dataclass

from crankfilm.constants import BEARING_MODELS

__all__ = ["Study"]


@dataclass(frozen=True)
class Study:
    """One study: what varies, and the figures it feeds.

    ``cavitation`` (None: the baseline's) and ``bearing_models`` set the films it runs
    under (the cavitation comparison of :mod:`crankfilm.studies.cavitation`);
    ``piston_cavitation`` the skirt's under ``cavitation`` (None: the baseline's, so that
    every bearing condition sees the same piston). ``mixed`` marks the mixed-lubrication
    studies, which the paper's findings and Table 2 leave out.
    """

    key: str
    title: str
    figures: tuple[str, ...]
    vary: dict
    vary_together: dict | None = None
    cavitation: str | None = None
    bearing_models: tuple[str, ...] = BEARING_MODELS
    piston_cavitation: str | None = None
    mixed: bool = False
