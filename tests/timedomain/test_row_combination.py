"""The row combination's CSR products (vtiss/timedomain/row_combination.py) against dense NumPy products."""

import numpy as np
import pytest

from vtiss.timedomain import kernels

pytestmark = pytest.mark.skipif(kernels.njit is None, reason="numba not installed")


@pytest.fixture(scope="module")
def combination(preset):
    from vtiss.timedomain.system import CoupledSystem
    from vtiss.track import SlabTrack

    system = CoupledSystem(preset, SlabTrack(preset.track, n_slabs=8, slab_mesh=(4, 2)), 350 / 3.6, "sparse")
    return system.combination


def test_csr_products_equal_dense_products(combination, rng):
    from vtiss.timedomain.row_combination import combination_csr, combination_dot, combination_gram, combination_vector

    comb = combination
    indptr, indices, values = csr = combination_csr(comb)
    # The CSR holds exactly the non-zeros (56 of 44 x 32 on the four-wheelset vehicle), row by row.
    assert indptr[-1] == np.count_nonzero(comb) and np.all(np.diff(indptr) >= 1)
    dense = np.zeros_like(comb)
    for i in range(comb.shape[0]):
        dense[i, indices[indptr[i]:indptr[i + 1]]] = values[indptr[i]:indptr[i + 1]]
    np.testing.assert_array_equal(dense, comb)
    # Sums of at most two non-zero terms per entry: the products agree with NumPy's to a rounding or
    # two of the largest entry (measured: bit for bit with numba's BLAS products, which the fused
    # loop used before, on the reference case's rows and 50 random draws); 4 eps of the largest allowed.
    eps = np.finfo(float).eps
    X = rng.standard_normal((comb.shape[1], 3)) * 10.0 ** rng.uniform(-8, 3, (comb.shape[1], 3))
    for k in (3, 2):
        expected = comb @ X[:, :k]
        np.testing.assert_allclose(combination_dot(csr, np.ascontiguousarray(X[:, :k])), expected, rtol=0,
                                   atol=4 * eps * np.abs(expected).max())
    x = X[:, 0].copy()
    np.testing.assert_allclose(combination_vector(csr, x), comb @ x, rtol=0, atol=4 * eps * np.abs(comb @ x).max())
    B = rng.standard_normal((comb.shape[1], comb.shape[1]))
    G, H = B @ B.T, rng.standard_normal((comb.shape[0], comb.shape[0]))
    expected = H + comb @ G @ comb.T
    np.testing.assert_allclose(combination_gram(csr, H, G), expected, rtol=0, atol=4 * eps * np.abs(expected).max())
