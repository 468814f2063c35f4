"""What a judged finding of the paper is (:class:`Finding`), what it reads of a finished
study (:class:`StudyResult`), and the orbit measures the findings judge."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
import pandas as pd
import xarray as xr

from crankfilm.constants import BEARING_MODELS
from crankfilm.units import to_um

__all__ = ["BEARINGS", "Finding", "StudyResult", "orbit_size", "piston_swing"]

#: The two journal bearings, as the study tables name them.
BEARINGS = ("main_bearing", "sub_bearing")


class StudyResult(Protocol):
    """What a finding reads of a finished study
    (:class:`crankfilm.studies.reproduce.StudyResult` provides it)."""

    table: pd.DataFrame

    def field(self) -> str | None:
        """The dotted name of the study's varied field (None: the baseline alone)."""

    def rows(self, model: str) -> pd.DataFrame:
        """Ok rows of one model, sorted along the varied field."""

    def dataset(self, case_id: str) -> xr.Dataset:
        """The result dataset of one case."""

    def labels(self, model: str) -> list[str]:
        """The figures' labels of the ok points of one model."""


@dataclass(frozen=True)
class Finding:
    """One finding of the paper beside our result.

    Attributes
    ----------
    text : str
        The paper's statement, in short (the same text under every cavitation model).
    ours : str
        What our runs give, with the numbers.
    holds : bool
    models : tuple of str
        The bearing models whose runs it reads.
    quote : str
        The paper's own words for it, with the section they are in.
    criterion : str
        The test it is judged by, in words and as a number.
    margin : str
        What was measured against the test's threshold.
    reason : str
        Why it does not hold, as the data show it ("" when it holds).
    """

    text: str
    ours: str
    holds: bool
    models: tuple[str, ...] = BEARING_MODELS
    quote: str = ""
    criterion: str = ""
    margin: str = ""
    reason: str = ""


def orbit_size(ds: xr.Dataset, name: str) -> float:
    """Largest journal-centre offset of bearing ``name`` (``main_bearing``, ``sub_bearing``)
    over the cycle [fraction of clearance]."""
    b = name.removesuffix("_bearing")
    c = float(ds["bearing_clearance"].sel(bearing=b))
    centre = ds["eccentricity"].sel(bearing=b, location="centre")
    return float(np.hypot(centre.sel(axis="x").values, centre.sel(axis="y").values).max() / c)


def piston_swing(ds: xr.Dataset) -> float:
    """Peak-to-peak lateral motion of the piston top and bottom over the cycle [µm]."""
    off = ds["piston_offset"]
    return to_um(max(float(np.ptp(off.sel(skirt_point="top").values)),
                     float(np.ptp(off.sel(skirt_point="bottom").values))))
