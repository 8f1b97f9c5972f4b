import textwrap

import pytest

from ringsuite.errors import RingsuiteError
from ringsuite.study.case_result import CaseResult
from ringsuite.study.file import load_study, parse_study
from ringsuite.study.key_lines import key_lines
from ringsuite.study.registry import Param, register_case_kind
from tests.paths import STUDIES

EULER_STUDY = STUDIES / "euler_check.toml"

BASE = """\
[study]
name = "t"
kind = "euler_beam"

[defaults]
E = 180e9
n_modes = 3

[[case]]
id = "one"
L = 0.26

[[case]]
L = 0.3
bc = "clamped-free"
"""


def _err(text: str) -> str:
    with pytest.raises(RingsuiteError) as info:
        parse_study(textwrap.dedent(text), "studies/t.toml")
    return str(info.value)


def test_parse_and_defaults():
    s = parse_study(BASE, "studies/t.toml")
    assert s.name == "t" and s.kinds == ("euler_beam",)
    assert [c.case_id for c in s.cases] == ["one", "case-002"]
    c = s.cases[1]
    assert c.params["n_modes"] == 3 and c.params["bc"] == "clamped-free"
    assert c.params["rho"] == 7850.0 and isinstance(c.params["E"], float)
    assert c.units["L"] == "m" and c.units["E"] == "Pa"
    assert c.line == 13
    assert len(s.sha256) == 64


def test_unknown_key_names_file_and_line():
    msg = _err(BASE.replace("L = 0.3\n", "L = 0.3\nLx = 2.0\n"))
    assert msg.startswith("studies/t.toml:15: ")
    assert "unknown parameter 'Lx'" in msg and "did you mean 'L'" in msg


def test_bad_value_names_line():
    msg = _err(BASE.replace('bc = "clamped-free"', 'bc = "pinned"'))
    assert msg.startswith("studies/t.toml:15: ") and "must be one of" in msg
    msg = _err(BASE.replace("n_modes = 3", 'n_modes = "three"'))
    assert msg.startswith("studies/t.toml:7: ") and "'n_modes' must be an integer" in msg
    msg = _err(BASE.replace("L = 0.26", "L = -0.26"))
    assert msg.startswith("studies/t.toml:11: ") and "> 0" in msg


def test_unknown_keys_elsewhere():
    assert _err(BASE.replace('kind = "euler_beam"', 'kind = "euler_beam"\nnmae = "x"')) \
        .startswith("studies/t.toml:4: unknown key 'nmae' in [study]")
    assert _err(BASE + "\n[sweeps]\nL = [1.0]\n").startswith("studies/t.toml:17: unknown top")
    assert _err(BASE.replace("E = 180e9", "Ee = 180e9")).startswith("studies/t.toml:6: ")
    assert "unknown case kind 'euler'" in _err(BASE.replace('"euler_beam"', '"euler"'))
    assert _err(BASE.replace('kind = "euler_beam"\n', "")).startswith("studies/t.toml:1: ")


def test_cross_parameter_check_points_at_case_header():
    msg = _err(BASE.replace("L = 0.26", "L = 0.26\nf1_target = 77.2"))
    assert msg.startswith("studies/t.toml:9: ") and "exactly one of 'L' or 'f1_target'" in msg


def test_duplicate_ids_and_bad_ids():
    msg = _err(BASE.replace("[[case]]\nL = 0.3", '[[case]]\nid = "one"\nL = 0.3'))
    assert msg.startswith("studies/t.toml:13: duplicate case id 'one' (first at line 9)")
    assert "case id must be" in _err(BASE.replace('id = "one"', 'id = "a/b"'))


def test_toml_syntax_error_reports_line():
    msg = _err(BASE.replace("L = 0.3", "L = = 0.3"))
    assert msg.startswith("studies/t.toml:14:") and "TOML syntax error" in msg


def test_sweep_expansion_order_and_ids():
    text = """\
    [study]
    name = "s"
    kind = "euler_beam"
    [sweep]
    id = "grid"
    bc = ["free-free", "clamped-free"]
    L = [0.1, 0.2, 0.3]
    n_modes = 2
    """
    s = parse_study(textwrap.dedent(text))
    assert [c.case_id for c in s.cases] == [f"grid-{i:03d}" for i in range(1, 7)]
    assert [(c.params["bc"], c.params["L"]) for c in s.cases[:3]] == [
        ("free-free", 0.1), ("free-free", 0.2), ("free-free", 0.3)]
    assert all(c.params["n_modes"] == 2 for c in s.cases)
    bad = textwrap.dedent(text).replace("L = [0.1, 0.2, 0.3]", "L = [0.1, -0.2]")
    with pytest.raises(RingsuiteError, match=r"<study>:7: sweep case bc='free-free', L=-0.2"):
        parse_study(bad)
    with pytest.raises(RingsuiteError, match="no values"):
        parse_study(textwrap.dedent(text).replace("L = [0.1, 0.2, 0.3]", "L = []"))


def test_several_sweeps_and_no_cases():
    text = textwrap.dedent("""\
    [study]
    name = "s"
    kind = "euler_beam"
    [[sweep]]
    L = [0.1, 0.2]
    [[sweep]]
    f1_target = [50.0, 60.0, 70.0]
    """)
    s = parse_study(text)
    assert [c.case_id for c in s.cases] == ["sweep1-001", "sweep1-002", "sweep2-001",
                                            "sweep2-002", "sweep2-003"]
    with pytest.raises(RingsuiteError, match="<study>:1: the study has no cases"):
        parse_study('[study]\nname = "s"\nkind = "euler_beam"\n')


def test_key_lines_skips_multiline_values():
    text = textwrap.dedent('''\
    [study]
    description = """
    x = 1 looks like a key
    """
    values = [
      1,
      2,
    ]
    name = "n"   # comment with [brackets]
    [[case]]
    L = 1
    [[case]]
    L = 2
    "quoted.key" = 3
    ''')
    lines = key_lines(text)
    assert lines[("study", "description")] == 2
    assert ("study", "x") not in lines
    assert lines[("study", "name")] == 9
    assert lines[("case", 0, "L")] == 11 and lines[("case", 1, "L")] == 13
    assert lines[("case", 1, "quoted.key")] == 14


def test_shipped_study_files_parse():
    s = load_study(EULER_STUDY)
    assert s.name == "euler_check" and len(s.cases) == 13


def _other_case(params):
    return CaseResult()


register_case_kind("test_other", _other_case, {"L": Param("float", "m")}, replace=True)


def test_multi_kind_study_needs_case_kind_and_known_outputs():
    text = '[study]\nname = "m"\nkinds = ["euler_beam", "test_other"]\n[[case]]\nL = 0.2\n'
    with pytest.raises(RingsuiteError, match=r"<study>:4: this study has several kinds"):
        parse_study(text)
    with pytest.raises(RingsuiteError, match=r"<study>:5: case kind 'nope' is not one of"):
        parse_study(text.replace("L = 0.2", 'kind = "nope"\nL = 0.2'))
    s = parse_study(text.replace("L = 0.2", 'kind = "test_other"\nL = 0.2'))
    assert s.kinds == ("euler_beam", "test_other") and s.cases[0].kind == "test_other"
    bad = BASE.replace('kind = "euler_beam"', 'kind = "euler_beam"\noutputs = ["modez"]')
    msg = _err(bad)
    assert msg.startswith("studies/t.toml:4: unknown output 'modez'")
    assert "did you mean 'modes'" in msg


def test_toml_syntax_error_at_end_of_document_and_second_sweep_lines():
    msg = _err('[study]\nname = "t"\ndescription = """never closed\n')
    assert msg.startswith("studies/t.toml:") and "TOML syntax error" in msg
    text = textwrap.dedent("""\
    [study]
    name = "s"
    kind = "euler_beam"
    [[sweep]]
    L = [0.1]
    [[sweep]]
    n_modes = 2
    L = [0.2, 0.0]
    """)
    with pytest.raises(RingsuiteError, match=r"<study>:8: sweep case n_modes=2, L=0.0: "):
        parse_study(text)


def test_a_plain_number_no_ring_has_is_read_as_si_with_one_warning(capsys):
    """``R = 44.5`` (millimetres meant?) is 44.5 m, as documented, with one warning naming
    the file and line (a grid line once, not once per case); plausible values say nothing."""
    text = textwrap.dedent("""\
        [study]
        name = "w"
        kind = "beam_modes"
        [[grid]]
        section = "paper_table3"
        R = [44.5, 0.0445]
        gap = [12, 12]
        zip = [["R", "gap"]]
        """)
    s = parse_study(text, "studies/w.toml")
    assert [c.params["R"] for c in s.cases] == [44.5, 0.0445]     # the value is unchanged
    warnings = [ln for ln in capsys.readouterr().err.splitlines() if ln.startswith("warning:")]
    assert warnings == [
        "warning: studies/w.toml:6: R = 44.5 has no unit: read as 44.5 m (plain numbers are "
        "SI); if other units were meant, write them as a string (e.g. 44.5mm)",
        "warning: studies/w.toml:7: gap = 12 has no unit: read as 12 m (plain numbers are "
        "SI); if other units were meant, write them as a string (e.g. 44.5mm)"]
    parse_study(text.replace("44.5, ", "").replace("[12, 12]", "[0.012]"), "studies/w.toml")
    assert "warning" not in capsys.readouterr().err
