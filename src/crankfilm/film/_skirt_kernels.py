"""Compiled kernels of the skirt film (numba): its gaps, rough-film coefficients and
Reynolds problem, load integrals, edge flows, contact loads and the shear through the gap,
each in one pass over the grid.

The numpy twins, kept as the reference of the tests, are in
:mod:`crankfilm.film._skirt_twin` (``rough_film_reference``, ``skirt_loads_reference``,
``contact_loads_reference``) and :mod:`crankfilm.film.skirt_geometry`
(``geometry_reference``, ``field_integrals_reference``, ``shear_through_gap_reference``).
"""

from __future__ import annotations

import numpy as np

from crankfilm.film._jit import njit
from crankfilm.film.rough._asperity_kernels import gt_fast
from crankfilm.film.rough._factor_kernels import (
    mean_gap,
    phi_f_far,
    phi_fp,
    phi_x,
    shear_flow,
    shear_table,
)

#: Rows of the node block of :func:`rough_film`.
(N_GAP, N_DGAP, N_D2GAP, N_SHEAR, N_DSHEAR, N_DLEVER, N_PC, N_DPC, N_LEVER,
 N_F) = range(10)
#: Rows of its θ-face block (T) and axial-face block (A).
T_PHI, T_DPHI, T_COND, T_DCOND, T_G = range(5)
A_PHI, A_DPHI, A_COND, A_DCOND, A_GAP, A_DGAP, A_G = range(7)


@njit(cache=True)
def _shear_point(H, tab, step, fp_rows, series):
    """(φ_f + φ_fs, its slope, φ_fp, its slope) at ``H ≥ 0``: the table below 40, the
    exact factors above (Φ_fs = 0 beyond H = 7)."""
    if H < 40.0:
        return shear_table(H, tab, step)
    f, df = phi_f_far(H, series)
    fp, dfp = phi_fp(H, fp_rows)
    return f, df, fp, dfp


@njit(cache=True)
def _faces(ha, sigma, rows, sf_rows, vr, scale, A, axial):
    """θ-face (block T) or axial-face (block A) coefficients: φ, dφ/dh, φ h_T³, its
    slope, the conductance and, on the axial faces, the Couette gap h_T + σ φ_s and its
    slope (``scale``: 1/(R Δθ)² or 1/Δx′²)."""
    nt, nf = ha.shape
    for i in range(nt):
        for j in range(nf):
            H = ha[i, j] / sigma
            phi, dphi = phi_x(H, rows)
            g, dg, _ = mean_gap(H)
            hT = sigma * g
            A[0, i, j] = phi
            A[1, i, j] = dphi / sigma
            A[2, i, j] = phi * hT**3
            A[3, i, j] = dphi / sigma * hT**3 + 3.0 * phi * hT**2 * dg
            if axial:
                gap, dgap = sigma * g, dg
                if vr != 0.0:
                    fs, dfs = shear_flow(H, sf_rows)
                    gap, dgap = gap + sigma * vr * fs, dgap + vr * dfs
                A[A_GAP, i, j] = gap
                A[A_DGAP, i, j] = dgap
                A[A_G, i, j] = A[2, i, j] * scale
            else:
                A[T_G, i, j] = A[2, i, j] * scale


@njit(cache=True)
def rough_film(h, h_tf, h_af, shape_n, sigma, px, py, sf, vr, fp_rows, tab, step, series,
               contact, gt_tab, gl_x, gl_w, span, h_zero, width, dx, mu, v0, v1, v_p):
    """The rough skirt film's coefficients and Reynolds problem of one geometry.

    Returns the node block N (12, n_t, n_x + 1) (rows ``N_*``, the three source fields
    from ``N_F``), the θ-face block T (5, n_t, n_x + 1), the axial-face block A
    (7, n_t, n_x) and the edge nodes' φ_x, Couette gap and φ_x h_T³ E (3, n_t, 2).
    """
    nt, nn = h.shape
    N = np.zeros((12, nt, nn))
    T = np.empty((5, nt, nn))
    A = np.empty((7, nt, nn - 1))
    E = np.empty((3, nt, 2))
    # np.bool_: literal True/False would compile _faces twice
    _faces(h_tf, sigma, py, sf, vr, 1.0 / width**2, T, np.bool_(False))
    _faces(h_af, sigma, px, sf, vr, 1.0 / dx**2, A, np.bool_(True))
    for i in range(nt):
        for j in range(nn):
            H = h[i, j] / sigma
            gn, dgn, d2gn = mean_gap(H)
            N[N_GAP, i, j] = sigma * gn
            N[N_DGAP, i, j] = dgn
            N[N_D2GAP, i, j] = d2gn / sigma
            # (φ_f + φ_fs)/h keeps its value at H = SHEAR_MIN below it (finite at contact)
            hs = max(H, 0.05)
            live = H > 0.05
            c, dc, fp, dfp = _shear_point(hs, tab, step, fp_rows, series)
            N[N_SHEAR, i, j] = c / (sigma * hs)
            N[N_DSHEAR, i, j] = (dc / hs - c / hs**2) / sigma**2 if live else 0.0
            N[N_DLEVER, i, j] = (dfp if live else 0.0) * gn + fp * dgn
            N[N_LEVER, i, j] = fp * sigma * gn
            if H < h_zero:
                f0, _, f2 = gt_fast(H, gt_tab, gl_x, gl_w, span)
                N[N_PC, i, j] = contact * f2
                N[N_DPC, i, j] = -2.5 * contact / sigma * f0
            u0 = 12.0 * mu * dgn * shape_n[0, i, j]
            u1 = 12.0 * mu * dgn * shape_n[1, i, j]
            N[N_F + 1, i, j] = u0
            N[N_F + 2, i, j] = u1
            wedge = 0.0
            if 0 < j < nn - 1:
                wedge = (A[A_GAP, i, j] - A[A_GAP, i, j - 1]) / dx
            N[N_F, i, j] = 6.0 * mu * v_p * wedge + v0 * u0 + v1 * u1
        for e in range(2):
            jj = 0 if e == 0 else nn - 1
            H = h[i, jj] / sigma
            E[0, i, e] = phi_x(H, px)[0]
            gap = N[N_GAP, i, jj]
            if vr != 0.0:
                gap = gap + sigma * vr * shear_flow(H, sf)[0]
            E[1, i, e] = gap
            E[2, i, e] = E[0, i, e] * N[N_GAP, i, jj] ** 3
    return N, T, A, E


@njit(cache=True)
def field_integrals(fields, lever, x, dx, a_g, R, dth, cos_n):
    """Lateral force, moment (pressure + its Poiseuille shear) and axial shear force of
    each pressure field (trapezoid in x′, ∂p/∂x′ as numpy.gradient), shape (3, fields)."""
    nf, nt, nn = fields.shape
    out = np.zeros((3, nf))
    for k in range(nf):
        force = 0.0
        moment = 0.0
        fric = 0.0
        m_f = 0.0
        for i in range(nt):
            sw = 0.0
            swm = 0.0
            tw = 0.0
            for j in range(nn):
                w = 0.5 * dx if j == 0 or j == nn - 1 else dx
                p = fields[k, i, j]
                if j == 0:
                    grad = (fields[k, i, 1] - p) / dx
                elif j == nn - 1:
                    grad = (p - fields[k, i, j - 1]) / dx
                else:
                    grad = (fields[k, i, j + 1] - fields[k, i, j - 1]) / (2.0 * dx)
                sw += p * w
                swm += p * (w * (x[j] - a_g))
                tw += -0.5 * lever[i, j] * grad * w
            force += sw * cos_n[i]
            moment += swm * cos_n[i]
            fric += tw
            m_f += tw * cos_n[i]
        out[0, k] = -R * dth * force
        out[1, k] = -R * dth * moment - R**2 * dth * m_f
        out[2, k] = -R * dth * fric
    return out


@njit(cache=True)
def film_loads(fields, lever, couette, h, x, dx, a_g, R, dth, cos_n, edges, edge_gap,
               edge_cond, mu, v_p):
    """:func:`field_integrals` of the fields, the Couette shear's friction and moment,
    the edge flows, the peak pressure and the axial node of the thinnest film:
    (integrals (3, fields), [F_c, M_c, q_top, q_bottom, p_max, j_min]).

    ``edges``: 0 no edge flows (jfo: the balance's own), 1 the smooth film's (gap h,
    conductance h³), 2 the given ``edge_gap``, ``edge_cond`` (n_t, 2) (rough)."""
    out = field_integrals(fields, lever, x, dx, a_g, R, dth, cos_n)
    nt, nn = h.shape
    fr = 0.0
    mc = 0.0
    for i in range(nt):
        s = 0.0
        for j in range(nn):
            s += couette[i, j] * (0.5 * dx if j == 0 or j == nn - 1 else dx)
        fr += s
        mc += s * cos_n[i]
    q = np.zeros(2)
    width = R * dth
    for i in range(nt if edges else 0):
        g0 = (fields[0, i, 1] - fields[0, i, 0]) / dx
        g1 = (fields[0, i, nn - 1] - fields[0, i, nn - 2]) / dx
        if edges == 1:
            a, b = h[i, 0], h[i, nn - 1]
            q[0] += v_p * a / 2.0 - a**3 / (12.0 * mu) * g0
            q[1] += v_p * b / 2.0 - b**3 / (12.0 * mu) * g1
        else:
            q[0] += v_p * edge_gap[i, 0] / 2.0 - edge_cond[i, 0] / (12.0 * mu) * g0
            q[1] += v_p * edge_gap[i, 1] / 2.0 - edge_cond[i, 1] / (12.0 * mu) * g1
    p_max = fields[0, 0, 0]
    j_min, h_min = 0, h[0, 0]
    for i in range(nt):
        for j in range(nn):
            p_max = max(p_max, fields[0, i, j])
            if h[i, j] < h_min or (h[i, j] == h_min and j < j_min):
                h_min, j_min = h[i, j], j
    extra = np.empty(6)  # element by element: np.array([...]) compiles its constructor
    extra[0], extra[1] = -R * dth * fr, -R**2 * dth * mc
    extra[2], extra[3] = width * q[0], width * q[1]
    extra[4], extra[5] = p_max, float(j_min)
    return out, extra


@njit(cache=True)
def contact_sums(p_c, dp_c, shape_n, x, dx, a_g, R, dth, cos_n, slide):
    """The asperities' (lateral force, moment, boundary friction) of p_c and of its
    derivatives per unit (e_t, e_b), shape (3, 3): columns the value, ∂/∂e_t, ∂/∂e_b."""
    nt, nn = p_c.shape
    out = np.zeros((3, 3))
    for i in range(nt):
        for k in range(3):
            sw = 0.0
            swm = 0.0
            for j in range(nn):
                w = 0.5 * dx if j == 0 or j == nn - 1 else dx
                f = p_c[i, j] if k == 0 else dp_c[i, j] * shape_n[k - 1, i, j]
                sw += f * w
                swm += f * (w * (x[j] - a_g))
            out[0, k] += sw * cos_n[i]
            out[1, k] += swm * cos_n[i]
            out[2, k] += sw
    for k in range(3):
        lateral, tilt, total = out[0, k], out[1, k], out[2, k]
        out[0, k] = -R * dth * lateral
        out[1, k] = -R * dth * tilt - R**2 * dth * slide * lateral
        out[2, k] = -R * dth * slide * total
    return out


@njit(cache=True)
def gap_shear(p, theta, h, dshear, dlever, rough, shape_n, dx, R, dth, cos_n, mu, v_p):
    """Friction and its moment through h itself per unit (e_t, e_b), shape (2, 2): rows
    (F_f,X, M_f), the Couette shear μ V_p θ/h (rough: θ μ V_p (φ_f + φ_fs)/h) and the
    Poiseuille lever h/2 (rough: φ_fp h/2) at fixed p."""
    nt, nn = p.shape
    out = np.zeros((2, 2))
    for i in range(nt):
        s0 = 0.0
        s1 = 0.0
        for j in range(nn):
            w = 0.5 * dx if j == 0 or j == nn - 1 else dx
            if j == 0:
                grad = (p[i, 1] - p[i, 0]) / dx
            elif j == nn - 1:
                grad = (p[i, j] - p[i, j - 1]) / dx
            else:
                grad = (p[i, j + 1] - p[i, j - 1]) / (2.0 * dx)
            if rough:
                dtau = mu * v_p * theta[i, j] * dshear[i, j] - 0.5 * grad * dlever[i, j]
            else:
                dtau = -mu * v_p * theta[i, j] / h[i, j] ** 2 - 0.5 * grad
            s0 += dtau * shape_n[0, i, j] * w
            s1 += dtau * shape_n[1, i, j] * w
        out[0, 0] += s0
        out[0, 1] += s1
        out[1, 0] += s0 * cos_n[i]
        out[1, 1] += s1 * cos_n[i]
    for k in range(2):
        out[0, k] *= -R * dth
        out[1, k] *= -R**2 * dth
    return out


@njit(cache=True)
def _gap(C, q0, q1, s, d, out):
    for i in range(out.shape[0]):
        for j in range(out.shape[1]):
            v = C + q0 * s[0, i, j] + q1 * s[1, i, j]
            out[i, j] = v + d[i, j] if d.shape[0] else v


@njit(cache=True)
def film_gaps(C, q0, q1, s_n, s_tf, s_af, d_n, d_tf, d_af):
    """h = C + e_t ∂h/∂e_t + e_b ∂h/∂e_b (+ the profile δ) at the nodes, θ-faces and
    axial faces, in numpy's order of operations (the same bits); ``d_*`` with no rows:
    a straight skirt."""
    h = np.empty(s_n.shape[1:])
    h_tf = np.empty(s_tf.shape[1:])
    h_af = np.empty(s_af.shape[1:])
    _gap(C, q0, q1, s_n, d_n, h)
    _gap(C, q0, q1, s_tf, d_tf, h_tf)
    _gap(C, q0, q1, s_af, d_af, h_af)
    return h, h_tf, h_af


@njit(cache=True)
def edge_flows(f0, ga, p, cav, edge_gap, face_gap, rough, v_p, width, dx, mu):
    """Flows along +x′ through the top and bottom edges of a Reynolds or Gümbel skirt film
    [m³/s]: each edge node's Couette flow plus the pressure flow of its face less half its
    half cell's source, counted where the node inside the film is full (``rough``: the
    half cell's wedge from the face's gap ``face_gap`` to the node's ``edge_gap``)."""
    nt, nn = p.shape
    wedge = 12.0 * mu * v_p / dx
    out_lo = 0.0
    out_hi = 0.0
    gap_lo = 0.0
    gap_hi = 0.0
    for i in range(nt):
        s_lo = 0.0
        s_hi = 0.0
        if not cav[i, 0]:
            s_lo = f0[i, 0]
            if rough:
                s_lo += wedge * (face_gap[i, 0] - edge_gap[i, 0])
        if not cav[i, cav.shape[1] - 1]:
            s_hi = f0[i, nn - 1]
            if rough:
                s_hi += wedge * (edge_gap[i, 1] - face_gap[i, nn - 2])
        out_lo += ga[i, 0] * (p[i, 1] - p[i, 0]) - 0.5 * s_lo
        out_hi += ga[i, nn - 2] * (p[i, nn - 2] - p[i, nn - 1]) - 0.5 * s_hi
        gap_lo += edge_gap[i, 0]
        gap_hi += edge_gap[i, 1]
    scale = width * dx / (12.0 * mu)
    return (0.5 * v_p * width * gap_lo - out_lo * scale,
            0.5 * v_p * width * gap_hi + out_hi * scale)
