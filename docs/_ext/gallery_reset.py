"""What sphinx-gallery resets before each example, beside matplotlib's state.

The examples run two at a time, each in one of joblib's ``loky`` worker processes. Such
a worker's multiprocessing start method is ``loky``, which a process it starts (the Dask
workers of the clearance-sweep example, crankfilm's local pool) inherits and cannot
resolve; the standard ``spawn`` can.
"""

from __future__ import annotations

import multiprocessing


def spawn_children(gallery_conf, fname) -> None:
    """Give the example's own child processes the standard ``spawn`` start method."""
    if multiprocessing.get_start_method(allow_none=True) not in \
            multiprocessing.get_all_start_methods():
        multiprocessing.set_start_method("spawn", force=True)
