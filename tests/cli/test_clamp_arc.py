"""``--clamp-arc`` and ``--foundation-Q`` on the beam commands: units, the same result
as the library, the study parameters of the same names, and clear errors."""

import json

import numpy as np
import pytest

from ringsuite.beam.model import build_model
from ringsuite.beam.modes import solve_modes
from ringsuite.cli.main import main
from ringsuite.ring import Ring
from ringsuite.section import library_section
from ringsuite.study.registry import ParamError, get_case_kind, load_builtin_kinds

RING = ["--section", "paper_table3", "--radius", "42.878mm", "--gap", "11.92mm",
        "--bc", "clamped-free", "--modes", "3"]


def _modes(capsys, *argv):
    assert main(["modes", *RING, *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_modes_clamp_arc_in_mm_matches_the_library(capsys):
    out = _modes(capsys, "--clamp-arc", "5mm")
    ring = Ring.from_section(library_section("paper_table3"), 42.878e-3, 11.92e-3)
    ref = solve_modes(build_model(ring, "clamped-free", clamp_arc=5e-3), 3).frequencies_hz
    np.testing.assert_allclose([m["frequency_hz"] for m in out["results"]["modes"]], ref, rtol=1e-9)
    assert out["results"]["clamp"] == {"clamp_arc_m": pytest.approx(5e-3), "foundation": {}}


def test_modes_foundation_units_and_softening(capsys):
    rigid = _modes(capsys, "--clamp-arc", "5mm")
    soft = _modes(capsys, "--clamp-arc", "5mm", "--foundation-u", "100GPa",
                  "--foundation-v", "1e11", "--foundation-w", "1e11N/m2",
                  "--foundation-phi", "1e5")
    assert soft["results"]["clamp"]["foundation"] == {"u": 1e11, "v": 1e11, "w": 1e11, "phi": 1e5}
    f_r = np.array([m["frequency_hz"] for m in rigid["results"]["modes"]])
    f_s = np.array([m["frequency_hz"] for m in soft["results"]["modes"]])
    assert np.all(f_s < f_r)


@pytest.mark.parametrize(("argv", "match"), [
    (["--clamp-arc", "5xx"], "unknown length units"),
    (["--clamp-arc", "1m"], "--clamp-arc 1m is not shorter than the ring"),
    (["--foundation-u", "1e9"], "--foundation-u: a foundation acts over a clamped arc"),
    (["--clamp-arc", "5mm", "--foundation-u", "-1"], ">= 0"),
])
def test_modes_bad_clamp_options_exit_2_with_one_line(capsys, argv, match):
    assert main(["modes", *RING, *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ") and match in err[0], err


def test_compare_clamp_arc_needs_clamped_free(capsys):
    argv = ["compare", "--section", "paper_table3", "--radius", "42.878mm", "--gap",
            "11.92mm", "--clamp-arc", "5mm"]
    assert main(argv) == 2
    assert "clamped-free" in capsys.readouterr().err


def test_study_parameters_have_the_option_names():
    load_builtin_kinds()
    for kind in ("beam_modes", "ring_sweep"):
        params = get_case_kind(kind).normalise(
            {"section": "paper_table3", "bc": "clamped-free", "clamp_arc": 5e-3,
             "foundation_u": 1e11, "foundation_phi": 1e5} if kind == "beam_modes" else
            {"section": "paper_table3", "clamp_arc": 5e-3, "foundation_w": 1e11})
        assert params["clamp_arc"] == 5e-3
    with pytest.raises(ParamError, match="clamped-free"):
        get_case_kind("beam_modes").normalise({"section": "paper_table3", "clamp_arc": 5e-3})
    with pytest.raises(ParamError, match="clamp_arc"):
        get_case_kind("ring_sweep").normalise({"section": "paper_table3",
                                               "foundation_u": 1e11})
