"""The ``section_properties`` kind and the sections renderer: run, store, render, check."""

import math

import numpy as np
import pytest
import tomllib

from ringsuite.errors import RingsuiteError
from ringsuite.report.writer import render_study, write_report
from ringsuite.section import library_names
from ringsuite.study import registry
from ringsuite.study.file import load_study, parse_study
from ringsuite.study.runner import run_study
from ringsuite.study.schema import validate_store
from ringsuite.study.store import open_study
from tests.paths import STUDIES

TABLE3 = {"area": 3.461e-6, "Iyy": 3.356e-13, "Izz": 3.097e-12, "J": 1.051e-12}
A_RECT, B_RECT = 3.244e-3, 1.067e-3          # the paper's equivalent rectangle [m]

TINY = """
[study]
name = "sec_tiny"
kind = "section_properties"
[defaults]
rtol = 1e-5
[[case]]
id = "paper_table3"
section = "paper_table3"
[[case]]
id = "paper_rectangle"
section = "paper_rectangle"
[[case]]
id = "internal_step"
section = "internal_step"
"""


def rectangle_j(a: float, b: float) -> float:
    """Saint-Venant J of an a × b rectangle (b ≤ a), series to n = 7999."""
    n = np.arange(1, 8000, 2)
    return a * b**3 / 3 * (1 - 192 / math.pi**5 * b / a * np.sum(np.tanh(n * math.pi * a
                                                                          / (2 * b)) / n**5))


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    out = tmp_path_factory.mktemp("sections")
    study = out / "tiny.toml"
    study.write_text(TINY)
    summary = run_study(study, out, jobs=1, progress=False)
    assert set(summary.computed) == {"paper_table3", "paper_rectangle", "internal_step"}
    return out / "sec_tiny.h5"


def test_store_validates_and_holds_every_property(store):
    assert validate_store(store) == []
    s = open_study(store)
    c = s.case("paper_rectangle")
    attrs = c.result.attrs
    for key in ("area", "centroid", "Iyy", "Izz", "Iyz", "I11", "I22", "principal_angle", "J",
                "shear_centre", "y_alpha", "z_alpha", "Is", "J_error_estimate"):
        assert key in attrs
    assert attrs["area"].unit == "m^2" and attrs["J"].unit == "m^4"
    assert attrs["centroid"].unit == "m" and attrs["principal_angle"].unit == "rad"
    assert s.unit("paper_rectangle", "outer") == "m"
    assert s.array("paper_rectangle", "outer").shape == (4, 2)
    assert s.array("paper_rectangle", "holes").shape == (0, 2)


def test_rectangle_against_closed_forms(store):
    attrs = open_study(store).case("paper_rectangle").result.attrs
    a, b = A_RECT, B_RECT                      # y radial width a, z axial height b
    assert attrs["area"].value == pytest.approx(a * b, rel=1e-12, abs=0)
    assert attrs["Iyy"].value == pytest.approx(a * b**3 / 12, rel=1e-12, abs=0)   # ∫ z² dA
    assert attrs["Izz"].value == pytest.approx(b * a**3 / 12, rel=1e-12, abs=0)   # ∫ y² dA
    assert attrs["centroid"].value == pytest.approx([a / 2, b / 2], rel=1e-12, abs=0)
    assert attrs["J"].value == pytest.approx(rectangle_j(a, b), rel=2e-5, abs=0)
    assert attrs["y_alpha"].value == pytest.approx(0.0, abs=1e-9)         # symmetric
    assert attrs["z_alpha"].value == pytest.approx(0.0, abs=1e-9)


def test_paper_table3_section_within_one_percent_of_table3(store):
    attrs = open_study(store).case("paper_table3").result.attrs
    for key, paper in TABLE3.items():
        assert abs(attrs[key].value / paper - 1) < 0.01, key


def test_renderer_from_the_store_alone(store, monkeypatch):
    def refuse(params):
        raise AssertionError("the report must not recompute")

    kind = registry.get_case_kind("section_properties")
    monkeypatch.setitem(registry._KINDS, "section_properties",
                        registry.CaseKind("section_properties", refuse, kind.params))
    (r,) = render_study(open_study(store))
    md = r.markdown
    assert "| Section | A (mm²) |" in md and "J (mm⁴)" in md
    # Table 3 row beside the fitted section: percentages computed from Table 3's values
    p = open_study(store).case("paper_table3").result.attrs
    d_area = 100 * (p["area"].value - TABLE3["area"]) / TABLE3["area"]
    assert f"| A = area (mm²) | 3.4610 | {1e6 * p['area'].value:.4f} | {d_area:+.2f} |" in md
    assert "| Jp = J (mm⁴) | 1.0510 |" in md
    assert "fit_paper_table3.py" in md
    assert "outlines" in r.figures
    path = write_report(store.parent)
    assert (store.parent / "sec_tiny-outlines.png").read_bytes()[:4] == b"\x89PNG"
    assert "| `internal_step` |" in path.read_text()


def test_sections_study_lists_every_shipped_section():
    spec = load_study(STUDIES / "sections.toml")
    assert sorted(c.params["section"] for c in spec.cases) == sorted(library_names())
    papers = tomllib.loads((STUDIES / "paper.toml").read_text())["reproduce"]["studies"]
    assert "sections.toml" in papers


def test_unknown_section_is_a_clear_error():
    with pytest.raises(RingsuiteError, match=r"parameter 'section' must be one of.*'napier'"):
        parse_study('[study]\nname = "x"\nkind = "section_properties"\n[[case]]\n'
                    'section = "nope"\n', "x.toml")
    with pytest.raises(RingsuiteError, match=r"x\.toml:5: .*rtol"):
        parse_study('[study]\nname = "x"\nkind = "section_properties"\n[[case]]\n'
                    'rtol = 0.5\nsection = "napier"\n', "x.toml")


def test_every_stored_property_has_its_unit():
    """Each field of SectionProperties has a unit in the kind's table (Gamma, the shear
    areas, the third moments and dJ/dk were stored as '1' before), and the unit is the one
    its scaling says: the section scaled by s = 2 about the origin multiplies a property of
    unit m^n by s^n (an asymmetric section, so the third moments are not zero)."""
    import re
    from dataclasses import fields

    from ringsuite.section import SectionProperties, library_section, section_properties
    from ringsuite.section.shape import Section
    from ringsuite.study.kinds.section import PROPERTY_UNITS

    names = {f.name for f in fields(SectionProperties)}
    assert names <= set(PROPERTY_UNITS), names - set(PROPERTY_UNITS)
    sec = library_section("internal_bevel")
    big = Section(2.0 * sec.outer, tuple(2.0 * h for h in sec.holes))
    a = section_properties(sec, rtol=1e-3).to_dict()
    b = section_properties(big, rtol=1e-3).to_dict()
    for key, unit in PROPERTY_UNITS.items():
        m = re.fullmatch(r"m(?:\^(\d))?", unit)
        if m is None or key.endswith("error_estimate"):
            continue
        n = int(m.group(1) or 1)
        x, y = np.ravel(a[key]).astype(float), np.ravel(b[key]).astype(float)
        big_enough = np.abs(x) > 1e-6 * np.max(np.abs(x))
        np.testing.assert_allclose(y[big_enough], 2.0**n * x[big_enough], rtol=2e-3,
                                   err_msg=f"{key} [{unit}]")
