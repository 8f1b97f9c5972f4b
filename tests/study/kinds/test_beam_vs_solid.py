"""The ``beam_vs_solid`` case kind and its renderer through the study runner (coarse solids)."""

import numpy as np
import pytest

from ringsuite.beam.model import build_model
from ringsuite.beam.modes import solve_modes
from ringsuite.materials import Material
from ringsuite.report.beam_vs_solid import render_beam_vs_solid
from ringsuite.ring import Ring
from ringsuite.section import library_section
from ringsuite.study.file import load_study
from tests.paths import STUDIES
from tests.study.kinds._studies import run_study_text

STUDY = """\
[study]
name = "bvs_check"
kind = "beam_vs_solid"

[defaults]
R = "42.878mm"
gap = "11.92mm"
mesh = "coarse"
n_modes = 3
tol = 0.05

[[case]]
id = "rect-ff"
section = "paper_rectangle"
"""


def isotropic_ring() -> Ring:
    """The case's ring as the kind builds its beam: the paper rectangle, G = E/2(1+ν)."""
    mat = Material()
    return Ring.from_section(library_section("paper_rectangle"), 42.878e-3, 11.92e-3,
                             material=Material(E=mat.E, G=mat.G_isotropic, rho=mat.rho,
                                               nu=mat.nu))


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    return run_study_text(tmp_path_factory, STUDY, "bvs_check")


def test_beam_column_is_the_isotropic_beam_and_differences_are_ratios(store):
    t = store.cases["rect-ff"].result.tables["pairs"]
    # independent: the beam of the same ring with G = E/2(1+ν), solved directly
    ref = solve_modes(build_model(isotropic_ring(), "free-free"), 3)
    np.testing.assert_allclose(t["beam"], ref.frequencies_hz, rtol=1e-9)
    np.testing.assert_allclose(t["difference"], t["beam"] / t["solid"] - 1, rtol=1e-12)
    assert list(t["plane"]) == list(ref.kinds)
    # a compact rectangle: every pair within 1 % even on the coarsest rungs, MAC near 1
    assert np.all(np.abs(t["difference"]) < 0.01) and np.all(t["mac"] > 0.99)
    # the estimate is a positive number for every mode, and the tolerance (5 %) is met
    assert np.all(t["solid_error"] > 0)
    assert np.all(t["solid_relative_error"] < 0.05)
    assert store.cases["rect-ff"].result.attrs["stop_reason"].value == "tolerance met"


def test_classical_column_is_the_euler_bernoulli_beam_against_the_same_solid(store):
    t = store.cases["rect-ff"].result.tables["pairs"]
    ref = solve_modes(build_model(isotropic_ring(), "free-free", shear=False), 3)
    np.testing.assert_allclose(t["beam_classical"], ref.frequencies_hz, rtol=1e-9)
    default = solve_modes(build_model(isotropic_ring(), "free-free", shear=True), 3)
    np.testing.assert_allclose(t["beam"], default.frequencies_hz, rtol=1e-9)
    # the same solid modes: the pairing agrees and the ratio uses the paired solid
    np.testing.assert_array_equal(t["solid_mode_classical"], t["solid_mode"])
    np.testing.assert_allclose(t["difference_classical"], t["beam_classical"] / t["solid"] - 1,
                               rtol=1e-12)
    # shear deformation only softens: the default (shear) beam lies below the classical one
    assert np.all(t["beam"] < t["beam_classical"])


def test_renderer_shows_one_row_per_mode_and_a_summary(store):
    md = render_beam_vs_solid(store).markdown
    assert "G = E/2(1+ν)" in md
    rows = [ln for ln in md.splitlines() if ln.startswith("| paper_rectangle | free-free |")]
    assert len(rows) == 1 + 3  # summary + three modes
    t = store.cases["rect-ff"].result.tables["pairs"]
    assert f"{100 * t['difference'][0]:+.3f} %" in rows[1]


def test_the_shipped_study_covers_every_library_section_and_both_ends():
    from ringsuite.section import library_names

    spec = load_study(STUDIES / "beam_vs_solid.toml")
    got = {(c.params["section"], c.params["bc"]) for c in spec.cases}
    assert got == {(n, bc) for n in library_names() for bc in ("free-free", "clamped-free")}
    papers = (STUDIES / "paper.toml").read_text()
    assert "beam_vs_solid" not in papers  # opt-in: reproduce stays fast


def test_the_free_shape_keys_pair_both_models_along_the_free_shape(tmp_path_factory):
    """free_shape = "uniform": the beam and the solid of the kind are both the free-shape
    ring (its frequencies differ from the circle's case by the free shape's effect, and
    the two models agree to the coarse solid's accuracy); the store says which."""
    from tests.study.kinds._studies import run_study_text

    text = """
[study]
name = "bvsfs"
kinds = ["beam_vs_solid"]
[defaults]
section = "paper_rectangle"
R = 0.042878
gap = 0.0119
n_modes = 3
mesh = "coarse"
tol = 0.5
max_dof = 1000
[[case]]
id = "circle"
kind = "beam_vs_solid"
[[case]]
id = "shape"
kind = "beam_vs_solid"
free_shape = "uniform"
"""
    store = run_study_text(tmp_path_factory, text, "bvsfs")
    circle, shape = store.cases["circle"].result, store.cases["shape"].result
    assert circle.attrs["free_shape"].value == "circle"
    assert shape.attrs["free_shape"].value == "design uniform"
    fc = np.asarray(circle.tables["pairs"]["beam"], float)
    fs = np.asarray(shape.tables["pairs"]["beam"], float)
    assert np.max(np.abs(fs / fc - 1)) > 1e-3          # the free shape moves the modes
    assert np.max(np.abs(np.asarray(shape.tables["pairs"]["difference"], float))) < 0.03
    # every output the case writes is one the kind declares (its worst classical
    # difference was once declared under an old name)
    from ringsuite.study.registry import get_case_kind

    declared = set(get_case_kind("beam_vs_solid").outputs)
    written = {*circle.attrs, *circle.arrays, *circle.tables}
    assert written <= declared, written - declared


IN_BORE_STUDY = """
[study]
name = "bvsbore"
kind = "beam_vs_solid"
[defaults]
section = "paper_rectangle"
R = "42.878mm"
gap = "11.92mm"
free_shape = "uniform"
in_bore = "89mm"
groove_stiffness = 1e10
mesh = "coarse"
n_modes = 3
[[case]]
id = "cold"
liner_load = "central"
[[case]]
id = "gas-line"
gas_pressure = 5e5
solid_contact = "line"
"""
#: The same two rings on the command line (``compare --in-bore``).
IN_BORE_CLI = ["compare", "--section", "paper_rectangle", "--radius", "42.878mm", "--gap",
               "11.92mm", "--free-shape", "uniform", "--in-bore", "89mm", "--groove-stiffness",
               "1e10", "--mesh", "coarse", "--modes", "3", "--json"]


def test_the_bore_keys_run_what_compare_in_bore_runs(tmp_path_factory, capsys):
    """Two in-bore cases (rung 1: cold on the face; 5 bar on the contact line) against
    ``ringsuite compare --in-bore`` of the same inputs: the same pairs to 1e-9, the bore's
    settings in the store with their units."""
    import json

    from ringsuite.cli.main import main
    from ringsuite.study.registry import get_case_kind

    store = run_study_text(tmp_path_factory, IN_BORE_STUDY, "bvsbore")
    for cid, extra in (("cold", ["--liner-load", "central"]),
                       ("gas-line", ["--gas-pressure", "5bar", "--solid-contact", "line"])):
        assert main([*IN_BORE_CLI, *extra]) == 0
        cli = json.loads(capsys.readouterr().out)["results"]
        res = store.cases[cid].result
        t = res.tables["pairs"]
        for col, key in (("beam", "beam_hz"), ("solid", "solid_hz"), ("mac", "mac"),
                         ("difference", "difference")):
            np.testing.assert_allclose(np.asarray(t[col], float),
                                       [p[key] for p in cli["pairs"]], rtol=1e-9)
        assert [int(m) for m in t["solid_mode"]] == [p["solid_mode"] for p in cli["pairs"]]
        assert res.attrs["n_dof"].value == cli["solid_n_dof"]
        assert res.attrs["tangential_force"].value == pytest.approx(
            cli["installed"]["tangential_force_N"], rel=1e-12)
        assert res.attrs["groove_stiffness"].unit == "N/m^2"
        # what is not like for like, stored as the command prints it
        stored = [ln for ln in str(res.attrs["not_like_for_like"].value).split("\n") if ln]
        assert stored == cli["not_like_for_like"]
    gas = store.cases["gas-line"].result.attrs
    assert (gas["gas_pressure"].value, gas["gas_pressure"].unit) == (5e5, "Pa")
    assert gas["solid_contact"].value == "line"
    assert store.cases["cold"].result.attrs["gas_pressure"].value == 0.0
    assert store.cases["cold"].result.attrs["liner_load"].value in ("central", b"central")
    declared = set(get_case_kind("beam_vs_solid").outputs)
    res = store.cases["cold"].result
    assert {*res.attrs, *res.arrays, *res.tables} <= declared
    rows = [ln for ln in render_beam_vs_solid(store).markdown.splitlines()
            if ln.startswith("| paper_rectangle | in a 89 mm bore")]
    assert len(rows) == 2 * (1 + 3)                     # two summaries, three modes each
    # the two cases told apart; no 'nan %' where an in-bore case has no estimate
    assert sum("in a 89 mm bore, gas 5 bar, groove 1e+10 N/m^2, solid on the contact "
               "line |" in r for r in rows) == 4
    assert not any("nan" in r for r in rows)
    # the cold case's beam (central) is not the face contact's like-for-like liner load
    # (patch): said under the tables, once, naming the case; the gas case is like for like
    md = render_beam_vs_solid(store).markdown
    notes = [ln for ln in md.splitlines() if "not like for like" in ln]
    assert len(notes) == 1 and "central" in notes[0] and "liner load central" in notes[0]


@pytest.mark.parametrize("lines, key, words", [
    ('gas_pressure = 1e5', "gas_pressure", ["'gas_pressure'", "in_bore"]),
    ('solid_contact = "line"', "solid_contact", ["'solid_contact'", "in_bore"]),
    ('in_bore = "89mm"\nbc = "clamped-free"', "bc", ["'bc'", "bore"]),
    ('in_bore = "89mm"\ntol = 0.01', "tol", ["'tol'", "error ladder"]),
    ('in_bore = "89mm"\ndistortion = "13:5:0"', "distortion", ["distortion", "13"]),
    ('in_bore = "89mm"\nsolid_contact = "band"', "solid_contact", ["solid_contact", "band"]),
    ('in_bore = "89mm"\ngroove = 1e9', "groove", ["groove", "groove_stiffness"]),
    ('liner_load = "point"', "liner_load", ["'liner_load'", "in_bore"]),
    ('in_bore = "89mm"\nliner_load = "rolling"', "liner_load", ["liner_load", "rolling"]),
    ('bore_profile = "b.csv"', "bore_profile", ["'bore_profile'", "in_bore"]),
    ('tol = 1e-12', "tol", ["'tol'", "1e-12", "1e-09"]),
    ('in_bore = "89mm"\nbore_profile = "no_such_bore.csv"', "bore_profile",
     ["bore_profile", "no_such_bore.csv"]),
])
def test_inconsistent_bore_keys_are_one_error_naming_the_key(lines, key, words):
    """Bore keys without ``in_bore``, the free solid's ladder or a clamp with it, a bad
    distortion or contact, an unknown key: one error naming the key and its line in the
    file (the command's one ``error:`` line)."""
    from ringsuite.errors import RingsuiteError
    from ringsuite.study.file import parse_study

    text = f"""
[study]
name = "bad"
kind = "beam_vs_solid"
[[case]]
id = "c"
section = "paper_rectangle"
R = 0.042878
gap = 0.0119
{lines}
"""
    with pytest.raises(RingsuiteError) as err:
        parse_study(text, "bad.toml")
    line = next(i for i, ln in enumerate(text.splitlines()) if ln.startswith(key)) + 1
    assert str(err.value).startswith(f"bad.toml:{line}:"), str(err.value)
    for w in words:
        assert w in str(err.value), (w, str(err.value))
