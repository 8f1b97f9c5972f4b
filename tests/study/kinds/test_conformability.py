"""The ``conformability`` case kind and its renderer through the study runner (two orders)."""

import numpy as np
import pytest

from ringsuite.report.conformability import HEADING, render_conformability
from ringsuite.study.file import load_study
from tests.paths import STUDIES
from tests.study.kinds._studies import run_study_text

STUDY = """\
[study]
name = "conf_check"
kind = "conformability"

[defaults]
bore = "89mm"
orders = [2, 6]

[[case]]
id = "paper"
section = "paper_table3"
ft = 12.0
"""


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    return run_study_text(tmp_path_factory, STUDY, "conf_check")


def test_stored_reference_is_dunaevskys_closed_form_of_the_stored_ring(store):
    c = store.cases["paper"].result
    a = {k: v.value for k, v in c.attrs.items()}
    t = c.tables["orders"]
    n = np.asarray(t["order"], float)
    # the pre-load of a design for Ft is the mean line load 2 Ft / D (ISO 6621's
    # p0 = 2 Ft / (D h) times h): Ft is the input
    assert a["q0"] == pytest.approx(2 * 12.0 / 89e-3, rel=1e-3)
    np.testing.assert_allclose(t["dunaevsky"],
                               a["q0"] * a["R_centroid"] ** 4 / (a["EI"] * (n * n - 1) ** 2),
                               rtol=1e-12)
    # the split ring away from its tips: within 6 % of the closed ring (docs/bore.md)
    np.testing.assert_allclose(t["worst_to_dunaevsky"], 1.0, atol=0.06)
    assert np.all(np.asarray(t["tip_gap_crest"]) > 0) and not a["light_in_round_bore"]


def test_renderer_draws_one_panel_with_a_legend_and_opens_with_the_subsection(store):
    r = render_conformability(store)
    assert r.markdown.startswith(HEADING)
    assert "| 2 |" in r.markdown and "| 6 |" in r.markdown
    ax = r.figures["chart"].axes
    assert len(ax) == 1 and ax[0].get_yscale() == "log" and ax[0].get_legend() is not None


def test_shipped_study_is_in_the_paper_set():
    text = (STUDIES / "paper.toml").read_text()
    assert '"conformability.toml"' in text
    study = load_study(STUDIES / "conformability.toml")
    assert len(study.cases) >= 3


def test_a_measured_bore_is_fitted_and_compared_with_the_limit(tmp_path_factory, store):
    """A profile of 0.5 × the stored order-6 limit (deviation in µm, every 5°) comes back
    from the fit and as half the conformability; the tips lift (they do at any amplitude)."""
    worst = store.cases["paper"].result.tables["orders"]
    a6 = 0.5 * float(np.asarray(worst["worst"])[1])
    d = tmp_path_factory.mktemp("profile")
    prof = d / "bore.csv"
    prof.write_text("# units: um\n# values: deviation\n" + "".join(
        f"{x},{1e6 * a6 * np.cos(6 * np.radians(x)):.12g}\n" for x in range(0, 360, 5)))
    text = STUDY.replace('ft = 12.0', f'ft = 12.0\nbore_profile = "{prof}"')
    s2 = run_study_text(tmp_path_factory, text.replace("conf_check", "conf_profile"),
                        "conf_profile")
    c = s2.cases["paper"]
    t = c.result.tables["profile"]
    assert list(np.asarray(t["order"])) == [6]
    assert float(np.asarray(t["amplitude"])[0]) == pytest.approx(a6, rel=1e-9)
    assert float(np.asarray(t["of_conformability"])[0]) == pytest.approx(0.5, rel=1e-6)
    assert c.result.attrs["profile_light_arcs"].value >= 1
    assert len(c.inputs["bore_profile_sha256"]) == 64


def test_a_bad_profile_is_refused_by_the_study_naming_the_key(tmp_path_factory):
    from ringsuite.errors import RingsuiteError

    d = tmp_path_factory.mktemp("badprofile")
    (d / "p.csv").write_text("# units: mm\n0,44.5\n10,44.5\n")
    text = STUDY.replace('ft = 12.0', f'ft = 12.0\nbore_profile = "{d / "p.csv"}"')
    with pytest.raises(RingsuiteError, match=r"bore_profile.*p\.csv.*at least 25"):
        run_study_text(tmp_path_factory, text, "conf_bad")
