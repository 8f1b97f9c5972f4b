"""The paper-table studies end to end on the shipped study files, fast: a stand-in
identify store (known reading and gap) feeds table1 and table4; the rendered tables must
carry the paper's values and ours, computed here independently by the beam model."""

import math

import numpy as np
import pytest

from ringsuite.beam.model import build_model
from ringsuite.beam.modes import solve_modes
from ringsuite.report.writer import render_study
from ringsuite.ring import BeamSection, Ring
from ringsuite.section import library_section, section_properties
from ringsuite.study.case_result import CaseResult
from ringsuite.study.runner import run_study
from ringsuite.study.schema import validate_store
from ringsuite.study.store import StoredCase, StudyHeader, open_study, write_store
from tests.paths import STUDIES

GAP = 11.8e-3


@pytest.fixture
def results(tmp_path):
    """results/identify.h5 as studies/identify.toml would leave it (reading, gap)."""
    res = CaseResult(attrs={"reading": ("outer", ""), "gap": (GAP, "m")})
    case = StoredCase(case_id="table1-rectangle", kind="beam_identify", input_hash="x",
                      code_version="test", inputs={}, input_units={}, result=res)
    write_store(tmp_path / "identify.h5", StudyHeader(name="identify", kinds=("beam_identify",)),
                [case])
    return tmp_path


def curved_frequencies(name, bc="free-free"):
    sec = library_section(name)
    props = section_properties(sec)
    R = 44.5e-3 - (sec.outer[:, 0].max() - props.centroid[0])
    ring = Ring(BeamSection.from_properties(props), radius=R, gap=GAP)
    return solve_modes(build_model(ring, bc), 3).frequencies_hz


def test_table1_and_table4_from_study_files(results):
    for name in ("table1", "table4"):
        run_study(STUDIES / f"{name}.toml", results, jobs=1, progress=False)
        assert validate_store(results / f"{name}.h5") == []
    md = "\n".join(r.markdown for r in render_study(open_study(results / "table1.h5")))
    f_rect = curved_frequencies("paper_rectangle")
    f_real = curved_frequencies("paper_table3")
    for paper, ours in ((88.9, f_rect[0]), (182.6, f_rect[1]), (86.9, f_real[0]),
                        (193.0, f_real[1])):
        assert f"| {paper:.1f} |" in md or f" {paper:.1f} |" in md
        assert f"{ours:.1f}" in md
        assert f"{100 * (ours - paper) / paper:+.1f}" in md
    md4 = "\n".join(r.markdown for r in render_study(open_study(results / "table4.h5")))
    assert "77.20" in md4 and "212.81" in md4   # eqs. 1-4 at the implied length
    assert f"{f_real[0]:.1f}" in md4


def test_identify_study_picks_outer_reading(tmp_path):
    """The shipped identify study on the real Table 1 targets (about 10 s)."""
    run_study(STUDIES / "identify.toml", tmp_path, jobs=1, progress=False)
    case = open_study(tmp_path / "identify.h5").case("table1-rectangle")
    a = {k: v.value for k, v in case.result.attrs.items()}
    assert a["reading"] == "outer"
    assert 0.005 < a["gap"] < 0.02
    assert a["rms_outer"] < a["rms_centroid"]
    # the fitted model reproduces the three targets within 1 %
    fit = case.result.tables["fit"]
    for r in fit.rows():
        assert r["fitted"] == pytest.approx(r["target"], rel=0.01)
    assert math.isclose(a["R_centroid"], 44.5e-3 - 1.622e-3, rel_tol=1e-9)
    assert np.all(np.isfinite(case.result.arrays["frequencies"].value))
