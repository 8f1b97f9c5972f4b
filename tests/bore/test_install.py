"""The ring in the bore against closed forms (docs/bore.md).

Expected values come from thin-ring statics, never from the code under test: the design
pattern (ringsuite.free_shape.design, its own closed form), the circular free ring's
lift-off solution (derived in docs/bore.md: the free span ends β = 122.566° from the tip,
sin β (2 − cos β) = β; tip force P_t = M₀ / (R sin β), M₀ = E I (1/R − 1/R_f)), and the
rigid-liner identity that a gas pressure's load is carried by the contact where it touches.
"""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from ringsuite.bore.bore import Bore, parse_distortion
from ringsuite.bore.install import Installation
from ringsuite.bore.reference import FREE_MODES, HELD_MODES
from ringsuite.errors import RingsuiteError
from ringsuite.free_shape.design import DesignSection, design_free_shape
from ringsuite.free_shape.pattern import fourier_pattern
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section import library_section

D = 89e-3
MAT = Material()
SEC = library_section("paper_table3")
BETA = brentq(lambda b: math.sin(b) * (2 - math.cos(b)) - b, 1.0, 3.0)


@pytest.fixture(scope="module")
def designed():
    ds = DesignSection.from_section(SEC)
    des = design_free_shape(D, 0.3e-3, fourier_pattern({2: -0.336}), ds, MAT.E, ft=12.0)
    ring = Ring.from_section(SEC, None, None, free_shape=des.free_shape, material=MAT)
    return des, Installation(ring, D, shear=False)


@pytest.fixture(scope="module")
def circular():
    ds = DesignSection.from_section(SEC)
    Rf = D / 2 - ds.outer + 0.6e-3
    ring = Ring.from_section(SEC, Rf, 12e-3, material=MAT)
    return Rf, Installation(ring, D, shear=False)


def test_beta_is_the_root_quoted():
    assert math.degrees(BETA) == pytest.approx(122.566, abs=1e-3)


def test_rigid_motions_store_no_energy(designed):
    _, inst = designed
    K = inst.ref.model.K
    for name in HELD_MODES + FREE_MODES:
        r = inst.ref.rigid[name]
        assert abs(r @ (K @ r)) < 1e-9 * abs(K.diagonal()).max() * (r @ r), name


def test_designed_ring_gives_back_its_pattern(designed):
    """Thick (paper ring, e/R = 0.037) against thin theory: within 2e-4 everywhere, no light
    gap, no tip force; Ft and the closed gap within 3e-3 (docs/bore.md has the numbers)."""
    des, inst = designed
    r = inst.solve(Bore(D))
    err = r.line_load / des.line_load(r.angle) - 1.0
    assert np.abs(err).max() < 2e-4
    assert not r.light_gaps
    assert max(abs(f) for f in r.tip_forces) < 1e-4 * des.tangential_force
    assert r.tangential_force == pytest.approx(des.tangential_force, rel=3e-3)
    assert r.closed_gap == pytest.approx(des.closed_gap, rel=1e-2)


def test_a_light_gap_is_only_what_the_solve_resolves():
    """The paper ring designed for a uniform pressure, with the shear beam (tip forces
    0.50 N): no light gap. Before, its tip sample — carrying the tip force, its line load
    0 — was a light gap of 0.19..0.19 deg, largest 9e-27 m ("largest 0.000 um"); and on the
    circular ring the arc started at a contact point (5.50 deg, gap 1.3e-21 m) where the
    clearance is 1.1 µm at the next sample. A gap counts above contact.ROUND_OFF of the
    clearance and the face's motion (result._gap_floor), as the solve's complementarity."""
    ring = Ring.from_section(SEC, 45.1e-3, 12e-3, radius_is="outer").with_free_shape(
        "uniform", 0.3e-3, D)
    from ringsuite.bore.modes import liner_stiffness

    r = Installation(ring, D).solve(Bore(D, contact_stiffness=liner_stiffness(D)),
                                    second_order=False)          # as modes --in-bore
    assert min(r.tip_forces) > 0.1 and r.line_load[0] == 0.0
    assert not r.light_gaps and r.largest_gap == 0.0
    circle = Installation(Ring.from_section(SEC, 45.1e-3, 12e-3, radius_is="outer"), D)
    lit = circle.solve(Bore(D), second_order=False).light_gaps
    assert len(lit) == 2
    assert math.degrees(lit[0][0]) == pytest.approx(5.75, abs=0.01)     # 5.50 before


def test_a_symmetric_section_s_twist_is_zero_not_round_off(circular):
    """The paper's rectangle-like section (symmetric about its mid-plane, a face without a
    crown) does not twist: its twist is 0 (before: "-2.35e-10..1.02e-09 arcmin" printed and
    in --json), below the solve's resolution, a gap's round-off across the axial height;
    the bevel's twist (measured -6.41..-1.07 arcmin) is far above it."""
    _, inst = circular
    r = inst.solve(Bore(D))
    assert np.abs(r.twist).max() <= r.twist_resolution < 1e-8
    assert "twist 0.000..0.000 arcmin" in r.summary() and "linear 0.000..0.000;" in r.summary()
    d = r.to_dict()
    assert d["twist_rad"] == {"min": 0.0, "max": 0.0, "mean": 0.0}
    assert set(d["curves"]["twist_rad"]) == {0.0}
    bevel = library_section("internal_bevel")
    b = Installation(Ring.from_section(bevel, 45.1e-3, 12e-3, radius_is="outer",
                                       material=MAT), D).solve(Bore(D))
    assert np.abs(b.twist).max() > 1e6 * b.twist_resolution


def test_a_designed_ring_s_tip_forces_and_twist_are_zero_not_round_off(designed):
    """The ring designed for its pattern presses with no tip force and, symmetric, does not
    twist: "tip forces 0, 0 N" and "twist 0.000..0.000 arcmin" (before: 1.2e-10, 2.8e-11 N and
    -1.74e-09..2.33e-09 arcmin: its motion from the installed circle is itself round-off,
    so the gap's floor alone let the twist's through); both below their resolutions, which
    lie far below a real tip force (the circle's 4.9 N) and twist (a bevel's 1e-3 rad)."""
    _, inst = designed
    r = inst.solve(Bore(D))
    assert max(abs(f) for f in r.tip_forces) <= r.force_resolution < 1e-4
    assert np.abs(r.twist).max() <= r.twist_resolution <= 1e-8
    assert "tip forces 0, 0 N" in r.summary() and "twist 0.000..0.000 arcmin" in r.summary()
    assert r.to_dict()["tip_forces_N"] == [0.0, 0.0]


def _thin_designed(scale: float, pattern: dict, intervals: int):
    """max |q/q_design − 1|, light, tip forces / Ft of a rectangle × ``scale`` designed by
    thin-ring statics and installed (classical beam)."""
    from ringsuite.section.shape import Section

    sec = Section.rectangle(3.244e-3 * scale, 1.067e-3 * scale)
    des = design_free_shape(D, 0.3e-3, fourier_pattern(pattern), DesignSection.from_section(sec),
                            MAT.E, ft=12.0 * scale**4)
    ring = Ring.from_section(sec, None, None, free_shape=des.free_shape, material=MAT)
    r = Installation(ring, D, shear=False, intervals=intervals).solve(Bore(D))
    err = np.abs(r.line_load / des.line_load(r.angle) - 1.0).max()
    return err, r.light_gaps, max(abs(f) for f in r.tip_forces) / des.tangential_force


def test_designed_pattern_comes_back_to_1e6_in_the_thin_limit():
    """The issue's 1e-6 against the thin-ring design, where it is exact (e/R → 0): the beam's
    thick-ring difference falls like (e/R)² (the uniform pattern, which the quadratic
    B-splines carry exactly: measured 1.6e-7 at e/R 2.3e-3, 1.2e-8 at 5.7e-4), the
    multipliers' like h³ (1 − 0.336 cos 2θ at e/R 5.7e-4: 3.3e-6 with 120 intervals, 4.0e-7
    with 240, 7.1e-8 with 480). docs/bore.md."""
    u4, light, tip = _thin_designed(0.0625, {}, 120)
    u16, light16, _ = _thin_designed(0.015625, {}, 120)
    assert u16 < 1e-7 and not light and not light16 and tip < 1e-9
    assert 10.0 < u4 / u16 < 22.0                     # (e/R)²: 16
    coarse, _, _ = _thin_designed(0.015625, {2: -0.336}, 120)
    fine, light, tip = _thin_designed(0.015625, {2: -0.336}, 240)
    assert fine < 1e-6 and not light and tip < 1e-9
    assert coarse / fine > 6.0                        # h³: 8


def _back_resultant(section, radius: float) -> float:
    """∫ r dz over the back the axis sees, r = R + y_min(z) of the section at height z
    (centroid-relative, midpoint rule on 20 000 heights): the gas's radial resultant per
    unit angle per Pa [m²]."""
    from ringsuite.section.geometry import geometric_properties

    yc, zc = geometric_properties(section).centroid
    y, z = section.outer[:, 0] - yc, section.outer[:, 1] - zc
    y1, z1 = np.roll(y, -1), np.roll(z, -1)
    zs = np.linspace(z.min(), z.max(), 20001)
    zm = 0.5 * (zs[1:] + zs[:-1])
    lo, hi = np.minimum(z, z1), np.maximum(z, z1)
    span = (lo[None, :] <= zm[:, None]) & (zm[:, None] <= hi[None, :]) & (hi > lo)[None, :]
    t = (zm[:, None] - z[None, :]) / np.where(z1 != z, z1 - z, 1.0)[None, :]
    y_at = np.where(span, y[None, :] + t * (y1 - y)[None, :], np.inf)
    return float(np.sum((radius + y_at.min(axis=1)) * np.diff(zs)))


def test_gas_pressure_adds_its_load_where_the_ring_touches(designed):
    _, inst = designed
    p = 1e5
    r0, r1 = (inst.solve(Bore(D, gas_pressure=g), warm=False, second_order=False)
              for g in (0.0, p))
    geo = inst.ref.geometry
    # p h r_i / (D/2) on a straight back (→ p h when thin); the section's own back here
    expected = p * _back_resultant(SEC, inst.ref.radius) / (D / 2)
    # the designed ring's tips press with zero force: whether a tip's point multiplier is in
    # the active set is round-off (one swap with the gas), moving q near it by 1.1e-6
    assert np.allclose(r1.line_load - r0.line_load, expected, rtol=2e-6, atol=0.0)
    straight = p * geo.height * (inst.ref.radius - geo.inner) / (D / 2)
    assert expected / straight - 1 == pytest.approx(0.0, abs=1e-3)   # paper_table3's back


@pytest.mark.parametrize("name, shift", [("paper_rectangle", 0.0),
                                         ("internal_bevel", 2.4e-3),
                                         ("internal_step", 6.4e-3)])
def test_the_gas_pushes_on_the_back_the_axis_sees(name, shift):
    """A bevel or an inner step puts part of the back at a larger radius: the gas's
    resultant p ∫ r dz is that much above p h r_i (measured +2.4e-3, +6.4e-3)."""
    from ringsuite.bore.reference import Geometry

    sec = library_section(name)
    ring = Ring.from_section(sec, 42.9e-3, 10e-3, material=MAT)
    geo = Geometry.of(ring)
    exact = _back_resultant(sec, ring.radius)
    # (the midpoint rule's interval across a step's jump: ~1e-6)
    assert geo.gas_height * (ring.radius + geo.gas_offset) == pytest.approx(exact, rel=1e-5)
    straight = geo.height * (ring.radius - geo.inner)
    assert exact / straight - 1 == pytest.approx(shift, abs=2e-4)


def test_circular_free_ring_lifts_off_between_tips_and_back(circular):
    Rf, inst = circular
    r = inst.solve(Bore(D))
    R = inst.ref.radius
    M0 = MAT.E * inst.ring.section.Izz * (1 / R - 1 / Rf)
    tip = M0 / (R * math.sin(BETA))
    assert r.tip_forces[0] == pytest.approx(tip, rel=1e-3)
    assert r.tip_forces[1] == pytest.approx(tip, rel=1e-3)
    # two light arcs, from the tips to about θ_t + β, mirror images
    lit = [(a, b) for a, b, g in r.light_gaps if g > 1e-6]
    assert len(lit) == 2
    end = inst.ref.theta_tip + BETA
    assert lit[0][1] == pytest.approx(end, abs=math.radians(8))
    assert lit[1][0] == pytest.approx(2 * math.pi - end, abs=math.radians(8))
    # the largest gap of the thin-ring solution
    phi = np.linspace(0, BETA, 4001)
    sb, cb = math.sin(BETA), math.cos(BETA)
    c = R**2 * M0 / (MAT.E * inst.ring.section.Izz)
    b = -(1 - cb + BETA * cb / (2 * sb)) / sb
    u = c * (1 + phi * np.cos(phi) / (2 * sb) - np.cos(phi) + b * np.sin(phi))
    assert r.largest_gap == pytest.approx(np.abs(u).max(), rel=5e-3)


def test_bad_bores_are_refused():
    with pytest.raises(RingsuiteError, match="contact stiffness"):
        Bore(D, contact_stiffness=-1.0)
    with pytest.raises(RingsuiteError, match="order"):
        Bore(D, distortion=((13, 1e-6, 0.0),))
    with pytest.raises(RingsuiteError, match="repeat"):
        Bore(D, distortion=((2, 1e-6, 0.0), (2, 2e-6, 0.0)))
    with pytest.raises(RingsuiteError, match="gas pressure"):
        Bore(D, gas_pressure=-1.0)
    with pytest.raises(RingsuiteError, match="order:amplitude"):
        parse_distortion("2-10")
    assert parse_distortion("2:10:90") == ((2, pytest.approx(1e-5), pytest.approx(math.pi / 2)),)


def test_a_bore_too_small_for_the_ring_is_refused():
    ring = Ring.from_section(SEC, 40e-3, 2e-3, material=MAT)   # L = 249.3 mm
    with pytest.raises(RingsuiteError, match="tips would overlap"):
        Installation(ring, 2 * (40e-3 + 1.6e-3) - 2e-3)


def test_closed_ring_conformability_is_dunaevskys_in_the_thin_limit():
    """A_n = q0 R⁴ / (E I (n² − 1)²), q0 the gas pressure's line load, a/R = 5.6e-4."""
    from ringsuite.bore.install import conformability
    from ringsuite.section.shape import Section

    a, h = 0.025e-3, 1e-3
    R = D / 2 - a / 2
    ring = Ring.from_section(Section.rectangle(a, h), R, 0.0, material=MAT)
    inst = Installation(ring, D, shear=False, elements=96, intervals=96)
    bore = Bore(D, gas_pressure=1e5)
    q0 = 1e5 * h * (R - a / 2) / (D / 2)
    EI = MAT.E * a**3 * h / 12
    for n in range(2, 9):
        An = q0 * R**4 / (EI * (n * n - 1) ** 2)
        assert conformability(inst, bore, n) == pytest.approx(An, rel=1e-3), n
    # and the LCP agrees: just below A_2 no light, just above a light gap (the contact
    # state alone: this ribbon, 0.025 mm thick, is unstable out of plane under the gas's
    # hoop force without the groove's support, so it has no second-order twist)
    A2 = conformability(inst, bore, 2)
    below = inst.solve(Bore(D, ((2, 0.99 * A2, 0.0),), gas_pressure=1e5), second_order=False)
    above = inst.solve(Bore(D, ((2, 1.05 * A2, 0.0),), gas_pressure=1e5), second_order=False)
    assert not below.light_gaps and above.light_gaps


def test_elastic_liner_shares_the_gas_load_with_the_hoop():
    """A closed ring, gas p, Winkler liner k: a uniform expansion δ with
    p h r_i / R = EA δ / R² + k δ (D/2) / R per unit centroid length; q = k δ."""
    from ringsuite.section.shape import Section

    a, h = 3.244e-3, 1.067e-3
    R = D / 2 - a / 2
    ring = Ring.from_section(Section.rectangle(a, h), R, 0.0, material=MAT)
    k, p = 2e9, 5e5
    r = Installation(ring, D, shear=False, elements=48, intervals=72).solve(
        Bore(D, contact_stiffness=k, gas_pressure=p))
    EA = MAT.E * a * h
    delta = (p * h * (R - a / 2) / R) / (EA / R**2 + k * (D / 2) / R)
    assert np.allclose(r.line_load, k * delta, rtol=1e-6)
    assert np.allclose(r.gap, -delta, rtol=1e-6)
    assert not r.light_gaps


def test_static_twist_follows_the_section_asymmetry():
    """The installed moment twists an asymmetric section through Iyz: the section mirrored
    axially (Iyz → −Iyz) twists the other way by as much; a symmetric one not at all."""
    from ringsuite.free_shape.pattern import UNIFORM
    from ringsuite.section.shape import Section

    bevel = library_section("internal_bevel")
    mirror = Section.from_points(bevel.outer * [1.0, -1.0], name="mirrored")
    twist = {}
    for name, sec in (("bevel", bevel), ("mirror", mirror), ("symmetric", SEC)):
        des = design_free_shape(D, 0.3e-3, UNIFORM, DesignSection.from_section(sec), MAT.E,
                                ft=12.0)
        ring = Ring.from_section(sec, None, None, free_shape=des.free_shape, material=MAT)
        twist[name] = Installation(ring, D, shear=False).solve(Bore(D)).twist
    assert np.abs(twist["bevel"]).min() > math.radians(10 / 60)      # > 10 arcmin everywhere
    assert np.allclose(twist["mirror"], -twist["bevel"], rtol=1e-6,
                       atol=1e-9 * np.abs(twist["bevel"]).max())
    assert np.abs(twist["symmetric"]).max() < 1e-9 * np.abs(twist["bevel"]).max()


def test_shear_beam_tip_force_is_its_boundary_layer():
    """With shear deformation the section turns freely on the rigid liner: the tip carries
    V(0) = ℓ q(θ_t) D/(2R), ℓ = √(E Izz / (G A_s)) (docs/bore.md; 1.65 mm on the paper ring,
    converged in the mesh to 0.2 % of the asymptotic form)."""
    from ringsuite.free_shape.pattern import UNIFORM

    des = design_free_shape(D, 0.3e-3, UNIFORM, DesignSection.from_section(SEC), MAT.E, ft=12.0)
    ring = Ring.from_section(SEC, None, None, free_shape=des.free_shape, material=MAT)
    inst = Installation(ring, D)                       # the beam's default: shear on
    assert inst.ref.model.shear
    r = inst.solve(Bore(D))
    ell = math.sqrt(MAT.E * ring.section.Izz / (MAT.G * ring.section.shear_area_y))
    expected = ell * des.line_load(inst.ref.theta_tip) * D / (2 * inst.ref.radius)
    assert r.tip_forces[0] == pytest.approx(expected, rel=1e-2)
    assert r.tip_forces[1] == pytest.approx(expected, rel=1e-2)


@pytest.mark.parametrize("distortion", [((3, 20e-6, 0.3),), ((2, 40e-6, 1.0), (5, 5e-6, 0.2)),
                                        ((6, 30e-6, 0.5),)])
def test_distorted_bores_are_solved_complementarily(circular, distortion):
    """Narrow contact patches (a circular ring in distorted bores): a solution is found (the
    pivoting cycles on the second; the interior point answers), q ≥ 0, and the ring touches
    where it presses, to the weighted gaps' pointwise slack (measured ≤ 0.4 % penetration,
    ≤ 3 % of the largest gap under the load: docs/bore.md)."""
    _, inst = circular
    r = inst.solve(Bore(D, distortion))
    assert r.line_load.min() >= 0.0
    scale = np.abs(r.gap).max()
    assert r.gap.min() > -1e-2 * scale
    pressing = r.line_load > 1e-3 * r.line_load.max()
    assert np.abs(r.gap[pressing]).max() < 5e-2 * scale
    assert r.light_gaps


@pytest.mark.parametrize("distortion, presses", [
    (((0, 0.55e-3, 0.0),), True), (((0, 0.5e-3, 0.0), (2, 50e-6, 0.0)), True),
    (((0, 0.595e-3, 0.0),), False), (((0, 0.62e-3, 0.0),), False),
    (((0, 0.7e-3, 0.0), (2, 50e-6, 0.0)), False), (((0, 1e-3, 0.0),), False)])
def test_a_bore_widened_past_the_free_ring_is_refused(circular, distortion, presses):
    """The circular free ring's outer radius is 0.6 mm over the bore's: a bore whose
    narrowest circle (order 0 less orders 2..12) is 0.6 mm wider holds it without contact
    (the linearisation about D lets the contact go at 0.5916 mm: refused there too); an
    order 2 of 50 um on a 0.5 mm widening still touches it (the pivoting cycles there: the
    interior point's answer). Before: exit 0 with round-off line loads (1e-5 N/m) and 'no
    light gap'."""
    _, inst = circular
    bore = Bore(D, distortion=distortion)
    if presses:
        out = inst.solve(bore, warm=False, second_order=False)
        assert out.line_load.max() > 0.05 * inst.solve(Bore(D), warm=False,
                                                       second_order=False).line_load.max()
        return
    with pytest.raises(RingsuiteError, match=r"order 0 widens it .* does not press"):
        inst.solve(bore, warm=False, second_order=False)


def _by_hand(ring, shift: float, monkeypatch):
    """The installed state with the contact line moved by hand ``shift`` [m] from the
    face's middle (the reference's own geometry moved, the edge judgement off: the method
    of tools/bore_lifted_face_measure.py's ``edge``)."""
    import dataclasses

    from ringsuite.bore import install

    plain = install.reference

    def moved(*a, **kw):
        r = plain(*a, **kw)
        return dataclasses.replace(r, geometry=dataclasses.replace(
            r.geometry, z_contact=r.geometry.z_contact + shift))

    with monkeypatch.context() as m:
        m.setattr(install, "reference", moved)
        m.setattr(Installation, "_pressed_line", lambda self, out, bore: self.contact_edge)
        return Installation(ring, D, shear=False, **COARSE).solve(Bore(D), liner="point")


#: A coarser beam for the edge tests (48 elements, 60 intervals: the back twist within
#: 0.01 arcmin of the default's; half the cost).
COARSE = {"elements": 48, "intervals": 60}


@pytest.mark.parametrize(("name", "middle", "edge"), [
    ("internal_bevel", -40.73, -29.60), ("internal_step", -97.43, -87.13)])
def test_a_twisted_flat_face_rests_on_its_edge(name, middle, edge, monkeypatch):
    """The designed flat asymmetric sections twist so that their faces' edges turn by far
    more than any penetration: on a rigid liner each rests on the edge its twist turns
    outward, the lower one (φ < 0; docs/bore.md, "The flat face rests on an edge"). The
    solve finds that edge all along the arc (line load and tips) and its state is the one
    with the reference's contact line moved there by hand, to 1e-9; the face's middle (the
    former contact line) twists 27 % (bevel) and 11 % (step) more at the back."""
    from ringsuite.bore.face import face_profile
    from ringsuite.free_shape.pattern import UNIFORM

    sec = library_section(name)
    des = design_free_shape(D, 0.3e-3, UNIFORM, DesignSection.from_section(sec), MAT.E,
                            ft=12.0)
    ring = Ring.from_section(sec, None, None, free_shape=des.free_shape, material=MAT)
    h = face_profile(ring).height
    r = Installation(ring, D, shear=False, **COARSE).solve(Bore(D), liner="point")
    assert r.contact_edges() == {"lower": 1.0, "middle": 0.0, "upper": 0.0}
    np.testing.assert_array_equal(r.contact_line_m, -h / 2)
    hand, mid = _by_hand(ring, -h / 2, monkeypatch), _by_hand(ring, 0.0, monkeypatch)
    for a, b in ((r.linear_twist, hand.linear_twist), (r.twist, hand.twist),
                 (r.line_load, hand.line_load)):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-9 * np.abs(b).max())
    back = int(np.argmin(np.abs(r.angle - math.pi)))
    arcmin = 60 * np.degrees([r.linear_twist[back], mid.linear_twist[back]])
    np.testing.assert_allclose(arcmin, [edge, middle], atol=0.01)
    assert np.all(r.twist < 0.0)                        # the lower edge is the pressed one


def test_a_crowned_face_keeps_its_contact_at_the_crown(designed):
    """The paper ring's crowned face: its contact is the crown's tip whatever it twists."""
    r = designed[1].solve(Bore(D))
    assert r.contact_edges()["middle"] == 1.0
    assert not np.any(r.contact_line_m) and not np.any(designed[1].contact_edge)


def test_conformability_is_on_the_line_the_ring_rests_on():
    """The designed bevel rests on its lower edge in the round bore: its conformability is
    taken there, whatever the installation's last solve was (5 bar: the face's middle)."""
    from ringsuite.bore.install import conformability
    from ringsuite.free_shape.pattern import UNIFORM

    sec = library_section("internal_bevel")
    des = design_free_shape(D, 0.3e-3, UNIFORM, DesignSection.from_section(sec), MAT.E,
                            ft=12.0)
    ring = Ring.from_section(sec, None, None, free_shape=des.free_shape, material=MAT)
    inst = Installation(ring, D, shear=False, **COARSE)
    fresh = conformability(inst, Bore(D), 3)
    assert np.all(inst.contact_edge == -1)
    assert not np.any(inst.solve(Bore(D, gas_pressure=5e5), second_order=False).contact_edge)
    assert conformability(inst, Bore(D), 3) == fresh
    assert np.all(inst.contact_edge == -1) and 0.0 < fresh < math.inf
