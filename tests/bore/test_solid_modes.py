"""The 3D solid's in-bore modes (bore/solid_modes.py): invariants of the foundation and the
pre-stress, a closed ring on a uniform radial foundation against the beam's Fourier closed
form, and the installed split ring against the beam's in-bore modes (docs/bore.md, "The 3D
solid in the bore")."""

import math

import numpy as np
import pytest

from ringsuite.bore.bore import Bore
from ringsuite.bore.install import Installation
from ringsuite.bore.modes import InBoreSettings, in_bore_modes, liner_stiffness
from ringsuite.bore.solid_liner import running_face_points
from ringsuite.bore.solid_modes import in_bore_solid, solid_in_bore_modes
from ringsuite.errors import RingsuiteError
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section.library import library_section
from ringsuite.section.shape import Section
from ringsuite.solid.mesh import mesh_level
from ringsuite.solid.modes import solid_modes
from ringsuite.solid.statics import rigid_motions
from tests.bore.test_modes import fourier_in_plane

D, MAT = 89e-3, Material()
A, H = 3.244e-3, 1.067e-3
K_LINER = 1e7          # N/m²: the in-plane pairs at 2.2-7 kHz, the bending still a third


@pytest.fixture(scope="module")
def closed():
    """A closed rectangle 1 µm larger than the bore: uniform contact, q ≈ 9.7 N/m."""
    ring = Ring.from_section(Section.rectangle(A, H), D / 2 - A / 2 + 1e-6, 0.0, material=MAT)
    inst = Installation(ring, D, shear=False, elements=96, intervals=96)
    state = inst.solve(Bore(D, contact_stiffness=K_LINER))
    assert not state.light_gaps
    return ring, inst, state


def _rayleigh(model, x):
    return float(x @ (model.K @ x)), float(x @ (model.M @ x))


def test_rigid_translation_costs_the_foundation_over_half_the_arc(closed):
    """A rigid translation moves the face radially by cos θ: on a full-contact ring its
    Rayleigh quotient is k·(arc length)/(2·mass) (∫ cos² = half the arc), and with the
    pre-stress the contact load adds q π (½ ∫ q sin²θ / r dℓ, a load pointing at the axis);
    measured to 2e-11 (the face and arc quadratures integrate cos² exactly)."""
    _, inst, state = closed
    off = in_bore_solid(inst, state, mesh_level(1), InBoreSettings(K_LINER, prestress=False))
    on = in_bore_solid(inst, state, mesh_level(1), InBoreSettings(K_LINER))
    x = rigid_motions(off.mesh)[:, 0]
    r_face = off.mesh.radius + off.mesh.section_points[:, 0].max()
    k_x, mass = _rayleigh(off, x)
    assert k_x / mass == pytest.approx(K_LINER * 2 * math.pi * r_face / (2 * mass), rel=1e-9)
    q = float(np.mean(state.line_load))
    assert _rayleigh(on, x)[0] == pytest.approx(K_LINER * math.pi * r_face + q * math.pi,
                                                rel=1e-9)


def test_rotation_about_the_bore_axis_stays_free_under_the_gas(closed):
    """With 1 bar behind the ring the gas's follower stiffness joins K_σ and the contact
    load's: the rotation still costs round-off (measured 3.9e-6 of the load term, where the
    gas's own term alone, −p h_g 2π r_i², is 7× the load term: a missing or wrong-signed
    gas stiffness fails by that)."""
    _, inst, _ = closed
    state = inst.solve(Bore(D, contact_stiffness=K_LINER, gas_pressure=1e5))
    model = in_bore_solid(inst, state, mesh_level(1), InBoreSettings(K_LINER))
    x = rigid_motions(model.mesh)[:, 5]
    r_face = model.mesh.radius + model.mesh.section_points[:, 0].max()
    load_term = float(np.mean(state.line_load)) * 2 * math.pi * r_face**2
    r_i = model.mesh.radius + model.mesh.section_points[:, 0].min()
    assert 1e5 * H * 2 * math.pi * r_i**2 > 5 * load_term
    assert abs(_rayleigh(model, x)[0]) < 2e-5 * load_term


def test_the_gas_follower_against_its_closed_forms(closed):
    """inner_face_stiffness on the closed rectangle's straight back (radius r_i, height h,
    η_b from the centroid), 1 bar, xᵀKx = 2 p ΔV₂: an in-plane wave u_r = U cos 2θ,
    u_θ = V sin 2θ gives −p h π (U² + V² + 4UV) (the beam's −p ΔA, r-independent), a twist
    φ about the tangent through the centroid −2π p φ² (r_i h η_b + h³/12) (the face turning
    with the section: the beam's line of action through the axis); rigid translations
    nothing. Measured within 1.0e-3 and 3e-5 (rung 1's quadratic arc interpolating the
    waves and the circle; the same K on the mesh's own fields is the in-plane −p ΔA to 1e-15)."""
    from ringsuite.solid.loads import inner_face_stiffness

    _, inst, _ = closed
    mesh = in_bore_solid(inst, inst.solve(Bore(D, contact_stiffness=K_LINER)), mesh_level(1),
                         InBoreSettings(K_LINER, prestress=False)).mesh
    p = 1e5
    K = inner_face_stiffness(mesh, p)
    th = mesh.theta[:, None]
    eta, zeta = mesh.section_points[:, 0], mesh.section_points[:, 1]
    ones = np.ones((th.size, eta.size))

    def field(u_r, u_t, u_z):
        u = np.stack([u_r * np.cos(th) - u_t * np.sin(th), u_r * np.sin(th) + u_t * np.cos(th),
                      u_z], axis=-1)
        return u.ravel()

    U, V = 1e-6, 0.5e-6
    x = field(U * np.cos(2 * th) * ones, V * np.sin(2 * th) * ones, 0 * ones)
    assert x @ K @ x == pytest.approx(-p * H * math.pi * (U**2 + V**2 + 4 * U * V), rel=3e-3)
    phi = 1e-3
    x = field(-zeta[None, :] * phi * ones, 0 * ones, eta[None, :] * phi * ones)
    r_i, eta_b = mesh.radius + eta.min(), eta.min()
    twist = -2 * math.pi * p * phi**2 * (r_i * H * eta_b + H**3 / 12)
    assert x @ K @ x == pytest.approx(twist, rel=3e-3)
    for j in range(3):
        r = rigid_motions(mesh)[:, j]
        assert abs(r @ K @ r) < 1e-12 * abs(twist) / phi**2


def test_the_gas_moves_the_solids_modes_as_the_beams(paper_rectangle):
    """5 bar behind the paper's rectangle in its bore (groove 1e10 N/m², rung 1): on the
    beam's contact line the solid's liner load sits at the line's material point and Δq =
    p h there twists with the section, so its first mode falls by the beam's with its
    liner so (``liner='point'``; measured −84.9 against −87.6 Hz, −1.8 %); the beam in
    its bore (the liner's load through the crown's centre) moves by < 0.01 %."""
    inst, state = paper_rectangle
    gas = inst.solve(Bore(D, contact_stiffness=liner_stiffness(D), gas_pressure=5e5))
    beam = [in_bore_modes(inst, s, 2, groove_stiffness=1e10,
                          liner="point").frequencies_hz[0] for s in (state, gas)]
    line = [solid_in_bore_modes(inst, s, 4, spec=mesh_level(1), groove_stiffness=1e10,
                                contact="line").frequencies_hz[0] for s in (state, gas)]
    assert line[1] - line[0] == pytest.approx(beam[1] - beam[0], rel=0.1)
    assert line[1] - line[0] < -0.01 * line[0]
    central = [in_bore_modes(inst, s, 2, groove_stiffness=1e10).frequencies_hz[0]
               for s in (state, gas)]
    assert abs(central[1] / central[0] - 1) < 1e-4


def test_rotation_about_the_bore_axis_stays_free_under_the_prestress(closed):
    """K_σ of the installed hoop compression and the contact load's stiffness cancel on the
    rigid rotation about the axis (∫ (σ_xx + σ_yy) dV = −∫ q r dℓ by equilibrium): its energy
    against the load term alone, q·2π r², is round-off and the arc's interpolation."""
    _, inst, state = closed
    model = in_bore_solid(inst, state, mesh_level(1), InBoreSettings(K_LINER))
    x = rigid_motions(model.mesh)[:, 5]
    r_face = model.mesh.radius + model.mesh.section_points[:, 0].max()
    load_term = float(np.mean(state.line_load)) * 2 * math.pi * r_face**2
    assert abs(_rayleigh(model, x)[0]) < 2e-5 * load_term     # measured 5.4e-6 (rung 2: 1.2e-6)
    assert model.rigid_modes == 2          # the rotation and the axial translation


def _in_plane(res):
    f = res.frequencies_hz[np.array(res.kinds) == "in-plane"]
    return np.unique(np.round(f, 2))


def test_closed_ring_on_a_uniform_foundation_against_the_beam(closed):
    """Solid (rung 1, no pre-stress) against the beam's Fourier form of the same ring on the
    same foundation, order 2: the foundation's share of ω² agrees within 5e-4 (measured
    −1.8e-4; −3.7e-5 converged; without the face's Poisson contraction in the beam's liner
    −9.3e-4, converged −7.9e-4), and the solid with the liner is as close to the beam as the
    free solid is (3.7e-3 against 3.1e-2 at rung 1)."""
    ring, inst, state = closed
    res = solid_in_bore_modes(inst, state, 16, spec=mesh_level(1), prestress=False)
    assert res.rigid_body_modes == 2
    free = solid_modes(ring, "closed", 8, mesh=mesh_level(1))
    fk, f0 = _in_plane(res)[1], _in_plane(free)[0]      # order 2 (order 1 the translation)
    bk, b0 = (fourier_in_plane(ring, 2, k)[0] / (2 * math.pi) for k in (K_LINER, 0.0))
    assert (fk**2 - f0**2) / (bk**2 - b0**2) == pytest.approx(1.0, abs=5e-4)
    assert abs(fk / bk - 1) < 5e-3


def test_extensional_family_on_a_stiff_liner_meets_the_faces_poisson_contraction(closed):
    """The closed ring on the cast-iron liner (8.42e9 N/m²: the face held radially), no
    pre-stress, the extensional pairs n = 1, 2 (v ≈ V sin nθ, ≈ n c/R): the liner holds the
    face, whose radial motion carries the section's own Poisson contraction −ν ε a/2, so
    the centroid moves out by ν ε a/2 and the hoop strain grows by ν a/(2R) (1.1 %). The
    beam's in-bore modes within 1e-6 of their Fourier form, the solid (rung 1) within 1.5e-3
    of the beam (measured −6.7e-4, −7.4e-4; the rigid section's beam, before, +1.09 %, +1.19 %)."""
    ring, inst, state = closed
    k = liner_stiffness(D)
    beam = in_bore_modes(inst, state, 48, stiffness=k, prestress=False)
    solid = solid_in_bore_modes(inst, state, 72, spec=mesh_level(1), stiffness=k,
                                prestress=False)
    fb, fs = _in_plane(beam), _in_plane(solid)
    for n in (1, 2):
        closed_form = fourier_in_plane(ring, n, k)[0] / (2 * math.pi)
        rigid_section = fourier_in_plane(ring, n, k, poisson=False)[0] / (2 * math.pi)
        b = fb[np.argmin(np.abs(fb / closed_form - 1))]
        s = fs[np.argmin(np.abs(fs / closed_form - 1))]
        assert b == pytest.approx(closed_form, rel=1e-6), n
        assert abs(s / b - 1) < 1.5e-3, (n, s / b - 1)
        assert s / rigid_section - 1 > 9e-3, n         # the effect is there: 1.1 %, 1.2 %


@pytest.fixture(scope="module")
def paper_rectangle():
    ring = Ring.from_section(library_section("paper_rectangle"), 45.1e-3, 12e-3,
                             radius_is="outer").with_free_shape("uniform", 0.3e-3, D)
    inst = Installation(ring, D)
    return inst, inst.solve(Bore(D, contact_stiffness=liner_stiffness(D)))


def test_the_gas_behind_a_split_ring_leaves_the_axial_translation_free(paper_rectangle):
    """2 bar behind the designed rectangle, the face contact, no groove: the symmetrised
    follower on the open inner face couples the axial translation to the tilts by half the
    gas's net force F (the exact follower: 0 one way, F the other; here uz·K·tilt_Y =
    F_x/2 to 3.8e-6, F_x = 0.059 N its closed form), which made the translation a mode
    ("rigid-body modes not separated ... refine the grid", 3.7 Hz; 11.2i Hz on the
    circular ring). Held
    mass-orthogonal to it, one rigid mode is left, the rotation, well below the first
    elastic mode."""
    from ringsuite.solid.loads import inner_face_load, inner_face_stiffness

    inst, _ = paper_rectangle
    gas = inst.solve(Bore(D, contact_stiffness=liner_stiffness(D), gas_pressure=2e5))
    model = in_bore_solid(inst, gas, mesh_level(1), InBoreSettings(liner_stiffness(D)))
    R = rigid_motions(model.mesh)
    F = R[:, :3].T @ inner_face_load(model.mesh, 2e5)
    # the open face's net force, 2 p h r_i sin θ_t (the arc ends at ±θ_t from the gap)
    m = model.mesh
    r_i = m.radius + m.section_points[:, 0].min()
    h = np.ptp(m.section_points[:, 1])
    theta_t = math.pi - m.arc_angle / 2
    assert abs(F[0]) == pytest.approx(2 * 2e5 * h * r_i * math.sin(theta_t), rel=1e-3)
    Kg = inner_face_stiffness(model.mesh, 2e5)
    assert R[:, 2] @ Kg @ R[:, 4] == pytest.approx(F[0] / 2, rel=1e-5)    # 3.8e-6
    assert model.rigid_modes == 1 and model.held.shape[1] == 1
    res = solid_in_bore_modes(inst, gas, 2, spec=mesh_level(1))
    assert res.rigid_frequencies_hz.size == 1
    assert abs(res.rigid_frequencies_hz[0]) < 0.1 * res.frequencies_hz[0]


def test_installed_split_ring_on_the_contact_line_is_the_beams(paper_rectangle):
    """The paper's rectangle, designed for a uniform pressure, pre-stressed, the liner on
    the beam's contact line and the groove at 1e10 N/m²: the solid's first six modes pair
    with the beam's in-bore modes by MAC > 0.99 within 3 % (rung 1; measured 0.2-2.5 %;
    rung 2 within 1 % and 0.5 % out of plane, docs/bore.md)."""
    inst, state = paper_rectangle
    beam = in_bore_modes(inst, state, 6, groove_stiffness=1e10, liner="point")
    solid = solid_in_bore_modes(inst, state, 8, spec=mesh_level(1), groove_stiffness=1e10,
                                contact="line")
    assert solid.rigid_body_modes == 1
    assert list(solid.kinds[:6]) == list(beam.kinds)
    ratio = solid.frequencies_hz[:6] / beam.frequencies_hz
    assert np.all(np.abs(ratio - 1) < 3e-2), ratio


def test_cold_case_on_the_contact_line_is_the_beam_with_a_knife_edge_load():
    """The default in-bore case (no groove: the mean plane held, pre-stressed), the paper's
    rectangle on its contact line, G = E/2(1+ν) in both, rung 2: the solid's contact load
    acts at a material point of the face, which twists with the section (the load-height
    term ½ q η_c φ² of a knife edge); the beam with that term (``liner="point"``) pairs with
    the solid's first two modes within 0.3 % (measured +0.12, +0.04 %; rung 3 +0.03, 0.00 %),
    the beam in its bore (its line of action through the shear centre) stands 1.2 % and
    0.7 % above it (docs/bore.md, "The two lowest modes of the cold case")."""
    mat = Material(E=MAT.E, G=MAT.G_isotropic, rho=MAT.rho, nu=MAT.nu)
    ring = Ring.from_section(library_section("paper_rectangle"), 45.1e-3, 12e-3,
                             radius_is="outer", material=mat).with_free_shape("uniform",
                                                                               0.3e-3, D)
    inst = Installation(ring, D, elements=48, intervals=60)    # the cold modes to 1e-6
    state = inst.solve(Bore(D, contact_stiffness=liner_stiffness(D)))
    solid = solid_in_bore_modes(inst, state, 4, spec=mesh_level(2), contact="line")
    f = solid.frequencies_hz[:2]
    assert list(solid.kinds[:2]) == ["out-of-plane"] * 2
    knife = in_bore_modes(inst, state, 2, liner="point").frequencies_hz
    bore = in_bore_modes(inst, state, 2).frequencies_hz
    assert np.all(np.abs(f / knife - 1) < 3e-3), f / knife - 1
    assert np.all(bore / f - 1 > 5e-3), bore / f - 1


def test_refusals(paper_rectangle, closed):
    inst, state = paper_rectangle
    with pytest.raises(RingsuiteError, match="contact must be one of"):
        solid_in_bore_modes(inst, state, 4, contact="band")
    ring = Ring.from_section(library_section("paper_table3"), 45.1e-3, 12e-3,
                             radius_is="outer")
    from ringsuite.solid.mesh import build_mesh
    with pytest.raises(RingsuiteError, match="no cylindrical running face"):
        running_face_points(build_mesh(ring, mesh_level(1), "free-free"))
    from ringsuite.bore.solid_liner import patch_rows

    taper = Ring.from_section(library_section("taper_face"), 45.1e-3, 12e-3,
                              radius_is="outer")
    with pytest.raises(RingsuiteError, match="contact 'patch' needs a crowned"):
        patch_rows(build_mesh(taper, mesh_level(1), "free-free"), taper, np.ones_like, 1e9)


def test_the_face_over_its_height_is_a_twist_foundation_on_the_faces_rotation():
    """The liner spread over the running face (k/h_f) resists the face's rotation by
    ½ k h_f²/12 φ_f² per unit bore length, φ_f = φ + ν (a/2) κ_op the section's twist plus
    the face's anticlastic turn (the section's Poisson field; the beam's contact line has
    neither): the closed ring's out-of-plane modes (no pre-stress) are the beam's Fourier
    form with that twist foundation, n = 1 (the tilt, rigid on a line) and 2 at rung 2
    within 3e-3 on the cast-iron liner, 8.42e9 N/m² (measured 3.3e-4, 2.0e-3; rung 3
    1.1e-3, 2.3e-3, converged; on 1e8 N/m² 4e-5, 9e-5). On φ alone (the beam before)
    the cast iron's solid is 1.0 % and 1.5 % above, the flat face's residual of the paper's
    ring (docs/bore.md, "The flat face's residual"); without the foundation n = 2 is 4 %
    lower."""
    from ringsuite.beam.strain_operators import beam_coefficients, poisson_face_rotation
    from ringsuite.bore.reference import reference
    from tests.bore import fourier

    k = liner_stiffness(D)
    ring = Ring.from_section(Section.rectangle(A, H), D / 2 - A / 2 + 1e-6, 0.0, material=MAT)
    inst = Installation(ring, D, shear=False, elements=48, intervals=48)
    state = inst.solve(Bore(D, contact_stiffness=k))
    ref = reference(ring, D, elements=48, shear=False)
    coef = beam_coefficients(ring, "curved", warping=ref.model.warping, shear=False)
    sec = ring.section
    c = poisson_face_rotation(sec, MAT.nu, A / 2 - sec.y_alpha, -sec.z_alpha)
    assert c[2] == pytest.approx(MAT.nu * A / 2, rel=1e-9)
    face, twist, plain = [], [], []
    for n in (1, 2):
        K, Mm, d, w = fourier.ring_matrices(coef, n, ref.fields)
        wb = w * (D / 2) / ref.radius
        op = np.ix_(*[[i for i in fourier.OUT_OF_PLANE if Mm[i, i] > 0]] * 2)
        for out, ci in ((face, c), (twist, None)):
            Kt = K + fourier.face_twist_foundation(coef, d, wb, k * H**2 / 12, ci)
            out.append(fourier.frequencies(Kt[op], Mm[op])[0])
        plain.append(fourier.frequencies(K[op], Mm[op])[0])
    res = solid_in_bore_modes(inst, state, 8, spec=mesh_level(2), prestress=False)
    f = np.unique(np.round(res.frequencies_hz[np.array(res.kinds) == "out-of-plane"], 3))
    np.testing.assert_allclose(f[:2], face, rtol=3e-3)
    assert f[1] > 1.04 * plain[1]
    assert np.all(f[:2] / np.array(twist) - 1 > 8e-3), f[:2] / np.array(twist) - 1


@pytest.fixture(scope="module")
def closed_crowned():
    """paper_table3 closed, its crown 1 µm over the 89 mm bore, on the cast-iron liner:
    uniform contact, q ≈ 316 N/m."""
    from tests.bore.test_face import closed_ring_in_bore

    return closed_ring_in_bore("paper_table3")


def _section_twist(mesh, z_c: float) -> np.ndarray:
    """Every section turned by 1 rad about its tangent through (η = 0, ζ = z_c): u_r =
    −(ζ − z_c), u_z = η (linear in the section: exact on the mesh)."""
    th = mesh.theta[:, None]
    eta, zeta = mesh.section_points[:, 0][None, :], mesh.section_points[:, 1][None, :]
    u_r = -(zeta - z_c) * np.ones_like(th)
    return np.stack([u_r * np.cos(th), u_r * np.sin(th), eta * np.ones_like(th)],
                    axis=-1).ravel()


def test_the_patch_contact_has_the_beams_radial_and_twist_stiffness(closed_crowned):
    """``contact="patch"`` on the closed crowned ring: springs k/(2b) over |z − z_c| < b =
    √(3 q ρ / k). A rigid translation costs the radial line stiffness k over half the arc,
    k π r_face (as the face's liner); every section turned about its tangent through the
    crown costs the patch's twist stiffness k b²/3 = q ρ (the closed form of the Winkler
    crown, whatever its modulus) over the arc, q ρ 2π r_face: both within 1e-5 (measured
    3e-6: the mesh's face is straight chords of 268 µm under the crown, so the patch's
    points lie up to 0.25 µm inside r_face, and the twist's e_r is interpolated along the
    arc; the Gauss points on the patch's part of each face edge integrate the springs
    exactly)."""
    from ringsuite.bore.face import face_profile

    ring, inst, state = closed_crowned
    q = float(np.mean(state.line_load))
    assert np.ptp(state.line_load) < 1e-6 * q and q > 100
    k, rho = liner_stiffness(D), face_profile(ring).crown_radius
    model = in_bore_solid(inst, state, mesh_level(1), InBoreSettings(k, prestress=False),
                          contact="patch")
    Kf, mesh = model.foundation, model.mesh
    r_face = mesh.radius + mesh.section_points[:, 0].max()
    x = rigid_motions(mesh)[:, 0]
    assert x @ Kf @ x == pytest.approx(k * math.pi * r_face, rel=1e-5)
    t = _section_twist(mesh, 0.0)
    assert t @ Kf @ t == pytest.approx(q * rho * 2 * math.pi * r_face, rel=1e-5)
    # the patch, b ≈ 46 µm, is far inside the face (h_f/2 = 536 µm): ≪ the face's k h²/12
    assert q * rho < 0.02 * k * H**2 / 12
    assert model.rigid_modes == 2         # the patch holds the tilts (q ρ against the twist)


def test_the_patch_on_a_flat_face_is_the_face_contact(closed):
    """A flat face (ρ = ∞): the patch is the whole face, its springs k/h_f: the ``face``
    contact's K_f to 1e-9 (the face's ends read from the polygon), whose twist stiffness
    is k h_f²/12."""
    _, inst, state = closed
    settings = InBoreSettings(K_LINER, prestress=False)
    face = in_bore_solid(inst, state, mesh_level(1), settings, contact="face").foundation
    patch = in_bore_solid(inst, state, mesh_level(1), settings, contact="patch")
    assert abs(patch.foundation - face).max() < 1e-9 * abs(face).max()     # measured 4.5e-10
    t = _section_twist(patch.mesh, 0.0)
    r_face = patch.mesh.radius + A / 2
    # measured 1.5e-6: the arc's polynomial interpolation of the field's e_r at the nodes
    assert t @ face @ t == pytest.approx(K_LINER * H**2 / 12 * 2 * math.pi * r_face, rel=1e-5)


def test_the_patch_follows_the_line_load_along_the_arc(paper_table3_cold):
    """The split crowned ring (paper_table3, the free shape pressing uniformly: q 0…201 N/m
    along the arc, lowest near the tips): the sections turned by φ(θ) = (1 − θ/α)⁴ (weighted
    toward the first tip) cost ∫ q(θ) ρ φ² dℓ over the contact, the beam's patch term with b
    from q at each point: the integral on 20 001 points of the installed q against the
    solid's 48 × 4 Gauss points per arc element within 1e-4 (measured 8e-6; a patch of the
    mean load's b, as the first 3D check outside the package, is 6.5 % off); a pressing
    tip's rolling costs P ρ (the face's rotation of a rigid twist is 1, to 1e-12)."""
    from ringsuite.bore.face import face_profile
    from ringsuite.bore.solid_liner import liner_rows, tip_rolling

    inst, state = paper_table3_cold
    rho, k = face_profile(inst.ring).crown_radius, liner_stiffness(D)
    model = in_bore_solid(inst, state, mesh_level(1), InBoreSettings(k, prestress=False),
                          contact="patch")
    mesh, arc = model.mesh, model.mesh.arc_angle
    t = _section_twist(mesh, 0.0)
    weighted = (t.reshape(mesh.theta.size, -1, 3)
                * ((1 - mesh.theta / arc) ** 4)[:, None, None]).ravel()
    th = np.linspace(0.0, arc, 20001)
    q = np.interp(inst.ref.theta_tip + th, state.angle, state.line_load)
    r_face = mesh.radius + mesh.section_points[:, 0].max()
    expected = rho * np.trapezoid(np.maximum(q, 0.0) * (1 - th / arc) ** 8, th) * r_face
    assert weighted @ model.foundation @ weighted == pytest.approx(expected, rel=1e-4)
    P = np.asarray(state.tip_forces)
    assert np.all(P > 0)
    roll = tip_rolling(mesh, liner_rows(mesh, "patch", inst, state, k).rolling, P)
    assert t @ roll @ t == pytest.approx(P.sum() * rho, rel=1e-12)


@pytest.fixture(scope="module")
def paper_table3_cold():
    mat = Material(E=MAT.E, G=MAT.G_isotropic, rho=MAT.rho, nu=MAT.nu)
    ring = Ring.from_section(library_section("paper_table3"), 45.1e-3, 12e-3,
                             radius_is="outer", material=mat).with_free_shape("uniform",
                                                                               0.3e-3, D)
    inst = Installation(ring, D)
    return inst, inst.solve(Bore(D, contact_stiffness=liner_stiffness(D)))


@pytest.fixture(scope="module")
def designed_bevel():
    """The internal bevel designed for a uniform pattern (45.1 mm outer, 12 mm gap), a coarse
    beam (48 elements) and the solid's rung 1 on its installed circle."""
    from ringsuite.bore.solid_check import installed_circle_ring
    from ringsuite.solid.mesh import build_mesh

    ring = Ring.from_section(library_section("internal_bevel"), 45.1e-3, 12e-3,
                             radius_is="outer").with_free_shape("uniform", 0.3e-3, D)
    inst = Installation(ring, D, elements=48, intervals=60)
    mesh = build_mesh(installed_circle_ring(ring, inst.ref.radius), mesh_level(1), "free-free")
    return inst, mesh


def _spring_moments(mesh, rows):
    """Per arc point of the liner's rows: θ, Σ measure [m] (r dθ times the springs' share of
    k per length), their mean axial position z̄ and Σ measure (z − z̄)² / Σ measure [m²], z
    the points' axial position read through the rows (a field u_r = z over u_r = 1)."""
    m = len(mesh.section_points)
    z_node = mesh.section_points[np.arange(mesh.n_nodes) % m, 1]
    x = mesh.nodes
    e_r = x * [1.0, 1.0, 0.0] / np.hypot(x[:, 0], x[:, 1])[:, None]
    one = rows.radial @ e_r.ravel()                  # the arc's interpolation: 1 ± 2e-4
    z = (rows.radial @ (e_r * z_node[:, None]).ravel()) / np.where(one == 0.0, 1.0, one)
    th, inv = np.unique(rows.theta, return_inverse=True)
    w = np.bincount(inv, rows.measure)
    mean = np.bincount(inv, rows.measure * z) / w
    var = np.bincount(inv, rows.measure * (z - mean[inv]) ** 2) / w
    return th, w, mean, var


@pytest.mark.parametrize("k, gas, state_kind", [
    (liner_stiffness(D), 0.0, "lower edge"),       # the designed bevel: lifted all round
    (1e7, 0.0, "mixed"),                           # a soft liner: flush but near the tips
    (liner_stiffness(D), 5e5, "middle")])          # 5 bar: the statics keep the middle
def test_the_solids_liner_follows_the_statics_contact_state(designed_bevel, k, gas,
                                                            state_kind):
    """The solid's face contact puts the liner where the beam's statics have it (the one
    rule, ``face.pressed_edge`` in ``Installation.solve``): on the lower edge's node line
    where the twisted face rests on it, over the face's height where it stays flush (spread
    z̄ at the face's middle, variance h_f²/12), at the face's middle on a knife edge where
    the statics kept the middle but the twist lifts the face; the tips on the beam's tip
    line. At every arc point the springs sum to the beam's k per length, so the total is k
    times the contact length D/2 × the arc (full contact), the beam's k Σ w over its
    contact quadrature to 1e-9. Before, the face contact was the flush face everywhere."""
    from ringsuite.bore.face import face_profile
    from ringsuite.bore.solid_liner import liner_rows, running_face_points

    inst, mesh = designed_bevel
    state = inst.solve(Bore(D, contact_stiffness=k, gas_pressure=gas),
                       second_order=state_kind == "mixed")   # its tips: the pre-stressed twist
    assert not state.light_gaps
    rows = liner_rows(mesh, "face", inst, state, k)
    th, w, mean, var = _spring_moments(mesh, rows)
    from ringsuite.bore.solid_liner import _arc_rows

    assert np.allclose(w / (0.5 * D * _arc_rows(mesh, None)[3]), 1.0, rtol=1e-12)
    face = running_face_points(mesh)
    middle = float(face.weights @ (face.interp @ mesh.section_points[:, 1]))
    h = face_profile(inst.ring).height
    lower = middle - h / 2
    if state_kind == "lower edge":
        assert np.allclose(mean, lower, atol=1e-7 * h) and np.all(var < 1e-9 * h**2)
    elif state_kind == "middle":
        assert np.allclose(mean, middle, atol=1e-7 * h) and np.all(var < 1e-9 * h**2)
    else:                # where the statics' contact line is on the lower edge: that edge
        beam = np.interp(inst.ref.theta_tip + th, state.angle, state.contact_line_m)
        on_edge = beam < -0.49 * h
        assert 0 < on_edge.sum() < 0.2 * th.size
        assert np.allclose(mean[on_edge], lower, atol=1e-7 * h)
        flush = np.abs(beam) < 1e-12 * h
        assert flush.sum() > 0.8 * th.size
        assert np.allclose(mean[flush], middle, atol=1e-7 * h)
        assert np.allclose(var[flush], h**2 / 12, rtol=1e-6)
    # the springs' total: k per length at every arc point, the beam's k Σ w in all
    q = np.interp(inst.ref.theta_tip + rows.theta, state.angle, state.line_load)
    total = float(rows.measure @ (q > 0.0))
    assert total == pytest.approx(0.5 * D * mesh.arc_angle, rel=1e-9)
    m = inst.mult
    touching = np.interp(inst.ref.angle(m.quad_s), state.angle, state.line_load) > 0.0
    assert total == pytest.approx(float(m.quad_w @ touching), rel=1e-9)
    # the tips where the beam's are: its rigid point contacts rest on the lower edge
    tip_z = [float(t.weights @ (t.interp @ mesh.section_points[:, 1])) for t in rows.tips]
    expected = middle if state_kind == "middle" else lower
    assert np.allclose(tip_z, expected, atol=1e-7 * h), (tip_z, expected)


def test_a_lifted_faces_springs_are_the_beams_pressed_strip(designed_bevel):
    """Where the beam's statics rest the flat face on its lower edge and the installed load
    and twist lift it there, the solid's ``face`` springs are the beam's strip (its
    ``liner="patch"``): k/h_f per area over [edge, edge + c], c = √(2 q h_f/(k |φ|)), so at
    each arc point they sum to k c/h_f per length and their first moment about the edge is
    k c²/(2 h_f) (1e-10, the closed form, not ``face.lifted_strip``); where the twist turns
    the other edge out, or is too small to lift the face (c ≥ h_f), the knife edge on the
    lower edge's line (k per length, no moment), as the beam's. The load stays on the edge
    line (its rows: weight 1). A synthetic state: the designed bevel's with q(θ) = 176 (1 +
    ½ cos 3θ) N/m and φ(θ) = −6e-3 (sin(θ/2) − 0.15) rad (lifted onto the upper edge within
    17° of the tips, c ≥ h_f about 17°). Before, the springs were the edge line everywhere."""
    import dataclasses

    from ringsuite.bore.face import face_profile
    from ringsuite.bore.solid_liner import _arc_rows, liner_rows

    inst, mesh = designed_bevel
    k = liner_stiffness(D)
    state = inst.solve(Bore(D, contact_stiffness=k), second_order=False)
    assert np.all(state.contact_edge[:inst.mult.quad_s.size] == -1)
    ang = state.angle - inst.ref.theta_tip
    state = dataclasses.replace(state, line_load=176.0 * (1 + 0.5 * np.cos(3 * ang)),
                                twist=-6e-3 * (np.sin(ang / 2) - 0.15))
    rows = liner_rows(mesh, "face", inst, state, k)
    springs = getattr(rows, "springs", None) or (rows.radial, rows.theta, rows.measure)
    th, s0, zbar, _ = _spring_moments(mesh, dataclasses.replace(
        rows, radial=springs[0], theta=springs[1], measure=springs[2]))
    r_dth = 0.5 * D * _arc_rows(mesh, None)[3]
    h = face_profile(inst.ring).height
    pts = mesh.section_points
    lower = pts[pts[:, 0] >= pts[:, 0].max() - 1e-12 * h, 1].min()
    a = inst.ref.theta_tip + th
    q = np.interp(a, state.angle, state.line_load)
    phi = np.interp(a, state.angle, state.twist)
    c = np.sqrt(2 * q * h / (k * np.abs(phi)))
    strip = (phi < 0) & (c < h)
    assert 0.05 < np.mean(~strip) < 0.2 and np.any(phi > 0) and np.any((phi < 0) & (c >= h))
    per_length, moment = s0 / r_dth, s0 * (zbar - lower) / r_dth
    assert np.allclose(per_length[strip], c[strip] / h, rtol=1e-10, atol=0)
    assert np.allclose(moment[strip], c[strip] ** 2 / (2 * h), rtol=1e-10, atol=0)
    assert np.allclose(per_length[~strip], 1.0, rtol=1e-10)
    assert np.allclose(moment[~strip], 0.0, atol=1e-10 * h)
    _, w, mean, _ = _spring_moments(mesh, rows)                 # the load: the edge line
    assert np.allclose(w / r_dth, 1.0, rtol=1e-12) and np.allclose(mean, lower, atol=1e-7 * h)


def test_what_the_solid_has_that_the_beam_has_not_is_said(paper_rectangle, designed_bevel):
    """``compare --in-bore`` names what differs between its two models: the flush rectangle's
    face holds the tilts elastically where the beam (no groove) holds its mean plane (or,
    without the pre-stress, counts them rigid: the patch too); the designed bevel rests on
    its edge line all round (the tilts held as the beam's), and the groove holds the tilts
    of both: like for like. The unilateral reference says that it is one."""
    from ringsuite.bore.solid_modes import unlike_beam

    inst, state = paper_rectangle
    assert len(unlike_beam(inst, state, "face", 0.0)) == 1
    assert unlike_beam(inst, state, "face", 1e9) == ()
    assert unlike_beam(inst, state, "patch", 0.0) == ()
    assert unlike_beam(inst, state, "line", 0.0) == ()
    # without the pre-stress the beam counts its tilts rigid, the patch holds them
    assert len(unlike_beam(inst, state, "patch", 0.0, prestress=False)) == 1
    assert unlike_beam(inst, state, "line", 0.0, prestress=False) == ()
    assert len(unlike_beam(inst, state, "unilateral", 1e9)) == 1      # the reference
    bevel, _ = designed_bevel
    on_edge = bevel.solve(Bore(D, contact_stiffness=liner_stiffness(D)), second_order=False)
    assert on_edge.contact_edges()["lower"] == 1.0
    assert unlike_beam(bevel, on_edge, "face", 0.0) == ()


@pytest.mark.slow
@pytest.mark.parametrize("contact", ["face", "line"])
def test_compare_in_bore_on_the_bevel_is_like_for_like(contact):
    """``compare --in-bore`` on the internal bevel designed for a uniform pattern (45.1 mm
    outer, 12 mm gap, 89 mm bore, cast-iron liner, no groove, rung 2), each contact with its
    like-for-like beam: ``face`` (springs on the lifted face's pressed strip, the load on
    the pressed edge's line) beside the beam's default ``patch`` (the same strip), ``line``
    (the knife edge on the pressed edge) beside the beam's ``point``. The six lowest pairs
    within 0.6 % and MAC > 0.99, the first four within 0.15 % (measured: face −0.13,
    −0.03, −0.05, −0.09, −0.20, −0.43 %, rung 3 within 0.03 %; before, the solid's knife
    edge beside the beam's strip, +2.90 … −0.07 %; line −0.09 … −0.42 %), and nothing said
    unlike (docs/bore.md, "The solid's liner on the lifted face's strip"; with the solid
    over the flush face, as before "The liner follows the statics' contact state", −72 …
    −13 %, the first at MAC 0.75). 3-9 s wall each at load 3-9, 0.54 GB."""
    from ringsuite.analysis.beam_vs_solid import compare_in_bore

    ring = Ring.from_section(library_section("internal_bevel"), 45.1e-3, 12e-3,
                             radius_is="outer").with_free_shape("uniform", 0.3e-3, D)
    cmp = compare_in_bore(ring, Bore(D, contact_stiffness=liner_stiffness(D)), 6,
                          spec=mesh_level(2), contact=contact)
    assert cmp.liner_load == ("patch" if contact == "face" else "point")
    assert cmp.not_like_for_like == ()
    rows = list(cmp.pairs.rows())
    diff = np.array([r[5] for r in rows])
    mac = np.array([r[6] for r in rows])
    assert [r[1] for r in rows] == ["out-of-plane"] * 6
    assert np.all(np.abs(diff) < 6e-3), diff
    assert np.all(np.abs(diff[:4]) < 1.5e-3), diff
    assert np.all(mac > 0.99), mac


@pytest.mark.slow
def test_the_solids_own_unilateral_contact_rests_on_the_pressed_edges_strip(designed_bevel):
    """The reference (``contact="unilateral"``): the designed bevel's solid closed onto a
    Winkler liner k/h_f over its face, springs only where it presses, its mean plane held as
    the beam's statics hold it. Against independent models: its line load is the beam's
    statics' q within 1.5 % over the middle half of the arc, 3 % but for the tips' tenths
    (measured 0.23 % at the back, 1.1 % and 2.2 %); its back twist the beam's linear twist
    on the pressed edge within 4 % (measured −19.82 against −19.42 arcmin, rung 2 −19.98);
    it presses a strip at the lower edge whose width at the back is the Winkler form
    c = √(2 q h_f / (k |φ|)) of a rigidly turned face within 15 % (measured 7.2 % of h_f
    against 8.3 %; rung 2 8.6 %), the rest of the face lifted; a distorted bore is its gap.
    Rung 1, three states of nine factorisations each, 1.3-2.1 s at load 3: slow."""
    from ringsuite.bore import solid_modes
    from ringsuite.bore.face import face_profile
    from ringsuite.bore.solid_liner import contact_points
    from ringsuite.solid.modes import centroid_line

    inst, _ = designed_bevel
    k = liner_stiffness(D)
    state, own, model, q_solid, q_beam, theta = _own_contact(inst, Bore(D, contact_stiffness=k))
    mesh = model.mesh
    assert own.settled and model.rigid_modes == 2
    face = contact_points(mesh, "unilateral")
    n = face.weights.size
    z = face.interp @ mesh.section_points[:, 1]
    rows = solid_modes.liner_rows(mesh, "unilateral", inst, state, k)
    w = rows.measure.reshape(-1, n)
    half = math.pi - inst.ref.theta_tip
    err = np.abs(q_solid / q_beam - 1)
    assert np.all(err[np.abs(theta - math.pi) < 0.5 * half] < 1.5e-2)  # measured 1.1 %
    assert np.all(err[np.abs(theta - math.pi) < 0.8 * half] < 3e-2)    # 2.2 %
    back = int(np.argmin(np.abs(theta - math.pi)))
    pressed = own.penetration.reshape(-1, n)[back] > 0.0
    h = face_profile(inst.ring).height
    assert np.all(z[pressed] < z.min() + 0.2 * h)                 # the lower edge's strip
    phi = centroid_line(mesh, own.displacement.reshape(1, -1, 3)).phi[0]
    st = inst.ref.theta_tip + mesh.theta
    j = int(np.argmin(np.abs(st - math.pi)))
    beam = float(np.interp(math.pi, state.angle, state.linear_twist))
    assert phi[j] / beam - 1 == pytest.approx(0.0, abs=4e-2)
    c = float(w[back] @ pressed / w[back].sum()) * h
    form = math.sqrt(2 * q_solid[back] * h / (k * abs(phi[j])))
    assert c / form - 1 == pytest.approx(0.0, abs=0.15)
    # the bore's distortion is the liner's gap: 20 µm narrower / wider (order 0) move the
    # mean load over the middle half as the beam's (measured +3.01 / −3.02 N/m against
    # +2.88 / −2.88, 4.5 %)
    mid = np.abs(theta - math.pi) < 0.5 * half
    for a in (-20e-6, 20e-6):
        _, _, _, qs, qb, _ = _own_contact(inst, Bore(D, distortion=((0, a, 0.0),),
                                                     contact_stiffness=k))
        d_solid, d_beam = (qs - q_solid)[mid].mean(), (qb - q_beam)[mid].mean()
        assert np.sign(d_beam) == -np.sign(a)
        assert d_solid / d_beam - 1 == pytest.approx(0.0, abs=0.1), (d_solid, d_beam)


@pytest.mark.slow
@pytest.mark.parametrize("groove", [0.0, 1e9])
def test_the_beams_pressed_strip_meets_the_solids_own_contact(groove):
    """The beam's in-bore modes on the designed bevel (45.1 mm outer, 12 mm gap, 89 mm bore,
    cast-iron liner), a lifted flat face linearised on its pressed strip (``patch``, the
    default), against the reference, the solid in its own unilateral contact (rung 2).
    Measured (beam − solid): no groove −5.71, −2.30, −1.28, −1.08, −0.81, −1.06 %; the
    1e9 N/m² groove −1.98, −2.06, −2.41, −1.88, −0.95 (in plane), −1.83 %, every MAC
    ≥ 0.99. On the knife edge (before) −8.45, −3.50, −1.85, −1.56, −1.10, −1.40 % and, with
    the groove, −6.92 … −3.61 % and the in-plane pair +17.4 % at MAC 0.52 (its radial
    support k, not the strip's k c/h_f): fails. What is left on the first mode is the
    state: the reference's is linear (the back's twist −19.8′, its strip the wider), the
    beam's second order (−29.1′; docs/bore.md, "The lifted face's strip, linearised").
    3.8-4.8 s CPU: slow."""
    from ringsuite.analysis.beam_vs_solid import compare_in_bore

    ring = Ring.from_section(library_section("internal_bevel"), 45.1e-3, 12e-3,
                             radius_is="outer").with_free_shape("uniform", 0.3e-3, D)
    cmp = compare_in_bore(ring, Bore(D, contact_stiffness=liner_stiffness(D)), 6,
                          spec=mesh_level(2), groove_stiffness=groove, contact="unilateral")
    rows = list(cmp.pairs.rows())
    diff = np.array([r[5] for r in rows])
    mac = np.array([r[6] for r in rows])
    assert np.all(mac > 0.98), mac
    if groove:
        assert np.all(np.abs(diff) < 3e-2), diff               # measured ≤ 2.41 %
    else:
        assert abs(diff[0]) < 6.5e-2, diff                     # measured 5.71 %
        assert np.all(np.abs(diff[1:]) < 2.5e-2), diff         # 2.30 %


def _own_contact(inst, bore):
    """The beam's linear state in ``bore`` and the solid's own unilateral contact (rung 1,
    no pre-stress): (state, UnilateralState, model, the solid's q and the beam's q at the
    solid's arc points, their angles θ [rad])."""
    from ringsuite.bore import solid_modes
    from ringsuite.bore.solid_liner import contact_points

    state = inst.solve(bore, second_order=False)
    seen = {}
    unilateral = solid_modes.unilateral_state

    def keep(*args):
        seen["own"] = own = unilateral(*args)
        seen["rows"] = args[3]
        return own

    try:
        solid_modes.unilateral_state = keep
        model = in_bore_solid(inst, state, mesh_level(1),
                              InBoreSettings(bore.contact_stiffness, 0.0, False), "unilateral")
    finally:
        solid_modes.unilateral_state = unilateral
    own, rows = seen["own"], seen["rows"]
    n = contact_points(model.mesh, "unilateral").weights.size
    theta = inst.ref.theta_tip + rows.theta.reshape(-1, n)[:, 0]
    w = rows.measure.reshape(-1, n)
    q_solid = (own.line_load.reshape(-1, n) * w).sum(1) / w.sum(1)
    return state, own, model, q_solid, np.interp(theta, state.angle, state.line_load), theta
