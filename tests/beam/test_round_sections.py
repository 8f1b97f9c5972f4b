"""Sections without warping stiffness (issue 23): round wire, the NAFEMS free thin ring.

A circle has Γ = 0 and I_s = J: the warping field would have neither stiffness nor inertia
and the pencil would be singular (it was: "rigid-body modes not separated"). The model
drops it (:data:`ringsuite.beam.strain_operators.WARPING_NEGLIGIBLE`); these tests check
that a round section solves in every end condition, that it matches the beam's own
closed-ring continuum and Hoppe's thin-ring law, and that a polygon circle, the same circle
through a properties file and a Γ shrunk to 1e-30 of its value all give the same modes.
"""

import dataclasses
import json
import math

import numpy as np
import pytest

from ringsuite.beam.model import build_model
from ringsuite.beam.modes import solve_modes
from ringsuite.beam.strain_operators import WARPING_NEGLIGIBLE, beam_coefficients, warping_share
from ringsuite.ring import Ring, load_ring_properties
from ringsuite.section import Section, library_section, section_properties
from tests.beam.test_asymmetric import MAT, closed_in_plane_shear

R = 1.0    # the NAFEMS free thin ring: R = 1 m, solid circle d = 0.1 m
D = 0.1


def circle(sides: int = 720) -> Section:
    t = 2 * np.pi * np.arange(sides) / sides
    return Section.from_points(np.c_[D / 2 * np.cos(t), D / 2 * np.sin(t)], units="m")


@pytest.fixture(scope="module")
def round_ring():
    return Ring.from_section(circle(), R, 0.0, material=MAT)


def test_a_circle_has_no_warping_stiffness_and_a_ring_section_has(round_ring):
    sec = round_ring.section
    assert warping_share(sec, MAT.E, MAT.G, sec.J) < 1e-20
    assert not beam_coefficients(round_ring).warping
    l_ring = Ring.from_section(library_section("l_headland"), 42.878e-3, 11.92e-3)
    share = warping_share(l_ring.section, MAT.E, MAT.G, l_ring.section.J)
    assert share > 1e6 * WARPING_NEGLIGIBLE   # ring sections sit near 0.1
    assert beam_coefficients(l_ring).warping


def test_closed_round_ring_matches_its_continuum_and_hoppe(round_ring):
    """In-plane orders 2-4 against the beam's closed-ring continuum (shear, Winkler and
    Poisson terms) to 1e-7, and against Hoppe's thin-ring law within the (r/R)² the thin
    theory leaves out; the degenerate cos/sin pairs come out double."""
    res = solve_modes(build_model(round_ring, "closed", n=24), 14)
    f = res.frequencies_hz
    sec = round_ring.section
    for n in (2, 3, 4):
        expect = closed_in_plane_shear(sec, R, n)[0]
        near = np.sort(np.abs(f / expect - 1))[:2]
        assert np.all(near < 1e-7), (n, near)
        hoppe = math.sqrt(MAT.E * sec.Izz / (MAT.rho * sec.area * R**4)
                          * n**2 * (n**2 - 1) ** 2 / (n**2 + 1)) / (2 * math.pi)
        assert abs(expect / hoppe - 1) < 10 * n**2 * (D / 2 / R) ** 2


@pytest.mark.parametrize("bc", ["free-free", "clamped-free"])
def test_split_round_ring_solves_in_every_end_condition(bc):
    ring = Ring.from_section(circle(), 0.5, 0.05, material=MAT)
    model = build_model(ring, bc)
    assert not model.warping and model.shear
    res = solve_modes(model, 6)
    assert np.all(res.frequencies_hz > 0) and np.all(np.diff(res.frequencies_hz) >= 0)
    assert res.rigid_body_modes == (6 if bc == "free-free" else 0)


def test_polygon_circle_and_its_properties_file_agree_to_1e6(tmp_path, round_ring):
    """The 720-gon's properties written to a file with Γ = 0 (as one would write a circle
    by hand), and its Γ shrunk to 1e-30 of itself: the same modes as the drawing to 1e-6."""
    props = section_properties(circle()).to_dict()
    props["Gamma"] = 0.0
    path = tmp_path / "round.json"
    path.write_text(json.dumps(props))
    from_file = Ring(load_ring_properties(path)[0], MAT, R, 0.0)
    ref = solve_modes(build_model(round_ring, "closed"), 12).frequencies_hz
    got = solve_modes(build_model(from_file, "closed"), 12).frequencies_hz
    np.testing.assert_allclose(got, ref, rtol=1e-6)
    tiny = dataclasses.replace(round_ring, section=dataclasses.replace(
        round_ring.section, Gamma=1e-30 * round_ring.section.Gamma))
    np.testing.assert_allclose(solve_modes(build_model(tiny, "closed"), 12).frequencies_hz,
                               ref, rtol=1e-6)


def test_a_tiny_warping_constant_of_a_ring_section_gives_the_warping_free_modes():
    """Γ at 1e-30 of the L section's own: the same modes as warping switched off."""
    ring = Ring.from_section(library_section("l_headland"), 42.878e-3, 11.92e-3)
    tiny = dataclasses.replace(ring, section=dataclasses.replace(
        ring.section, Gamma=1e-30 * ring.section.Gamma))
    for bc in ("free-free", "clamped-free"):
        off = solve_modes(build_model(ring, bc, warping=False), 6).frequencies_hz
        np.testing.assert_allclose(solve_modes(build_model(tiny, bc), 6).frequencies_hz, off,
                                   rtol=1e-6)
