"""CalculiX deck export (default run) and the comparison with ccx (``pytest -m external``)."""

import re

import numpy as np
import pytest

from ringsuite.ring import Ring
from ringsuite.section.shape import Section
from ringsuite.solid.calculix import (
    ccx_connectivity,
    ccx_executable,
    ccx_mesh,
    read_ccx_frequencies,
    run_ccx,
    write_ccx_deck,
)
from ringsuite.solid.mesh import sweep_mesh
from ringsuite.solid.section_mesh import graded_section_mesh

B, H, R, GAP = 3.244e-3, 1.067e-3, 42.878e-3, 11.92e-3
L_SECTION = np.array([[0, 0], [3.244, 0], [3.244, 1.6], [2.444, 1.6], [2.444, 0.5],
                      [0, 0.5]]) * 1e-3


def _brick_volumes(mesh):
    """Signed volumes of the corner hexahedra of the C3D20 elements (must be > 0)."""
    _, conn = ccx_connectivity(mesh)
    p = mesh.nodes[conn]
    return np.einsum("ij,ij->i", np.cross(p[:, 1] - p[:, 0], p[:, 3] - p[:, 0]),
                     p[:, 4] - p[:, 0])


@pytest.mark.parametrize("bc", ["free-free", "clamped-free"])
def test_deck_nodes_elements_and_clamp(tmp_path, bc):
    m = sweep_mesh(Ring.from_section(Section.rectangle(B, H), R, GAP), n_arc=10, size=H / 2)
    deck = write_ccx_deck(tmp_path / "r.inp", m, bc=bc, n_modes=6).read_text()
    kind, conn = ccx_connectivity(m)
    assert kind == "C3D20" and conn.shape == (len(m.elements), 20)
    assert np.all(_brick_volumes(m) > 0)
    assert "TYPE=C3D20R" in deck
    n_nodes = len(re.findall(r"^\d+, [-\d.e+]+, [-\d.e+]+, [-\d.e+]+$", deck, flags=re.M))
    # hex27 -> 20 nodes: the section cells' centre nodes and the mid layer's non-corner
    # nodes are not written
    assert n_nodes == len(np.unique(conn))
    assert n_nodes < m.n_nodes
    numbers = re.findall(r"[-\d.e+]+", deck)
    assert max(len(x) for x in numbers) <= 20  # ccx's field width
    assert ("NCLAMP, 1, 3" in deck) == (bc == "clamped-free")
    want = 6 + (6 if bc == "free-free" else 0)
    assert re.search(r"\*FREQUENCY, SOLVER=SPOOLES\n(\d+)", deck).group(1) == str(want)


def test_wedge_deck_for_triangulated_sections(tmp_path):
    sec = graded_section_mesh(Section(L_SECTION), n_thick=1, cell="tri")
    m = sweep_mesh(Ring.from_section(Section(L_SECTION), R, GAP), n_arc=6, section_mesh=sec)
    kind, conn = ccx_connectivity(m)
    assert kind == "C3D15" and conn.shape[1] == 15
    p = m.nodes[conn]
    vol = np.einsum("ij,ij->i", np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]),
                    p[:, 3] - p[:, 0])
    assert np.all(vol > 0)
    assert "TYPE=C3D15" in write_ccx_deck(tmp_path / "w.inp", m).read_text()


def test_read_frequencies_of_a_dat_file(tmp_path):
    dat = tmp_path / "ring.dat"
    dat.write_text("""
     E I G E N V A L U E   O U T P U T

 MODE NO    EIGENVALUE                       FREQUENCY
                                     REAL PART            IMAGINARY PART
                           (RAD/TIME)      (CYCLES/TIME     (RAD/TIME)

      1  -0.8486951E-02   0.0000000E+00   0.0000000E+00   0.9212465E-01
      2   0.3160490E+06   0.5621824E+03   0.8947410E+02   0.0000000E+00
      3   0.1333761E+07   0.1154886E+04   0.1838058E+03   0.0000000E+00

     P A R T I C I P A T I O N   F A C T O R S
""")
    np.testing.assert_allclose(read_ccx_frequencies(dat), [0.0, 89.4741, 183.8058])


needs_ccx = pytest.mark.skipif(ccx_executable() is None, reason="ccx (CalculiX) not installed")

# (ccx section grid n_thick, ccx arc elements, ringsuite preset, ringsuite --tol): ccx
# C3D20R on the grid of graded_section_mesh(order=2), quadratic arc elements; both
# engines converge from above (docs/solid_fea.md has the ladders)
CASES = {
    ("rect", "free-free"): (3, 60, "fine", 2e-4),
    ("rect", "clamped-free"): (3, 120, "fine", 2e-4),
    ("L", "free-free"): (3, 60, "fine", None),
    ("L", "clamped-free"): (3, 120, "medium", None),  # rung 3 outgrows SuperLU's storage
}


@pytest.mark.external
@needs_ccx
@pytest.mark.parametrize(("name", "bc"), list(CASES))
def test_frequencies_agree_with_calculix(tmp_path, name, bc):
    """Both engines refined on their own meshes: the first six modes agree to 0.05 %."""
    from ringsuite.solid.mesh import graded_arc_edges
    from ringsuite.solid.refine import converged_modes

    ring = Ring.from_section(Section.rectangle(B, H) if name == "rect" else Section(L_SECTION),
                             R, GAP)
    nt, n, preset, tol = CASES[(name, bc)]
    sec = graded_section_mesh(ring.shape, n_thick=nt, order=2)
    edges = None
    if bc == "clamped-free":
        edges = graded_arc_edges(ring.opening_angle, R, n, clamp_size=0.5 * B / nt)
    m = sweep_mesh(ring, n_arc=n, arc_edges=edges, section_mesh=sec)
    run = run_ccx(write_ccx_deck(tmp_path / "ring.inp", m, bc=bc, n_modes=6))
    f_ccx = run.frequencies_hz[6:12] if bc == "free-free" else run.frequencies_hz[:6]
    ours = converged_modes(ring, bc, 6, mesh=preset, tol=tol)
    assert ours.converged
    np.testing.assert_allclose(ours.frequencies_hz, f_ccx, rtol=5e-4)


@pytest.mark.external
@needs_ccx
def test_closed_ring_agrees_with_calculix(tmp_path):
    """The closed ring (gap 0, seam nodes shared in the deck too): the first six elastic
    modes (three double pairs) of both engines agree to 0.05 %."""
    from ringsuite.solid.refine import converged_modes

    ring = Ring.from_section(Section.rectangle(B, H), R, 0.0)
    sec = graded_section_mesh(ring.shape, n_thick=3, order=2)
    m = sweep_mesh(ring, n_arc=61, section_mesh=sec)
    deck = write_ccx_deck(tmp_path / "ring.inp", m, bc="closed", n_modes=6)
    assert re.search(r"\*FREQUENCY, SOLVER=SPOOLES\n(\d+)", deck.read_text()).group(1) == "12"
    f_ccx = run_ccx(deck).frequencies_hz[6:12]
    ours = converged_modes(ring, "closed", 6, mesh="fine", tol=2e-4)
    assert ours.converged
    np.testing.assert_allclose(ours.frequencies_hz, f_ccx, rtol=5e-4)


def test_deck_dof_counts_nodes_only(tmp_path):
    from ringsuite.solid.calculix import _deck_dof

    m = sweep_mesh(Ring.from_section(Section.rectangle(B, H), R, GAP), n_arc=4, size=H)
    _, conn = ccx_connectivity(m)
    n = len(np.unique(conn))
    assert _deck_dof(write_ccx_deck(tmp_path / "a.inp", m)) == 3 * n
    # clamped: the face θ = 0 nodes the deck writes (corner and mid-edge nodes) are fixed
    face = np.intersect1d(m.end_faces[0], conn)
    deck = write_ccx_deck(tmp_path / "b.inp", m, bc="clamped-free")
    assert _deck_dof(deck) == 3 * (n - len(face))


@pytest.mark.parametrize("bc", ["free-free", "clamped-free"])
def test_ccx_mesh_is_quadratic_and_the_same_ring(bc):
    """A quadratic mesh goes to the deck as it is; a high-order one (the presets' upper
    rungs) is re-meshed with quadratic cells over the same ring: same arc angle, radius
    and volume (the mass of a constant field), p · n_arc / 2 arc elements (more when the
    arc is graded toward a clamp)."""
    from ringsuite.materials import Material
    from ringsuite.solid.mesh import build_mesh, mesh_level
    from ringsuite.solid.model import assemble

    ring = Ring.from_section(Section.rectangle(B, H), R, GAP)
    quad = sweep_mesh(ring, n_arc=8, size=H / 2)
    assert ccx_mesh(ring, quad, bc) is quad
    high = build_mesh(ring, mesh_level(4), bc=bc)
    assert high.arc_order > 2
    deck = ccx_mesh(ring, high, bc)
    assert deck.arc_order == 2 and deck.section_cells.shape[1] == 9
    if bc == "free-free":
        assert deck.n_arc == high.arc_order * high.n_arc // 2
    else:
        assert deck.n_arc >= high.arc_order * high.n_arc // 2
    assert deck.arc_angle == pytest.approx(high.arc_angle, rel=1e-14)
    assert deck.radius == high.radius
    mat = Material()

    def volume(m):
        one = np.zeros(m.n_dof)
        one[0::3] = 1.0
        return one @ assemble(m, mat)[1] @ one / mat.rho

    # a rectangle swept about the axis: V = A × centroid arc length (Pappus); the arc's
    # geometry is interpolated to O(Δθ^(p+1)), Δθ ≈ 0.17 rad here: 1e-4 for the
    # quadratic deck, 1e-7 for the rung's order-p arc
    exact = B * H * R * ring.opening_angle
    assert volume(deck) == pytest.approx(exact, rel=1e-4)
    assert volume(high) == pytest.approx(exact, rel=1e-7)
