"""The in_bore_modes kind and its report section: a one-case study run end to end, its
store rendered as "## The ring in the bore" with the Campbell diagram's crossings."""

import math

import numpy as np
import pytest

from ringsuite.cli.main import main
from ringsuite.report.in_bore import ORDERS, crossings
from ringsuite.study.store import open_study

STUDY = """
[study]
name = "in_bore"
kinds = ["in_bore_modes"]
renderer = "in_bore"

[defaults]
section = "paper_table3"
R = 0.0445
gap = 0.012
free_shape = "uniform"
bore = 0.089
n_modes = 4

[[case]]
id = "cold"
kind = "in_bore_modes"
"""


def test_crossings_are_where_the_orders_reach_the_frequencies():
    cross = crossings([100.0, 2000.0])
    # f = k rpm / 60: 100 Hz is met by every order k ≥ 0.75 below 8000 rpm, 2000 Hz by none
    assert [c[2] for c in cross if c[0] == 1] == sorted(
        [k for k in ORDERS if 6000.0 / k <= 8000.0], reverse=True)
    assert all(c[0] == 1 for c in cross)
    assert all(math.isclose(c[3], 60.0 * 100.0 / c[2]) for c in cross)


def test_in_bore_study_renders_the_ring_in_the_bore(tmp_path, capsys):
    (tmp_path / "s.toml").write_text(STUDY)
    out = tmp_path / "o"
    assert main(["study", str(tmp_path / "s.toml"), "--out", str(out), "--jobs", "1",
                 "--quiet"]) == 0
    case = open_study(out / "in_bore.h5").cases["cold"]
    f = np.asarray(case.result.arrays["frequencies"].value)
    ff = np.asarray(case.result.arrays["free_frequencies"].value)
    assert f.size == 4 and ff.size == 4
    assert case.result.attrs["liner_stiffness"].value > 0      # the liner estimate, resolved
    assert case.result.attrs["rigid_body_modes"].value == 1
    assert main(["report", str(out)]) == 0
    text = (out / "REPORT.md").read_text()
    assert "\n## The ring in the bore\n" in text and "\n## in_bore\n" not in text
    assert (out / "in_bore-campbell.png").stat().st_size > 10_000
    section = text.split("## The ring in the bore", 1)[1]
    for mode, _fi, k, rpm in crossings(f):
        assert f"{k:g} ({rpm:.0f})" in section, (mode, k)
    for x in (*f, *ff):
        assert f"{x:.1f}" in section
    # rendered again over its own report: the titled section is not taken for a missing one
    assert main(["report", str(out)]) == 0
    assert "Not in this folder" not in (out / "REPORT.md").read_text()


def test_the_liner_load_key_is_the_modes_option_and_an_unknown_one_is_refused(tmp_path, capsys):
    """``liner_load`` (default ``patch``, stored) runs what ``modes --in-bore --liner-load``
    runs (the same frequencies to 1e-9); a value that is no liner load is one error line
    naming the key."""
    import json

    study = STUDY.replace("n_modes = 4", "n_modes = 2\nliner_load = \"central\"")
    (tmp_path / "s.toml").write_text(study)
    out = tmp_path / "o"
    assert main(["study", str(tmp_path / "s.toml"), "--out", str(out), "--jobs", "1",
                 "--quiet"]) == 0
    case = open_study(out / "in_bore.h5").cases["cold"]
    assert case.result.attrs["liner_load"].value in ("central", b"central")
    f = np.asarray(case.result.arrays["frequencies"].value)
    capsys.readouterr()
    assert main(["modes", "--section", "paper_table3", "--radius", "44.5mm", "--gap", "12mm",
                 "--free-shape", "uniform", "--in-bore", "89mm", "--modes", "2",
                 "--liner-load", "central", "--json", "--quiet"]) == 0
    cli = json.loads(capsys.readouterr().out)
    np.testing.assert_allclose(f, [m["frequency_hz"] for m in cli["results"]["modes"]],
                               rtol=1e-9)
    (tmp_path / "bad.toml").write_text(study.replace('"central"', '"rolling"'))
    assert main(["study", str(tmp_path / "bad.toml"), "--out", str(tmp_path / "b"), "--jobs",
                 "1", "--quiet"]) == 2
    err = [ln for ln in capsys.readouterr().err.splitlines() if ln.startswith("error:")]
    assert len(err) == 1 and "liner_load" in err[0] and "rolling" in err[0]


def _profile(tmp_path):
    prof = tmp_path / "bore.csv"
    prof.write_text("# units: um\n# values: deviation\n" + "".join(
        f"{x},{5.0 * np.cos(2 * np.radians(x)):.12g}\n" for x in range(0, 360, 5)))
    return prof, STUDY.replace("n_modes = 4", f'n_modes = 2\nbore_profile = "{prof}"')


@pytest.mark.slow
def test_the_bore_profile_key_is_the_modes_option(tmp_path, capsys):
    """``bore_profile`` (a measured bore: a 5 µm order-2 deviation) runs what ``modes
    --in-bore --bore-profile`` runs (1e-9), its SHA-256 in the inputs (5 s at load 8)."""
    import json

    prof, study = _profile(tmp_path)
    (tmp_path / "s.toml").write_text(study)
    out = tmp_path / "o"
    assert main(["study", str(tmp_path / "s.toml"), "--out", str(out), "--jobs", "1",
                 "--quiet"]) == 0
    case = open_study(out / "in_bore.h5").cases["cold"]
    assert len(case.inputs["bore_profile_sha256"]) == 64
    f = np.asarray(case.result.arrays["frequencies"].value)
    capsys.readouterr()
    assert main(["modes", "--section", "paper_table3", "--radius", "44.5mm", "--gap", "12mm",
                 "--free-shape", "uniform", "--in-bore", "89mm", "--modes", "2",
                 "--bore-profile", str(prof), "--json", "--quiet"]) == 0
    cli = json.loads(capsys.readouterr().out)
    np.testing.assert_allclose(f, [m["frequency_hz"] for m in cli["results"]["modes"]],
                               rtol=1e-9)


def test_a_bad_bore_profile_key_is_refused_naming_it(tmp_path, capsys):
    """A profile file with too few points, and a profile beside ``distortion``: one error
    line each, naming the key (and the file), before any case runs."""
    prof, study = _profile(tmp_path)
    (tmp_path / "p.csv").write_text("# units: mm\n0,44.5\n10,44.5\n")
    for bad, said in ((study.replace(str(prof), str(tmp_path / "p.csv")), "p.csv"),
                      (study.replace("n_modes = 2", 'n_modes = 2\ndistortion = "2:5:0"'),
                       "distortion")):
        (tmp_path / "bad.toml").write_text(bad)
        assert main(["study", str(tmp_path / "bad.toml"), "--out", str(tmp_path / "b"),
                     "--jobs", "1", "--quiet"]) == 2
        err = [ln for ln in capsys.readouterr().err.splitlines() if ln.startswith("error:")]
        assert len(err) == 1 and "bore_profile" in err[0] and said in err[0], err
