"""NASTRAN SOL 103 deck export, read back by other programs' readers.

The geometry is checked independently of the writer's node-order table: meshio's NASTRAN
reader turns CHEXA20 / CPENTA15 into VTK's node order with its own permutation, and the
element volumes and Jacobians are integrated here with VTK-order serendipity shape
functions (themselves checked: δ_ab at the nodes). The ring's volume is Pappus's,
section area × developed centroid length. The cards (MAT1, SPC1, EIGRL, ...) are read by
pyNastran, an optional extra (``pip install -e ".[nastran]"``: pyNastran 1.4.1 needs
numpy < 2, so it is not in the ``test`` extra); those tests skip without it.
"""

import math

import numpy as np
import pytest

from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section.shape import Section
from ringsuite.solid import nastran
from ringsuite.solid.calculix import ccx_connectivity
from ringsuite.solid.mesh import sweep_mesh
from ringsuite.solid.nastran import real16, write_nastran_deck
from ringsuite.solid.section_mesh import graded_section_mesh

B, H, R, GAP = 3.244e-3, 1.067e-3, 42.878e-3, 11.92e-3
L_SECTION = np.array([[0, 0], [3.244, 0], [3.244, 1.6], [2.444, 1.6], [2.444, 0.5],
                      [0, 0.5]]) * 1e-3
L_AREA = 3.244e-3 * 0.5e-3 + 0.8e-3 * 1.1e-3  # closed form of the L polygon
STEEL = Material(name="test", E=2.07e11, G=7.9615e10, rho=7812.5, nu=0.3)

# --- VTK-order serendipity elements (natural coordinates of the nodes) --------------------
_HEX_CORNERS = np.array([[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1],
                         [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]], float)
_HEX_EDGES = [(0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4),
              (0, 4), (1, 5), (2, 6), (3, 7)]
HEX20 = np.vstack([_HEX_CORNERS] + [(_HEX_CORNERS[[a]] + _HEX_CORNERS[[b]]) / 2
                                    for a, b in _HEX_EDGES])
_WEDGE_CORNERS = np.array([[0, 0, -1], [1, 0, -1], [0, 1, -1],
                           [0, 0, 1], [1, 0, 1], [0, 1, 1]], float)
_WEDGE_EDGES = [(0, 1), (1, 2), (2, 0), (3, 4), (4, 5), (5, 3), (0, 3), (1, 4), (2, 5)]
WEDGE15 = np.vstack([_WEDGE_CORNERS] + [(_WEDGE_CORNERS[[a]] + _WEDGE_CORNERS[[b]]) / 2
                                        for a, b in _WEDGE_EDGES])


def _hex20_shape(p):
    """(n_points, 20) serendipity shape functions at natural points p (n, 3)."""
    x, y, z = (p[:, None, k] for k in range(3))
    a, b, c = (HEX20[None, :, k] for k in range(3))
    corner = (1 + a * x) * (1 + b * y) * (1 + c * z) * (a * x + b * y + c * z - 2) / 8
    mid = ((np.where(a == 0, 1 - x * x, 1 + a * x) * np.where(b == 0, 1 - y * y, 1 + b * y)
            * np.where(c == 0, 1 - z * z, 1 + c * z)) / 4)
    is_corner = (np.abs(HEX20) == 1).all(axis=1)
    return np.where(is_corner[None], corner, mid)


def _wedge15_shape(p):
    """(n_points, 15) shape functions of the 15-node wedge (VTK order)."""
    r, s, z = (p[:, k] for k in range(3))
    L = np.stack([1 - r - s, r, s], axis=1)
    out = []
    for zc in (-1.0, 1.0):  # corners
        for i in range(3):
            out.append(0.5 * L[:, i] * (1 + zc * z) * (2 * L[:, i] - 1)
                       - 0.5 * L[:, i] * (1 - z * z))
    for zc in (-1.0, 1.0):  # triangle edges
        for i, j in ((0, 1), (1, 2), (2, 0)):
            out.append(2 * L[:, i] * L[:, j] * (1 + zc * z))
    for i in range(3):  # joining edges
        out.append(L[:, i] * (1 - z * z))
    return np.stack(out, axis=1)


def _gauss(n):
    x, w = np.polynomial.legendre.leggauss(n)
    return x, w


def _rule(kind):
    """Natural points and weights: 4³ Gauss on the hex, a collapsed 4 × 4 Gauss × 4 on the
    wedge (both exact for these elements' Jacobians of straight-sided cells, ample here)."""
    x, w = _gauss(4)
    g = np.stack(np.meshgrid(x, x, x, indexing="ij"), -1).reshape(-1, 3)
    wg = np.einsum("i,j,k->ijk", w, w, w).ravel()
    if kind == "hexahedron20":
        return g, wg
    u, v = (g[:, 0] + 1) / 2, (g[:, 1] + 1) / 2
    return np.stack([u, v * (1 - u), g[:, 2]], 1), wg * (1 - u) / 4


def element_volumes(points, cells, kind):
    """Volumes and the smallest det J of each element (complex-step derivatives)."""
    shape = _hex20_shape if kind == "hexahedron20" else _wedge15_shape
    q, w = _rule(kind)
    h = 1e-30
    dN = np.stack([shape(q + 1j * h * np.eye(3)[k]).imag / h for k in range(3)], axis=1)
    X = points[cells]                                   # (e, n, 3)
    J = np.einsum("qkn,enj->eqkj", dN, X)                # (e, q, 3 natural, 3 xyz)
    det = np.linalg.det(J)
    return det @ w, det.min(axis=1)


@pytest.mark.parametrize("kind, nodes, shape", [("hex", HEX20, _hex20_shape),
                                                 ("wedge", WEDGE15, _wedge15_shape)])
def test_reference_shape_functions_are_nodal(kind, nodes, shape):
    np.testing.assert_allclose(shape(nodes), np.eye(len(nodes)), atol=1e-14)
    q, w = _rule("hexahedron20" if kind == "hex" else "wedge15")
    np.testing.assert_allclose(shape(q).sum(axis=1), 1.0, atol=1e-13)
    assert w.sum() == pytest.approx(8.0 if kind == "hex" else 1.0, rel=1e-13)


def _make(name, n_arc=12):
    """(mesh, section area [m²]): the rectangle as Q2 bricks, the L as P2 wedges."""
    if name == "rect-hex":
        ring = Ring.from_section(Section.rectangle(B, H), R, GAP)
        return sweep_mesh(ring, n_arc=n_arc, size=H / 2), B * H
    tri = graded_section_mesh(Section(L_SECTION), n_thick=1, cell="tri")
    ring = Ring.from_section(Section(L_SECTION), R, GAP)
    return sweep_mesh(ring, n_arc=n_arc, section_mesh=tri), L_AREA


MESHES = {name: _make(name) for name in ("rect-hex", "L-wedge")}


def _read(path):
    import meshio
    import meshio._mesh

    # meshio 5.3.5's NASTRAN reader makes "wedge15" blocks but its table of cell
    # dimensions lacks the type (a KeyError): added here
    meshio._mesh.topological_dimension.setdefault("wedge15", 3)
    return meshio.read(path, file_format="nastran")


def _pappus_error(mesh, area, path):
    """Relative error of the read-back elements' volume sum against A (2πR − g)."""
    vol, det_min = element_volumes(*_cells(path))
    return vol.sum() / (area * (2 * math.pi * R - GAP)) - 1, det_min.min()


@pytest.mark.parametrize("name", list(MESHES))
@pytest.mark.parametrize("bc", ["free-free", "clamped-free"])
def test_deck_geometry_read_back_by_meshio(tmp_path, name, bc):
    mesh, area = MESHES[name]
    path = write_nastran_deck(tmp_path / "ring.bdf", mesh, STEEL, bc=bc, n_modes=5)
    text = path.read_text()
    head, bulk = text.split("BEGIN BULK")
    assert max(map(len, head.splitlines())) <= 72 and max(map(len, bulk.splitlines())) <= 80
    back = _read(path)
    kind, conn = ccx_connectivity(mesh)
    used = np.unique(conn)
    assert back.points.shape == (len(used), 3)
    # 16-character fields: every coordinate within 5e-14 m (13 decimals below 1 m)
    assert np.abs(back.points - mesh.nodes[used]).max() < 5e-14
    (block,) = back.cells
    assert block.type == {"C3D20": "hexahedron20", "C3D15": "wedge15"}[kind]
    assert block.data.shape == conn.shape
    vol, det_min = element_volumes(back.points, block.data, block.type)
    assert det_min.min() > 0
    # the quadratic arc's interpolation of the circle: -1.3e-4 at 12 arc elements
    # (test_volume_converges_at_fourth_order)
    pappus = area * (2 * math.pi * R - GAP)
    assert vol.sum() == pytest.approx(pappus, rel=2e-4)


@pytest.mark.parametrize("name", list(MESHES))
def test_volume_converges_at_fourth_order(tmp_path, name):
    """The deck's volume tends to Pappus's as the arc is refined, at the O(Δθ⁴) of a
    3-node arc element on a circle (measured ratio 15.65, 15.91, 15.98 for 6 → 48
    elements on the rectangle): the volume error is the mesh's, not the deck's."""
    mesh, area = MESHES[name]
    fine, _ = _make(name, n_arc=24)
    e12, _ = _pappus_error(mesh, area, write_nastran_deck(tmp_path / "a.bdf", mesh))
    e24, det = _pappus_error(fine, area, write_nastran_deck(tmp_path / "b.bdf", fine))
    assert det > 0
    assert 14 < e12 / e24 < 17


def test_closed_ring_deck_shares_the_seam(tmp_path):
    """bc closed: the closed mesh (seam nodes shared) as a free deck; its volume is the
    torus's A 2πR to the same O(Δθ⁴) (13 elements of 0.483 rad: −1.13e-4, the
    12-element −1.30e-4 × (0.483 / 0.500)⁴), no SPC, six rigid-body modes asked for."""
    mesh = sweep_mesh(Ring.from_section(Section.rectangle(B, H), R, 0.0), n_arc=13,
                      size=H / 2)
    path = write_nastran_deck(tmp_path / "c.bdf", mesh, bc="closed", n_modes=4)
    points, cells, kind = _cells(path)
    assert len(points) == len(np.unique(ccx_connectivity(mesh)[1]))
    vol, det_min = element_volumes(points, cells, kind)
    assert det_min.min() > 0
    split = (2 * math.pi - GAP / R) / 12
    scaled = -1.2969e-4 * (2 * math.pi / 13 / split) ** 4   # -1.1285e-4; measured -1.1290e-4
    assert vol.sum() / (B * H * 2 * math.pi * R) - 1 == pytest.approx(scaled, rel=0.01)
    text = path.read_text()
    assert "SPC" not in text
    assert next(ln for ln in text.splitlines() if ln.startswith("EIGRL")).split()[-1] == "10"


def test_a_permuted_deck_fails_the_geometry_check(tmp_path, monkeypatch):
    """The CalculiX order written as NASTRAN's (no mid-edge permutation): the read-back
    elements fold (negative Jacobians)."""
    mesh, area = MESHES["rect-hex"]
    good = element_volumes(*_cells(write_nastran_deck(tmp_path / "a.bdf", mesh)))
    assert good[1].min() > 0
    identity = {k: (n, np.arange(len(o))) for k, (n, o) in nastran.NASTRAN_ORDER.items()}
    monkeypatch.setattr(nastran, "NASTRAN_ORDER", identity)
    vol, det_min = element_volumes(*_cells(write_nastran_deck(tmp_path / "b.bdf", mesh)))
    assert det_min.min() < 0
    assert abs(vol.sum() / (area * (2 * math.pi * R - GAP)) - 1) > 1e-2


def _cells(path):
    back = _read(path)
    (block,) = back.cells
    return back.points, block.data, block.type


def test_real16_keeps_sixteen_characters_and_the_digits():
    for v in [0.0445123456789012, -0.0445123456789012, 1.49e-20, -1.49e-20, 2.07e11, 0.3,
              7812.5, 0.99999999999999999, -999.9999999999999, 1.234e120, 0.0]:
        s = real16(v)
        assert len(s) <= 16 and "." in s
        assert abs(float(s) - v) <= max(5e-14, 5e-10 * abs(v))


# --- the cards, through pyNastran (optional) ---------------------------------------------

@pytest.mark.parametrize("name", list(MESHES))
@pytest.mark.parametrize("bc", ["free-free", "clamped-free"])
def test_deck_cards_read_back_by_pynastran(tmp_path, name, bc):
    bdf_module = pytest.importorskip("pyNastran.bdf.bdf", reason="pyNastran (.[nastran])")
    mesh, area = MESHES[name]
    clamp = 3e-3 if bc == "clamped-free" else None
    path = write_nastran_deck(tmp_path / "ring.bdf", mesh, STEEL, bc=bc, n_modes=5,
                              clamp_arc=clamp)
    model = bdf_module.BDF(debug=None)
    model.read_bdf(str(path), xref=True)
    kind, conn = ccx_connectivity(mesh)
    used = np.unique(conn)
    assert model.sol == 103
    assert len(model.nodes) == len(used)
    assert len(model.elements) == len(conn)
    want = {"C3D20": ("CHEXA", 20), "C3D15": ("CPENTA", 15)}[kind]
    assert {(e.type, len(e.node_ids)) for e in model.elements.values()} == {want}
    mat = model.materials[1]
    assert (mat.e, mat.nu, mat.rho) == pytest.approx((STEEL.E, STEEL.nu, STEEL.rho),
                                                     rel=1e-9)
    assert mat.g == pytest.approx(STEEL.E / (2 * (1 + STEEL.nu)), rel=1e-9)
    (eigrl,) = model.methods.values()
    assert eigrl.nd == 5 + (0 if bc == "clamped-free" else 6)
    assert {n.ps for n in model.nodes.values()} == {"456"}
    spcs = [c for cards in model.spcs.values() for c in cards]
    if bc == "free-free":
        assert spcs == []
    else:
        # the clamped nodes: the face θ = 0 and every node of arc s <= clamp
        fixed = used[(mesh.arc[used] <= clamp * (1 + 1e-12))]
        ids = np.searchsorted(used, fixed) + 1
        assert [c.components for c in spcs] == ["123"]
        assert sorted(spcs[0].node_ids) == sorted(ids.tolist())
        assert set(np.searchsorted(used, np.intersect1d(mesh.end_faces[0], used)) + 1) \
            <= set(spcs[0].node_ids)
    # pyNastran's own volumes, from the corners: (face area) × (distance of the two
    # section faces' centroids), the chord 2 r sin(Δθ/2) for the arc r Δθ; summed over the
    # straight-sided section cells at their centroid radii r, A R · 2 n sin(Δθ/2) (Pappus
    # with the chord), 1.04 % below A R Θ on these 12 elements
    vol = sum(e.Volume() for e in model.elements.values())
    n_arc = 12
    theta = 2 * math.pi - GAP / R
    assert vol == pytest.approx(area * R * 2 * n_arc * math.sin(theta / (2 * n_arc)),
                                rel=1e-9)
