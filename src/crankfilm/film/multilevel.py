"""A starting cavitation set for the active-set solver from the same film on coarser grids.

The primal-dual active set moves a re-filling boundary by about one node per iteration,
so a cold start from the sign of the source takes ~12 iterations at the default grid and
twice that on a grid twice as fine. Solving the film first on a grid with every other
node (recursively, down to a few hundred nodes, where an iteration costs ~1/8 of the
fine one) and interpolating its pressure gives a set that is off by about one node
along the boundaries; a few projected SOR sweeps on the fine grid correct most of
those, and the fine solve then settles in one or two iterations.
"""

from __future__ import annotations

import numpy as np

from crankfilm.film import _kernels
from crankfilm.film._border_kernels import MAX_RANK, active_set_border

#: Grids below this many interior nodes are solved directly from the source-sign start.
MIN_NODES = 90
#: Projected SOR sweeps (and their relaxation factor) on the prolonged pressure.
SMOOTH_SWEEPS = 8
SMOOTH_OMEGA = 1.5


def coarsen(gt: np.ndarray, ga: np.ndarray, f0: np.ndarray, p_lo: np.ndarray,
            p_hi: np.ndarray, held: np.ndarray):
    """Every other node of a film problem (field 0), or None if the grid does not halve.

    Conductances are per unit cell area, so a face twice as far apart conducts 1/4 as
    much (its h³ is the mean of the two fine faces it spans); sources are per unit area
    and are taken at the coarse nodes. A coarse node is held if its fine node or the
    one after it is, so a feed line on an odd node is not lost.
    """
    n_t, n_nodes = f0.shape
    n_a = n_nodes - 1
    if n_t % 4 or n_a % 4 or n_t * (n_a - 1) < 4 * MIN_NODES:
        return None
    gt_c = 0.125 * (gt[0::2, 0::2] + gt[1::2, 0::2])
    ga_c = 0.125 * (ga[0::2, 0::2] + ga[0::2, 1::2])
    f_c = np.ascontiguousarray(f0[0::2, 0::2])
    h = held[:, 1::2] | held[:, 0:-1:2][:, : (n_a // 2 - 1)]
    held_c = np.ascontiguousarray(h[0::2] | h[1::2])
    return (np.ascontiguousarray(gt_c), np.ascontiguousarray(ga_c), f_c[None],
            np.ascontiguousarray(p_lo[0::2]), np.ascontiguousarray(p_hi[0::2]), held_c)


def prolong(p_c: np.ndarray, n_t: int, n_nodes: int) -> np.ndarray:
    """Linear interpolation of a coarse nodal field to the fine nodes (periodic in θ)."""
    p = np.empty((n_t, n_nodes))
    p[0::2, 0::2] = p_c
    p[0::2, 1::2] = 0.5 * (p_c[:, :-1] + p_c[:, 1:])
    p[1::2] = 0.5 * (p[0::2] + np.roll(p[0::2], -1, axis=0))
    return p


def coarse_start(gt, ga, f0, p_lo, p_hi, held, max_iter: int = 60) -> np.ndarray | None:
    """Cavitation set (interior nodes) predicted from the coarser grids, or None."""
    coarse = coarsen(gt, ga, f0, p_lo, p_hi, held)
    if coarse is None:
        return None
    gt_c, ga_c, f_c, lo_c, hi_c, held_c = coarse
    cav = coarse_start(gt_c, ga_c, f_c[0], lo_c, hi_c, held_c, max_iter)
    if cav is None:
        cav = f_c[0, :, 1:-1] > 0.0
    cav &= ~held_c
    if cav.shape[1] >= _kernels.WIDE_BAND:
        out, _, status = _kernels.solve_set(gt_c, ga_c, f_c, lo_c, hi_c, held_c, cav, True,
                                            max_iter)[:3]
    else:
        # The bordered active set (the same iteration, to the same solution), as the
        # fine solve takes it: the plain one would cost a first run 5-7 s of compilation
        # for these few solves alone.
        out, _, status = active_set_border(gt_c, ga_c, f_c, lo_c, hi_c, held_c, cav,
                                           max_iter, MAX_RANK)[:3]
    if status != _kernels.OK:
        return None
    p = prolong(out[0], f0.shape[0], f0.shape[1])
    # A few projected over-relaxation sweeps on the fine grid move the interpolated
    # boundaries most of the remaining node (the error there is local, not smooth).
    _kernels.projected_sweeps(gt, ga, f0, held, SMOOTH_OMEGA, SMOOTH_SWEEPS, p)
    return p[:, 1:-1] <= 0.0


def prolonged_start(coarse_p: np.ndarray, n_theta: int, n_nodes: int):
    """A warm start (:class:`~crankfilm.film.reynolds.FilmSolution`) on the fine grid from a
    coarse solution's pressure ``coarse_p`` (same film frame, every other node)."""
    from crankfilm.film.problem import FilmSolution

    p = prolong(coarse_p, n_theta, n_nodes)
    return FilmSolution(p=p, dp=np.zeros((0,) + p.shape), cavitated=p[:, 1:-1] <= 0.0,
                        iterations=0)
