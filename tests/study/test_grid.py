"""Parameter grids of study files: ranges, lists, bundles, zip, units, readable ids, errors."""

import math
import textwrap

import pytest

from ringsuite.errors import RingsuiteError
from ringsuite.study.file import parse_study
from ringsuite.study.grid import number_tokens, parse_quantity
from ringsuite.study.registry import ParamError

HEAD = """\
[study]
name = "g"
kinds = ["beam_modes", "solid_modes"]
[defaults]
radius_is = "outer"
"""

GRID = HEAD + """\
[[grid]]
id = "chart"
kind = "beam_modes"
section = ["paper_rectangle", "keystone"]
R = {from = "30mm", to = "150mm", steps = 5}
gap = {from = "6mm", to = "30mm", steps = 5}
material = [{name = "steel", E = "180GPa", G = "69.8GPa", rho = "7850kg/m^3", nu = 0.3},
            {name = "iron", E = "110GPa", G = "43.65 GPa", rho = "7.2g/cm^3", nu = 0.26}]
zip = [["R", "gap"]]
bc = ["clamped-free", "free-free"]
n_modes = 4
"""


def _err(text: str) -> str:
    with pytest.raises(RingsuiteError) as info:
        parse_study(textwrap.dedent(text), "studies/g.toml")
    return str(info.value)


def test_grid_product_order_values_and_ids():
    s = parse_study(GRID, "studies/g.toml")
    assert len(s.cases) == 2 * 5 * 2 * 2
    first = s.cases[0]
    assert first.case_id == "chart-paper_rectangle-R030.0mm-steel-clamped-free"
    assert s.cases[1].case_id == "chart-paper_rectangle-R030.0mm-steel-free-free"
    assert s.cases[2].case_id == "chart-paper_rectangle-R030.0mm-iron-clamped-free"
    assert s.cases[4].case_id == "chart-paper_rectangle-R060.0mm-steel-clamped-free"
    assert s.cases[-1].case_id == "chart-keystone-R150.0mm-iron-free-free"
    assert first.line == 6 and first.kind == "beam_modes"
    # SI values: 30 mm = 0.03 m; zipped gap advances with R; bundles set E, G, rho
    assert first.params["R"] == pytest.approx(0.03) and first.params["gap"] == pytest.approx(6e-3)
    for c in s.cases:
        k = round((c.params["R"] - 0.03) / 0.03)
        assert c.params["gap"] == pytest.approx(6e-3 * (1 + k))
    iron = s.cases[2].params
    assert (iron["E"], iron["G"], iron["rho"]) == (110e9, 43.65e9, 7200.0)
    assert iron["nu"] == 0.26                    # the beam kinds know nu: a material override
    assert iron["n_modes"] == 4 and iron["radius_is"] == "outer"
    assert first.units["R"] == "m" and first.units["E"] == "Pa"


def test_grid_point_equals_the_value_written_out():
    """A range point and the same length written in a case are the same input (same hash)."""
    text = HEAD + textwrap.dedent("""\
    [[case]]
    id = "by-hand"
    kind = "beam_modes"
    section = "keystone"
    R = "90mm"
    gap = 0.018
    [[grid]]
    kind = "beam_modes"
    section = "keystone"
    R = {from = "30mm", to = "150mm", steps = 3}
    gap = 0.018
    """)
    s = parse_study(text)
    by_hand = s.cases[0]
    mid = next(c for c in s.cases if c.case_id == "grid-R090.0mm")
    assert dict(mid.params) == dict(by_hand.params)


def test_log_spacing_int_ranges_and_plain_numbers():
    text = HEAD + textwrap.dedent("""\
    [[grid]]
    kind = "beam_modes"
    section = "keystone"
    R = {from = 0.03, to = 0.3, steps = 3, spacing = "log"}
    n = {from = 10, to = 30, steps = 3}
    """)
    s = parse_study(text)
    assert [c.case_id for c in s.cases[:3]] == ["grid-R0.030-n10", "grid-R0.030-n20",
                                                "grid-R0.030-n30"]
    assert s.cases[3].case_id == "grid-R0.095-n10"
    Rs = sorted({c.params["R"] for c in s.cases})
    assert Rs[1] == pytest.approx(math.sqrt(0.03 * 0.3)) and Rs[2] == 0.3
    assert all(isinstance(c.params["n"], int) for c in s.cases)


def test_two_grids_with_kinds_and_shared_bundle_keys():
    text = HEAD + textwrap.dedent("""\
    [[grid]]
    id = "beam"
    kind = "beam_modes"
    section = "keystone"
    material = [{name = "a", E = "100GPa", G = "40GPa", nu = 0.25}, {name = "b", E = 2e11}]
    [[grid]]
    id = "solid"
    kind = "solid_modes"
    section = "keystone"
    material = [{name = "a", E = "100GPa", G = "40GPa", nu = 0.25}, {name = "b", E = 2e11}]
    mesh = "coarse"
    """)
    s = parse_study(text)
    assert [c.case_id for c in s.cases] == ["beam-a", "beam-b", "solid-a", "solid-b"]
    assert s.cases[0].params["G"] == 40e9 and s.cases[0].params["nu"] == 0.25
    assert s.cases[2].params["nu"] == 0.25 and "G" not in s.cases[2].params


def test_quantities_and_their_units():
    assert parse_quantity("30mm").value == pytest.approx(0.03)
    assert parse_quantity("1.5 in").value == pytest.approx(0.0381)
    assert parse_quantity("180GPa").value == 180e9
    assert parse_quantity("7.2 g/cm^3").value == pytest.approx(7200.0)
    assert parse_quantity("2kHz").si_unit == "Hz"
    with pytest.raises(ParamError, match="no unit"):
        parse_quantity("30")
    with pytest.raises(ParamError, match="unknown unit 'furlong'"):
        parse_quantity("3 furlong")
    assert number_tokens("E", [110e9, 180e9], parse_quantity("110GPa")) == ("E110.0GPa",
                                                                           "E180.0GPa")
    assert number_tokens("x", [0.1, 0.15, 0.2], None) == ("x0.10", "x0.15", "x0.20")
    assert number_tokens("R", [5e-6, 1e-5], parse_quantity("5µm")) == ("R05.0um", "R10.0um")


R_LINE = 'R = {from = "30mm", to = "150mm", steps = 5}'
MAT_LINE = 'material = [{name = "steel", E = "180GPa"'


@pytest.mark.parametrize(("old", "new", "line", "message"), [
    (R_LINE, R_LINE.replace("steps = 5", "steps = 1"), 10,
     "grid 'chart': the range of 'R': steps must be an integer >= 2"),
    (R_LINE, R_LINE.replace("150mm", "150GPa"), 10, "'R' is in m, but 150 GPa is in Pa"),
    (R_LINE, R_LINE.replace("steps = 5", "step = 5"), 10, "unknown key(s) 'step'"),
    (R_LINE, R_LINE.replace(', to = "150mm"', ""), 10, "missing 'to'"),
    (R_LINE, 'R = {from = 0, to = "150mm", steps = 5, spacing = "log"}', 10,
     "spacing = 'log' needs from and to > 0"),
    (R_LINE, R_LINE.replace("150mm", "150mmm"), 10, "unknown unit 'mmm'"),
    # equal ends: the same case 5 times, which said "duplicate case id" before
    (R_LINE, R_LINE.replace("150mm", "0.03m"), 10,
     "the range of 'R': from and to are the same value (0.03 SI)"),
    ('section = ["paper_rectangle", "keystone"]', "section = []", 9,
     "grid axis 'section' has no values"),
    ('"free-free"]', '"nope"]', 15, "must be one of"),
    ("bc = [", "bcc = [", 15, "unknown parameter 'bcc' in grid 'chart'"),
    ('steps = 5}\nmaterial', 'steps = 4}\nmaterial', 14,
     "zipped axes need equal lengths, got R: 5, gap: 4"),
    ('zip = [["R", "gap"]]', 'zip = [["R", "n_modes"]]', 14,
     "zip names 'n_modes', which is not a list, range or bundle"),
    ('zip = [["R", "gap"]]', 'zip = ["R", "gap"]', 14, "zip must be a list of lists"),
    (MAT_LINE, MAT_LINE.replace("name", "nam"), 12, "each bundle of 'material' needs a name"),
    (MAT_LINE, MAT_LINE.replace(" E =", " EE ="), 12,
     "unknown parameter 'EE' in grid 'chart'"),
    ("n_modes = 4", "n_modes = 4.5", 16,
     "grid case 'chart-paper_rectangle-R030.0mm-steel-clamped-free': "
     "parameter 'n_modes' must be an integer"),
    ('E = "180GPa"', 'E = "180"', 12, "parameter 'E': the quantity '180' has no unit"),
])
def test_grid_errors_name_the_file_and_line(old, new, line, message):
    assert old in GRID
    msg = _err(GRID.replace(old, new, 1))
    assert msg.startswith(f"studies/g.toml:{line}: "), msg
    assert message in msg, msg


def test_unit_strings_in_cases_and_defaults():
    text = HEAD.replace('radius_is = "outer"', 'radius_is = "outer"\nE = "110GPa"') + """\
[[case]]
id = "a"
kind = "beam_modes"
section = "keystone"
R = "2.0in"
[[case]]
id = "b"
kind = "beam_modes"
section = "keystone"
R = "45kg/m^3"
"""
    msg = _err(text)
    assert msg.startswith("studies/g.toml:16: parameter 'R' is in m, but 45 kg/m^3 is in kg/m^3")
    s = parse_study(text.split("[[case]]\nid = \"b\"")[0])
    assert s.cases[0].params["R"] == pytest.approx(0.0508) and s.cases[0].params["E"] == 110e9


def test_a_study_reads_units_as_the_command_line_does():
    """The study's quantities go through the same unit key as the command line: the Greek
    mu is the micro sign ('44500μm' was an unknown unit), superscripts are digits
    ('3.07mm⁴'), and a milli/mega prefix in the other case is refused ('10mHz' was 10 MHz)."""
    assert parse_quantity("44500\u03bcm", "R").value == pytest.approx(0.0445, rel=1e-15)
    assert parse_quantity("3.07mm\u2074", "Izz").value == pytest.approx(3.07e-12, rel=1e-15)
    with pytest.raises(ParamError, match="m is milli"):
        parse_quantity("10mHz", "f1_target")
