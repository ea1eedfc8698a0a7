"""The contact rows' combination matrix (basis rows -> contact rows) as CSR, and its compiled products.

The combination (:meth:`vtiss.timedomain.interaction.Interaction.combination`, 44 x 32 on the
four-wheelset vehicle) has 56 non-zeros: most contact rows pick one basis row with weight +-1,
the lateral rows add 0.095 of a rotation row, the gravitational rows average two. Through BLAS,
each product with it (13 per step in the fused loops: the rows' kinematics at three levels, their
values at the predictor, the rows' compliance block comb G comb^T of the Schur solve) was a
dgemm/dgemv call that cost ~1 us, mostly call overhead on a 44 x 32 x 3 product; over its
non-zeros it costs ~0.1 us (docs/performance.md, "The reduced step").

Same numbers as BLAS on this machine: OpenBLAS's dgemm sums each entry over k in order with
fused multiply-adds, its dgemv (one right-hand side) without, so :func:`combination_dot` contracts
and :func:`combination_vector` does not; the zero terms BLAS adds are exact. (Checked bit for bit
on the reference case's rows, docs/performance.md.)
"""

from __future__ import annotations

import numpy as np
from numba import njit


def combination_csr(matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(indptr, indices, values) of a dense matrix's non-zeros, row by row with increasing column."""
    matrix = np.asarray(matrix, dtype=float)
    rows, columns = np.nonzero(matrix)  # row-major order: each row's columns increase
    indptr = np.zeros(matrix.shape[0] + 1, dtype=np.int64)
    np.add.at(indptr, rows + 1, 1)
    return np.cumsum(indptr), columns.astype(np.int64), np.ascontiguousarray(matrix[rows, columns])


@njit(cache=True, fastmath={"contract"})
def combination_dot(csr, X):
    """comb @ X for X (n_basis, k), k >= 2 (the sums of OpenBLAS's dgemm: in order, fused multiply-adds)."""
    indptr, indices, values = csr
    n, k = indptr.size - 1, X.shape[1]
    out = np.empty((n, k))
    for i in range(n):
        for j in range(k):
            acc = 0.0
            for p in range(indptr[i], indptr[i + 1]):
                acc += values[p] * X[indices[p], j]
            out[i, j] = acc
    return out


@njit(cache=True)
def combination_vector(csr, x):
    """comb @ x for a vector x (n_basis,) (the sums of OpenBLAS's dgemv: in order, no fused multiply-add)."""
    indptr, indices, values = csr
    n = indptr.size - 1
    out = np.empty(n)
    for i in range(n):
        acc = 0.0
        for p in range(indptr[i], indptr[i + 1]):
            acc += values[p] * x[indices[p]]
        out[i] = acc
    return out


@njit(cache=True)
def combination_gram(csr, H, G):
    """H + comb G comb^T (n_rows, n_rows) for G (n_basis, n_basis): the Schur matrix's constant part
    (``H + comb @ G @ comb.T`` with dgemm's sums: T = comb G first, then T comb^T = (comb T^T)^T)."""
    T = combination_dot(csr, G)
    return H + combination_dot(csr, np.ascontiguousarray(T.T)).T
