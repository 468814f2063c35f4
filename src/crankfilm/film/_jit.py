"""The decorator of crankfilm's compiled kernels: numba's ``njit`` with one option added.

Every kernel is called from Python or from other kernels, never passed as a first-class
function value, so none needs numba's C-callable wrapper (``no_cfunc_wrapper``): leaving it
out makes every kernel's first compilation about a tenth shorter (one function less to
optimise and emit per kernel), and changes no generated arithmetic.
"""

from __future__ import annotations

from typing import Any

from numba import njit as _numba_njit

__all__ = ["njit"]


def njit(*args: Any, **options: Any) -> Any:
    """``numba.njit`` (same arguments) without the cfunc wrapper, unless asked for."""
    options.setdefault("no_cfunc_wrapper", True)
    return _numba_njit(*args, **options)
