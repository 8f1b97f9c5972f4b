"""Beam modes through the one eigensolver: kinetic shares of the centroid line against
the model's own mass matrix, the strain-energy extras, solving by cut-off."""

import numpy as np
import pytest

from ringsuite import Material, RingsuiteError
from ringsuite.beam.model import build_model
from ringsuite.beam.modes import (
    STRAIN_ENERGY_KEYS,
    beam_centroid_line,
    frequencies_and_kinds,
    sample_shapes,
    solve_modes,
)
from ringsuite.ring import BeamSection, Ring

MAT = Material()
R0 = 44.5e-3
# an asymmetric section: shear centre off the centroid in both directions, Iyz != 0
ASYM = BeamSection(area=3.3e-6, Iyy=3.1e-13, Izz=2.9e-12, J=9e-13, Iyz=1.5e-13,
                   y_alpha=2.0e-4, z_alpha=-1.0e-4)


@pytest.mark.parametrize("formulation", ["curved", "paper"])
@pytest.mark.parametrize("bc", ["free-free", "clamped-free"])
def test_kinetic_parts_add_up_to_the_mass_normalisation(formulation, bc):
    """ρ Σ (A∫u_C² + A∫v² + A∫w_C² + I_C∫φ²) against φᵀ M φ = 1.

    The paper formulation's inertia is exactly these four parts: the centroid shift, the
    polar moment and the Gauss quadrature reproduce its mass matrix to round-off. The
    curved formulation also carries the rotary inertia of bending, the warping inertia
    and the first-order r/R (Winkler) weighting (docs/asymmetric_sections.md), which the
    centroid line does not see: a small remainder of either sign (the Winkler weighting
    can add or take), as the solid's
    residual_fraction."""
    res = solve_modes(build_model(Ring(ASYM, MAT, R0, 10e-3), bc, formulation, "hermite5",
                                  12), 8)
    total = MAT.rho * res.centroid_line.kinetic_parts().sum(axis=1)
    if formulation == "paper":
        np.testing.assert_allclose(total, 1.0, rtol=1e-10)
    else:
        assert np.all(np.abs(1.0 - total) < 1e-2), total
    np.testing.assert_allclose(res.fractions[:, :4].sum(axis=1), 1.0, rtol=0, atol=1e-14)
    if formulation == "curved":  # Iyz and the curvature couple the planes
        ip = res.fraction("in_plane")
        assert np.max(np.minimum(ip, 1 - ip)) > 1e-4


def test_symmetric_section_modes_are_pure_in_both_energies():
    sec = BeamSection(area=3.461e-6, Iyy=3.356e-13, Izz=3.097e-12, J=1.051e-12)
    res = solve_modes(build_model(Ring(sec, MAT, R0, 10e-3), "free-free"), 8)
    ip_kin = res.fraction("in_plane")
    se = res.extras.strain_energy
    ip_strain = se[:, 0] + se[:, 1]
    assert np.all(np.minimum(ip_kin, 1 - ip_kin) < 1e-10)
    np.testing.assert_array_equal(np.rint(ip_kin), np.rint(ip_strain))
    # the other plane's shares are 0, not round-off (2e-28, -2.4e-19 in --json before)
    other = np.where(ip_strain[:, None] > 0.5, se[:, [2, 3]], se[:, [0, 1]])
    assert np.all(other == 0.0)
    assert np.all(np.minimum(ip_kin, 1 - ip_kin) == 0.0)
    assert res.kind_rule == "strain energy" and res.model == "beam"
    assert res.kinds == tuple("in-plane" if x > 0.5 else "out-of-plane" for x in ip_strain)
    d = res.to_dict()
    assert set(d["modes"][0]["extras"]["strain_energy"]) == {*STRAIN_ENERGY_KEYS, "in_plane",
                                                             "out_of_plane"}
    assert d["extras"]["discretisation"] == "hermite5"


def test_centroid_line_at_given_stations_is_the_moved_sampled_field():
    model = build_model(Ring(ASYM, MAT, R0, 10e-3), "clamped-free")
    res = solve_modes(model, 4)
    s = np.linspace(0, model.ring.length, 17)
    line = beam_centroid_line(model, res.shapes, s, np.full(s.size, 1.0))
    q = sample_shapes(res, s)
    np.testing.assert_allclose(line.u, q[:, 0] - ASYM.z_alpha * q[:, 3], rtol=1e-14)
    np.testing.assert_allclose(line.w, q[:, 2] + ASYM.y_alpha * q[:, 3], rtol=1e-14)
    np.testing.assert_array_equal(line.v, q[:, 1])
    with pytest.raises(RingsuiteError, match="quadrature weights"):
        beam_centroid_line(model, res.shapes, s)


def test_frequencies_and_kinds_are_those_of_solve_modes():
    """The fits' short cut (no centroid line, no model error) solves and classifies the
    same: the same frequencies to the bit and the same kinds, both families present."""
    model = build_model(Ring(ASYM, MAT, R0, 10e-3), "clamped-free", n=6)
    res = solve_modes(model, 10)
    f, kinds = frequencies_and_kinds(model, 10)
    np.testing.assert_array_equal(f, res.frequencies_hz)
    assert kinds == res.kinds and set(kinds) == {"in-plane", "out-of-plane"}
    with pytest.raises(RingsuiteError, match="number of modes"):
        frequencies_and_kinds(model, 0)


def test_solving_by_cutoff_gives_every_mode_below_it():
    model = build_model(Ring(ASYM, MAT, R0, 10e-3), "clamped-free")
    many = solve_modes(model, 30)
    cut = 0.5 * (many.frequencies_hz[11] + many.frequencies_hz[12])
    res = solve_modes(model, cutoff_hz=cut)
    assert res.n_modes == 12 and res.cutoff_hz == cut
    # (LAPACK by value and by index agree to the round-off floor of this pencil,
    # λ_max/λ_1 ~ 1e9 from the membrane stiffness: ~1e-8)
    np.testing.assert_allclose(res.frequencies_hz, many.frequencies_hz[:12], rtol=1e-7)
    assert many.cutoff_hz == many.frequencies_hz[-1]
    with pytest.raises(RingsuiteError, match="not both"):
        solve_modes(model, 4, cutoff_hz=cut)
    with pytest.raises(RingsuiteError, match="number of modes"):
        solve_modes(model, 0)
    with pytest.raises(RingsuiteError, match="unknown strain-energy fraction"):
        res.extras.strain_energy_fraction("radial")
