"""The solid's two-level eigensolver data (ringsuite.solid.two_level) and its modes."""

import numpy as np
import pytest

from ringsuite.errors import RingsuiteError
from ringsuite.ring import Ring
from ringsuite.section import library_section
from ringsuite.section.shape import Section
from ringsuite.solid.mesh import MeshSpec, build_mesh
from ringsuite.solid.model import assemble_upper
from ringsuite.solid.modes import solid_modes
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


@pytest.mark.parametrize("bc", ["free-free", "clamped-free"])
def test_two_level_modes_equal_the_direct_ones(bc):
    """The two-level solve's frequencies equal the direct solve's on the same mesh (the
    eigenvalues of the same matrices; the two differ by the direct solve's round-off,
    ≈ 1e-7 here), and its shapes span the same modes (MAC 1)."""
    direct = solid_modes(RECT, bc, 6, mesh=SPEC)
    block = solid_modes(RECT, bc, 6, mesh=SPEC, eigensolver="two-level")
    assert block.extras.solver["eigensolver"] == "two-level"
    np.testing.assert_allclose(block.frequencies_hz, direct.frequencies_hz, rtol=5e-7)
    a, b = direct.shapes.reshape(6, -1), block.shapes.reshape(6, -1)
    mac = (a * b).sum(1) ** 2 / ((a * a).sum(1) * (b * b).sum(1))
    assert np.all(mac > 1 - 1e-8)


def test_two_level_without_a_coarse_mesh_solves_directly():
    """Section order 2 (no coarser order) is solved directly, as ``extras.solver`` says."""
    res = solid_modes(RECT, "free-free", 4, mesh=coarse_spec(SPEC), eigensolver="two-level")
    assert "eigensolver" not in res.extras.solver and res.extras.solver["solves"] > 0


def test_unknown_eigensolver_is_refused():
    with pytest.raises(RingsuiteError, match="eigensolver must be one of direct, two-level"):
        solid_modes(RECT, "free-free", 4, mesh=SPEC, eigensolver="lobpcg")
