"""One per-step recorder for every revolution loop (piston, crankshaft, single journal)."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["Recorder"]


class Recorder:
    """Per-step outputs of a revolution, stacked with the step axis first.

    Each :meth:`record` gives the values of one step by name; the first call fixes each
    name's shape and dtype and allocates its (steps, ...) array.

    Parameters
    ----------
    steps
        Steps of the revolution.
    """

    def __init__(self, steps: int) -> None:
        self.steps = steps
        self.arrays: dict[str, np.ndarray] = {}

    def record(self, k: int, values: Mapping[str, ArrayLike]) -> None:
        """Store step ``k``'s ``values``."""
        for name, v in values.items():
            a = self.arrays.get(name)
            if a is None:
                v = np.asarray(v)
                a = self.arrays[name] = np.empty((self.steps, *v.shape), dtype=v.dtype)
            a[k] = v
