"""The solid's two-level eigensolver data (ringsuite.solid.two_level) and its modes."""

import numpy as np
import pytest
import scipy.sparse as sp

from ringsuite.errors import RingsuiteError
from ringsuite.modal.block import LowerTriangle, exact_lower_product
from ringsuite.modal.storage import KroneckerMass
from ringsuite.ring import Ring
from ringsuite.section import library_section
from ringsuite.section.shape import Section
from ringsuite.solid import modes
from ringsuite.solid.mesh import MeshSpec, build_mesh
from ringsuite.solid.model import assemble_upper, swept_stiffness_and_mass
from ringsuite.solid.modes import _fixed_nodes, solid_modes
from ringsuite.solid.swept_stiffness import PRODUCT_COLUMNS
from ringsuite.solid.two_level import coarse_spec, rigid_motions, section_prolongation

R, GAP = 42.878e-3, 11.92e-3
RECT = Ring.from_section(Section.rectangle(3.244e-3, 1.067e-3), R, GAP)
SPEC = MeshSpec(section_order=4, arc_order=6, n_arc=4)


def test_section_prolongation_is_exact_on_the_coarse_space():
    """A Q2 field (y², y z, z², ... per cell: a global quadratic) interpolated from the
    section at order 2 onto order 4 equals the field at the order-4 nodes (Q2 ⊂ Q4 on
    the same cells), on the L's graded grid; rows sum to 1."""
    ring = Ring.from_section(library_section("l_headland"), R, GAP)
    fine, coarse = build_mesh(ring, SPEC), build_mesh(ring, coarse_spec(SPEC))
    P = section_prolongation(fine, coarse)

    def field(p):
        y, z = p[:, 0] * 1e3, p[:, 1] * 1e3
        return 1 + y - 2 * z + 3 * y * y - y * z + 0.5 * z * z + y * y * z * z

    np.testing.assert_allclose(P @ field(coarse.section_points), field(fine.section_points),
                               rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(np.asarray(P.sum(axis=1)).ravel(), 1.0, rtol=1e-14)


def test_rigid_motions_are_k_s_null_space():
    """K R = 0 for the six closed-form rigid motions, to round-off of K's size."""
    m = build_mesh(RECT, MeshSpec(section_order=3, arc_order=4, n_arc=4))
    K, _ = assemble_upper(m, RECT.material)
    d = K.diagonal()
    R6 = rigid_motions(m)
    KR = K @ R6 + K.T @ R6 - d[:, None] * R6
    scale = np.abs(K).max() * np.abs(R6).max(axis=0)
    assert np.all(np.abs(KR).max(axis=0) < 1e-10 * scale)


def _exact_rayleigh(ring, spec, bc, shapes, swept=False):
    """√(φᵀKφ / φᵀMφ)/2π of shapes on the free DOFs, φᵀKφ in long double [Hz]: the
    pencil's eigenvalues to ≈ 1e-12 for shapes accurate to 1e-6 (quadratic error). K is
    the assembled one or (``swept``) the swept operator's, which the two-level solve uses
    (the same K to round-off: ``test_swept_stiffness_is_the_assembled_k``)."""
    m = build_mesh(ring, spec, bc=bc)
    K, Ms = assemble_upper(m, ring.material)
    fixed = _fixed_nodes(m, bc, None)
    free = ~np.repeat(fixed, 3)
    X = shapes.reshape(len(shapes), -1).T[free]
    if swept:
        KX = swept_stiffness_and_mass(m, ring.material, fixed)[0].exact_product(X)
    else:
        KX = exact_lower_product(sp.csc_matrix(K[free][:, free].T))(X)
    M = KroneckerMass(Ms[~fixed][:, ~fixed], 3)
    return np.sqrt(np.einsum("ij,ij->j", X, KX) / np.einsum("ij,ij->j", X, M @ X)) / (2 * np.pi)


def _ring(bc):
    return RECT if bc != "closed" else Ring.from_section(RECT.shape, R, 0.0)


@pytest.mark.parametrize("bc", ["free-free", "clamped-free", "closed"])
def test_swept_stiffness_is_the_assembled_k(bc):
    """The swept operator (one cylindrical matrix per arc-element length, rotated per
    station) applies the assembled K's free block: products in double and in long double,
    the diagonal and the station blocks (also as the smoother shares them: one block per
    class of stations in cylindrical components) agree to round-off of |K||X| (measured
    ≤ 9e-16),
    on a uniform arc, the clamp's graded one (six lengths) and the closed ring; the mass
    is assemble_upper's exactly."""
    ring = _ring(bc)
    m = build_mesh(ring, MeshSpec(section_order=3, arc_order=4, n_arc=4), bc=bc)
    K, Ms = assemble_upper(m, ring.material)
    fixed = _fixed_nodes(m, bc, None)
    free = ~np.repeat(fixed, 3)
    ref = LowerTriangle(sp.csc_matrix(K[free][:, free].T))
    op, Ms2 = swept_stiffness_and_mass(m, ring.material, fixed)
    assert op.shape == ref.shape and (Ms2 != Ms).nnz == 0
    # (more columns than one chunk of the product: PRODUCT_COLUMNS at a time)
    X = np.random.default_rng(0).standard_normal((op.shape[0], PRODUCT_COLUMNS + 3))
    size = abs(ref.L).max() * np.abs(X).max()
    assert np.abs(op @ X - ref @ X).max() < 4e-15 * size
    assert np.abs(op.exact_product(X) - ref.exact_product(X)).max() < 1e-15 * size
    assert np.abs(op.diagonal() - ref.diagonal()).max() < 1e-15 * abs(ref.L).max()
    b = 3 * len(m.section_points)
    for a in (0, op.shape[0] - b):
        assert abs(op.diagonal_block(a, a + b) - ref.diagonal_block(a, a + b)).max() \
            < 1e-15 * abs(ref.L).max()
    if bc == "free-free":  # one matrix for the uniform arc's four elements
        assert len(op.groups) == 1 and op.nbytes < 0.3 * (K.data.nbytes + K.indices.nbytes)
    # the smoother's shared station blocks: T_j B_c T_jᵀ is station j's block of K
    classes, frame_block, to_frame, from_frame = op.block_frames(b)
    assert len(set(classes)) < len(classes)
    x = X[:b, :2]
    for j in range(len(classes)):
        B = frame_block(classes[j])
        Bx = B @ to_frame(x, j) + B.T @ to_frame(x, j) - B.diagonal()[:, None] * to_frame(x, j)
        D = ref.diagonal_block(j * b, (j + 1) * b)
        Dx = D @ x + D.T @ x - D.diagonal()[:, None] * x
        assert np.abs(from_frame(Bx, j) - Dx).max() < 4e-15 * size


def test_swept_two_level_solve_matches_the_assembled_one(monkeypatch):
    """The two-level solve on the swept K against the same solve on the assembled K: the
    two are roundings of one K (entries within 1 ulp, above) and a 1-ulp random change of
    the assembled entries alone moves mode 1 of this pencil by 1.2e-8 (measured; the
    swept K rounded once to double moves it by 2.3e-10), so they agree to 5e-8 (measured
    2.7e-8 on mode 1, ≤ 3.6e-9 on modes 2-6), each within 5e-9 of its own pencil's
    eigenvalues (the test below)."""
    spec = MeshSpec(section_order=3, arc_order=4, n_arc=4)
    swept = solid_modes(RECT, "free-free", 6, mesh=spec, eigensolver="two-level")
    monkeypatch.setattr(modes, "SWEPT_STIFFNESS", False)
    assembled = solid_modes(RECT, "free-free", 6, mesh=spec, eigensolver="two-level")
    assert swept.extras.solver["stiffness"] == "swept"
    assert "stiffness" not in assembled.extras.solver
    np.testing.assert_allclose(swept.frequencies_hz, assembled.frequencies_hz, rtol=5e-8)


@pytest.mark.parametrize("bc", ["free-free", "clamped-free", "closed"])
def test_two_level_modes_are_the_pencil_s_eigenvalues(bc):
    """The two-level frequencies equal the long-double Rayleigh quotients of the direct
    solve's own eigenvectors on the K it solves (the swept one) to 5e-9 (measured ≤ 2.0e-9,
    the clamped ring's mode 2; ≤ 3.3e-10 free-free and closed); the direct solve's reported
    values are off by its round-off (6e-7 on the clamped mode 1 here), bounded at 2e-6.
    The shapes are the same modes (MAC 1; the closed ring's double pairs: the pair's
    subspace, the MAC against the direct pair summed)."""
    ring = _ring(bc)
    spec = MeshSpec(section_order=3, arc_order=4, n_arc=4)  # 1 428 DOF split
    direct = solid_modes(ring, bc, 6, mesh=spec)
    block = solid_modes(ring, bc, 6, mesh=spec, eigensolver="two-level")
    assert block.extras.solver["eigensolver"] == "two-level"
    exact = _exact_rayleigh(ring, spec, bc, direct.shapes, swept=True)
    np.testing.assert_allclose(block.frequencies_hz, exact, rtol=5e-9)
    np.testing.assert_allclose(direct.frequencies_hz, _exact_rayleigh(ring, spec, bc,
                                                                      direct.shapes), rtol=2e-6)
    a, b = direct.shapes.reshape(6, -1), block.shapes.reshape(6, -1)
    mac = (a @ b.T) ** 2 / np.outer((a * a).sum(1), (b * b).sum(1))
    if bc == "closed":
        mac = np.add.reduceat(np.add.reduceat(mac, [0, 2, 4], axis=0), [0, 2, 4], axis=1) / 2
    assert np.all(np.diag(mac) > 1 - 1e-8)


def test_two_level_without_a_coarse_mesh_solves_directly():
    """Section order 2 (no coarser order) is solved directly, as ``extras.solver`` says."""
    res = solid_modes(RECT, "free-free", 4, mesh=coarse_spec(SPEC), eigensolver="two-level")
    assert "eigensolver" not in res.extras.solver and res.extras.solver["solves"] > 0


def test_unknown_eigensolver_is_refused():
    with pytest.raises(RingsuiteError, match="eigensolver must be one of direct, two-level"):
        solid_modes(RECT, "free-free", 4, mesh=SPEC, eigensolver="lobpcg")


@pytest.mark.slow
def test_swept_two_level_on_the_l_section(monkeypatch):
    """The L's (4, 6, 4), 43 875 DOF, the directions ladder's answer: the swept solve
    within 5e-9 of the long-double Rayleigh quotients of its own vectors on the swept K
    (measured 5.4e-10 and, since the shared station blocks, 1.3e-9: the long-double
    product's own floor, docs/solid_fea.md), and within 5e-7 of the assembled-K
    two-level solve (measured
    1.5e-7 on mode 1, ≤ 3e-8 on modes 2-6: a random ±1 ulp of the assembled K moves
    mode 1 by 6e-8 to 1e-6, docs/solid_fea.md). ≈ 10 s CPU, 0.7 GB."""
    ring = Ring.from_section(library_section("l_headland"), R, GAP)
    swept = solid_modes(ring, "free-free", 6, mesh=SPEC, eigensolver="two-level")
    assert swept.extras.solver["stiffness"] == "swept"
    exact = _exact_rayleigh(ring, SPEC, "free-free", swept.shapes, swept=True)
    np.testing.assert_allclose(swept.frequencies_hz, exact, rtol=5e-9)
    monkeypatch.setattr(modes, "SWEPT_STIFFNESS", False)
    assembled = solid_modes(ring, "free-free", 6, mesh=SPEC, eigensolver="two-level")
    np.testing.assert_allclose(swept.frequencies_hz, assembled.frequencies_hz, rtol=5e-7)
