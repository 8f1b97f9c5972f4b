"""The ``solid_modes`` case kind through the study runner (coarse meshes)."""

import numpy as np
import pytest

from ringsuite.modal.mac import mac
from ringsuite.ring import Ring
from ringsuite.section.shape import Section
from ringsuite.solid.modes import solid_modes
from ringsuite.study.registry import ParamError, load_builtin_kinds
from tests.study.kinds._studies import run_study_text

STUDY = """\
[study]
name = "solid_check"
kind = "solid_modes"

[defaults]
R = 0.0445
gap = 0.012
mesh = "coarse"
n_modes = 3

[[case]]
id = "rect-outer"
rect_width = 3.244e-3
rect_height = 1.067e-3
radius_is = "outer"

[[case]]
id = "bevel-clamped"
section = "internal_bevel"
bc = "clamped-free"
clamp_arc = 0.002
n_modes = 2
"""


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    return run_study_text(tmp_path_factory, STUDY, "solid_check")


def test_rectangle_case_matches_the_library_call(store):
    res = store.cases["rect-outer"].result
    B = 3.244e-3
    direct = solid_modes(
        Ring.from_section(Section.rectangle(B, 1.067e-3), 0.0445 - B / 2, 0.012),
        mesh="coarse",
        n_modes=3,
    )
    np.testing.assert_allclose(res.arrays["frequencies"].value, direct.frequencies_hz, rtol=1e-7)
    assert res.attrs["R_centroid"].value == pytest.approx(0.0445 - B / 2)
    assert res.attrs["n_dof"].value == direct.n_dof
    assert res.attrs["rigid_body_modes"].value == 6
    assert tuple(res.attrs["kinds"].value) == direct.kinds
    assert res.arrays["frequencies"].unit == "Hz" and res.arrays["s"].unit == "m"
    fr = res.arrays["fractions"].value
    np.testing.assert_allclose(fr.sum(axis=1), 1.0, rtol=1e-12)
    u = res.arrays["u"].value
    assert u.shape == (3, res.arrays["s"].value.size)
    shapes = np.stack([res.arrays[k].value for k in ("u", "v", "w", "phi")], axis=1)
    line = direct.centroid_line
    ref = np.stack([line.u, line.v, line.w, line.phi], axis=1)
    np.testing.assert_allclose(np.diag(mac(shapes, ref)), 1.0, rtol=1e-8)
    assert res.attrs["time_solve"].value > 0
    table = res.tables["modes"]
    assert tuple(table.data["kind"]) == direct.kinds
    assert table.units["frequency"] == "Hz" and "twist" in table.columns


def test_clamped_library_section_case(store):
    res = store.cases["bevel-clamped"].result
    assert res.attrs["rigid_body_modes"].value == 0
    f = res.arrays["frequencies"].value
    assert f.size == 2 and np.all(np.diff(f) > 0)
    # a cantilevered ring is far softer than the free one (paper: 27 Hz vs 89 Hz)
    assert 20.0 < f[0] < 40.0
    # a triangulated section: P2 triangles swept with the preset's arc order
    assert res.attrs["element_type"].value.startswith("wedge")


def test_parameter_checks():
    load_builtin_kinds()
    from ringsuite.study.kinds.solid import _check

    with pytest.raises(ParamError, match="not both"):
        _check({"section": "paper_table3", "rect_width": 1e-3})
    with pytest.raises(ParamError, match="rect_height"):
        _check({"rect_width": 1e-3})
    with pytest.raises(ParamError, match="clamp_arc"):
        _check({"section": "paper_table3", "bc": "free-free", "clamp_arc": 1e-3})
    with pytest.raises(ParamError, match="set gap = 0"):
        _check({"section": "paper_table3", "bc": "closed", "gap": 0.01})
    with pytest.raises(ParamError, match="set bc = 'closed'"):
        _check({"section": "paper_table3", "bc": "free-free", "gap": 0.0})


def test_closed_ring_case():
    """bc = 'closed' with gap = 0: the closed solid, six rigid modes, the pair double."""
    from ringsuite.study.kinds.solid import run_solid_modes
    from ringsuite.study.registry import get_case_kind

    load_builtin_kinds()
    params = get_case_kind("solid_modes").normalise(
        {"rect_width": 2e-3, "rect_height": 1.5e-3, "R": 0.05, "gap": 0.0, "bc": "closed",
         "mesh": "coarse", "n_modes": 2})
    res = run_solid_modes(params)
    assert res.attrs["rigid_body_modes"].value == 6
    f = res.arrays["frequencies"].value
    assert f[0] == pytest.approx(f[1], rel=1e-6)


def test_renderer_lists_every_case(store):
    from ringsuite.report.writer import render_study

    (out,) = render_study(store)
    lines = out.markdown.splitlines()
    rect = next(ln for ln in lines if ln.startswith("| rect-outer"))
    bevel = next(ln for ln in lines if ln.startswith("| bevel-clamped"))
    f = store.cases["rect-outer"].result.arrays["frequencies"].value
    assert f"{f[0]:.2f} OP" in rect and "rect 3.244 x 1.067 mm" in rect
    assert "internal_bevel" in bevel and "clamped-free" in bevel and "—" in bevel


def test_solid_radial_wall_scaling_law_and_checks():
    """Section, R and gap × s with the same material and mesh preset: frequencies ÷ s."""
    from ringsuite.study.kinds.solid import _check, run_solid_modes

    load_builtin_kinds()
    base = {
        "section": "paper_rectangle",
        "R": 0.0445,
        "radius_is": "outer",
        "E": 180e9,
        "rho": 7850.0,
        "nu": 0.3,
        "gap": 0.01,
        "bc": "free-free",
        "mesh": "coarse",
        "n_modes": 3,
    }
    f0 = run_solid_modes(base).arrays["frequencies"].value
    s = 3.0
    big = {**base, "R": s * 0.0445, "gap": s * 0.01, "radial_wall": s * 3.244e-3}
    np.testing.assert_allclose(run_solid_modes(big).arrays["frequencies"].value * s, f0, rtol=1e-6)
    with pytest.raises(ParamError, match="scales a library"):
        _check({"rect_width": 1e-3, "rect_height": 1e-3, "radial_wall": 1e-3})
    with pytest.raises(ParamError, match="radius_is = 'outer'"):
        _check({"section": "keystone", "wall_ratio": 20.0, "radius_is": "centroid"})


def test_solid_modes_kind_sweeps_the_free_shape(tmp_path_factory):
    """The study keys free_shape / closed_gap of the beam kinds build the same free-shape
    ring for the solid: a coarse solid along it against the beam along it (the tolerance
    of tests/solid/test_free_shape_solid.py's coarse check), and the store says which."""
    import numpy as np

    from ringsuite.beam.model import build_model
    from ringsuite.beam.modes import solve_modes
    from ringsuite.ring import Ring
    from ringsuite.section import library_section
    from tests.study.kinds._studies import run_study_text

    text = """
[study]
name = "sfs"
kinds = ["solid_modes"]
[[case]]
id = "a"
kind = "solid_modes"
section = "paper_rectangle"
R = 0.042878
gap = 0.0119
mesh = "coarse"
n_modes = 4
free_shape = "uniform"
"""
    store = run_study_text(tmp_path_factory, text, "sfs")
    case = store.cases["a"]
    assert case.result.attrs["free_shape"].value == "design uniform"
    ring = Ring.from_section(library_section("paper_rectangle"), 0.042878, 0.0119)
    beam = solve_modes(build_model(ring.with_free_shape("uniform", 0.3e-3), "free-free"), 4)
    solid = np.asarray(case.result.arrays["frequencies"].value)
    np.testing.assert_allclose(solid, beam.frequencies_hz, rtol=0.03)
