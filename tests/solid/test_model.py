"""Assembly: symmetry, rigid-body null space, exact energy of a uniform strain."""

import math

import numpy as np
import pytest
import scipy.sparse as sp

from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section.shape import Section
from ringsuite.solid.mesh import sweep_mesh
from ringsuite.solid.model import assemble, lame

MAT = Material()


@pytest.fixture(scope="module", params=["quad", "tri"])
def system(request):
    m = sweep_mesh(
        Ring.from_section(Section.rectangle(3e-3, 1e-3), 40e-3, 20e-3),
        n_arc=8,
        size=1e-3,
        cell=request.param,
    )
    K, M = assemble(m, MAT)
    return m, K, M


def _rigid_fields(X):
    fields = []
    for i in range(3):
        u = np.zeros_like(X)
        u[:, i] = 1.0
        fields.append(u)
    for axis in np.eye(3):
        fields.append(np.cross(axis, X))
    return [f.ravel() for f in fields]


def test_symmetric_and_positive(system):
    _, K, M = system
    assert abs(K - K.T).max() <= 1e-12 * abs(K).max()
    assert abs(M - M.T).max() <= 1e-12 * abs(M).max()
    x = np.random.default_rng(1).normal(size=K.shape[0])
    assert x @ M @ x > 0 and x @ K @ x > 0


def test_rigid_motions_are_strain_free(system):
    m, K, _ = system
    scale = abs(K).max() * np.abs(m.nodes).max()
    for u in _rigid_fields(m.nodes):
        assert np.abs(K @ u).max() < 1e-10 * scale


def _check_uniform_strain(m, K, M, rel):
    """uᵀKu of a linear field u = ε x against V (λ (tr ε)² + 2μ ε:ε), V = the mass of a
    unit x-translation over ρ."""
    eps = np.array([[1.0, 0.3, -0.2], [0.3, -0.5, 0.4], [-0.2, 0.4, 0.7]]) * 1e-4
    u = (m.nodes @ eps.T).ravel()
    one = np.zeros(m.n_dof)
    one[0::3] = 1.0
    volume = one @ M @ one / MAT.rho
    lam, mu = lame(MAT)
    expected = volume * (lam * np.trace(eps) ** 2 + 2 * mu * np.sum(eps * eps))
    assert u @ K @ u == pytest.approx(expected, rel=rel)


def test_uniform_strain_energy_is_exact(system):
    """A linear displacement field is reproduced exactly: ½uᵀKu = ½ V (λ tr ε² + 2μ ε:ε)."""
    _check_uniform_strain(*system, rel=1e-10)


def test_lame_constants():
    lam, mu = lame(MAT)
    assert mu == pytest.approx(180e9 / 2.6)  # 69.23 GPa, not the paper's 69.8 GPa
    assert lam == pytest.approx(180e9 * 0.3 / (1.3 * 0.4))


@pytest.fixture(
    scope="module", params=[("quad", 4, None), ("tri", 3, "graded"), ("quad", 2, "graded")]
)
def high_order(request):
    """A Q3 / P2 section swept with arc order 4 / 3 / 2, uniform and clamp-graded arcs."""
    from ringsuite.solid.mesh import graded_arc_edges
    from ringsuite.solid.section_mesh import graded_section_mesh

    cell, p, arc = request.param
    outer = np.array([[0, 0], [3.2, 0], [3.2, 1.6], [2.4, 1.6], [2.4, 0.5], [0, 0.5]]) * 1e-3
    sec = graded_section_mesh(
        Section(outer), n_thick=1, order=3 if cell == "quad" else 2, cell=cell
    )
    edges = None
    if arc:
        edges = graded_arc_edges(2 * math.pi - 20e-3 / 40e-3, 40e-3, 4, clamp_size=2e-3)
    m = sweep_mesh(
        Ring.from_section(Section(outer), 40e-3, 20e-3),
        n_arc=4,
        arc_order=p,
        arc_edges=edges,
        section_mesh=sec,
    )
    return m, *assemble(m, MAT)


def test_rotation_invariant_assembly_equals_elementwise(high_order):
    from ringsuite.solid.model import assemble_elementwise

    m, K, M = high_order
    K2, M2 = assemble_elementwise(m, MAT)
    assert abs(K - K2).max() <= 1e-11 * abs(K).max()
    assert abs(M - M2).max() <= 1e-12 * abs(M).max()


def test_upper_triangle_and_node_mass_are_the_elementwise_matrices(high_order):
    """assemble_upper's arrays themselves: the upper triangle of the elementwise K (no entry
    below the diagonal, sorted CSR rows), and M_s with M = M_s ⊗ I₃."""
    from ringsuite.solid.model import assemble_elementwise, assemble_upper

    m, _, _ = high_order
    U, Ms = assemble_upper(m, MAT)
    K2, M2 = assemble_elementwise(m, MAT)
    rows = np.repeat(np.arange(U.shape[0]), np.diff(U.indptr))
    assert np.all(U.indices >= rows) and U.has_sorted_indices
    assert U.nnz == sp.triu(K2).nnz
    assert abs(U - sp.triu(K2)).max() <= 1e-11 * abs(K2).max()
    assert Ms.shape == (m.n_nodes, m.n_nodes)
    assert abs(sp.kron(Ms, sp.identity(3)) - M2).max() <= 1e-12 * abs(M2).max()


def test_high_order_rigid_motions_and_uniform_strain(high_order):
    m, K, M = high_order
    scale = abs(K).max() * np.abs(m.nodes).max()
    for u in _rigid_fields(m.nodes):
        assert np.abs(K @ u).max() < 1e-9 * scale
    _check_uniform_strain(m, K, M, rel=1e-9)


def test_mass_is_the_scalar_mass_times_identity_and_weighs_the_ring(system):
    m, _, M = system
    blocks = [[M[i::3, j::3] for j in range(3)] for i in range(3)]
    for i in range(3):
        assert abs(blocks[i][i] - blocks[0][0]).max() == 0
        for j in range(3):
            if i != j:
                assert blocks[i][j].nnz == 0 or abs(blocks[i][j]).max() == 0
    # a unit translation carries the ring's mass: rho * A * R * Theta (Pappus, centroid at
    # R), to the geometric error of 8 quadratic arc elements (5.6e-4 here)
    ux = np.zeros(M.shape[0])
    ux[0::3] = 1.0
    mass = MAT.rho * 3e-3 * 1e-3 * m.radius * m.arc_angle
    assert ux @ M @ ux == pytest.approx(mass, rel=1e-3)


def test_free_block_equals_fancy_indexing(system):
    from ringsuite.solid.modes import free_block

    _, K, _ = system
    keep = np.ones(K.shape[0], dtype=bool)
    keep[np.random.default_rng(3).choice(K.shape[0], 40, replace=False)] = False
    keep[-3:] = False  # the last rows and columns too
    got = free_block(K, keep)
    ref = K[keep][:, keep]
    assert got.shape == ref.shape and abs(got - ref).max() == 0
    assert free_block(K, np.ones(K.shape[0], dtype=bool)) is K


def test_csr_arrays_written_from_blocks_equal_bsr_and_kron():
    """_to_csr against SciPy's own conversions on a random block pattern (empty rows too)."""
    import scipy.sparse as sp

    from ringsuite.solid.model import _to_csr

    rng = np.random.default_rng(5)
    nn = 7
    pattern = sp.random(nn, nn, density=0.4, random_state=6, format="lil")
    pattern[3, :] = 0  # an empty node row
    brow, bcol = sp.csr_matrix(pattern).nonzero()
    order = np.lexsort((bcol, brow))
    brow, bcol = brow[order], bcol[order]
    nb = len(brow)
    blocks = rng.normal(size=(nb, 3, 3))
    mb = rng.normal(size=nb)
    K, M = _to_csr(np.ascontiguousarray(blocks.reshape(nb, 9).T), mb, brow, bcol, nn)
    indptr = np.searchsorted(brow, np.arange(nn + 1))
    K_ref = sp.bsr_matrix((blocks, bcol, indptr), shape=(3 * nn, 3 * nn)).toarray()
    M_ref = sp.kron(sp.csr_matrix((mb, bcol, indptr), shape=(nn, nn)), np.eye(3)).toarray()
    assert np.array_equal(K.toarray(), K_ref) and np.array_equal(M.toarray(), M_ref)
    assert K.has_sorted_indices and M.has_sorted_indices


def test_the_cpu_independent_kernels_are_det_inv_and_cos_sin():
    """The assembly's own 3x3 det/inverse (cofactors) and cos/sin (the C library, one value
    at a time), which keep K and M the same bits on another CPU, against numpy's LAPACK
    and SIMD versions (independent): to round-off, on Jacobians of sheared, stretched and
    left-handed cells."""
    from ringsuite.solid.model import _cos_sin, _det_inv3

    rng = np.random.default_rng(7)
    J = rng.normal(size=(50, 8, 3, 3)) + 3.0 * np.eye(3)
    J[::2, :, :, 0] *= -1.0                                   # left-handed, det < 0
    det, inv = _det_inv3(J)
    np.testing.assert_allclose(det, np.linalg.det(J), rtol=1e-12)
    np.testing.assert_allclose(inv, np.linalg.inv(J), rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(inv @ J, np.broadcast_to(np.eye(3), J.shape), atol=1e-12)
    t = np.linspace(-7.0, 7.0, 101).reshape(1, 101)
    c, s = _cos_sin(t)
    assert c.shape == s.shape == t.shape
    np.testing.assert_allclose(c, np.cos(t), atol=1e-15)
    np.testing.assert_allclose(s, np.sin(t), atol=1e-15)
