"""The clamp over an arc (ringsuite.beam.clamp): limits and invariants.

Expected values come from other models: the free-free ring (soft foundation), the
rigid arc clamp (stiff foundation, a different mesh and a different model of the
same clamp), a rigid translation of the ring (the base lift).
"""

import numpy as np
import pytest

from ringsuite.beam.clamp import ground_translation
from ringsuite.beam.model import build_model
from ringsuite.beam.modes import sample_fields, solve_modes
from ringsuite.errors import RingsuiteError
from ringsuite.ring import Ring
from ringsuite.section import library_section

C = 5e-3


@pytest.fixture(scope="module")
def ring():
    return Ring.from_section(library_section("paper_table3"), 42.878e-3, 11.92e-3)


def _foundation(k):
    # translations in N/m^2; twist N*m/m/rad scaled by a section size squared (~1 mm^2)
    return {"u": k, "v": k, "w": k, "phi": k * 1e-6}


def test_rigid_arc_raises_frequencies_and_vanishes_with_zero_arc(ring):
    face = solve_modes(build_model(ring, "clamped-free"), 4).frequencies_hz
    zero = solve_modes(build_model(ring, "clamped-free", clamp_arc=0.0), 4).frequencies_hz
    arc = solve_modes(build_model(ring, "clamped-free", clamp_arc=C), 4).frequencies_hz
    np.testing.assert_allclose(zero, face, rtol=1e-12)
    assert np.all(arc > face)


def test_rigid_arc_fields_vanish_over_the_clamped_arc(ring):
    model = build_model(ring, "clamped-free", clamp_arc=C)
    res = solve_modes(model, 3)
    s = np.linspace(0.0, ring.length, 401)
    q = sample_fields(model, res.shapes, s)
    assert np.all(q[:, :, s < C] == 0.0)
    assert np.all(np.abs(q[:, :, s > 2 * C]).max(axis=(1, 2)) > 0)


def test_soft_foundation_tends_to_the_free_free_ring(ring):
    free = solve_modes(build_model(ring, "free-free"), 4).frequencies_hz
    model = build_model(ring, "clamped-free", clamp_arc=C, foundation=_foundation(1.0))
    f = solve_modes(model, 10).frequencies_hz
    assert np.all(f[:6] < 2.0)  # the six rigid motions, held by a 1 N/m^2 foundation
    np.testing.assert_allclose(f[6:], free, rtol=1e-4)


def test_soft_foundation_on_the_l_section_keeps_its_precision():
    """The strongly coupled L headland section (principal axes at 8 degrees, shear centre
    off the centroid) at a 5 mm arc: a graded arc mesh once lost this ring's digits
    (six 19.6 Hz "rigid" modes, elastic ones 3 % off, negative frequencies when stiff);
    the soft and stiff limits hold. The soft limit is checked to 3e-4, not 1e-4: with six
    near-zero modes the dense solve of this pencil carries a floor near 1e-4 on the L
    (its rigid-like cluster reads ±2 Hz; LAPACK's full-spectrum driver reads 0.1 Hz, the
    subset driver the eigensolver uses does not), an open defect noted for the next
    session."""
    ring = Ring.from_section(library_section("l_headland"), 42.878e-3, 11.92e-3)
    # a free-free reference as fine as the foundation model's mesh (12 + 12 elements)
    free = solve_modes(build_model(ring, "free-free", n=48), 4).frequencies_hz
    f = solve_modes(build_model(ring, "clamped-free", clamp_arc=C,
                                foundation=_foundation(1.0)), 10).frequencies_hz
    assert np.all(np.abs(f[:6]) < 5.0)
    np.testing.assert_allclose(f[6:], free, rtol=3e-4)
    rigid = solve_modes(build_model(ring, "clamped-free", clamp_arc=C), 4).frequencies_hz
    stiff = solve_modes(build_model(ring, "clamped-free", clamp_arc=C,
                                    foundation=_foundation(1e12)), 4).frequencies_hz
    assert np.all(stiff < rigid) and np.all(stiff > 0.99 * rigid)


def _stiff_limit(ring, shear):
    """Relative error of the foundation clamp against the rigid arc at k = 1e11, 1e12, 1e13."""
    # 24 elements: both models converged well below the differences looked at here
    rigid = solve_modes(build_model(ring, "clamped-free", clamp_arc=C, warping=False, n=24,
                                    shear=shear), 4).frequencies_hz
    errs = []
    for k in (1e11, 1e12, 1e13):
        m = build_model(ring, "clamped-free", clamp_arc=C, warping=False, n=24, shear=shear,
                        foundation=_foundation(k))
        errs.append(solve_modes(m, 4).frequencies_hz / rigid - 1.0)
    return np.array(errs)


def test_stiff_foundation_tends_to_the_rigid_arc_of_the_shear_beam(ring):
    """The shear-deformable section rotates on its own: the grip must hold its rotations
    too (the tangential foundation spread over the section), else even k = 1e13 N/m²
    leaves mode 4 0.66 % soft of the rigid arc, the exact limit."""
    errs = _stiff_limit(ring, shear=True)
    assert np.all(errs < 0), errs
    assert np.all(np.diff(np.abs(errs), axis=0) < 0), errs
    assert np.all(np.abs(errs[-1]) < 3e-3), errs
    # the shear boundary layer √(G A_s / k) makes the error fall at least as k^(-1/4)
    assert np.all(errs[2] / errs[1] < 10 ** -0.25), errs


def test_stiff_foundation_tends_to_the_rigid_arc(ring):
    """Without warping the rigid arc is the exact limit: the error falls monotonically with
    k; the in-plane mode of the classical beam follows the beam-on-elastic-foundation law
    k^(-1/4) (boundary layer (4EI/k)^(1/4)), and its Richardson extrapolation hits the
    rigid arc."""
    errs = _stiff_limit(ring, shear=False)
    assert np.all(errs < 0), errs  # a foundation relaxes the rigid constraint
    assert np.all(np.diff(np.abs(errs), axis=0) < 0), errs
    assert np.all(np.abs(errs[-1]) < 5e-3), errs
    inplane = 2  # 78 Hz, the first in-plane mode
    ratio = errs[2, inplane] / errs[1, inplane]
    assert abs(ratio - 10 ** -0.25) < 0.03, ratio
    extrapolated = errs[2, inplane] + (errs[2, inplane] - errs[1, inplane]) / (10 ** 0.25 - 1)
    assert abs(extrapolated) < 2e-4, extrapolated


@pytest.mark.parametrize("kind", ["rigid", "foundation", "face"])
@pytest.mark.parametrize("direction", ["axial", "radial"])
def test_base_lift_is_the_rigid_translation_of_the_clamp_block(ring, kind, direction):
    kw = {"rigid": {"clamp_arc": C}, "face": {},
          "foundation": {"clamp_arc": C, "foundation": _foundation(1e9)}}[kind]
    model = build_model(ring, "clamped-free", **kw)
    p = model.base_lift(direction)
    s = np.linspace(model.s_offset, ring.length, 17)
    g = ground_translation(s, ring.radius, model.clamp_arc, direction)
    for f in ("u", "v", "w", "phi"):
        got = model.disc.evaluate(s - model.s_offset, f, 0) @ p
        np.testing.assert_allclose(got, g[f], atol=1e-5, err_msg=f)


@pytest.mark.parametrize(("kw", "match"), [
    ({"bc": "free-free", "clamp_arc": C}, "clamped-free"),
    ({"clamp_arc": 1.0}, "clamp arc must lie"),
    ({"clamp_arc": -1e-3}, "clamp arc must lie"),
    ({"foundation": {"u": 1e9}}, "clamp arc > 0"),
    ({"clamp_arc": C, "foundation": {"x": 1e9}}, "unknown foundation direction"),
    ({"clamp_arc": C, "foundation": {"u": -1.0}}, "must be finite and >= 0"),
    ({"clamp_arc": C, "foundation": {"u": float("inf")}}, "must be finite"),
    ({"clamp_arc": C, "foundation": {"u": 1e9}, "discretisation": "fd"}, "Hermite"),
    ({"clamp_arc": C, "foundation": {"u": 1e9}, "clamp_springs": {"u": 1e6}}, "not both"),
])
def test_bad_clamp_input(ring, kw, match):
    kw = {"bc": "clamped-free", **kw}
    with pytest.raises(RingsuiteError, match=match):
        build_model(ring, **kw)
