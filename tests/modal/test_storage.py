"""The eigensolver's matrix forms and their index work, against direct SciPy expressions
(``tril``, ``kron``, fancy indexing of the full matrix)."""

import numpy as np
import scipy.sparse as sp

from ringsuite.modal.storage import KroneckerMass


def test_lower_triangle_equals_tril():
    from ringsuite.modal.storage import lower

    A = sp.random(60, 60, density=0.2, random_state=2, format="csc")
    A = (A + A.T).tolil()
    A[:, 7] = 0  # an empty column (and row)
    A[7, :] = 0
    A = A.tocsc()
    A.eliminate_zeros()
    low = lower(A)
    assert abs(low - sp.tril(A)).max() == 0 and low.nnz == sp.tril(A).nnz


def test_kronecker_mass_products_equal_the_full_matrix():
    rng = np.random.default_rng(4)
    Ms = sp.random(9, 9, density=0.4, random_state=4, format="csr")
    Ms = Ms + Ms.T + sp.identity(9)
    M = KroneckerMass(sp.csr_matrix(Ms), 3)
    full = sp.kron(Ms, sp.identity(3)).toarray()
    x, X = rng.normal(size=27), rng.normal(size=(27, 4))
    np.testing.assert_allclose(M @ x, full @ x, rtol=1e-14)
    np.testing.assert_allclose(M @ X, full @ X, rtol=1e-14)
    np.testing.assert_allclose(M @ X[:, ::2], full @ X[:, ::2], rtol=1e-14)  # a strided view
    assert M.shape == (27, 27) and np.array_equal(M.diagonal(), np.diag(full))
    assert abs(M.lower_csc() - sp.tril(full)).max() == 0


def test_adding_into_a_pattern_that_lacks_an_entry_leaves_it_untouched():
    from ringsuite.modal.storage import add_into

    A = sp.csc_matrix(np.array([[4.0, 0, 0], [1, 4, 0], [0, 1, 4]]))
    B = sp.csc_matrix(np.array([[1.0, 0, 0], [0, 1, 0], [0, 0, 1]]))
    assert add_into(A, B, 2.0) and np.array_equal(A.toarray(), [[6, 0, 0], [1, 6, 0], [0, 1, 6]])
    C = sp.csc_matrix(np.array([[0.0, 0, 0], [0, 0, 0], [1, 0, 0]]))  # (2, 0): not in A
    before = A.toarray()
    assert not add_into(A, C, 1.0) and np.array_equal(A.toarray(), before)
    # chunks of one column each: the same result
    A2 = sp.csc_matrix(np.array([[4.0, 0, 0], [1, 4, 0], [0, 1, 4]]))
    assert add_into(A2, B, 2.0, chunk=1) and np.array_equal(A2.toarray(), A.toarray())


def test_permuted_lower_triangle_equals_the_permuted_matrix():
    """permuted_lower: the lower triangle of A(p, p), in column chunks of any size."""
    from ringsuite.modal.storage import lower, permuted_lower

    A = sp.random(50, 50, density=0.2, random_state=7, format="csc")
    A = (A + A.T + sp.identity(50)).tocsc()
    p = np.random.default_rng(8).permutation(50)
    ref = np.tril(A.toarray()[np.ix_(p, p)])
    for chunk in (1, 7, 2**22):
        for overwrite in (False, True):
            low = lower(A)
            B = permuted_lower(low, p, chunk=chunk, overwrite=overwrite)
            assert B.has_sorted_indices and B.nnz == sp.csc_matrix(ref).nnz
            assert np.array_equal(B.toarray(), ref)


def test_upper_kronecker_mass_is_the_symmetric_one():
    """A KroneckerMass held by M_s's upper triangle (``upper``) is the one held by M_s:
    products (blocks and vectors), the whole matrix, its lower triangle, the diagonal and
    a station's block, to round-off of |M_s||X| (the sums are ordered differently)."""
    rng = np.random.default_rng(3)
    A = sp.random(40, 40, density=0.2, random_state=4, format="csr")
    Ms = (A + A.T + sp.identity(40) * 5.0).tocsr()
    full, upper = KroneckerMass(Ms, 3), KroneckerMass(sp.triu(Ms, format="csr"), 3, True)
    X = rng.standard_normal((120, 5))
    size = abs(Ms).max() * np.abs(X).max() * 40
    assert np.abs(upper @ X - full @ X).max() < 1e-14 * size
    assert np.abs(upper @ X[:, 0] - full @ X[:, 0]).max() < 1e-14 * size
    assert abs(upper.tocsr() - full.tocsr()).max() < 1e-15 * abs(Ms).max()
    assert abs(upper.lower_csc() - full.lower_csc()).max() == 0.0
    np.testing.assert_array_equal(upper.diagonal(), full.diagonal())
    block = upper.station_block(10, 20)
    assert block.upper and abs(block.tocsr() - full.station_block(10, 20).tocsr()).max() \
        < 1e-15 * abs(Ms).max()
