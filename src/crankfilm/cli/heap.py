"""The garbage collector during a command's computation."""

from __future__ import annotations

import gc
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["frozen_heap"]


@contextmanager
def frozen_heap() -> Iterator[None]:
    """Within, the collector leaves alone what existed on entry (``gc.freeze``).

    The objects the imports made live as long as the process; a run allocates many
    small ones, and every full collection would scan the imports' again (about half of
    the collector's time in a run). On exit they are handed back (``gc.unfreeze``), so a
    process that goes on (a notebook, the tests) collects them as before.
    """
    gc.freeze()
    try:
        yield
    finally:
        gc.unfreeze()
