"""3D solid ring modes against closed forms: rigid modes, Euler-Bernoulli beams, Hoppe's ring."""

import math

import numpy as np
import pytest

from ringsuite.errors import RingsuiteError
from ringsuite.materials import Material
from ringsuite.modal.fractions import FRACTION_KEYS
from ringsuite.modal.mac import mac
from ringsuite.ring import Ring
from ringsuite.section.shape import Section
from ringsuite.solid.mesh import sweep_mesh
from ringsuite.solid.modes import centroid_line, solid_modes

MAT = Material()
B, H, R_PAPER = 3.244e-3, 1.067e-3, 44.5e-3

# slender, nearly straight beam: L = 0.2 m on an arc of Θ = 0.002 rad (R = 100 m);
# the curvature parameter Θ·L/r_g (r_g = section gyration radius) is 0.6
BR, HA, L, THETA = 2e-3, 1e-3, 0.2, 0.002
BETA_FF = (4.730040745, 7.853204624)
BETA_CF = (1.875104069, 4.694091133)


def _eb(beta, inertia):
    """Euler-Bernoulli frequency [Hz] of a uniform beam of length L."""
    return beta**2 / (2 * math.pi * L**2) * math.sqrt(MAT.E * inertia / (MAT.rho * BR * HA))


def _by_kind(res, kind):
    return [f for f, k in zip(res.frequencies_hz, res.kinds, strict=True) if k == kind]


@pytest.fixture(scope="module")
def paper_ring():
    return solid_modes(Ring.from_section(Section.rectangle(B, H), R_PAPER, 10e-3), mesh="coarse")


def test_six_rigid_body_modes_free_free(paper_ring):
    res = paper_ring
    assert res.rigid_body_modes == 6
    assert np.all(np.abs(res.rigid_frequencies_hz) < 1e-3 * res.frequencies_hz[0])
    assert res.frequencies_hz[0] > 50.0
    assert np.all(np.diff(res.frequencies_hz) >= 0)
    assert len(res.frequencies_hz) == 8 and res.shapes.shape == (8, res.extras.mesh.n_nodes, 3)


def test_shapes_are_mass_normalised_and_orthogonal(paper_ring):
    """Φᵀ M Φ = I over the whole mesh, by an independent assembly of M."""
    from ringsuite.solid.model import assemble

    res = paper_ring
    _, M = assemble(res.extras.mesh, MAT)
    X = res.shapes.reshape(res.n_modes, -1)
    np.testing.assert_allclose(X @ (M @ X.T), np.eye(res.n_modes), atol=1e-9)


def test_fractions_and_dict(paper_ring):
    res = paper_ring
    fr = res.fractions
    np.testing.assert_allclose(fr[:, :4].sum(axis=1), 1.0, rtol=0, atol=1e-12)
    ip = res.fraction("in_plane")
    np.testing.assert_allclose(ip, fr[:, 0] + fr[:, 1], rtol=0, atol=1e-15)
    np.testing.assert_allclose(res.fraction("out_of_plane"), 1 - ip, rtol=0, atol=1e-12)
    for kind, x in zip(res.kinds, ip, strict=True):
        assert (kind == "in-plane") == (x > 0.5)
        # a doubly symmetric section: the planes decouple exactly
        assert min(x, 1 - x) < 1e-6
    # the beam reduction captures nearly all kinetic energy of these low modes
    assert np.all(np.abs(res.extras.residual_fraction) < 0.01)
    js = res.to_dict()
    assert js["model"] == "solid" and js["kind_rule"] == "kinetic energy"
    assert js["rigid_body_modes"] == 6 and js["n_dof"] == res.n_dof
    assert set(js["modes"][0]) == {"frequency_hz", "kind", "fractions", "extras"}
    assert tuple(js["modes"][0]["fractions"]) == FRACTION_KEYS
    assert set(js["modes"][0]["extras"]) == {"residual_fraction"}
    assert js["extras"]["element_type"] == res.extras.element_type


@pytest.mark.parametrize(("bc", "betas"), [("free-free", BETA_FF), ("clamped-free", BETA_CF)])
def test_slender_beam_against_euler_bernoulli(bc, betas):
    radius = L / THETA
    res = solid_modes(
        Ring.from_section(Section.rectangle(BR, HA), radius, 2 * math.pi * radius - L),
        bc=bc,
        n_modes=6,
        size=HA,
        n_arc=40,
    )
    izz, iyy = BR**3 * HA / 12, BR * HA**3 / 12
    in_plane, out_plane = _by_kind(res, "in-plane"), _by_kind(res, "out-of-plane")
    for i, beta in enumerate(betas):
        assert in_plane[i] == pytest.approx(_eb(beta, izz), rel=0.01)
        assert out_plane[i] == pytest.approx(_eb(beta, iyy), rel=0.01)
    assert res.rigid_body_modes == (6 if bc == "free-free" else 0)


def test_free_free_beam_mode_shape_mac():
    radius = L / THETA
    res = solid_modes(
        Ring.from_section(Section.rectangle(BR, HA), radius, 2 * math.pi * radius - L),
        n_modes=2,
        size=HA,
        n_arc=40,
    )
    beta = BETA_FF[0] / L
    line = res.centroid_line
    x = line.s
    sig = (math.cosh(BETA_FF[0]) - math.cos(BETA_FF[0])) / (
        math.sinh(BETA_FF[0]) - math.sin(BETA_FF[0])
    )
    shape = np.cosh(beta * x) + np.cos(beta * x) - sig * (np.sinh(beta * x) + np.sin(beta * x))
    first = int(np.argmax(res.fraction("axial")))
    other = 1 - first
    assert mac(line.w[first], shape)[0, 0] > 0.999
    # the other mode is the first in-plane one: the same shape, radially
    assert mac(line.u[other], shape)[0, 0] > 0.999
    assert res.fraction("axial")[first] > 0.99


def _hoppe(radius, n, br, ha):
    area, izz, iyy = br * ha, br**3 * ha / 12, br * ha**3 / 12
    a, b = max(br, ha), min(br, ha)
    series = sum(math.tanh(k * math.pi * a / (2 * b)) / k**5 for k in range(1, 60, 2))
    j = a * b**3 / 3 * (1 - 192 / math.pi**5 * b / a * series)  # Saint-Venant torsion constant
    c = MAT.E / (MAT.rho * area * radius**4) * n**2 * (n**2 - 1) ** 2
    f_ip = math.sqrt(c * izz / (n**2 + 1)) / (2 * math.pi)
    f_op = math.sqrt(c * iyy / (n**2 + MAT.E * iyy / (MAT.G_isotropic * j))) / (2 * math.pi)
    return f_ip, f_op


def test_closed_thin_ring_against_hoppe():
    """gap = 0: the periodic closed ring, whose n = 2, 3 modes are double (sin/cos nθ)."""
    br, ha, radius = 1e-3, 1.5e-3, 40e-3
    res = solid_modes(
        Ring.from_section(Section.rectangle(br, ha), radius, 0.0), "closed", n_modes=8,
        size=br / 2, n_arc=72
    )
    assert res.rigid_body_modes == 6
    f = res.frequencies_hz
    np.testing.assert_allclose(f[0::2], f[1::2], rtol=1e-6)  # degenerate pairs
    ip, op = _by_kind(res, "in-plane"), _by_kind(res, "out-of-plane")
    for i, n in enumerate((2, 3)):
        f_ip, f_op = _hoppe(radius, n, br, ha)
        assert ip[2 * i] == pytest.approx(f_ip, rel=0.01)
        assert op[2 * i] == pytest.approx(f_op, rel=0.01)


def test_arc_refinement_converges_monotonically_with_quadratic_order():
    freqs = []
    for n_arc in (16, 32, 64):
        m = solid_modes(
            Ring.from_section(Section.rectangle(B, H), R_PAPER, 10e-3),
            n_modes=4,
            size=H,
            n_arc=n_arc,
        )
        freqs.append(m.frequencies_hz)
    f = np.array(freqs)
    kinds = np.array(m.kinds)
    assert np.all(np.diff(f, axis=0) < 0)  # from above (conforming, consistent mass)
    order = np.log2((f[0] - f[1]) / (f[1] - f[2]))
    # quadratic elements: O(h^4) asymptotically. The in-plane modes show it already; the
    # out-of-plane (bending-twist) modes are still pre-asymptotic here (observed ≈ 2.2,
    # rising to ≈ 2.6 on the next doubling, docs/solid_fea.md).
    assert np.all((order[kinds == "in-plane"] > 3.5) & (order[kinds == "in-plane"] < 4.5)), order
    assert np.all(order > 2.0), order


def test_clamp_block_stiffens():
    kw = {"bc": "clamped-free", "n_modes": 3, "mesh": "coarse"}
    face = solid_modes(Ring.from_section(Section.rectangle(B, H), R_PAPER, 10e-3), **kw)
    zero = solid_modes(
        Ring.from_section(Section.rectangle(B, H), R_PAPER, 10e-3), clamp_arc=0.0, **kw
    )
    block = solid_modes(
        Ring.from_section(Section.rectangle(B, H), R_PAPER, 10e-3), clamp_arc=10e-3, **kw
    )
    np.testing.assert_allclose(zero.frequencies_hz, face.frequencies_hz, rtol=1e-7)
    assert np.all(block.frequencies_hz > face.frequencies_hz)
    assert face.rigid_body_modes == 0
    assert block.n_dof < face.n_dof


def test_centroid_line_sign_convention():
    """Rigid motions read as in docs/beam_models.md: X translation u = cos θ, v = -sin θ;
    rotation about X: w = R sin θ, φ = -sin θ."""
    m = sweep_mesh(
        Ring.from_section(Section.rectangle(B, H), R_PAPER, 10e-3), n_arc=8, size=H, cell="tri"
    )
    tx = np.zeros_like(m.nodes)
    tx[:, 0] = 1.0
    rot = np.cross(np.array([1.0, 0.0, 0.0]), m.nodes)
    line = centroid_line(m, np.stack([tx, rot]))
    th = line.s / R_PAPER
    np.testing.assert_allclose(line.u[0], np.cos(th), atol=1e-12)
    np.testing.assert_allclose(line.v[0], -np.sin(th), atol=1e-12)
    np.testing.assert_allclose(line.w[1], R_PAPER * np.sin(th), atol=1e-12)
    np.testing.assert_allclose(line.phi[1], -np.sin(th), atol=1e-9)
    assert line.area == pytest.approx(B * H, rel=1e-12)
    assert line.polar_moment == pytest.approx(B * H * (B**2 + H**2) / 12, rel=1e-12)
    # Simpson weights integrate the arc: its length exactly, R cos θ within Simpson's
    # error bound (b - a) h^4 max|f''''| / 180 (h: half an element, in θ)
    arc = R_PAPER * m.arc_angle
    assert line.weights.sum() == pytest.approx(arc, rel=1e-12)
    h = m.arc_angle / m.n_arc / 2
    assert line.weights @ np.cos(th) == pytest.approx(
        R_PAPER * math.sin(m.arc_angle), abs=arc * h**4 / 180
    )


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"bc": "pinned"}, "bc must be"),
        ({"n_modes": 0}, "n_modes"),
        ({"mesh": "huge"}, "mesh must be"),
        ({"size": 0.0}, "size"),
        ({"gap": 0.0, "bc": "clamped-free"}, "closed ring"),
        ({"gap": 0.0, "bc": "free-free"}, "use bc 'closed'"),
        ({"bc": "closed"}, "needs gap 0"),
        ({"bc": "clamped-free", "clamp_arc": 1.0}, "clamp_arc"),
        ({"clamp_arc": 1e-3}, "only applies"),
        ({"gap": 0.3}, "circumference"),
    ],
)
def test_bad_input(kwargs, match):
    args = {"gap": 10e-3, "mesh": "coarse", "n_modes": 2}
    args.update(kwargs)
    with pytest.raises(RingsuiteError, match=match):
        ring = Ring.from_section(Section.rectangle(B, H), R_PAPER, args.pop("gap"))
        solid_modes(ring, **args)


def test_triangulated_and_structured_sections_agree():
    kw = {"n_modes": 4, "size": H / 2, "n_arc": 24}
    quad = solid_modes(
        Ring.from_section(Section.rectangle(B, H), R_PAPER, 10e-3), cell="quad", **kw
    )
    tri = solid_modes(Ring.from_section(Section.rectangle(B, H), R_PAPER, 10e-3), cell="tri", **kw)
    assert quad.extras.element_type == "hex27" and tri.extras.element_type == "wedge18"
    assert quad.kinds == tri.kinds
    ip = np.array(quad.kinds) == "in-plane"
    # in-plane bending hardly feels the section mesh; out-of-plane (twist) does
    np.testing.assert_allclose(tri.frequencies_hz[ip], quad.frequencies_hz[ip], rtol=1e-4)
    np.testing.assert_allclose(tri.frequencies_hz[~ip], quad.frequencies_hz[~ip], rtol=2e-3)


def test_asymmetric_section_couples_the_planes():
    """An internal bevel breaks the z-symmetry: in- and out-of-plane motion mix."""
    bevel = (
        np.array(
            [[-1.622, -0.5335], [1.622, -0.5335], [1.622, 0.5335], [-0.8, 0.5335], [-1.622, 0.0]]
        )
        * 1e-3
    )
    res = solid_modes(Ring.from_section(Section(bevel), R_PAPER, 10e-3), n_modes=6, mesh="coarse")
    ip = res.fraction("in_plane")
    assert np.allclose(res.fractions[:, :4].sum(axis=1), 1.0, rtol=0, atol=1e-12)
    assert np.max(np.minimum(ip, 1 - ip)) > 5e-3
    assert res.kinds[:2] == ("out-of-plane", "in-plane")


def test_placement_and_outer_radius_reading_do_not_change_the_modes():
    """A library Section placed off the origin gives the centred rectangle's modes; the
    outer-radius reading of Ring.from_section moves the centroid in by B/2."""
    from ringsuite.section import library_section

    sec = library_section("paper_rectangle")  # corner at the origin, 3.244 x 1.067 mm
    kw = {"n_modes": 3, "mesh": "coarse"}
    ref = solid_modes(Ring.from_section(Section.rectangle(B, H), R_PAPER - B / 2, 10e-3), **kw)
    a = solid_modes(Ring.from_section(sec, R_PAPER, 10e-3, radius_is="outer"), **kw)
    b = solid_modes(Ring.from_section(sec, R_PAPER - B / 2, 10e-3), **kw)
    assert a.extras.mesh.radius == pytest.approx(R_PAPER - B / 2, rel=1e-12)
    np.testing.assert_allclose(a.frequencies_hz, ref.frequencies_hz, rtol=1e-7)
    np.testing.assert_allclose(b.frequencies_hz, ref.frequencies_hz, rtol=1e-7)


def test_the_material_is_the_rings():
    """The solid takes E, ν, ρ from the ring: a stiffer, lighter material at the same
    geometry scales every frequency by √(E ρ₀ / E₀ ρ) (ν fixed)."""
    kw = {"n_modes": 3, "mesh": "coarse"}
    base = Ring.from_section(Section.rectangle(B, H), R_PAPER, 10e-3)
    other = base.with_material(Material(E=2 * MAT.E, rho=MAT.rho / 2, nu=MAT.nu))
    # to the round-off of the factorisation on these ill-conditioned matrices: SuperLU's LU of
    # 2A is exactly L (2U); CHOLMOD's Cholesky of 2A is sqrt(2) L, rounded (6e-9 measured)
    np.testing.assert_allclose(solid_modes(other, **kw).frequencies_hz,
                               2 * solid_modes(base, **kw).frequencies_hz, rtol=1e-7)
