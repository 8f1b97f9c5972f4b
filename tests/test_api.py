"""The front door, ``import ringsuite as rs``: re-exports, one call shape, short summaries."""

import importlib
import subprocess
import sys
import types

import numpy as np
import pytest

import ringsuite as rs
from ringsuite import api
from ringsuite.errors import RingsuiteError
from ringsuite.materials import material_from

RECT = rs.Section.rectangle(3.244e-3, 1.067e-3)


def test_import_is_cheap_and_every_name_resolves():
    code = ("import sys, ringsuite; assert not any(m.startswith(('ringsuite.beam', "
            "'ringsuite.solid', 'ringsuite.api')) for m in sys.modules), sorted(sys.modules)")
    subprocess.run([sys.executable, "-c", code], check=True)
    assert set(rs.API_NAMES) | {"RingsuiteError", "Material"} == set(api.__all__)
    for name in rs.API_NAMES:
        assert getattr(rs, name) is getattr(api, name)
    assert "beam_modes" in dir(rs)
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        rs.nope  # noqa: B018


def test_rooms_re_export_flat():
    from ringsuite.beam import build_model
    from ringsuite.beam.model import build_model as owner
    from ringsuite.solid import solid_modes
    from ringsuite.solid.modes import solid_modes as solid_owner

    assert build_model is owner and solid_modes is solid_owner
    import ringsuite.analysis
    import ringsuite.analysis.response_frequencies  # the submodule first: it must not win
    import ringsuite.beam
    import ringsuite.dynamics
    import ringsuite.modal
    import ringsuite.solid
    from ringsuite.modal import mac

    assert callable(mac) and not isinstance(mac, types.ModuleType)
    for room in (ringsuite.beam, ringsuite.solid, ringsuite.modal, ringsuite.dynamics,
                 ringsuite.analysis):
        for name in room.__all__:
            owner = importlib.import_module(f"{room.__name__}.{room.EXPORTS[name]}")
            # twice: the second read is the package's attribute, not __getattr__
            for _ in range(2):
                assert getattr(room, name) is getattr(owner, name), (room.__name__, name)


def test_ring_lengths_with_units_and_material_by_name():
    a = rs.Ring.from_section(RECT, "44.5mm", "10mm", radius_is="outer",
                             material="grey_cast_iron")
    b = rs.Ring.from_section(RECT, 44.5e-3, 10e-3, radius_is="outer",
                             material=material_from("grey_cast_iron"))
    assert a.radius == pytest.approx(44.5e-3 - 3.244e-3 / 2, rel=1e-12)  # rectangle centroid
    assert a.radius == pytest.approx(b.radius, rel=1e-14) and a.gap == pytest.approx(10e-3)
    assert a.material == b.material
    with pytest.raises(RingsuiteError, match="ring radius: unknown length units 'furlong'"):
        rs.Ring.from_section(RECT, "44.5furlong", "10mm")
    with pytest.raises(RingsuiteError, match="needs its centroid radius"):
        rs.Ring(rs.BeamSection(area=3.461e-6, Iyy=3.356e-13, Izz=3.097e-12, J=1.051e-12))


def test_beam_and_solid_modes_in_one_shape():
    ring = rs.Ring.from_section(RECT, "44.5mm", "10mm", radius_is="outer")
    beam = rs.beam_modes(ring, "free-free")
    solid = rs.solid_modes(ring, "free-free", mesh="coarse")
    assert type(beam) is type(solid) is rs.ModalResult
    assert beam.n_modes == solid.n_modes == rs.DEFAULT_MODES
    assert beam.kinds[:4] == solid.kinds[:4]
    # the shear-free beam is the solid's long-wavelength limit: within 3 % on the first four
    np.testing.assert_allclose(beam.frequencies_hz[:4], solid.frequencies_hz[:4], rtol=0.03)
    for res in (beam, solid):
        r = repr(res)
        assert len(r) < 250 and "array" not in r and f"n_modes={res.n_modes}" in r
        lines = res.summary().splitlines()
        assert len(lines) == res.n_modes + 2
        assert f"{res.frequencies_hz[0]:.3f}" in lines[2]
        assert res.to_dict()["modes"][0]["frequency_hz"] == res.frequencies_hz[0]
    assert rs.beam_modes(ring, "free-free", cutoff_hz=500.0).frequencies_hz.max() <= 500.0


def test_a_sweep_from_the_modes_alone_is_tagged():
    ring = rs.Ring.from_section(rs.load_section("paper_table3"), "44.5mm", "11.8mm",
                                radius_is="outer")
    modes = rs.beam_modes(ring, "clamped-free", cutoff_hz=500)
    shaker = rs.LinearSweep(f0_hz=10.0, f1_hz=35.0, duration=3.0, envelope=(5e-4,))
    sw = rs.sweep(modes, duration=3.0, rate=1000.0, band=(5, 60), excitation=shaker)
    assert isinstance(sw, rs.AnalysedSweep)
    assert {r.kind for r in sw.response_frequencies} >= {"mode", "end_of_sweep"}
    assert sw.sweep.result.truncation.cutoff_hz == 500.0
