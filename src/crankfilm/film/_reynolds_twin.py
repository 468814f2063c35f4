"""Pure-numpy twin of the Reynolds solver (scipy.sparse): the tests check the kernels with it."""

from __future__ import annotations

import numpy as np

from crankfilm.film.problem import Cavitation, FilmProblem, FilmSolution


def assemble_sparse(problem: FilmProblem, fixed: np.ndarray):
    """Sparse matrix and right-hand sides of the problem with the nodes ``fixed`` at 0.

    Returns
    -------
    A : scipy.sparse.csr_matrix, shape (n, n) with n = n_t (n_a - 1)
    b : ndarray, shape (n, n_f)
    """
    import scipy.sparse as sp

    gt, ga, f = problem.gt, problem.ga, problem.f
    n_f, n_t, n_nodes = f.shape
    n_j = n_nodes - 2
    idx = np.arange(n_t * n_j).reshape(n_t, n_j)
    jj = np.arange(1, n_j + 1)
    g_e = gt[:, jj]
    g_w = np.roll(gt, 1, axis=0)[:, jj]
    g_n = ga[:, jj]
    g_s = ga[:, jj - 1]
    diag = g_e + g_w + g_n + g_s
    rows = [idx.ravel()]
    cols = [idx.ravel()]
    vals = [diag.ravel()]
    for nb, g in ((np.roll(idx, -1, axis=0), g_e), (np.roll(idx, 1, axis=0), g_w)):
        rows.append(idx.ravel())
        cols.append(nb.ravel())
        vals.append(-g.ravel())
    rows.append(idx[:, :-1].ravel())
    cols.append(idx[:, 1:].ravel())
    vals.append(-g_n[:, :-1].ravel())
    rows.append(idx[:, 1:].ravel())
    cols.append(idx[:, :-1].ravel())
    vals.append(-g_s[:, 1:].ravel())
    r = np.concatenate(rows)
    c = np.concatenate(cols)
    v = np.concatenate(vals)
    b = -f[:, :, 1:-1].reshape(n_f, -1).T.copy()
    b[idx[:, 0], 0] += ga[:, 0] * problem.p_lo
    b[idx[:, -1], 0] += ga[:, -1] * problem.p_hi
    fx = fixed.ravel()
    keep = ~(fx[r] | fx[c])
    r, c, v = r[keep], c[keep], v[keep]
    r = np.concatenate([r, np.flatnonzero(fx)])
    c = np.concatenate([c, np.flatnonzero(fx)])
    v = np.concatenate([v, np.ones(fx.sum())])
    b[fx] = 0.0
    n = n_t * n_j
    return sp.csr_matrix((v, (r, c)), shape=(n, n)), b


def solve_reference(problem: FilmProblem, cavitation: Cavitation = "reynolds",
                    max_iter: int = 100) -> FilmSolution:
    """Same answer as :func:`solve` (``direct``), by sparse LU and a plain numpy active set."""
    import scipy.sparse.linalg as sla

    n_f, n_t, n_nodes = problem.f.shape
    n_j = n_nodes - 2
    held = problem.held.ravel()
    cav = np.zeros_like(held)
    A_full, b_full = assemble_sparse(problem, held)

    def full_p(x):
        p = np.empty((n_t, n_nodes))
        p[:, 0] = problem.p_lo
        p[:, -1] = problem.p_hi
        p[:, 1:-1] = x.reshape(n_t, n_j)
        return p

    it = 0
    for it in range(1, max_iter + 1):  # noqa: B007 (it is reported)
        A, b = assemble_sparse(problem, held | cav)
        x = sla.spsolve(A.tocsc(), b[:, 0])
        if cavitation == "gumbel":
            cav = (x < 0.0) & ~held
            break
        lam = A_full @ x - b_full[:, 0]
        new = np.where(cav, lam > 0.0, x < 0.0) & ~held
        # Tiny values of either sign are at the boundary of the set; keep them as they are.
        scale = np.abs(x).max()
        new = np.where(~cav & (np.abs(x) <= 1e-13 * scale), False, new)
        if np.array_equal(new, cav):
            break
        cav = new
    fixed = held | cav if cavitation == "reynolds" else held
    A, b = assemble_sparse(problem, fixed)
    X = sla.spsolve(A.tocsc(), b)
    X = X.reshape(-1, n_f) if X.ndim == 1 else X
    p_lin = full_p(X[:, 0])
    p0 = np.maximum(p_lin, 0.0)
    if cavitation == "gumbel":
        X = X * (X[:, :1] > 0.0)
    dp = np.zeros((n_f - 1, n_t, n_nodes))
    for k in range(1, n_f):
        dp[k - 1, :, 1:-1] = X[:, k].reshape(n_t, n_j)
    return FilmSolution(p=p0, dp=dp, cavitated=cav.reshape(n_t, n_j), iterations=it)
