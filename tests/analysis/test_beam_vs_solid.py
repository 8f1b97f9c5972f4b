"""Issue 4: a thin ring, 3D solid vs curved beam model, first three modes of each plane.

The paper's ring (R = 44.5 mm read as the OUTER radius, gap 12 mm, R/h ≈ 13 radially,
40 axially) with the paper rectangle and the asymmetric internal-bevel section of the
library (Iyz ≠ 0, shear centre off the centroid in y and z). The beam uses G = E/2(1+ν)
so both models see the same shear modulus. Expected: within 1 % (solid meshes here are
medium: ≈ 0.3 % above their converged values; the careful table is the slow test).
"""

import numpy as np
import pytest

from ringsuite.analysis.beam_vs_solid import beam_ring, compare_beam_solid
from ringsuite.errors import RingsuiteError
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section import library_section, section_properties
from ringsuite.section.shape import Section

R_OUTER, GAP = 44.5e-3, 12e-3
THIN = 1.067e-3  # axial height of both sections [m]


def _check_pairs(pairs, tol=0.01):
    idx = pairs.first_of_each_plane(3)
    assert len(idx) == 6, "three modes of each plane"
    kinds = np.asarray(pairs.beam_kinds)[idx]
    solid_kinds = np.asarray(pairs.solid.kinds)[pairs.solid_index[idx]]
    np.testing.assert_array_equal(kinds, solid_kinds)
    assert len(set(pairs.solid_index[idx])) == 6  # one-to-one
    assert np.all(pairs.mac[idx] > 0.99)
    assert np.all(np.abs(pairs.difference[idx]) < tol), pairs.to_markdown()


@pytest.mark.parametrize("bc", ["free-free", "clamped-free"])
def test_paper_rectangle_ring_beam_vs_solid(bc):
    sec = library_section("paper_rectangle")
    R = Ring.from_section(sec, R_OUTER, GAP, radius_is="outer").radius
    pairs = compare_beam_solid(sec, R, GAP, bc, n_beam=8, n_solid=10, mesh="medium")
    _check_pairs(pairs)


@pytest.mark.parametrize("bc", ["free-free", "clamped-free"])
def test_internal_bevel_ring_beam_vs_solid(bc):
    sec = library_section("internal_bevel")
    props = section_properties(sec)
    assert abs(props.Iyz) > 0.01 * np.sqrt(props.Iyy * props.Izz)  # really asymmetric
    assert abs(props.y_alpha) > 1e-5 and abs(props.z_alpha) > 1e-5
    R = Ring.from_section(sec, R_OUTER, GAP, radius_is="outer").radius
    pairs = compare_beam_solid(sec, R, GAP, bc, n_beam=8, n_solid=10, props=props,
                               size=THIN / 2, n_arc=40)
    _check_pairs(pairs)
    # the asymmetry couples the planes in both models (beam: Iyz and the shear-centre
    # offsets; solid: elasticity): the minor plane's kinetic share of each mode agrees
    idx = pairs.first_of_each_plane(3)
    beam_minor, solid_minor = [], []
    for i in idx:
        solid_ip = pairs.solid.fraction("in_plane")[pairs.solid_index[i]]
        beam_ip = pairs.beam.fraction("in_plane")[i]
        ip_mode = pairs.beam_kinds[i] == "in-plane"
        beam_minor.append(1 - beam_ip if ip_mode else beam_ip)
        solid_minor.append(1 - solid_ip if ip_mode else solid_ip)
    beam_minor, solid_minor = np.array(beam_minor), np.array(solid_minor)
    big = solid_minor > 1e-3  # measurable coupling (the first out-of-plane mode has ~1e-4)
    assert big.sum() >= 3
    np.testing.assert_allclose(beam_minor[big], solid_minor[big], rtol=0.3)


def test_beam_ring_uses_the_isotropic_shear_modulus():
    sec = library_section("paper_rectangle")
    ring = beam_ring(sec, 0.04, 0.01, Material())
    assert ring.material.G == pytest.approx(180e9 / 2.6)
    assert ring.radius == 0.04 and ring.gap == 0.01
    with pytest.raises(RingsuiteError, match="n_beam"):
        compare_beam_solid(sec, 0.04, 0.01, n_beam=0)


# --------------------------------------------------------------------------- slow studies
# pytest -m slow tests/analysis/test_beam_vs_solid.py -s   (prints the tables of docs/solid_fea.md)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["paper_rectangle", "paper_table3"])
@pytest.mark.parametrize("bc", ["free-free", "clamped-free"])
def test_paper_ring_table(name, bc):
    """The paper ring (R = 44.5 mm outer, gap 12 mm), `fine` solid: within 0.5 %."""
    sec = library_section(name)
    R = Ring.from_section(sec, R_OUTER, GAP, radius_is="outer").radius
    pairs = compare_beam_solid(sec, R, GAP, bc, n_beam=8, n_solid=10, mesh="fine")
    print(f"\n{name}, {bc}, R_centroid = {R * 1e3:.4f} mm, solid {pairs.solid.n_dof} DOF")
    print(pairs.to_markdown())
    _check_pairs(pairs, tol=0.005)


@pytest.mark.slow
def test_thinner_ring_agrees_better():
    """Halving the section (R/h ≈ 27 radially) shrinks the free-free differences, which
    grow like (h/λ)² (shear deformation and rotary inertia the beam neglects), to < 0.05 %."""
    from ringsuite.section import Section

    b, h = 3.244e-3 / 2, 1.067e-3 / 2
    pairs = compare_beam_solid(Section.rectangle(b, h), R_OUTER - b / 2, GAP, "free-free",
                               n_beam=8, n_solid=10, size=h / 3, n_arc=140)
    print("\nhalf-size paper rectangle, free-free\n" + pairs.to_markdown())
    _check_pairs(pairs, tol=5e-4)


@pytest.mark.slow
def test_clamp_warping_restraint_explains_clamped_out_of_plane_gap():
    """The solid's clamped face also stops the section warping. Releasing the face's
    tangential displacement except its mean and its two linear moments (a penalty on
    ∫u_θ dA, ∫u_θ y dA, ∫u_θ z dA) lowers the out-of-plane clamped-free modes and leaves
    the in-plane ones alone. The beam models both ends: with its warping degree of freedom
    held at the clamp (the default, Benscoter, E Γ) it follows the face clamp, and with
    free warping (``warping=False``) the released face (each pair within this coarse
    solid's error), and the
    beam's warping restraint raises the out-of-plane modes by what the solid's does."""

    import scipy.sparse as sp

    from ringsuite.beam.model import build_model
    from ringsuite.beam.modes import solve_modes
    from ringsuite.modal.solve import solve_eigenproblem
    from ringsuite.solid.mesh import sweep_mesh
    from ringsuite.solid.model import assemble
    from ringsuite.solid.modes import _section_quadrature, shift_scale

    b, h = 3.244e-3, 1.067e-3
    R = R_OUTER - b / 2
    mesh = sweep_mesh(Ring.from_section(Section.rectangle(b, h), R, GAP), n_arc=100, size=h / 3)
    K, M = assemble(mesh, Material())
    face = mesh.end_faces[0]  # θ = 0: X radial, Y tangential, Z axial

    def freqs(K, fixed):
        free = np.setdiff1d(np.arange(K.shape[0]), fixed)
        Kf, Mf = K[free][:, free].tocsc(), M[free][:, free].tocsc()
        scale = shift_scale(mesh, Material(), "clamped-free")
        return solve_eigenproblem(Kf, Mf, n_modes=6, shift_scale=scale).frequencies_hz

    full = freqs(K, np.concatenate([3 * face, 3 * face + 1, 3 * face + 2]))
    P, wq, ez = _section_quadrature(mesh)
    C = np.stack([P.T @ wq, P.T @ (wq * ez[:, 0]), P.T @ (wq * ez[:, 1])])
    m = len(face)
    rows = sp.csr_matrix((C.ravel(), (np.repeat(np.arange(3), m), np.tile(3 * face + 1, 3))),
                         shape=(3, K.shape[0]))
    alpha = 1e6 * K.diagonal().max() / np.abs(C).max() ** 2
    warp_free = freqs((K + alpha * (rows.T @ rows)).tocsr(),
                      np.concatenate([3 * face, 3 * face + 2]))
    ring = beam_ring(library_section("paper_rectangle"), R, GAP)
    held = solve_modes(build_model(ring, "clamped-free"), 6)
    free_w = solve_modes(build_model(ring, "clamped-free", warping=False), 6)
    op = np.asarray(held.kinds) == "out-of-plane"
    assert held.kinds == free_w.kinds
    print("\nbeam, warping held", np.round(held.frequencies_hz, 3))
    print("face clamp        ", np.round(full, 3))
    print("beam, warping free", np.round(free_w.frequencies_hz, 3))
    print("warp-free face    ", np.round(warp_free, 3))
    assert np.all(warp_free[op] < full[op] * (1 - 3e-4))
    np.testing.assert_allclose(warp_free[~op], full[~op], rtol=1e-4)
    # the restraint's effect, solid against beam: the mesh error (this solid is coarse,
    # h/3 and 100 arc elements, about 0.1 % high on the higher out-of-plane modes) cancels
    beam_effect = held.frequencies_hz[op] / free_w.frequencies_hz[op] - 1
    solid_effect = full[op] / warp_free[op] - 1
    print("warping restraint raises out-of-plane modes by (beam, solid) [%]",
          np.round(100 * beam_effect, 3), np.round(100 * solid_effect, 3))
    assert np.all(beam_effect > 0)
    np.testing.assert_allclose(beam_effect, solid_effect, rtol=0.3)
    np.testing.assert_allclose(held.frequencies_hz, full, rtol=2e-3)
    np.testing.assert_allclose(free_w.frequencies_hz, warp_free, rtol=2e-3)


def test_pair_modes_takes_a_degenerate_solid_pair_as_a_subspace():
    """A closed ring's pair in two arbitrary bases (beam: cos/sin 2θ; solid: rotated by
    π/4 − 0.05): mode by mode each beam member matches a solid member by MAC 0.55, a
    pairing that reads as poor; with the solid's frequencies the pair is compared as a
    subspace: the beam pair takes the two members, MAC 1."""
    from ringsuite.analysis.beam_vs_solid import pair_modes
    from ringsuite.modal.fractions import CentroidLine

    s = np.linspace(0, 2 * np.pi, 60, endpoint=False)
    beam = np.stack([np.cos(2 * s), np.sin(2 * s), np.cos(3 * s)])
    a = np.pi / 4 - 0.05
    solid = np.stack([np.cos(2 * s - a), np.sin(2 * s - a), np.cos(3 * s)])
    zero = np.zeros_like(beam)

    def line(u):
        return CentroidLine(s=s, u=u, v=zero, w=zero, phi=zero, weights=np.full(s.size, 0.1),
                            area=1.0, polar_moment=1.0)

    _, best, best_mac = pair_modes(line(beam), line(solid))
    np.testing.assert_allclose(best_mac[:2], np.cos(a) ** 2, rtol=1e-12)  # 0.55
    _, best, best_mac = pair_modes(line(beam), line(solid), np.array([10.0, 10.0, 20.0]))
    assert best.tolist() == [0, 1, 2]
    np.testing.assert_allclose(best_mac, 1.0, rtol=1e-12)
