"""The nodal resultants of pressure fields on a journal grid (compiled), shared by the
finite film's loads and the short film's kernel."""

from __future__ import annotations

import numpy as np

from crankfilm.film._jit import njit


@njit(cache=True)
def resultant_sums(p, cos, sin, wz, z):
    """Σ over the nodes of (-p cos θ, -p sin θ, ζ p sin θ, -ζ p cos θ) w_ζ, per field."""
    n_f, n_t, n_z = p.shape
    out = np.zeros((n_f, 4))
    for k in range(n_f):
        for i in range(n_t):
            col = 0.0
            colz = 0.0
            for j in range(n_z):
                v = p[k, i, j] * wz[j]
                col += v
                colz += v * z[j]
            out[k, 0] -= col * cos[i]
            out[k, 1] -= col * sin[i]
            out[k, 2] += colz * sin[i]
            out[k, 3] -= colz * cos[i]
    return out
