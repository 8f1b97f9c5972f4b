"""The running face's profile and the liner's patch on it (ringsuite/bore/face.py): the
Winkler patch's twist stiffness against its closed forms on a dense 1-D integral, the crown
radius read from the section polygon, and the patch term of ``liner="patch"`` on a closed
ring against the beam's Fourier form with that twist foundation (docs/bore.md, "The crowned
face rolls: the liner's patch")."""

import math

import numpy as np
import pytest

from ringsuite.beam.strain_operators import beam_coefficients, poisson_face_rotation
from ringsuite.bore.bore import Bore
from ringsuite.bore.face import (
    FaceProfile,
    crown_patch,
    face_profile,
    liner_twist_support,
    patch_twist_stiffness,
    pressed_edge,
)
from ringsuite.bore.install import Installation
from ringsuite.bore.modes import prestress_stiffness
from ringsuite.bore.reference import Geometry
from ringsuite.errors import RingsuiteError
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section import library_section
from tests.bore import fourier

D, MAT = 89e-3, Material()
H = 1.0717e-3


@pytest.mark.parametrize("k_a", [1e12, 7.86e12, 1e14])
def test_a_crowns_patch_twist_stiffness_is_q_rho_whatever_the_liner(k_a):
    """g = z²/(2ρ), p = k_a (δ − g)₊: q = (4/3) k_a δ b and ∫ k_a z² dz = (2/3) k_a b³ = q ρ,
    on the dense integral (2e-3: the patch's edge on the sampling), for q of 20-2000 N/m."""
    rho = 28.7e-3
    z = np.linspace(-H / 2, H / 2, 20001)
    q = np.array([20.0, 190.0, 2000.0])
    got = patch_twist_stiffness(q, k_a, z, z**2 / (2 * rho))
    np.testing.assert_allclose(got, q * rho, rtol=2e-3)
    delta, b = crown_patch(190.0, k_a, rho)
    assert 4 / 3 * k_a * delta * b == pytest.approx(190.0, rel=1e-12)
    assert b == pytest.approx(math.sqrt(2 * rho * delta), rel=1e-12)


def test_a_flat_face_rests_on_the_edge_its_twist_turns_out():
    """A point at ζ on the face moves out by ζ φ: the edge sign(φ) h/2 presses, once that
    turn |φ| h/2 passes the liner's penetration q/k (rigid: any turn above round-off);
    below it the face is flush, and a crown never rests on an edge."""
    z = np.linspace(-H / 2, H / 2, 11)
    flat, crown = FaceProfile(z, np.zeros_like(z), math.inf), FaceProfile(z, z**2, 0.03)
    k, q = 8.4e9, np.full(6, 200.0)
    turn = q / k / (H / 2)                              # the twist whose edges sink q/k
    phi = turn * np.array([-1.01, -0.99, 0.0, 0.99, 1.01, 5.0])
    assert pressed_edge(flat, q, k, phi).tolist() == [-1, 0, 0, 0, 1, 1]
    assert pressed_edge(flat, q, None, phi).tolist() == [-1, -1, 0, 1, 1, 1]
    assert pressed_edge(flat, q, None, np.full(6, 1e-16)).tolist() == [0] * 6
    assert pressed_edge(flat, np.zeros(6), k, phi).tolist() == [-1, -1, 0, 1, 1, 1]
    assert pressed_edge(crown, q, None, phi).tolist() == [0] * 6
    # the patch's hold rule is the same judgement: k h²/12 where flush, else the edge's 0
    held = liner_twist_support(flat, q, k, phi) > 0.0
    assert held.tolist() == (pressed_edge(flat, q, k, phi) == 0).tolist()


def test_a_flat_face_and_a_crown_pressed_past_its_edges():
    """A flat face: ∫ k_a z² over the whole height, k h²/12 (k = k_a h) for any load. A
    symmetric crown's patch reaches both edges (b = h/2) when δ = g(h/2) = h²/(8ρ), at
    q_f = (2/3) k_a h g(h/2), where q_f ρ = k_a h³/12: so K_t = min(q ρ, k h²/12), both
    regimes on the dense integral."""
    k = 8.42e9
    z = np.linspace(-H / 2, H / 2, 20001)
    flat = patch_twist_stiffness(np.array([1.0, 190.0, 1e5]), k / H, z, np.zeros_like(z))
    np.testing.assert_allclose(flat, k * H**2 / 12, rtol=1e-7)
    rho = 28.7e-3
    q_f = 2 / 3 * k * H**2 / (8 * rho)
    assert q_f * rho == pytest.approx(k * H**2 / 12, rel=1e-12)
    q = q_f * np.array([0.5, 0.99, 1.01, 3.0])
    got = patch_twist_stiffness(q, k / H, z, z**2 / (2 * rho))
    np.testing.assert_allclose(got, np.minimum(q * rho, k * H**2 / 12), rtol=2e-3)
    assert got[-1] == pytest.approx(k * H**2 / 12, rel=1e-7)


def test_the_crown_radius_from_the_section_polygon():
    """paper_table3's barrel: 5 µm over the 1.0717 mm face, a circle arc through its ends and
    crown, ρ = ((h/2)² + s²)/(2s) = 28.716 mm; the patch q ρ there; paper_rectangle flat:
    k h²/12; a taper's face is no arc (its patch is the polygon's profile)."""
    ring = Ring.from_section(library_section("paper_table3"), 44.5e-3, 12e-3)
    prof = face_profile(ring)
    s = 5e-6
    assert prof.crown_radius == pytest.approx(((H / 2) ** 2 + s**2) / (2 * s), rel=1e-6)
    assert prof.height == pytest.approx(H, rel=1e-9)
    assert prof.gap.max() == pytest.approx(s, rel=1e-6)
    assert prof.z[np.argmin(prof.gap)] == pytest.approx(Geometry.of(ring).z_contact, abs=1e-9)
    q = np.array([190.0])
    assert liner_twist_support(prof, q, 8.42e9)[0] == pytest.approx(190.0 * prof.crown_radius)
    rect = Ring.from_section(library_section("paper_rectangle"), 44.5e-3, 12e-3)
    prof_r = face_profile(rect)
    assert math.isinf(prof_r.crown_radius)
    assert liner_twist_support(prof_r, q, 8.42e9)[0] == pytest.approx(
        8.42e9 * prof_r.height**2 / 12, rel=1e-9)
    taper = face_profile(Ring.from_section(library_section("taper_face"), 44.5e-3, 12e-3))
    assert math.isnan(taper.crown_radius) and taper.gap.max() > 0


def closed_ring_in_bore(section: str):
    """``section`` closed, its outermost point 1 µm over the 89 mm bore, on the cast-iron
    liner (no shear, 48 elements): the ring, its installation and the installed state."""
    sec = library_section(section)
    probe = Ring.from_section(sec, 40e-3, 0.0, material=MAT)
    ring = Ring.from_section(sec, D / 2 - Geometry.of(probe).outer + 1e-6, 0.0, material=MAT)
    inst = Installation(ring, D, shear=False, elements=48, intervals=48)
    return ring, inst, inst.solve(Bore(D, contact_stiffness=8.42e9))


@pytest.fixture(scope="module")
def closed_crowned():
    """paper_table3 closed, its crown 1 µm over the 89 mm bore, on the cast-iron liner."""
    return closed_ring_in_bore("paper_table3")


@pytest.fixture(scope="module")
def closed_flat():
    """paper_rectangle closed (a flat face), 1 µm over the 89 mm bore, on the cast-iron liner."""
    return closed_ring_in_bore("paper_rectangle")


def _patch_against_fourier(ring, inst, state, Kt: float):
    """The beam's K plus ``patch`` − ``point`` of :func:`prestress_stiffness`, its
    out-of-plane frequencies nearest the Fourier form's of n = 2, 3 with the twist
    foundation K_t [N·m/m of bore] on the face's rotation φ + c·(ε, κ_ip, κ_op)
    (:func:`poisson_face_rotation`), that form's, and the form's with it on φ alone."""
    import scipy.linalg as la

    dK = (prestress_stiffness(inst, state, liner="patch")
          - prestress_stiffness(inst, state, liner="point")).toarray()
    model, ref = inst.ref.model, inst.ref
    K = model.K.toarray() + dK
    Kp = model.T.T @ K @ model.T if model.T is not None else K
    coef = beam_coefficients(ring, "curved", warping=model.warping, shear=False)
    sec = ring.section
    c = poisson_face_rotation(sec, ring.material.nu, ref.geometry.outer - sec.y_alpha,
                              ref.geometry.z_contact - sec.z_alpha)
    face, twist = [], []
    for n in (2, 3):
        Kf, Mf, d, w = fourier.ring_matrices(coef, n, ref.fields)
        wb = w * (D / 2) / ref.radius                            # bore length
        op = np.ix_(*[[i for i in fourier.OUT_OF_PLANE if Mf[i, i] > 0]] * 2)
        for out, ci in ((face, c), (twist, None)):
            Kt_f = Kf + fourier.face_twist_foundation(coef, d, wb, Kt, ci)
            out.append(fourier.frequencies(Kt_f[op], Mf[op])[0])
    lam = la.eigh(Kp, model.M.toarray(), eigvals_only=True, subset_by_index=[0, 29])
    f = np.sqrt(np.abs(lam)) / (2 * math.pi)
    return np.array([f[np.argmin(np.abs(f - e))] for e in face]), np.array(face), np.array(twist)


def test_patch_term_on_a_closed_ring_is_the_fourier_twist_foundation(closed_crowned):
    """The closed crowned ring (paper_table3, 1 µm over the bore, uniform q): ``patch`` −
    ``point`` of :func:`prestress_stiffness` is the twist foundation q ρ per bore length on
    the face's rotation; the beam's K plus it against the Fourier form with that foundation,
    out of plane n = 2, 3 within 1e-6 (measured 1e-9; q = 316.5 N/m), and n = 2 moves by
    > 1 % (350.1 → 365.0 Hz; 364.5 Hz on φ alone)."""
    ring, inst, state = closed_crowned
    q = float(np.mean(state.line_load))
    assert np.ptp(state.line_load) < 1e-6 * q and q > 100
    rho = face_profile(ring).crown_radius
    got, expected, _ = _patch_against_fourier(ring, inst, state, q * rho)
    np.testing.assert_allclose(got, expected, rtol=1e-6)
    coef = beam_coefficients(ring, "curved", warping=inst.ref.model.warping, shear=False)
    Kf, Mf, _, _ = fourier.ring_matrices(coef, 2, inst.ref.fields)
    op = np.ix_(*[[i for i in fourier.OUT_OF_PLANE if Mf[i, i] > 0]] * 2)
    assert expected[0] > 1.01 * fourier.frequencies(Kf[op], Mf[op])[0]


def test_a_flat_faces_patch_resists_the_faces_rotation_not_the_sections_twist(closed_flat):
    """The closed flat-faced ring (paper_rectangle) on the cast-iron liner: the patch is the
    whole face, K_t = k h_f²/12 (800 N), and it resists the face's rotation, the section's
    twist φ plus the face's anticlastic turn ν η_c κ_op (the section's Poisson field, 0.48 mm
    × κ_op here): the beam within 1e-6 of that Fourier form (measured 1e-9) where the form
    on φ alone, the beam before, is 1.7 % lower (n = 2, 3) — the 3D solid's face
    contact agrees with the face's rotation (tests/bore/test_solid_modes.py)."""
    ring, inst, state = closed_flat
    h = face_profile(ring).height
    got, face, twist = _patch_against_fourier(ring, inst, state, 8.42e9 * h**2 / 12)
    np.testing.assert_allclose(got, face, rtol=1e-6)
    assert np.all(face / twist - 1 > 5e-3), face / twist - 1


def test_an_unknown_liner_load_is_refused(closed_crowned):
    _, inst, state = closed_crowned
    with pytest.raises(RingsuiteError, match=r"liner load must be one of.*patch"):
        prestress_stiffness(inst, state, liner="roll")


def test_the_patch_holds_only_while_the_turned_face_keeps_it():
    """The face turned by φ (docs/bore.md, "The liner's patch in the statics"): a flat face
    stays pressed all over while φ h_f/2 ≤ δ = q/k (k h_f²/12), past it it rests on an edge
    (0: the knife edge), and on a rigid liner always on an edge; a crown keeps q ρ while its
    contact, rolled by ρ φ, stays on the face (ρ |φ| + b ≤ h_f/2), any liner, a rigid one
    too (b = 0)."""
    rect = face_profile(Ring.from_section(library_section("paper_rectangle"), 44.5e-3, 12e-3))
    q, k, h = 190.0, 8.42e9, rect.height
    edge = 2 * q / (k * h)                                  # the twist that lifts an edge
    got = liner_twist_support(rect, np.full(3, q), k, np.array([0.0, 0.99, 1.01]) * edge)
    np.testing.assert_allclose(got, [k * h**2 / 12] * 2 + [0.0], rtol=1e-12)
    assert np.all(liner_twist_support(rect, np.full(2, q), None, np.array([0.0, 1e-3])) == 0)
    crown = face_profile(Ring.from_section(library_section("paper_table3"), 44.5e-3, 12e-3))
    rho = crown.crown_radius
    b = crown_patch(q, k / H, rho)[1]
    off = (H / 2 - b) / rho                                 # the roll that reaches an edge
    got = liner_twist_support(crown, np.full(3, q), k, np.array([0.0, -0.99, 1.01]) * off)
    np.testing.assert_allclose(got, [q * rho, q * rho, 0.0], rtol=1e-12)
    rigid = liner_twist_support(crown, np.full(2, q), None, np.array([0.0, 0.99 * H / 2 / rho]))
    np.testing.assert_allclose(rigid, [q * rho] * 2, rtol=1e-12)


def test_a_closed_rings_uniform_twist_on_either_edge_is_the_fourier_forms():
    """The closed bevel 1 µm over a rigid bore: a uniform state (n = 0), U + ζ Φ = −δ at the
    contact line ζ and ½ xᵀ K x least, K the Fourier form's (U, Φ) block of the same beam
    (no finite elements): Φ(ζ) = −δ (K⁻¹g)_Φ / (gᵀK⁻¹g), g = (1, ζ). On the lower and the
    upper edge (the load's moment ∓q h_f/2 about the face's middle) and at the middle the
    package's twist is that to 1e-9. And the form says why this ring rests on no edge: a
    radial load twists it not at all at ζ* = K_UΦ/K_UU, 14 µm below the face's middle,
    inside the face, so on either edge Φ turns that edge in and the other out (+4.9 and
    −4.8 arcmin against −0.51 at the middle): the edge judgement does not settle and keeps
    the middle (docs/bore.md, "The flat face rests on an edge"; the flush face would hold
    Φ = 0 there, a state of two contact lines not built)."""
    ring, inst, _ = closed_ring_in_bore("internal_bevel")
    coef = beam_coefficients(ring, "curved", warping=inst.ref.model.warping, shear=False)
    Kf = fourier.ring_matrices(coef, 0, inst.ref.fields)[0]
    K = Kf[np.ix_([0, 3], [0, 3])]                                   # (U, Φ) at n = 0
    delta = inst.ref.radius + inst.ref.geometry.outer - D / 2         # 1 µm

    def closed_form(zeta):
        g = np.array([1.0, zeta])
        y = np.linalg.solve(K, g)
        return -delta * y[1] / (g @ y)

    z0 = inst.ref.geometry.z_contact - ring.section.z_alpha
    h = face_profile(ring).height
    for side in (-1, 0, 1):
        inst._use_line(np.full(inst.contact_edge.size, side, dtype=np.int8))
        r = inst._solve_line(Bore(D), False, False, 0.0, "patch")
        assert np.ptp(r.twist) < 1e-9 * np.abs(r.twist).max()          # uniform
        assert float(np.mean(r.twist)) == pytest.approx(closed_form(z0 + side * h / 2),
                                                        rel=1e-9)
    star = K[0, 1] / K[0, 0]
    assert z0 - h / 2 < star < z0 + h / 2
    assert closed_form(z0 - h / 2) > 0.0 > closed_form(z0 + h / 2)
    r = inst.solve(Bore(D), second_order=False)
    assert r.contact_edges()["middle"] == 1.0
    assert float(np.mean(r.twist)) == pytest.approx(closed_form(z0), rel=1e-9)


def _winkler_energy(k_a: float, h: float, a: float, b: float, n: int = 200001) -> float:
    """½ ∫₀^h k_a (a − b ξ)₊² dξ on a dense trapezoid (ξ from the pressed edge): the liner's
    energy under a flat face whose edge sinks a and which turns off the liner by b."""
    xi = np.linspace(0.0, h, n)
    return 0.5 * k_a * np.trapezoid(np.maximum(a - b * xi, 0.0) ** 2, xi)


@pytest.mark.parametrize("sign", [-1.0, 1.0])
def test_the_lifted_strips_tangent_is_the_winkler_energys(sign):
    """A flat face (h_f 1.0717 mm) turned rigidly by |φ| = 30' on a Winkler liner k/h_f
    (k 8.42e9 N/m²), pressed by q = 176 N/m: the edge's penetration δ_e from q = ∫ k_a
    (δ_e − |φ| ξ)₊ dξ (a root on the dense integral, not the closed form), then the strip
    ``lifted_strip`` returns is the energy's: c = δ_e/|φ|, the load's line at the pressure's
    centroid (c/3 from the edge, sign(φ)(h_f/2 − c/3) from the middle), and the second
    differences of the dense energy, the strip's width moving with the perturbation, in
    (the radial motion at the strip's centre, the face's rotation) are k c/h_f, k c³/(12
    h_f) and an uncoupled 0 (docs/bore.md, "The lifted face's strip, linearised")."""
    from scipy.optimize import brentq

    from ringsuite.bore.face import lifted_strip

    h, k, q, phi = H, 8.42e9, 176.0, sign * math.radians(0.5)
    k_a, b = k / h, abs(phi)
    xi = np.linspace(0.0, h, 200001)

    def load(a):
        return k_a * np.trapezoid(np.maximum(a - b * xi, 0.0), xi)

    a = brentq(lambda a: load(a) - q, 1e-12, b * h, xtol=1e-22)
    flat = FaceProfile(xi - h / 2, np.zeros_like(xi), math.inf)
    st = lifted_strip(flat, np.array([q]), k, np.array([phi]))
    c = float(st.width[0])
    assert st.lifted[0] and c == pytest.approx(a / b, rel=1e-6)
    assert 0.05 < c / h < 0.2                                   # the bevel's strips
    p = np.maximum(a - b * xi, 0.0)
    centroid = np.trapezoid(p * xi, xi) / np.trapezoid(p, xi)
    assert centroid == pytest.approx(c / 3, rel=1e-5)
    assert st.load_line[0] == pytest.approx(sign * (h / 2 - centroid), rel=1e-6)
    xi_m = h / 2 - sign * st.centre[0]                           # the centre, from the edge
    assert xi_m == pytest.approx(c / 2, rel=1e-9)

    def U(dr, dpsi):            # the centre moves out by dr, the face turns on by dpsi
        return _winkler_energy(k_a, h, a + dr + dpsi * xi_m, b + dpsi)

    dr, dp = 2e-3 * a, 2e-3 * b
    K_rr = (U(dr, 0) - 2 * U(0, 0) + U(-dr, 0)) / dr**2
    K_pp = (U(0, dp) - 2 * U(0, 0) + U(0, -dp)) / dp**2
    K_rp = (U(dr, dp) - U(dr, -dp) - U(-dr, dp) + U(-dr, -dp)) / (4 * dr * dp)
    assert K_rr == pytest.approx(st.radial[0], rel=1e-4)
    assert K_pp == pytest.approx(st.twist[0], rel=1e-3)
    assert abs(K_rp) < 1e-3 * math.sqrt(K_rr * K_pp)


def test_the_strip_meets_the_flush_face_and_the_knife_edge():
    """The strip is continuous with the flush face at the lift (c → h_f: k at the middle,
    k h_f²/12, where ``liner_twist_support`` holds the flush patch just below the lift) and
    tends to the knife edge on a stiffening liner: its twist support k c³/(12 h_f) ∝ k^(−½)
    → 0 while its radial k c/h_f ∝ k^(½) grows; a crowned face and a rigid liner have no
    strip."""
    from ringsuite.bore.face import lifted_strip

    rect = face_profile(Ring.from_section(library_section("paper_rectangle"), 44.5e-3, 12e-3))
    q, k, h = 190.0, 8.42e9, rect.height
    lift = 2 * q / (k * h)                                   # the twist that lifts an edge
    st = lifted_strip(rect, np.full(3, q), k, np.array([0.999, 1.001, -1.001]) * lift)
    assert st.lifted.tolist() == [False, True, True]
    np.testing.assert_allclose(st.radial[1:], k, rtol=1e-3)
    np.testing.assert_allclose(st.twist[1:], k * h**2 / 12, rtol=2e-3)
    np.testing.assert_allclose(st.centre[1:], 0.0, atol=1e-3 * h)
    flush = liner_twist_support(rect, np.full(1, q), k, np.array([0.999 * lift]))
    assert flush[0] == pytest.approx(k * h**2 / 12, rel=1e-12)
    ks = np.array([1e9, 1e11, 1e13])
    tw = np.array([lifted_strip(rect, np.full(1, q), kk, np.full(1, 0.01)).twist[0]
                   for kk in ks])
    rad = np.array([lifted_strip(rect, np.full(1, q), kk, np.full(1, 0.01)).radial[0]
                    for kk in ks])
    np.testing.assert_allclose(tw[1:] / tw[:-1], 0.1, rtol=1e-9)
    np.testing.assert_allclose(rad[1:] / rad[:-1], 10.0, rtol=1e-9)
    crown = face_profile(Ring.from_section(library_section("paper_table3"), 44.5e-3, 12e-3))
    assert not lifted_strip(crown, np.full(2, q), k, np.full(2, 0.01)).lifted.any()
    assert not lifted_strip(rect, np.full(2, q), None, np.full(2, 0.01)).lifted.any()


def test_the_contact_rows_at_any_offset_are_the_contact_operators(closed_flat):
    """The strips' centres vary point by point; the rows there, interpolated from the
    middle's and the edges', are ``contact_operator`` at each point's own offset to
    round-off (the radial motion is quadratic in the offset)."""
    from ringsuite.bore.modes import _rows_at
    from ringsuite.bore.mortar import contact_operator

    _, inst, _ = closed_flat
    s = inst.mult.quad_s[:7]
    half = 0.5 * face_profile(inst.ring).height
    off = half * np.array([-1.0, -0.93, -0.4, 0.0, 0.17, 0.88, 1.0])
    got = _rows_at(inst.ref, s, off, half).toarray()
    want = np.vstack([contact_operator(inst.ref, s[i:i + 1], True, off[i]).toarray()
                      for i in range(s.size)])
    scale = np.abs(want).max()
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12 * scale)


def test_crowned_and_flush_faces_have_no_strip(closed_crowned, closed_flat):
    """The strip is only where a flat face's turn lifts it: the crowned ring (paper_table3)
    and the flush flat one (paper_rectangle, untwisted) keep the liner's K_f bit for bit."""
    from ringsuite.bore.modes import contact_foundation, lifted_face_strip

    for _, inst, state in (closed_crowned, closed_flat):
        inst.use_line_of(state)
        assert not lifted_face_strip(inst, state, 8.42e9).lifted.any()
        a = contact_foundation(inst, state, 8.42e9, strip=True)
        b = contact_foundation(inst, state, 8.42e9)
        assert (a != b).nnz == 0


def test_a_closed_rings_uniform_strip_is_the_fourier_forms(closed_flat):
    """The closed flat ring (paper_rectangle, 1 µm over the bore, its uniform q) with a
    uniform twist φ₀ = −7′ that lifts its face onto the lower edge all round: the beam's
    K plus ``contact_foundation(strip=True)`` against the Fourier form of the same beam
    with a uniform foundation k c/h_f on the radial motion (Poisson's included) of the face
    point at the strip's centre, −(h_f − c)/2, and k c³/(12 h_f) on the face's rotation,
    c = √(2 q h_f/(k |φ₀|)) (the closed form): every frequency of orders 2 and 3 within
    1e-6 of the beam's nearest."""
    import dataclasses

    import scipy.linalg as la

    from ringsuite.beam.strain_operators import poisson_radial_motion, strain_measures
    from ringsuite.bore.modes import contact_foundation

    ring, inst, state = closed_flat
    k, phi0 = 8.42e9, -2e-3
    lifted = dataclasses.replace(state, twist=np.full_like(state.twist, phi0),
                                 contact_edge=np.full_like(state.contact_edge, -1))
    inst.use_line_of(lifted)
    try:
        Kf = contact_foundation(inst, lifted, k, strip=True).toarray()
    finally:
        inst.use_line_of(state)
    q = float(np.mean(state.line_load))
    assert np.ptp(state.line_load) < 1e-6 * q
    h = face_profile(ring).height
    c = math.sqrt(2 * q * h / (k * abs(phi0)))
    assert 0.1 < c / h < 0.5
    model, ref = inst.ref.model, inst.ref
    K = model.K.toarray() + Kf
    T = model.T.toarray() if model.T is not None else np.eye(K.shape[0])
    lam = la.eigh(T.T @ K @ T, T.T @ model.M.toarray() @ T, eigvals_only=True)
    beam = np.sqrt(np.abs(lam)) / (2 * math.pi)
    coef = beam_coefficients(ring, "curved", warping=model.warping, shear=False)
    sec, nu = ring.section, ring.material.nu
    eta = ref.geometry.outer - sec.y_alpha
    zeta = ref.geometry.z_contact - sec.z_alpha - (h - c) / 2
    rho = poisson_radial_motion(sec, nu, eta, zeta)
    rot_c = poisson_face_rotation(sec, nu, eta, ref.geometry.z_contact - sec.z_alpha)
    for n in (2, 3):
        Kn, Mn, d, w = fourier.ring_matrices(coef, n, ref.fields)
        wb = w * (D / 2) / ref.radius                            # bore length
        eps = strain_measures(coef.curvature, d, coef.lam)
        r = d["u", 0] + zeta * d["phi", 0]
        for ci, name in zip(rho, ("extension", "kappa_ip", "kappa_op"), strict=True):
            r = r + ci * eps.get(name, np.zeros_like(r))
        Kn = (Kn + k * c / h * fourier.gram(wb, r)
              + fourier.face_twist_foundation(coef, d, wb, k * c**3 / (12 * h), rot_c))
        for f in fourier.frequencies(Kn, Mn):
            assert beam[np.argmin(np.abs(beam - f))] == pytest.approx(f, rel=1e-6), (n, f)
