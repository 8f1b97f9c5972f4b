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
    assert "grey_cast_iron" in rs.material_names()          # ringsuite materials' names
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
    import ringsuite.bore
    import ringsuite.dynamics
    import ringsuite.free_shape
    import ringsuite.modal
    import ringsuite.solid
    from ringsuite.bore import install
    from ringsuite.modal import mac

    assert callable(mac) and not isinstance(mac, types.ModuleType)
    assert isinstance(install, types.ModuleType)     # the module: its name is not exported
    for room in (ringsuite.beam, ringsuite.solid, ringsuite.modal, ringsuite.dynamics,
                 ringsuite.analysis, ringsuite.bore, ringsuite.free_shape):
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


# ------------------------------------------------ the free shape and the ring in its bore
PAPER = rs.load_section("paper_table3")


@pytest.fixture(scope="module")
def designed():
    """The paper's section made to press uniformly on an 89 mm bore, and its ring."""
    design = rs.design_free_shape(PAPER, "89mm", "0.3mm", "uniform", free_gap="12mm")
    return design, rs.Ring.from_section(PAPER, None, None, free_shape=design.free_shape)


def test_a_uniform_design_installed_in_its_round_bore_gives_its_pattern_back(designed):
    from ringsuite.bore.install import Installation

    design, ring = designed
    state = rs.install(ring, "89mm")
    assert isinstance(state, rs.InstalledRing) and not state.light_gaps
    # the closed form of the design: q = 2 Ft / D everywhere (Euler beam; docs/bore.md)
    q = state.line_load[state.line_load > 0]
    assert np.median(q) == pytest.approx(2 * design.tangential_force / 0.089, rel=0.01)
    # the wrapper is the room's call: the same state
    same = Installation(ring, 0.089).solve(rs.Bore(0.089))
    np.testing.assert_array_equal(state.line_load, same.line_load)
    for text in (repr(state), state.summary()):
        assert "no light gap" in text and "e-0" not in text      # no round-off digits
    assert "twist 0.000..0.000 arcmin" in state.summary()         # a symmetric section
    assert state.to_dict()["tangential_force_N"] == state.tangential_force


def test_bore_takes_units_and_the_option_spelling():
    from ringsuite.bore.bore import Bore

    a = rs.Bore("89mm", "2:10:0,4:3:45", contact_stiffness="1e11Pa", gas_pressure="5bar")
    b = Bore(0.089, ((2, 10e-6, 0.0), (4, 3e-6, np.radians(45))), 1e11, 5e5)
    assert a.diameter == b.diameter and a.gas_pressure == b.gas_pressure
    np.testing.assert_allclose(np.array(a.distortion), np.array(b.distortion), rtol=1e-15)
    r = repr(a)
    assert "89 mm" in r and "2:10:0,4:3:45" in r and "5 bar" in r and "9999" not in r


def test_conformability_against_dunaevsky_and_the_design_summary(designed):
    design, ring = designed
    lim = rs.conformability(ring, "89mm", orders=(3,))
    (crest, _trough), = lim.limits
    # Dunaevsky's closed thin ring, q0 R^4 / (E I (n^2 - 1)^2), q0 = 2 Ft / D
    EI = design.E * design.section.Izz
    a3 = 2 * design.tangential_force / 0.089 * design.radius**4 / (EI * 64)
    assert crest.dunaevsky == pytest.approx(a3, rel=0.02)   # its q0: the installed mean
    assert crest.amplitude == pytest.approx(a3, rel=0.1)
    assert lim.to_dict()["3"]["crest"] == crest.amplitude
    assert "conformability order 3" in lim.summary() and "um" in repr(lim)
    lines = design.summary().splitlines()
    assert len(lines) < 25 and "free gap m (running face)      12  mm" in design.summary()
    assert design.to_dict()["free_gap_m"] == pytest.approx(12e-3, rel=1e-12)


def test_in_bore_modes_are_the_rooms_with_the_cli_s_default_liner(designed):
    from ringsuite.bore.install import Installation
    from ringsuite.bore.modes import in_bore_modes, liner_stiffness

    _, ring = designed
    modes = rs.in_bore_modes(ring, "89mm", 3, memory=rs.MemoryBudget(4e9))  # not the machine's
    bore = rs.Bore(0.089, contact_stiffness=liner_stiffness(0.089))
    inst = Installation(ring, 0.089)
    same = in_bore_modes(inst, inst.solve(bore), 3)
    np.testing.assert_array_equal(modes.frequencies_hz, same.frequencies_hz)
    assert isinstance(modes, rs.ModalResult) and len(repr(modes)) < 250


@pytest.mark.slow
def test_compare_in_bore_pairs_the_installed_beam_with_the_solid():
    # 1.2 s CPU: the solid's in-bore modes on the coarse mesh (compare --in-bore's own tests
    # check the numbers; here the front door's shape of call and result)
    ring = rs.Ring.from_section(RECT, "45.1mm", "12mm", radius_is="outer")
    cmp = rs.compare_in_bore(ring, "89mm", 4, mesh="coarse")
    assert cmp.pairs.beam.bc == "in-bore" and len(cmp.pairs.beam_hz) == 4
    assert len(repr(cmp)) < 400 and "array" not in repr(cmp)
    assert "| beam mode | kind |" in cmp.summary()
    record = cmp.to_dict()
    assert [p["beam_hz"] for p in record["pairs"]] == cmp.pairs.beam_hz.tolist()
    assert "curves" not in record["installed"]


def test_a_contour_file_and_a_bore_profile_are_read(tmp_path, designed):
    design, _ = designed
    # the designed ring's own running face written as a measured contour, read back
    s = np.linspace(0.0, design.free_shape.length, 361)
    outer = design.section.outer
    xy = design.free_shape.offset_points(s, outer) * 1e3
    path = tmp_path / "ring.txt"
    path.write_text("# format: cartesian\n# units: mm\n"
                    + "".join(f"{x:.6f}, {y:.6f}\n" for x, y in xy), encoding="utf-8")
    fit = rs.read_free_shape(path, PAPER)
    assert isinstance(fit, rs.ContourFit) and "ring.txt" in repr(fit)
    assert fit.free_shape.length == pytest.approx(design.free_shape.length, rel=1e-4)
    theta = np.linspace(0, 360, 73)[:-1]
    prof = tmp_path / "bore.csv"
    prof.write_text("# units: mm\n# values: deviation\n" + "".join(
        f"{t:g}, {0.01 * np.cos(np.radians(2 * t)):.9f}\n" for t in theta), encoding="utf-8")
    profile = rs.read_bore_profile(prof, "89mm")
    order2 = [a for n, a, _ in profile.distortion if n == 2]
    assert order2 == [pytest.approx(10e-6, rel=1e-6)]
    assert "largest order 2 10 um" in repr(profile) and "array" not in repr(profile)
    assert len(profile.to_dict()["angle_deg"]) == 72 and "2: 10 um" in profile.summary()


def test_the_front_door_checks_the_memory_budget_as_the_cli(designed):
    from ringsuite.cli import budget
    from ringsuite.resources.memory import MemoryBudgetError

    ring = rs.Ring.from_section(RECT, "44.5mm", "10mm", radius_is="outer")
    tight = rs.MemoryBudget(3e8, "the test's budget")
    with pytest.raises(MemoryBudgetError) as err:
        rs.beam_modes(ring, n=3000, memory=tight)
    assert err.value.estimate_bytes == budget.beam_bytes(3000, rs.DEFAULT_MODES)
    # the default grid: its few DOF bound the modes' basis (modes --modes counts it so)
    with pytest.raises(MemoryBudgetError) as err:
        rs.beam_modes(ring, n_modes=20, memory=rs.MemoryBudget(1e8))
    assert err.value.estimate_bytes == budget.beam_bytes(2 * 401, 0)
    modes = rs.beam_modes(ring, "clamped-free", cutoff_hz=300.0)
    with pytest.raises(MemoryBudgetError) as err:
        rs.sweep(modes, duration="100s", rate="1MHz", memory=tight)
    assert err.value.estimate_bytes == budget.sweep_bytes(100.0, 1e6, 300.0)
    # the installed beam: its dense compliances, and a free shape's dense pre-stress
    with pytest.raises(MemoryBudgetError) as err:
        rs.in_bore_modes(designed[1], "89mm", 4, n=500, memory=tight)
    assert err.value.estimate_bytes == budget.in_bore_bytes(500, 4, dense=True)
    # a truncation check propagates every mode of the full model over its window
    with pytest.raises(MemoryBudgetError, match="truncation check of 100 s") as err:
        rs.sweep(modes, duration="100s", rate="8kHz", truncation_window="100s", memory=tight)
    # measured: 330 kB per window sample at 8 kHz on this beam (docs/resources.md)
    assert 0.5 < err.value.estimate_bytes / (330e3 * 8e5) < 2


#: Bad arguments as a new notebook user gives them: (call, what the one error line says).
#: ``ring`` is the rectangle's circle ring, ``fs`` the uniform design's free-shape ring.
BAD = [
    # units of another dimension, negative, NaN, wrong types, for a length
    (lambda ring, fs: rs.Bore("3Hz"),
     r"bore diameter: 'Hz' in '3Hz' is a frequency unit; the value is a length"),
    (lambda ring, fs: rs.Bore("-1mm"), r"bore diameter must be positive .* '-1mm'"),
    (lambda ring, fs: rs.Bore(float("nan")), r"bore diameter must be positive .* nan"),
    (lambda ring, fs: rs.Bore([89]), r"bore diameter must be a number .* \[89\]"),
    (lambda ring, fs: rs.Bore("89mm", gas_pressure="-1bar"), r"gas pressure must be >= 0"),
    (lambda ring, fs: rs.Bore("89mm", "13:10:0"), r"distortion order 13 is not in 0\.\.12"),
    (lambda ring, fs: rs.Bore("89mm", [(2, 1e-5)]), r"distortion item \(2, 1e-05\)"),
    (lambda ring, fs: rs.install(fs, [89]), r"bore must be a Bore .* got list"),
    (lambda ring, fs: rs.install("ring", "89mm"), r"ring must be a Ring .* got str"),
    (lambda ring, fs: rs.install(fs, "80mm"), r"bore 80 mm is smaller than the ring"),
    (lambda ring, fs: rs.install(fs, "89mm", liner="pach"), r"liner must be one of patch"),
    (lambda ring, fs: rs.install(fs, "89mm", groove_stiffness=-1.0),
     r"groove_stiffness must be >= 0 .* -1"),
    (lambda ring, fs: rs.install(fs, "89mm", second_order="yes"),
     r"second_order must be True or False"),
    (lambda ring, fs: rs.in_bore_modes(fs, "89mm", shear="no"), r"shear must be True or False"),
    (lambda ring, fs: rs.install(fs, rs.Bore("89mm", "2:2000:0")),
     r"distortion 2:2000:0 is larger than the closed gap allows"),
    (lambda ring, fs: rs.design_free_shape(PAPER, "89mm", "0.3mm", ft="3Hz"),
     r"ft: 'Hz' in '3Hz' is a frequency unit; the value is a force"),
    (lambda ring, fs: rs.design_free_shape(PAPER, "89mm", "-0.3mm", ft="8N"),
     r"closed_gap must be >= 0 .* '-0\.3mm'"),
    (lambda ring, fs: rs.design_free_shape(PAPER, "89mm", "0.3mm"),
     r"exactly one load level"),
    (lambda ring, fs: rs.design_free_shape(PAPER, "89mm", "0.3mm", "unifrm", ft="8N"),
     r"pattern 'unifrm': not a pattern name"),
    (lambda ring, fs: rs.design_free_shape(PAPER, "89mm", "0.3mm", {2: float("nan")},
                                           ft="8N"), r"c2 must be finite"),
    (lambda ring, fs: rs.design_free_shape(3, "89mm", "0.3mm", ft="8N"),
     r"section must be a Section .* or a name, got int"),
    (lambda ring, fs: rs.pressure_pattern(3), r"pattern must be .* got int"),
    # counts: 0, a float, a string, more than the grid resolves
    (lambda ring, fs: rs.beam_modes(ring, "free-free", 0), r"n_modes must be >= 1, got 0"),
    (lambda ring, fs: rs.beam_modes(ring, "free-free", 2.5), r"n_modes must be a positive "
                                                              r"integer, got 2\.5"),
    (lambda ring, fs: rs.beam_modes(ring, "free-free", "8"), r"n_modes must be a positive "
                                                              r"integer, got '8'"),
    (lambda ring, fs: rs.beam_modes(ring, "free-free", 10**7),
     r"n_modes=10000000: the beam grid .* resolves only the lowest \d+ elastic modes"),
    (lambda ring, fs: rs.in_bore_modes(fs, "89mm", 0), r"n_modes must be >= 1, got 0"),
    (lambda ring, fs: rs.in_bore_modes(fs, "89mm", n=10**6), r"installed beam of 1000000 "
                                                              r"elements .* memory budget"),
    (lambda ring, fs: rs.compare_in_bore(fs, "89mm", mesh="corse"),
     r"mesh must be one of coarse, .* got 'corse'"),
    (lambda ring, fs: rs.compare_in_bore(fs, "89mm", contact="edge"),
     r"contact must be one of face, line, patch.* got 'edge'"),
    (lambda ring, fs: rs.conformability(fs, "89mm", orders=(2.5,)),
     r"orders must be integers in 2\.\.12, got \[2\.5\]"),
    (lambda ring, fs: rs.conformability(fs, "89mm", orders=(1,)), r"order 1 is not in 2\.\.12"),
    (lambda ring, fs: rs.conformability(fs, "89mm", orders=()), r"no orders given"),
    (lambda ring, fs: rs.beam_modes(ring, cutoff_hz="3mm"),
     r"cutoff_hz: 'mm' in '3mm' is a length unit; the value is a frequency"),
    (lambda ring, fs: rs.beam_modes(ring, "free"), r"unknown boundary condition 'free'"),
    # an allocation nobody estimated
    (lambda ring, fs: rs.beam_modes(ring, n=10**7), r"beam model of 10000000 nodes .* memory "
                                                    r"budget"),
    # unknown or missing keywords: never swallowed, the nearest name given
    (lambda ring, fs: rs.beam_modes(ring, formulaton="paper"),
     r"beam_modes: unknown keyword 'formulaton'; did you mean 'formulation'"),
    (lambda ring, fs: rs.install(fs, "89mm", grove_stiffness=1e9),
     r"install: .*'grove_stiffness'; did you mean 'groove_stiffness'"),
    (lambda ring, fs: rs.design_free_shape(PAPER, "89mm", "0.3mm", Ft="8N"),
     r"design_free_shape: .*'Ft'; did you mean 'ft'"),
    (lambda ring, fs: rs.in_bore_modes(fs, "89mm", n_mode=3), r"did you mean 'n_modes'"),
    (lambda ring, fs: rs.install(fs), r"install: missing a required argument: 'bore'"),
    # ... and the rooms' functions the front door re-exports
    (lambda ring, fs: rs.Ring.from_section(RECT, "44.5mm", "10mm", radus_is="outer"),
     r"Ring\.from_section: .*'radus_is'; did you mean 'radius_is'"),
    (lambda ring, fs: rs.solid_modes(ring, meshh="coarse"), r"solid_modes: .*'meshh'; did "
                                                            r"you mean 'mesh'"),
    (lambda ring, fs: rs.run_study("s.toml", outdir="x"), r"run_study: .*did you mean "
                                                          r"'out_dir'"),
    (lambda ring, fs: rs.material("grey_cast_iron", EE=1.0), r"did you mean 'E'"),
    (lambda ring, fs: rs.Bore("89mm", gass_pressure="5bar"),
     r"Bore: .*'gass_pressure'; did you mean 'gas_pressure'"),
    (lambda ring, fs: rs.sweep("modes"), r"modes must be a ModalResult .* got str"),
    (lambda ring, fs: rs.sweep(rs.beam_modes(ring, "clamped-free", cutoff_hz=200.0),
                               truncation_window="-1s"),
     r"truncation_window must be positive and finite, got '-1s'"),
    (lambda ring, fs: rs.sweep(rs.beam_modes(ring, "clamped-free", cutoff_hz=200.0),
                               rate="8kHz", duration="3Hz"),
     r"duration: 'Hz' in '3Hz' is a frequency unit; the value is a time"),
    (lambda ring, fs: rs.material("grey_cast_iron", E="100mm"),
     r"E: 'mm' in '100mm' is a length unit; the value is a pressure"),
    (lambda ring, fs: rs.Ring.from_section(RECT, "44.5mm", "10mm", material=3),
     r"a ring's material is a Material or a library name .* got 3"),
    (lambda ring, fs: rs.load_section(3), r"a drawing file or a shipped name .* got int"),
    (lambda ring, fs: rs.write_report(3), r"write_report: results_dir must be a folder path"),
    (lambda ring, fs: rs.write_report("results", dpi_=90), r"did you mean 'dpi'"),
    (lambda ring, fs: rs.read_free_shape("nope.txt", PAPER), r"contour nope\.txt: no such file"),
    (lambda ring, fs: rs.read_bore_profile("nope.csv", "89Hz"),
     r"diameter: 'Hz' in '89Hz' is a frequency unit; the value is a length"),
    # records: empty, not a dict, NaN, options that would be ignored
    (lambda ring, fs: rs.analyse_record({"axial": np.array([])}, 1000.0),
     r"the response 'axial' must be a 1-D record of 8 samples or more, got shape \(0,\)"),
    (lambda ring, fs: rs.analyse_record(np.zeros(100), 1000.0),
     r"responses must be a dict of records, .* got ndarray"),
    (lambda ring, fs: rs.analyse_record({"axial": np.r_[np.zeros(99), np.nan]}, 1000.0),
     r"the response 'axial' has a non-finite value at sample 99"),
    (lambda ring, fs: rs.analyse_record({"axial": np.zeros(1000)}, 1000.0, identify=False,
                                        max_order=5), r"max_order belong\(s\) to the modal "
                                                      r"identification"),
]


@pytest.mark.parametrize("call, message", BAD, ids=[m[:40] for _, m in BAD])
def test_bad_arguments_are_one_error_naming_them(call, message, designed):
    ring = rs.Ring.from_section(RECT, "44.5mm", "10mm", radius_is="outer")
    with pytest.raises(RingsuiteError, match=message) as err:
        call(ring, designed[1])
    assert "\n" not in str(err.value)


def test_the_solid_refined_to_a_tolerance_from_the_front_door():
    """``rs.converged_modes`` is ``fea --tol``: the frequencies of the finest rung with an
    estimate each, the estimate below the tolerance asked for when it says it is met, a
    one-screen summary and a short repr; a tolerance below the solid's round-off floor and
    a misspelt keyword are one error each."""
    ring = rs.Ring.from_section(RECT, "44.5mm", "10mm", radius_is="outer")
    conv = rs.converged_modes(ring, "free-free", 4, mesh="coarse", tol=2e-2)
    assert isinstance(conv, rs.ConvergedModes) and len(conv.frequencies_hz) == 4
    assert conv.converged == bool(np.all(conv.relative_error_estimate <= 2e-2))
    lines = conv.summary().splitlines()
    assert len(lines) == 4 + 2 and conv.stop_reason in lines[0]
    assert f"{conv.frequencies_hz[0]:.3f}" in lines[2]
    r = repr(conv)
    assert len(r) < 250 and "array" not in r
    with pytest.raises(RingsuiteError, match=r"tol 1e-12 is below"):
        rs.converged_modes(ring, tol=1e-12)
    with pytest.raises(RingsuiteError, match=r"converged_modes: .*'tool'; did you mean 'tol'"):
        rs.converged_modes(ring, tool=1e-3)
