"""The curved bar's torsion constant J(R) = J + dJ_dk / R against independent references.

References: the twisted annular plate (thin strips, J(R) = ∫ t³/3 (R/r)³ dr, so
dJ_dk → −∫ y t³ dy), the exact curved-bar torsion problem solved here on the same mesh
(min over ω̃ of ∫ (r/R) |(r/R) ∇ω̃ + (R/r) p|² dA, whose (J(R) − J) R tends to dJ_dk as
1/R → 0), and the symmetry y → −y (no first-order term).
"""

import math

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ringsuite.section import Section, library_section, section_properties
from ringsuite.section.geometry import geometric_properties
from ringsuite.section.mesh import graded_mesh, quadratic_mesh, thickness_scale
from ringsuite.section.warping import _DN, _QL, _QW


def trapezoid(b: float, t_in: float, t_out: float) -> Section:
    """Radial length b (y from 0 to b), axial thickness t_in at y = 0 and t_out at y = b [mm],
    symmetric about z = 0."""
    return Section.from_points([(0, -t_in / 2), (b, -t_out / 2), (b, t_out / 2),
                                (0, t_in / 2)], units="mm")


def plate_djdk(b: float, t_in: float, t_out: float) -> float:
    """−∫ y t(y)³ dy about the centroid, linear t(y) [m⁵] (the plate's first-order term)."""
    y = np.linspace(0.0, b, 20001) * 1e-3
    t = (t_in + (t_out - t_in) * y / (b * 1e-3)) * 1e-3
    yc = np.trapezoid(y * t, y) / np.trapezoid(t, y)
    return -float(np.trapezoid((y - yc) * t**3, y))


def curved_bar_J(section: Section, R: float, frac: float = 0.08) -> tuple[float, float]:
    """(J, J(R)): the straight and the exact curved-bar torsion constants on one P2 mesh."""
    geo = geometric_properties(section)
    pts, tris = graded_mesh(section, frac * thickness_scale(section))
    nodes, el = quadratic_mesh(pts, tris)
    xy = nodes - np.asarray(geo.centroid)
    vtx = xy[el[:, :3]]
    d1, d2 = vtx[:, 1] - vtx[:, 0], vtx[:, 2] - vtx[:, 0]
    two_a = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    y, z = vtx[:, :, 0], vtx[:, :, 1]
    gl = np.empty((len(el), 3, 2))
    for i, (j, k) in enumerate(((1, 2), (2, 0), (0, 1))):
        gl[:, i, 0] = (z[:, j] - z[:, k]) / two_a
        gl[:, i, 1] = (y[:, k] - y[:, j]) / two_a
    wa = _QW[:, None] * (0.5 * two_a)[None, :]
    q = np.einsum("qi,eik->qek", _QL, vtx)
    grad = np.matmul(_DN[:, None], gl[None])
    p = np.stack([-q[..., 1], q[..., 0]], axis=-1)
    n = len(xy)
    rows = np.broadcast_to(el[:, :, None], (len(el), 6, 6)).ravel()
    cols = np.broadcast_to(el[:, None, :], (len(el), 6, 6)).ravel()

    def minimum(s):  # s = r/R at the quadrature points
        ke = np.einsum("qe,qeik,qejk->eij", wa * s**3, grad, grad, optimize=True)
        fe = -np.einsum("qe,qeik,qek->ei", wa * s, grad, p, optimize=True)
        K = sp.csc_matrix((ke.ravel(), (rows, cols)), shape=(n, n))
        F = np.bincount(el.ravel(), weights=fe.ravel(), minlength=n)
        om = np.zeros(n)
        om[1:] = spla.spsolve(K[1:, 1:], F[1:])
        g = s[..., None] * np.einsum("qeik,ei->qek", grad, om[el], optimize=True)
        g = g + p / s[..., None]
        return float(np.sum(wa * s * np.sum(g * g, axis=-1)))

    return minimum(np.ones_like(q[..., 0])), minimum(1.0 + q[..., 0] / R)


@pytest.mark.parametrize("shape", [(1.0, 1.0), (3.0, 1.0), (1.0, 3.0)])
def test_sections_symmetric_in_y_have_no_first_order_term(shape):
    """y → −y maps the ring to one of curvature −1/R: J(R) is even in 1/R for such sections."""
    p = section_properties(Section.from_points([(0, 0), (shape[0], 0), shape, (0, shape[1])],
                                               units="mm"), rtol=1e-5)
    size = math.sqrt(p.area)
    # discretisation level (the mesh is not mirror-symmetric): a keystone's is ~5e-2
    assert abs(p.dJ_dk) < 1e-5 * p.J * size


def test_thin_tapered_strip_tends_to_the_twisted_annular_plate():
    """A strip thin in z whose thickness tapers along y: dJ_dk → −∫ y t³ dy as t/b → 0,
    the remainder O(t/b) (the strip's end zones): halving as b doubles, and the
    Richardson extrapolation in t/b lands on the plate's value."""
    ratios = []
    for b in (10.0, 20.0, 40.0):
        p = section_properties(trapezoid(b, 0.8, 1.2), rtol=1e-5)
        ratios.append(p.dJ_dk / plate_djdk(b, 0.8, 1.2))
    err = [abs(r - 1) for r in ratios]
    assert 1.7 < err[0] / err[1] < 2.3 and 1.7 < err[1] / err[2] < 2.3, ratios
    assert abs(2 * ratios[2] - ratios[1] - 1) < 0.01, ratios
    # the sign: thicker outward puts the shear flow outward, where the ring is softer
    assert section_properties(trapezoid(20.0, 0.8, 1.2), rtol=1e-5).dJ_dk < 0
    assert section_properties(trapezoid(20.0, 1.2, 0.8), rtol=1e-5).dJ_dk > 0


@pytest.mark.parametrize("name", ["keystone_15", "l_headland"])
def test_first_order_term_is_the_slope_of_the_exact_curved_bar(name):
    """(J(R) − J) R / dJ_dk → 1 as the section shrinks against R, with an O(1/R) remainder
    (halving when R doubles; its Richardson extrapolation is 1)."""
    sec = library_section(name)
    dj = section_properties(sec).dJ_dk
    size = math.sqrt(geometric_properties(sec).area)
    ratios = []
    for R in (50 * size, 100 * size):
        J, JR = curved_bar_J(sec, R)
        ratios.append((JR - J) * R / dj)
    err = [abs(r - 1) for r in ratios]
    assert err[1] < 0.2 and 1.7 < err[0] / err[1] < 2.3, ratios
    assert abs(2 * ratios[1] - ratios[0] - 1) < 0.01, ratios


def test_properties_carry_the_curvature_terms_to_the_ring():
    from ringsuite.ring import Ring

    sec = library_section("napier")
    p = section_properties(sec)
    ring = Ring.from_section(sec, 42.878e-3, 11.92e-3)
    assert ring.section.dJ_dk == p.dJ_dk != 0.0
    assert ring.section.Izzz == p.Izzz
    d = p.to_dict()
    assert {"dJ_dk", "Izzz"} <= set(d)
