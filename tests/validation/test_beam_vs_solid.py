"""The curved beam against ringsuite's 3D solid on the paper rectangle and the 15° keystone
(slow).

Both models see E, ν, ρ and G = E/2(1+ν); the solid mesh is finer than the ``fine``
preset along the arc (200 quadratic elements, 2 across the thickness: within about
0.06 % of the converged solid, docs/asymmetric_sections.md). Before issue 13 the beam
missed the clamped-free out-of-plane mode 2 by 0.32 % (no warping restraint at the
clamp); the bound below would fail it.
"""

import numpy as np
import pytest

from ringsuite.analysis.beam_vs_solid import compare_beam_solid, pair_with_solid
from ringsuite.section import library_section

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("bc", ["free-free", "clamped-free"])
def test_paper_rectangle_first_six_modes_within_0p2_percent(bc):
    pairs = compare_beam_solid(library_section("paper_rectangle"), 42.878e-3, 11.92e-3, bc,
                               n_beam=6, size=1.067e-3 / 2, n_arc=200)
    assert np.all(pairs.mac > 0.999)
    assert len(set(pairs.solid_index)) == 6  # six distinct solid modes
    assert np.max(np.abs(pairs.difference)) < 2e-3, pairs.to_markdown()
    # the dominant plane is the same in both models
    assert list(pairs.beam_kinds) == [pairs.solid.kinds[j] for j in pairs.solid_index]


def test_fifteen_degree_keystone_clamped_within_0p3_percent():
    """The 15° double keystone, clamped: its shear flow lies outward, so the curved bar
    twists more easily than the straight one (dJ_dk/R = −0.8 % of J). Without that term
    and the clamp's resolved warping layer the beam was +0.42 % on out-of-plane mode 2;
    the solid is refined to 1e-3 (71 280 DOF, its worst estimate 5.4e-4, a fifth of
    the 3e-3 asserted; at tol 5e-4 that estimate stopped the ladder at max_dof, unconverged,
    since session 7's estimates). Both beams, the default (shear-deformable) and the
    classical one, against the one solid (measured −0.15…0.00 %)."""
    pairs = compare_beam_solid(library_section("keystone_15"), 42.878e-3, 11.92e-3,
                               "clamped-free", n_beam=6, mesh="medium", tol=1e-3,
                               max_dof=80_000)
    assert pairs.solid_estimate["converged"]
    classical = pair_with_solid(pairs.beam.extras.model.ring, "clamped-free", pairs.solid, 6,
                                shear=False)
    for p in (pairs, classical):
        assert np.all(p.mac > 0.999) and len(set(p.solid_index)) == 6
        assert np.max(np.abs(p.difference)) < 3e-3, p.to_markdown()
        assert list(p.beam_kinds) == [p.solid.kinds[j] for j in p.solid_index]
