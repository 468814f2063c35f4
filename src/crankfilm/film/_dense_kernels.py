"""A small dense solve for compiled kernels: LAPACK ``dgesv`` called by name (numba).

``np.linalg.solve`` inside a kernel compiles numba's general implementation (layout
dispatch, 1-d/2-d right-hand sides, shape checks whose messages format the shapes): about
a tenth of the first compilation of :func:`crankfilm.film._border_kernels.border_solve`
and of every kernel that inlines it. :func:`dense_solve` calls the routine that
``np.linalg.solve`` ends in, SciPy's ``dgesv`` (``scipy.linalg.cython_lapack``), on the
same column-major copies, so its result is the same to the bit, for a fraction of the
compilation. The routine is registered with LLVM under a name of ours at import, so the
compiled code refers to it by name and numba's on-disk cache keeps it.
"""

from __future__ import annotations

import numpy as np
from llvmlite import binding
from numba import types
from numba.extending import get_cython_function_address

from crankfilm.film._jit import njit

_SYMBOL = "crankfilm_dgesv"
binding.add_symbol(_SYMBOL, get_cython_function_address("scipy.linalg.cython_lapack", "dgesv"))

_INT = types.CPointer(types.int32)
_REAL = types.CPointer(types.float64)
#: ``dgesv(n, nrhs, a, lda, ipiv, b, ldb, info)``, Fortran: every argument by pointer.
_dgesv = types.ExternalFunction(_SYMBOL, types.void(_INT, _INT, _REAL, _INT, _INT, _REAL,
                                                    _INT, _INT))


@njit(cache=True)
def dense_solve(a, b):
    """``np.linalg.solve(a, b)`` for a square ``a`` (m, m) and ``b`` (m, nrhs), float64.

    The same LAPACK call on the same copies as numba's ``np.linalg.solve``, so the same
    bits, and the same errors: ``LinAlgError`` for non-finite entries or a singular ``a``.

    Parameters
    ----------
    a : ndarray, shape (m, m)
        Matrix [any unit], not modified.
    b : ndarray, shape (m, nrhs)
        Right-hand sides [unit of ``a`` times that of the solution], not modified.

    Returns
    -------
    x : ndarray, shape (m, nrhs), Fortran order
        The solution.
    """
    m = a.shape[0]
    nrhs = b.shape[1]
    if a.shape[1] != m or b.shape[0] != m:
        raise np.linalg.LinAlgError("Incompatible array sizes, system is not dimensionally "
                                    "valid.")
    acpy = np.empty((m, m)).T  # Fortran order, as LAPACK reads it
    x = np.empty((nrhs, m)).T
    finite = True
    for j in range(m):
        for i in range(m):
            acpy[i, j] = a[i, j]
            finite &= np.isfinite(a[i, j])
    for j in range(nrhs):
        for i in range(m):
            x[i, j] = b[i, j]
            finite &= np.isfinite(b[i, j])
    if not finite:
        raise np.linalg.LinAlgError("Array must not contain infs or NaNs.")
    if m == 0:
        return x
    ints = np.empty(3, dtype=np.int32)  # n (= lda = ldb), nrhs, info
    ints[0], ints[1], ints[2] = m, nrhs, 0
    ipiv = np.empty(m, dtype=np.int32)
    _dgesv(ints[0:].ctypes, ints[1:].ctypes, acpy.ctypes, ints[0:].ctypes, ipiv.ctypes,
           x.ctypes, ints[0:].ctypes, ints[2:].ctypes)
    if ints[2] != 0:
        # info < 0 (an illegal argument) cannot happen with the sizes above
        raise np.linalg.LinAlgError("Matrix is singular to machine precision.")
    return x
