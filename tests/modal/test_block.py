"""The two-level block eigensolver (ringsuite.modal.block) against closed forms."""

import numpy as np
import pytest
import scipy.sparse as sp

from ringsuite.errors import RingsuiteError
from ringsuite.modal.block import LowerTriangle, TwoLevel, exact_lower_product, lower_product
from ringsuite.modal.solve import solve_eigenproblem


def _free_chain(n: int, k: float = 3.0, m: float = 2.0):
    """A free-free chain of n equal masses m and springs k: K the Neumann Laplacian."""
    main = np.full(n, 2 * k)
    main[[0, -1]] = k
    K = sp.diags([main, -k * np.ones(n - 1), -k * np.ones(n - 1)], [0, 1, -1], format="csr")
    return K, sp.identity(n, format="csr") * m


def _linear_prolongation(n_c: int) -> sp.csr_matrix:
    """Coarse node i at fine node 2i, the fine nodes between them averaged (n = 2 n_c − 1)."""
    n = 2 * n_c - 1
    rows, cols, vals = [], [], []
    for i in range(n):
        if i % 2 == 0:
            rows.append(i), cols.append(i // 2), vals.append(1.0)
        else:
            rows += [i, i]
            cols += [i // 2, i // 2 + 1]
            vals += [0.5, 0.5]
    return sp.csr_matrix((vals, (rows, cols)), shape=(n, n_c))


def _chain_two_level(n_c: int, K, M, block: int) -> TwoLevel:
    P = _linear_prolongation(n_c)
    return TwoLevel(prolongation=P, coarse_k=sp.triu(P.T @ K @ P).tocsr(),
                    coarse_m=(P.T @ M @ P).tocsr(), block=block,
                    null_space=np.ones((K.shape[0], 1)))


def test_free_chain_matches_its_closed_form():
    """The lowest elastic ω² of the free chain, λ_j = (4k/m) sin²(jπ/2n), to 1e-9, with
    the constant (rigid) mode deflated and reported at 0."""
    n_c, k, m = 626, 3.0, 2.0  # n = 1 251 = 3 blocks of 417
    K, M = _free_chain(2 * n_c - 1, k, m)
    n = K.shape[0]
    tl = _chain_two_level(n_c, K, M, block=n // 3)
    eig = solve_eigenproblem(K, M, n_modes=5, rigid_modes=1, shift_scale=4 * k / m *
                             np.sin(np.pi / (2 * n)) ** 2, two_level=tl)
    lam = (2 * np.pi * eig.frequencies_hz) ** 2
    exact = 4 * k / m * np.sin(np.arange(1, 6) * np.pi / (2 * n)) ** 2
    np.testing.assert_allclose(lam, exact, rtol=1e-9)
    assert abs(eig.rigid_frequencies_hz[0]) < 1e-6 * eig.frequencies_hz[0]
    X = eig.shapes.T
    np.testing.assert_allclose(X.T @ (M @ X), np.eye(5), atol=1e-10)
    assert eig.solver["eigensolver"] == "two-level" and eig.solver["steps"] >= 1


def test_overwrite_k_releases_the_coarse_k():
    """With overwrite_k the coarse pencil is formed in the TwoLevel's coarse K (left an
    all-zero matrix, so nothing but the factor holds its arrays); without it the coarse K
    is untouched. The frequencies are the same (the same pencil, factorised alike)."""
    n_c, k, m = 626, 3.0, 2.0
    K, M = _free_chain(2 * n_c - 1, k, m)
    n = K.shape[0]
    scale = 4 * k / m * np.sin(np.pi / (2 * n)) ** 2
    kept, taken = (_chain_two_level(n_c, K, M, block=n // 3) for _ in range(2))
    nnz = kept.coarse_k.nnz
    a = solve_eigenproblem(K, M, n_modes=4, rigid_modes=1, shift_scale=scale, two_level=kept)
    b = solve_eigenproblem(K, M, n_modes=4, rigid_modes=1, shift_scale=scale,
                           two_level=taken, overwrite_k=True)
    assert kept.coarse_k.nnz == nnz > 0 and taken.coarse_k.nnz == 0
    assert taken.coarse_k.shape == kept.coarse_k.shape
    np.testing.assert_allclose(b.frequencies_hz, a.frequencies_hz, rtol=1e-13)


def test_exact_product_is_the_product():
    """The long-double product equals K X (to round-off) and is closer to the exact one
    where K X cancels: the near-null vector of a stiff chain."""
    K, _ = _free_chain(3001, k=1e9)
    L = sp.tril(K).tocsc()
    rng = np.random.default_rng(0)
    X = rng.standard_normal((3001, 3))
    np.testing.assert_allclose(exact_lower_product(L, chunk=1000)(X), K @ X, rtol=1e-9,
                               atol=1e-6 * np.abs(K @ X).max())
    k = 1e9 / 3
    K, _ = _free_chain(3001, k=k)
    L = sp.tril(K).tocsc()
    x = 2.0**30 + np.arange(3001.0)[:, None] ** 2  # exact; K x = −2k inside, exactly
    inside = slice(1, -1)
    err_ld = np.abs(exact_lower_product(L)(x)[inside] + 2 * k).max()
    err_d = np.abs(lower_product(L)(x)[inside] + 2 * k).max()
    assert err_d > 1e-9 * 2 * k  # (double precision loses digits here)
    assert err_ld < 1e-2 * err_d


def test_two_level_refuses_what_it_does_not_solve():
    n_c = 301
    K, M = _free_chain(2 * n_c - 1)
    tl = _chain_two_level(n_c, K, M, block=n_c * 2 - 1)
    with pytest.raises(RingsuiteError, match="by number of modes"):
        solve_eigenproblem(K, M, cutoff_hz=1.0, rigid_modes=1, two_level=tl)
    bad = TwoLevel(tl.prolongation, tl.coarse_k, tl.coarse_m, tl.block, np.ones((5, 1)))
    with pytest.raises(RingsuiteError, match="null space"):
        solve_eigenproblem(K, M, n_modes=3, rigid_modes=1, shift_scale=1e-3, two_level=bad)
    odd = TwoLevel(tl.prolongation, tl.coarse_k, tl.coarse_m, 7, tl.null_space)
    with pytest.raises(RingsuiteError, match="block"):
        solve_eigenproblem(K, M, n_modes=3, rigid_modes=1, shift_scale=1e-3, two_level=odd)


def test_two_level_that_does_not_converge_says_so(monkeypatch):
    """No convergence within MAX_STEPS (here: a change criterion no step can meet) is a
    RingsuiteError naming the way out; so is a coarse pencil too small for the block."""
    import ringsuite.modal.block as block

    n_c = 626
    K, M = _free_chain(2 * n_c - 1)
    tl = _chain_two_level(n_c, K, M, block=417)
    monkeypatch.setattr(block, "CHANGE_TOL", 0.0)
    monkeypatch.setattr(block, "MAX_STEPS", 2)
    with pytest.raises(RingsuiteError, match=r"did not converge in 2 steps.*direct"):
        solve_eigenproblem(K, M, n_modes=3, rigid_modes=1, shift_scale=1e-5, two_level=tl)
    monkeypatch.undo()
    x = np.arange(K.shape[0], dtype=float)  # a coarse "mesh" of 3 nodes: 1 elastic mode
    nodes = np.array([0.0, x[-1] / 2, x[-1]])
    P = sp.csr_matrix(np.column_stack([np.interp(x, nodes, e) for e in np.eye(3)]))
    tiny = TwoLevel(P, sp.triu(P.T @ K @ P).tocsr(), (P.T @ M @ P).tocsr(), 417,
                    tl.null_space)
    with pytest.raises(RingsuiteError, match=r"coarse pencil \(3 DOF\).*direct"):
        solve_eigenproblem(K, M, n_modes=3, rigid_modes=1, shift_scale=1e-5, two_level=tiny)


def test_k_as_an_operator_needs_the_two_level_solve():
    """A StiffnessOperator K (products only) is refused by the shift-invert path, which
    factorises K − σM, with one error naming the option."""
    K = sp.csc_matrix(sp.diags([2.0] * 50) - sp.diags([1.0] * 49, -1))
    with pytest.raises(RingsuiteError, match="needs the two-level eigensolver"):
        solve_eigenproblem(LowerTriangle(K), sp.identity(50, format="csr"), n_modes=2,
                           shift_scale=1.0)
