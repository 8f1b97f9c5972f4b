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
