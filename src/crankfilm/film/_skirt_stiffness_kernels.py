"""The position derivative of a Reynolds skirt film's loads in two compiled passes (numba).

Per accepted piston step: :func:`position_terms`, the derivatives of the conductances and
of the source per unit (e_t, e_b); then (the caller) the back-substitutions on the
solve's bordered factor (:func:`crankfilm.film._border_kernels.border_derivative`); then
:func:`derivative_loads`, the load integrals of the two derivative fields and the shear's
change through the gap itself. The back-substitutions stay a kernel of their own: numba
optimises every kernel together with the kernels it calls, so one kernel around all three
would compile the band solves a second time (about 1.2 CPU s more after an install).
The numpy twin is :func:`crankfilm.film._skirt_twin.position_loads_reference` (each part
in numpy, the derivative by scipy's sparse LU).
"""

from __future__ import annotations

import numpy as np

from crankfilm.film._jit import njit
from crankfilm.film._skirt_kernels import field_integrals, gap_shear


@njit(cache=True)
def position_terms(rough, h_tf, h_af, dcond_t, dcond_a, dgap_a, d2gap_n, shape_tf,
                    shape_af, shape_n, cos_n, width, dx, length, mu, v0, v1, v_p):
    """∂gt, ∂ga and ∂f_0 per unit (e_t, e_b): shapes (2, n_t, n_x + 1), (2, n_t, n_x),
    (2, n_t, n_x + 1), in the problem's units.

    Rough: the Patir–Cheng conductances' slopes and the source's Couette wedge (face
    differences of the Couette gap) and squeeze (d²h_T/dh²); smooth: 3 h² ∂h/∂e and the
    Couette wedge of the tilt, ``±6 μ V_p cos θ / L``."""
    nt, nn = shape_n.shape[1], shape_n.shape[2]
    dgt = np.empty((2, nt, nn))
    dga = np.empty((2, nt, nn - 1))
    df = np.zeros((2, nt, nn))
    ct = 1.0 / width**2
    ca = 1.0 / dx**2
    wedge = 6.0 * mu * v_p
    for k in range(2):
        for i in range(nt):
            for j in range(nn):
                if rough:
                    dgt[k, i, j] = (dcond_t[i, j] * ct) * shape_tf[k, i, j]
                else:
                    dgt[k, i, j] = 3.0 * h_tf[i, j] ** 2 * shape_tf[k, i, j] / width**2
            for j in range(nn - 1):
                if rough:
                    dga[k, i, j] = (dcond_a[i, j] * ca) * shape_af[k, i, j]
                else:
                    dga[k, i, j] = 3.0 * h_af[i, j] ** 2 * shape_af[k, i, j] / dx**2
            if not rough:
                c = wedge / length * cos_n[i]
                for j in range(nn):
                    df[k, i, j] = c if k == 0 else -c
                continue
            for j in range(nn):
                rate = v0 * shape_n[0, i, j] + v1 * shape_n[1, i, j]
                couette = 0.0
                if 0 < j < nn - 1:
                    couette = wedge * ((dgap_a[i, j] * shape_af[k, i, j]
                                        - dgap_a[i, j - 1] * shape_af[k, i, j - 1]) / dx)
                df[k, i, j] = couette + (12.0 * mu * d2gap_n[i, j] * rate) * shape_n[k, i, j]
    return dgt, dga, df


@njit(cache=True)
def derivative_loads(dp, p, rough, h, dshear, dlever, lever, shape_n, x, cos_n, dx, a_g, R,
                     dth, mu, v_p):
    """∂(F_h, M_h + M_f)/∂(e_t, e_b) (2, 2) and ∂F_f,X/∂(e_t, e_b) (2,) of a Reynolds skirt
    film from its pressure ``p`` and its derivative fields ``dp`` (2, n_t, n_x + 1), on
    its cavitation set, asperities excluded [N/m, N; N/m]."""
    ints = field_integrals(dp, lever, x, dx, a_g, R, dth, cos_n)
    gs = gap_shear(p, np.ones(p.shape), h, dshear, dlever, rough, shape_n, dx, R, dth, cos_n,
                   mu, v_p)
    stiffness = np.empty((2, 2))
    friction_q = np.empty(2)
    for k in range(2):
        stiffness[0, k] = ints[0, k]
        stiffness[1, k] = ints[1, k] + gs[1, k]
        friction_q[k] = ints[2, k] + gs[0, k]
    return stiffness, friction_q
