"""The one eigensolver against closed forms: spring chains (fixed-free and free-free),
dense and sparse, by number and by cut-off; the rigid-body rule; bad input."""

import math

import numpy as np
import pytest
import scipy.sparse as sp

from ringsuite.errors import RingsuiteError
from ringsuite.modal.solve import (
    DENSE_LIMIT,
    RIGID_RATIO,
    cholmod_available,
    first_bending_omega2,
    ldlt_available,
    solve_eigenproblem,
)
from ringsuite.modal.storage import KroneckerMass
from tests.synthetic_models import diagonal_modal_system, spring_chain

M_NODE, K_SPRING = 0.01, 2.0e4  # kg, N/m


def chain(n, clamped):
    """Spring chain of n+1 masses; clamped: node 0 removed (n DOFs, fixed-free)."""
    M, K = spring_chain(n, M_NODE, K_SPRING)
    if clamped:
        M, K = M[1:, 1:], K[1:, 1:]
    return M, K


def fixed_free_hz(n, count):
    """ω_j² = 4k/m sin²((2j−1)π / (2(2n+1))), j = 1.. (n masses, wall at one end)."""
    j = np.arange(1, count + 1)
    return np.sqrt(4 * K_SPRING / M_NODE) * np.sin((2 * j - 1) * np.pi / (2 * (2 * n + 1))) \
        / (2 * np.pi)


def free_free_hz(n_masses, count):
    """ω_j² = 4k/m sin²(jπ / (2N)), j = 0.. (N masses, both ends free)."""
    j = np.arange(count)
    return np.sqrt(4 * K_SPRING / M_NODE) * np.sin(j * np.pi / (2 * n_masses)) / (2 * np.pi)


@pytest.mark.parametrize("sparse", [False, True])
def test_fixed_free_chain_by_number(sparse):
    n = 2 * DENSE_LIMIT if sparse else 50  # sparse input above the limit: shift-invert
    M, K = chain(n, clamped=True)
    if sparse:
        M, K = sp.csr_matrix(M), sp.csr_matrix(K)
    ref = fixed_free_hz(n, 6)
    res = solve_eigenproblem(K, M, n_modes=6, shift_scale=(2 * np.pi * ref[0]) ** 2)
    assert res.method == ("sparse" if sparse else "dense")
    np.testing.assert_allclose(res.frequencies_hz, ref, rtol=1e-9)
    assert res.rigid_body_modes == 0 and res.shapes.shape == (6, n)
    # mass-normalised and M-orthogonal, mode index first
    Md = M.toarray() if sparse else M
    np.testing.assert_allclose(res.shapes @ Md @ res.shapes.T, np.eye(6), atol=1e-10)
    # K φ = ω² M φ
    Kd = K.toarray() if sparse else K
    resid = res.shapes @ Kd - (res.omega**2)[:, None] * (res.shapes @ Md)
    assert np.abs(resid).max() < 1e-8 * np.abs(Kd).max()
    assert res.cutoff_hz == res.frequencies_hz[-1]


@pytest.mark.parametrize("sparse", [False, True])
def test_fixed_free_chain_by_cutoff(sparse):
    """Every mode below the cut-off and none above; the sparse solve has to grow its
    number of modes past its first try to get there."""
    n = 2 * DENSE_LIMIT
    M, K = chain(n, clamped=True)
    if sparse:
        M, K = sp.csr_matrix(M), sp.csr_matrix(K)
    all_hz = fixed_free_hz(n, n)
    cutoff = 0.5 * (all_hz[79] + all_hz[80])  # 80 modes below it
    res = solve_eigenproblem(K, M, cutoff_hz=cutoff)
    assert res.method == ("sparse" if sparse else "dense")
    assert res.frequencies_hz.size == 80 and res.cutoff_hz == cutoff
    np.testing.assert_allclose(res.frequencies_hz, all_hz[:80], rtol=1e-9)


def test_every_mode_is_a_dense_solve_even_for_sparse_input():
    n = 2 * DENSE_LIMIT
    M, K = chain(n, clamped=True)
    res = solve_eigenproblem(sp.csr_matrix(K), sp.csr_matrix(M), cutoff_hz=np.inf)
    assert res.method == "dense" and res.frequencies_hz.size == n
    np.testing.assert_allclose(res.frequencies_hz, fixed_free_hz(n, n), rtol=1e-9)


@pytest.mark.parametrize("sparse", [False, True])
def test_free_free_chain_has_one_rigid_mode(sparse):
    n_masses = 2 * DENSE_LIMIT + 1
    M, K = chain(n_masses - 1, clamped=False)
    if sparse:
        M, K = sp.csr_matrix(M), sp.csr_matrix(K)
    ref = free_free_hz(n_masses, 5)
    res = solve_eigenproblem(K, M, n_modes=4, rigid_modes=1,
                             shift_scale=(2 * np.pi * ref[1]) ** 2)
    assert res.rigid_body_modes == 1
    assert abs(res.rigid_frequencies_hz[0]) < 1e-3 * ref[1]  # round-off of ω² ≈ 0
    # the rigid mode is the uniform translation, mass-normalised
    total_mass = M_NODE * n_masses
    np.testing.assert_allclose(np.abs(res.rigid_shapes[0]), 1 / math.sqrt(total_mass),
                               rtol=1e-6)
    np.testing.assert_allclose(res.frequencies_hz, ref[1:], rtol=1e-9)


def test_rigid_rule_names_both_grid_faults_above_the_roundoff_floor():
    """A ring beam at 8000 nodes lifted its rigid modes to 29 Hz (floor 2.5 Hz) and was told
    to "refine the grid": the message must name the too-fine grid as well."""
    from ringsuite.modal.solve import _check_rigid

    freqs = np.array([0.1, 29.1, 82.6, 170.0])
    with pytest.raises(RingsuiteError, match=r"2\.5 Hz round-off floor") as e:
        _check_rigid(freqs, 2, floor_hz=2.5)
    assert "coarsen it" in str(e.value) and "refine it" in str(e.value)
    with pytest.raises(RingsuiteError) as e:
        _check_rigid(freqs, 2)
    assert "floor" not in str(e.value)


def test_rigid_rule_names_the_problem():
    M, K = chain(30, clamped=False)  # one rigid mode
    with pytest.raises(RingsuiteError, match="rigid-body modes not separated: 2 expected"):
        solve_eigenproblem(K, M, n_modes=3, rigid_modes=2)
    # the count is the caller's: unexpected, the rigid mode is the first one returned
    res = solve_eigenproblem(K, M, n_modes=3)
    assert abs(res.frequencies_hz[0]) < 1e-3 * free_free_hz(31, 2)[1]
    np.testing.assert_allclose(res.frequencies_hz[1:], free_free_hz(31, 3)[1:], rtol=1e-9)
    # a soft but genuine first mode is elastic: a mode below RIGID_RATIO x the next is
    # rigid only if the caller expects it
    low = diagonal_modal_system([0.5 * RIGID_RATIO * 100.0, 100.0, 200.0])
    res = solve_eigenproblem(low[1], low[0], n_modes=3)
    np.testing.assert_allclose(res.frequencies_hz, [2.5, 100.0, 200.0], rtol=1e-12)
    res = solve_eigenproblem(low[1], low[0], n_modes=2, rigid_modes=1)
    np.testing.assert_allclose(res.rigid_frequencies_hz, [2.5], rtol=1e-12)
    with pytest.raises(RingsuiteError, match="only 0 modes"):
        solve_eigenproblem(low[1], low[0], cutoff_hz=1.0, rigid_modes=1)


def test_frequencies_do_not_depend_on_the_dof_units():
    """A diagonal change of units (DOFs spanning 12 decades) leaves the frequencies and
    the physical shapes unchanged: the scaling of the dense path takes it out."""
    M, K = chain(40, clamped=True)
    d = 10.0 ** np.linspace(-6, 6, 40)
    Ms, Ks = d[:, None] * M * d[None, :], d[:, None] * K * d[None, :]
    ref = solve_eigenproblem(K, M, n_modes=5)
    got = solve_eigenproblem(Ks, Ms, n_modes=5)
    np.testing.assert_allclose(got.frequencies_hz, ref.frequencies_hz, rtol=1e-12)
    np.testing.assert_allclose(np.abs(got.shapes * d[None, :]), np.abs(ref.shapes),
                               rtol=1e-8, atol=1e-12 * np.abs(ref.shapes).max())


def test_sparse_solves_repeat_exactly():
    M, K = (sp.csr_matrix(a) for a in chain(2 * DENSE_LIMIT, clamped=True))
    a = solve_eigenproblem(K, M, n_modes=4, shift_scale=1e4)
    b = solve_eigenproblem(K, M, n_modes=4, shift_scale=1e4)
    np.testing.assert_array_equal(a.frequencies_hz, b.frequencies_hz)
    np.testing.assert_array_equal(a.shapes, b.shapes)


def test_modes_are_mass_normalised_for_a_non_unit_mass():
    M, K = diagonal_modal_system([10.0, 20.0, 3000.0])
    b = solve_eigenproblem(K * 2.0, M * 2.0, cutoff_hz=2000.0)
    np.testing.assert_allclose(b.frequencies_hz, [10.0, 20.0], rtol=1e-12)
    np.testing.assert_allclose(b.shapes @ (2 * M) @ b.shapes.T, np.eye(2), atol=1e-12)


def test_first_bending_omega2_is_the_euler_bernoulli_mode():
    """Against the eigen solve of a finely discretised Euler–Bernoulli beam (cubic
    Hermite elements, consistent mass): the free-free and the clamped-free first mode."""
    from tests.synthetic_models import hermite_beam

    E, rho, b, h, L = 2.1e11, 7850.0, 3e-3, 1e-3, 0.25
    area, inertia = b * h, b * h**3 / 12
    Mf, Kf, _ = hermite_beam(60, L, E * inertia, rho * area)
    ff = solve_eigenproblem(Kf, Mf, n_modes=1, rigid_modes=2)
    cf = solve_eigenproblem(Kf[2:, 2:], Mf[2:, 2:], n_modes=1)
    for res, supports in ((ff, "free-free"), (cf, "clamped-free")):
        w2 = first_bending_omega2(E, rho, area, inertia, L, supports)
        assert res.omega[0] ** 2 == pytest.approx(w2, rel=1e-6)
    with pytest.raises(RingsuiteError, match="positive, finite"):
        first_bending_omega2(E, rho, 0.0, 1e-12, L)
    with pytest.raises(RingsuiteError, match="supports"):
        first_bending_omega2(E, rho, area, inertia, L, "pinned")


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"K": np.ones((2, 3))}, "K must be a square matrix"),
        ({"M": np.eye(3)}, "differ in shape"),
        ({"K": np.triu(np.ones((4, 4))) + 4 * np.eye(4)}, "K is not symmetric"),
        ({"M": -np.eye(4)}, "not positive definite"),
        ({"n_modes": None}, "exactly one"),
        ({"cutoff_hz": 100.0}, "exactly one"),
        ({"n_modes": 0}, "positive integer"),
        ({"n_modes": None, "cutoff_hz": -1.0}, "cutoff_hz must be positive"),
        ({"rigid_modes": -1}, "rigid_modes"),
    ],
)
def test_bad_input(kwargs, match):
    M, K = chain(4, clamped=True)
    args = {"K": K, "M": M, "n_modes": 2}
    args.update(kwargs)
    with pytest.raises(RingsuiteError, match=match):
        solve_eigenproblem(args.pop("K"), args.pop("M"), **args)


def test_a_sparse_solve_by_number_needs_its_shift_scale():
    M, K = (sp.csr_matrix(a) for a in chain(2 * DENSE_LIMIT, clamped=True))
    with pytest.raises(RingsuiteError, match="needs shift_scale"):
        solve_eigenproblem(K, M, n_modes=3)
    with pytest.raises(RingsuiteError, match="shift_scale must be positive"):
        solve_eigenproblem(K, M, n_modes=3, shift_scale=-1.0)


@pytest.mark.parametrize("factorization", ["superlu", "cholmod", "ldlt"])
@pytest.mark.parametrize("clamped", [True, False])
def test_each_factorization_gives_the_chain_modes(factorization, clamped):
    """SuperLU's LU, CHOLMOD's Cholesky and rslab's LDLᵀ of K − σM: the closed-form
    frequencies, free-free (singular K, one rigid mode) and fixed-free; the solver reports
    which ran."""
    if factorization == "cholmod" and not cholmod_available():
        pytest.skip("scikit-sparse (CHOLMOD) not installed")
    n = 2 * DENSE_LIMIT
    M, K = (sp.csr_matrix(a) for a in chain(n, clamped=clamped))
    ref = fixed_free_hz(n, 5) if clamped else free_free_hz(n + 1, 6)[1:]
    res = solve_eigenproblem(K, M, n_modes=5, rigid_modes=0 if clamped else 1,
                             shift_scale=(2 * np.pi * ref[0]) ** 2, factorization=factorization)
    auto = solve_eigenproblem(K, M, n_modes=5, rigid_modes=0 if clamped else 1,
                              shift_scale=(2 * np.pi * ref[0]) ** 2)
    assert auto.solver["factorization"] == "superlu"  # below CHOLMOD_MIN_DOF
    np.testing.assert_allclose(res.frequencies_hz, ref, rtol=1e-9)
    assert res.solver["factorization"] == factorization
    assert res.solver["solves"] > 5
    if factorization != "cholmod":
        assert res.solver["factor_entries"] >= n


def test_ldlt_is_a_dependency():
    """rslab is a plain wheel in the package's dependencies: a fresh install has it."""
    assert ldlt_available()


def test_auto_prefers_cholmod_then_ldlt_then_superlu(monkeypatch):
    """Above CHOLMOD_MIN_DOF, 'auto' takes CHOLMOD when installed, else rslab's LDLᵀ, else
    SuperLU; each gives the closed form. 'ldlt' without rslab says what to install."""
    import sys

    import ringsuite.modal.factor as solve_mod

    n = 2 * DENSE_LIMIT
    M, K = (sp.csr_matrix(a) for a in chain(n, clamped=True))
    ref = fixed_free_hz(n, 3)
    scale = (2 * np.pi * ref[0]) ** 2
    monkeypatch.setattr(solve_mod, "CHOLMOD_MIN_DOF", 10)
    monkeypatch.setattr(solve_mod, "_CHOLMOD_PID", None)
    first = "cholmod" if cholmod_available() else "ldlt"
    assert solve_eigenproblem(K, M, n_modes=3, shift_scale=scale).solver["factorization"] \
        == first
    monkeypatch.setitem(sys.modules, "sksparse.cholmod", None)  # import fails
    res = solve_eigenproblem(K, M, n_modes=3, shift_scale=scale)
    assert res.solver["factorization"] == "ldlt"
    np.testing.assert_allclose(res.frequencies_hz, ref, rtol=1e-9)
    monkeypatch.setitem(sys.modules, "rslab", None)
    res = solve_eigenproblem(K, M, n_modes=3, shift_scale=scale)
    assert res.solver["factorization"] == "superlu"
    np.testing.assert_allclose(res.frequencies_hz, ref, rtol=1e-9)
    with pytest.raises(RingsuiteError, match="needs rslab"):
        solve_eigenproblem(K, M, n_modes=3, shift_scale=scale, factorization="ldlt")


def test_auto_factorization_falls_back_to_superlu_without_cholmod(monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "sksparse.cholmod", None)  # import fails
    n = 2 * DENSE_LIMIT
    M, K = (sp.csr_matrix(a) for a in chain(n, clamped=True))
    ref = fixed_free_hz(n, 3)
    scale = (2 * np.pi * ref[0]) ** 2
    res = solve_eigenproblem(K, M, n_modes=3, shift_scale=scale)
    assert res.solver["factorization"] == "superlu"
    np.testing.assert_allclose(res.frequencies_hz, ref, rtol=1e-9)
    with pytest.raises(RingsuiteError, match="needs scikit-sparse"):
        solve_eigenproblem(K, M, n_modes=3, shift_scale=scale, factorization="cholmod")
    with pytest.raises(RingsuiteError, match="factorization must be one of"):
        solve_eigenproblem(K, M, n_modes=3, shift_scale=scale, factorization="lu")


def test_sparse_symmetry_check_sees_one_asymmetric_pair():
    """The probe check of a sparse matrix: one entry pair off by 1e-6 of the matrix (relative)
    is refused, a symmetric round-off of 1e-13 is not."""
    n = 2 * DENSE_LIMIT
    M, K = (sp.lil_matrix(a) for a in chain(n, clamped=True))
    scale = (2 * np.pi * fixed_free_hz(n, 1)[0]) ** 2
    K[10, 11] *= 1 + 1e-13
    solve_eigenproblem(K.tocsr(), M.tocsr(), n_modes=2, shift_scale=scale)
    K[300, 301] *= 1 + 1e-5
    with pytest.raises(RingsuiteError, match="K is not symmetric"):
        solve_eigenproblem(K.tocsr(), M.tocsr(), n_modes=2, shift_scale=scale)


def test_auto_uses_superlu_in_a_fork_of_a_process_that_ran_cholmod(monkeypatch):
    """CHOLMOD is not fork-safe: 'auto' falls back to SuperLU when the process that ran it
    is not this one (as in a forked pool worker), with the same frequencies."""
    import ringsuite.modal.factor as solve_mod

    n = 2 * DENSE_LIMIT
    M, K = (sp.csr_matrix(a) for a in chain(n, clamped=True))
    ref = fixed_free_hz(n, 3)
    monkeypatch.setattr(solve_mod, "CHOLMOD_MIN_DOF", 10)
    monkeypatch.setattr(solve_mod, "_CHOLMOD_PID", -1)  # "another process ran it"
    res = solve_eigenproblem(K, M, n_modes=3, shift_scale=(2 * np.pi * ref[0]) ** 2)
    assert res.solver["factorization"] == "superlu"
    np.testing.assert_allclose(res.frequencies_hz, ref, rtol=1e-9)


def _kron_chain(n):
    """A chain's M ⊗ I₃ and K ⊗ diag(1, 2, 3): the chain's ω² times 1, 2 and 3 (closed form)."""
    M, K = chain(n, clamped=True)
    Ms = sp.csr_matrix(M)
    Kk = sp.kron(sp.csr_matrix(K), sp.diags([1.0, 2.0, 3.0]), format="csr")
    ref = np.sort((fixed_free_hz(n, 6)[:, None] * np.sqrt([1.0, 2.0, 3.0])).ravel())[:6]
    return Kk, Ms, ref


@pytest.mark.parametrize("factorization", ["superlu", "cholmod", "ldlt"])
@pytest.mark.parametrize("triangle", ["upper", "lower"])
@pytest.mark.parametrize("fmt", ["csr", "csc"])
def test_one_triangle_and_kronecker_mass_give_the_closed_form(factorization, triangle, fmt):
    """K given by one triangle (any layout) and M = M_s ⊗ I₃ by M_s: the same closed-form
    frequencies as the whole matrices, sparse and dense path; overwrite_k reuses K's arrays."""
    if factorization == "cholmod" and not cholmod_available():
        pytest.skip("scikit-sparse not installed")
    n = DENSE_LIMIT
    Kk, Ms, ref = _kron_chain(n)
    tri = (sp.triu if triangle == "upper" else sp.tril)(Kk, format=fmt)
    scale = (2 * np.pi * ref[0]) ** 2
    full = solve_eigenproblem(Kk, sp.kron(Ms, sp.identity(3), format="csr"), n_modes=6,
                              shift_scale=scale, factorization=factorization)
    res = solve_eigenproblem(tri, KroneckerMass(Ms, 3), n_modes=6, shift_scale=scale,
                             factorization=factorization, k_triangle=triangle)
    assert res.method == "sparse" and res.solver["factorization"] == factorization
    np.testing.assert_allclose(res.frequencies_hz, ref, rtol=1e-9)
    np.testing.assert_allclose(res.frequencies_hz, full.frequencies_hz, rtol=1e-12)
    # mass-normalised with the full M
    Mf = sp.kron(Ms, sp.identity(3)).toarray()
    np.testing.assert_allclose(res.shapes @ Mf @ res.shapes.T, np.eye(6), atol=1e-10)
    before = tri.data.copy()
    solve_eigenproblem(tri, KroneckerMass(Ms, 3), n_modes=6, shift_scale=scale,
                       factorization=factorization, k_triangle=triangle)
    assert np.array_equal(tri.data, before)  # not overwritten unless asked
    again = solve_eigenproblem(tri, KroneckerMass(Ms, 3), n_modes=6, shift_scale=scale,
                               factorization=factorization, k_triangle=triangle,
                               overwrite_k=True)
    np.testing.assert_allclose(again.frequencies_hz, res.frequencies_hz, rtol=1e-12)
    if (triangle, fmt) in (("upper", "csr"), ("lower", "csc")):  # the layouts read in place
        assert tri.shape == Kk.shape and tri.nnz == 0 and tri.toarray().any() == 0  # consumed
    else:
        assert np.array_equal(tri.data, before)
    small = _kron_chain(40)
    dense = solve_eigenproblem((sp.triu if triangle == "upper" else sp.tril)(small[0]),
                               KroneckerMass(small[1], 3), n_modes=6, k_triangle=triangle)
    assert dense.method == "dense"
    np.testing.assert_allclose(dense.frequencies_hz, small[2], rtol=1e-9)


def test_a_triangle_with_entries_in_the_other_triangle_is_refused():
    Kk, Ms, ref = _kron_chain(DENSE_LIMIT)
    with pytest.raises(RingsuiteError, match="one triangle but has entries in the other"):
        solve_eigenproblem(Kk, KroneckerMass(Ms, 3), n_modes=3, k_triangle="upper",
                           shift_scale=(2 * np.pi * ref[0]) ** 2)
    with pytest.raises(RingsuiteError, match="k_triangle must be one of"):
        solve_eigenproblem(Kk, KroneckerMass(Ms, 3), n_modes=3, k_triangle="both")
    with pytest.raises(RingsuiteError, match="needs a sparse K"):
        solve_eigenproblem(Kk.toarray(), KroneckerMass(Ms, 3), n_modes=3, k_triangle="lower")
    bad = Ms.tolil()
    bad[1, 2] = 1e-3 * M_NODE  # (the chain's mass is diagonal)
    with pytest.raises(RingsuiteError, match="M is not symmetric"):
        solve_eigenproblem(sp.triu(Kk, format="csr"), KroneckerMass(bad.tocsr(), 3),
                           n_modes=3, k_triangle="upper", shift_scale=(2 * np.pi * ref[0]) ** 2)


def test_auto_factors_an_indefinite_shifted_matrix_with_ldlt(monkeypatch):
    """K' = K − 2λ₁M puts its lowest eigenvalue −λ₁ below σ = −λ₁/2, so K' − σM is
    indefinite: CHOLMOD refuses it, and 'auto' factors the (permuted) matrix with rslab's
    pivoting LDLᵀ, or SuperLU without rslab (the closed form λ_j − 2λ₁, signed);
    'cholmod' insists and says why."""
    import sys

    import ringsuite.modal.factor as solve_mod

    n = 2 * DENSE_LIMIT
    M, K = (sp.csr_matrix(a) for a in chain(n, clamped=True))
    lam = (2 * np.pi * fixed_free_hz(n, 3)) ** 2
    shifted = (K - 2 * lam[0] * M).tocsr()
    ref = np.sign(lam - 2 * lam[0]) * np.sqrt(np.abs(lam - 2 * lam[0])) / (2 * np.pi)
    monkeypatch.setattr(solve_mod, "CHOLMOD_MIN_DOF", 10)
    monkeypatch.setattr(solve_mod, "_CHOLMOD_PID", None)
    for rslab_there, name in ((True, "ldlt"), (False, "superlu")):
        if not rslab_there:
            monkeypatch.setitem(sys.modules, "rslab", None)
        res = solve_eigenproblem(sp.triu(shifted, format="csr"), M, n_modes=3,
                                 shift_scale=lam[0] / 2, k_triangle="upper")
        assert res.solver["factorization"] == name
        np.testing.assert_allclose(res.frequencies_hz, ref, rtol=1e-8)
    if cholmod_available():
        with pytest.raises(RingsuiteError, match="not positive definite"):
            solve_eigenproblem(shifted, M, n_modes=3, shift_scale=lam[0] / 2,
                               factorization="cholmod")


def test_cholmod_ordering_is_metis_and_falls_back_without_it():
    """The fill-reducing permutation: METIS when CHOLMOD has it, else CHOLMOD's default;
    either is a permutation of 0..n-1."""
    chm = pytest.importorskip("sksparse.cholmod")
    from ringsuite.modal.factor import _ordering

    n = 400
    A = sp.diags([np.full(n - 1, -1.0), np.full(n, 2.5), np.full(n - 1, -1.0)], [-1, 0, 1],
                 format="csc")
    A = sp.tril(A, format="csc")
    calls = []

    def analyze(B, **kw):
        calls.append(kw.get("ordering_method"))
        if kw.get("ordering_method") == "metis" and len(calls) == 1 and refuse:
            raise chm.CholmodError("METIS not installed")
        return chm.analyze(B, **kw)

    for refuse in (False, True):
        calls.clear()
        p = _ordering(analyze, A)
        assert np.array_equal(np.sort(p), np.arange(n))
        assert calls == (["metis", None] if refuse else ["metis"])


@pytest.mark.parametrize("sparse", [False, True])
def test_constraints_hold_a_motion_mass_orthogonally(sparse):
    """The free-free chain with its translation held, Cᵀφ = 0 for C = M 1: no rigid mode
    left, the elastic modes the free chain's (they are M-orthogonal to the translation);
    dense on the null space, sparse through the saddle system."""
    n_masses = 2 * DENSE_LIMIT + 1 if sparse else 40
    M, K = chain(n_masses - 1, clamped=False)
    C = M @ np.ones((n_masses, 1))
    if sparse:
        M, K = sp.csr_matrix(M), sp.csr_matrix(K)
    ref = free_free_hz(n_masses, 5)
    res = solve_eigenproblem(K, M, n_modes=4, rigid_modes=0, constraints=C,
                             shift_scale=(2 * np.pi * ref[1]) ** 2)
    np.testing.assert_allclose(res.frequencies_hz, ref[1:], rtol=1e-9)
    np.testing.assert_allclose(C.T @ res.shapes.T, 0.0, atol=1e-10)
    with pytest.raises(RingsuiteError, match="constraints must be"):
        solve_eigenproblem(K, M, n_modes=4, constraints=C[:-1])


def test_highest_frequency_of_a_chain_is_its_closed_form():
    """A fixed-fixed chain of n unit masses and springs k: ω_j = 2√k sin(jπ / 2(n+1));
    the sparse (Lanczos from the top) and dense (LAPACK) paths give the top one."""
    import scipy.sparse as sps

    from ringsuite.modal.solve import highest_frequency_hz

    for n in (10, 400):
        k = 3.0e6
        K = sps.diags([-k * np.ones(n - 1), 2 * k * np.ones(n), -k * np.ones(n - 1)],
                      [-1, 0, 1], format="csc")
        M = sps.identity(n, format="csc")
        exact = 2 * np.sqrt(k) * np.sin(n * np.pi / (2 * (n + 1))) / (2 * np.pi)
        assert highest_frequency_hz(K, M) == pytest.approx(exact, rel=1e-9)
        assert highest_frequency_hz(K.toarray(), M.toarray()) == pytest.approx(exact, rel=1e-12)


@pytest.mark.parametrize("factorization", ["ldlt", "superlu"])
def test_a_factorisation_above_the_budget_is_refused_before_its_numeric_phase(
        factorization, monkeypatch):
    """The peak estimated before the numeric factorisation (the resident size, rslab's
    memory plan or SuperLU's bound, the Lanczos vectors) above the budget: one
    MemoryBudgetError naming the factorisation, the estimate and the budget, and the
    numeric factorisation never starts; a budget above it solves."""
    import scipy.sparse.linalg as spla

    import ringsuite.modal.factor as factor
    from ringsuite.resources.memory import MemoryBudget, MemoryBudgetError

    n = 3000  # above CHOLMOD_MIN_DOF: rslab's analysis gives both estimates
    M, K = (sp.csr_matrix(a) for a in chain(n, clamped=True))
    kw = dict(n_modes=3, shift_scale=(2 * np.pi * fixed_free_hz(n, 1)[0]) ** 2,
              factorization=factorization)
    analysis = factor._ldlt_analysis

    class NoNumeric:  # rslab's analysis, whose numeric factorisation must not run
        def __init__(self, sym):
            self.sym, self.factor_nnz = sym, sym.factor_nnz

        def memory_plan(self, **k):
            return self.sym.memory_plan(**k)

        def factor(self, data):
            raise AssertionError("numeric factorisation started")

    monkeypatch.setattr(factor, "_ldlt_analysis", lambda r, A: NoNumeric(analysis(r, A)))
    monkeypatch.setattr(spla, "splu", lambda A: (_ for _ in ()).throw(AssertionError("splu")))
    # (at 1 MB rslab's path is refused before its analysis already: the next test)
    name = "rslab's symbolic analysis" if factorization == "ldlt" else "SuperLU's LU"
    with pytest.raises(MemoryBudgetError, match=rf"{name} .*3,000 DOF.* would need about .*"
                                                r"above the memory budget of 1 MB"):
        solve_eigenproblem(K, M, memory=MemoryBudget(1e6), **kw)
    monkeypatch.undo()
    res = solve_eigenproblem(K, M, memory=MemoryBudget(1e12), **kw)
    np.testing.assert_allclose(res.frequencies_hz, fixed_free_hz(n, 3), rtol=1e-9)
    assert res.solver["memory_estimate_bytes"] > res.solver["factor_entries"] * 8


def test_rslab_s_analysis_above_the_budget_is_refused_before_it_runs(monkeypatch):
    """The symbolic analysis (rslab's public call copies the pattern with 64-bit indices:
    the whole solve's peak on the rectangle's rungs 3-6, docs/resources.md) is checked
    before it runs, at :func:`ringsuite.modal.factor.analysis_heap` above the resident
    size: a budget that leaves half of that is refused naming the analysis, which never
    starts (it ran first, and the check came after it)."""
    import ringsuite.modal.factor as factor
    from ringsuite.resources.memory import MemoryBudget, MemoryBudgetError, resident_bytes

    n = 3000
    M, K = (sp.csr_matrix(a) for a in chain(n, clamped=True))
    monkeypatch.setattr(factor, "_ldlt_analysis",
                        lambda r, A: (_ for _ in ()).throw(AssertionError("analysed")))
    lower = sp.tril(K).nnz
    # the solve returns the free heap to the system before its check (malloc_trim): do it
    # here first, or a long test process's resident size drops by more than the half
    # analysis between this reading and the check's (flaky in the full run: "analysed")
    factor.return_free_heap()
    budget = MemoryBudget(resident_bytes() + 0.5 * factor.analysis_heap(lower))
    with pytest.raises(MemoryBudgetError, match=r"rslab's symbolic analysis of 3,000 DOF"):
        solve_eigenproblem(K, M, n_modes=3, factorization="ldlt", memory=budget,
                           shift_scale=(2 * np.pi * fixed_free_hz(n, 1)[0]) ** 2)
