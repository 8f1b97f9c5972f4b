"""Mode shapes with a fixed sign and degenerate sets with a fixed basis: the same shapes
from LAPACK and ARPACK, whatever sign or rotation the solver returned."""

import numpy as np
import scipy.sparse as sp

from ringsuite.modal.signs import canonical_modes, mode_sets, reference_weights
from ringsuite.modal.solve import DENSE_LIMIT, solve_eigenproblem
from tests.synthetic_models import spring_chain

M_NODE, K_SPRING = 0.01, 2.0e4  # kg, N/m


def ring_chain(n):
    """n equal masses on a closed loop of n springs: one rigid mode, then degenerate pairs
    cos(2πjx/n), sin(2πjx/n) at ω² = 4k/m sin²(πj/n)."""
    K = 2 * np.eye(n) - np.roll(np.eye(n), 1, axis=1) - np.roll(np.eye(n), -1, axis=1)
    return np.diag(np.full(n, M_NODE)), K_SPRING * K


def both_paths(M, K, n_modes, rigid):
    """The same pencil solved dense (LAPACK) and sparse (shift-invert ARPACK)."""
    kw = dict(n_modes=n_modes, rigid_modes=rigid, shift_scale=1e4)
    dense = solve_eigenproblem(K, M, **kw)
    sparse = solve_eigenproblem(sp.csr_matrix(K), sp.csr_matrix(M), **kw)
    assert (dense.method, sparse.method) == ("dense", "sparse")
    return dense, sparse


def test_symmetric_modes_get_one_sign_from_lapack_and_arpack():
    # free-free chain: modes alternately symmetric and antisymmetric about the middle,
    # equal largest entries at the two tips ("largest entry positive" would be a tie)
    M, K = spring_chain(2 * DENSE_LIMIT - 1, M_NODE, K_SPRING)
    dense, sparse = both_paths(M, K, 8, rigid=1)
    ends = np.abs(dense.shapes[:, [0, -1]])
    np.testing.assert_allclose(ends[:, 0], ends[:, 1], rtol=1e-8)      # the tie
    np.testing.assert_allclose(sparse.shapes, dense.shapes, atol=1e-8 * np.abs(dense.shapes).max())
    w = reference_weights(M.shape[0], 1)[:, 0]
    assert np.all(dense.shapes @ w > 0)


def test_a_degenerate_pair_gets_one_basis_of_its_span():
    n = 2 * DENSE_LIMIT
    M, K = ring_chain(n)
    dense, sparse = both_paths(M, K, 6, rigid=1)
    f = dense.frequencies_hz
    np.testing.assert_allclose(f[::2], f[1::2], rtol=1e-9)            # three pairs
    scale = np.abs(dense.shapes).max()
    np.testing.assert_allclose(sparse.shapes, dense.shapes, atol=1e-7 * scale)
    np.testing.assert_allclose(sparse.rigid_shapes, dense.rigid_shapes, atol=1e-7 * scale)
    np.testing.assert_allclose(dense.shapes @ M @ dense.shapes.T, np.eye(6), atol=1e-10)


def test_any_sign_or_rotation_within_a_set_gives_the_same_columns():
    rng = np.random.default_rng(3)
    X = np.linalg.qr(rng.standard_normal((40, 5)))[0]
    sets = mode_sets(np.array([0.0, 1e-9, 10.0, 10.0 * (1 + 1e-9), 20.0]), rigid_modes=2)
    assert [list(s) for s in sets] == [[0, 1], [2, 3], [4]]
    ref = canonical_modes(X.copy(), sets)
    c, s = np.cos(0.7), np.sin(0.7)
    Y = X.copy()
    Y[:, 2:4] = Y[:, 2:4] @ np.array([[c, -s], [s, c]])                 # rotated pair
    Y[:, [0, 4]] *= -1.0                                               # flipped signs
    np.testing.assert_allclose(canonical_modes(Y, sets), ref, atol=1e-13)
    np.testing.assert_allclose(ref.T @ ref, np.eye(5), atol=1e-13)    # still orthonormal
    A = reference_weights(40, 2).T @ ref[:, 2:4]
    assert abs(A[0, 1]) < 1e-13 and A[0, 0] > 0 and A[1, 1] > 0        # lower triangular
