"""Table 5's damped sub-section and wavelet-resolution table, rendered from a small store
(two short sweeps, undamped and damped): the decay rate fitted after the passage is the
closed form zeta*omega_n, the damped ridge sits below the undamped one, the side-by-side
figures are drawn, the sigma_f listed is f / n_cycles."""

import math
import re
import textwrap

import pytest

from ringsuite.report.table5 import render_table5
from ringsuite.study.file import parse_study
from ringsuite.study.runner import run_study
from ringsuite.study.store import open_study

ZETA = 0.01
STUDY = textwrap.dedent(f"""\
    [study]
    name = "t5"
    kinds = ["ring_sweep"]

    [defaults]
    section = "paper_rectangle"
    R = "42.878mm"
    gap = "11.847mm"
    excite = "axial"
    duration = 5.0        # the paper's sweep to 50 Hz: crosses the first two modes
    rate = 1000.0
    cutoff_hz = 400.0
    band_hi = 60.0

    [[case]]
    id = "sweep-u"
    kind = "ring_sweep"

    [[case]]
    id = "sweep-d"
    kind = "ring_sweep"
    damping = "zeta={ZETA}"
    """)


@pytest.fixture(scope="module")
def rendered(tmp_path_factory):
    out = tmp_path_factory.mktemp("t5")
    s = run_study(parse_study(STUDY, str(out / "t5.toml")), out, jobs=1, progress=False)
    return open_study(s.store), render_table5(open_study(s.store))


def _rows(md: str, header_start: str) -> list[list[str]]:
    lines = md.splitlines()
    i = next(k for k, ln in enumerate(lines) if ln.startswith(f"| {header_start}"))
    rows = []
    for ln in lines[i + 2:]:
        if not ln.startswith("|"):
            break
        rows.append([c.strip() for c in re.split(r"(?<!\\)\|", ln)[1:-1]])
    return rows


def test_damped_section_decay_and_ridge(rendered):
    _store, r = rendered
    md = r.markdown
    assert "### Damped run" in md and "typical value, not a measurement" in md
    rows = _rows(md, "Natural freq.")
    assert len(rows) >= 1
    stored = {cid: [r["frequency"] for r in _store.cases[cid].result.tables[
        "response_frequencies"].rows() if r["kind"] == "mode"] for cid in ("sweep-u", "sweep-d")}
    for k, row in enumerate(rows):
        fn = float(row[0])
        assert float(row[2]) == pytest.approx(100 * ZETA)
        # damping moves the ridge down (the stored readings: the printed ones keep only the
        # digits their grid bound determines, 45 and 45 at the second mode)
        assert stored["sweep-d"][k] < stored["sweep-u"][k]
        assert float(row[4]) <= float(row[3])
        if not row[7].startswith("—"):
            rate = float(row[7].split()[0])              # fitted on the stored scalogram
            assert rate == pytest.approx(ZETA * 2 * math.pi * fn, rel=5e-3)
        # the damped ring has decayed, the undamped one not: far below 1 at the end
        assert float(row[9]) < 0.5
    assert {"scalogram-damped-vs-undamped", "response-damped-vs-undamped"} <= set(r.figures)
    fig = r.figures["scalogram-damped-vs-undamped"]
    titles = [ax.get_title() for ax in fig.axes if ax.get_title()]
    assert any("undamped" in t for t in titles) and any("damped, zeta" in t for t in titles)
    # the damped case is not scored as a second undamped Table 5 block
    assert "**Case `sweep-d`**" not in md and "**Case `sweep-u`**" in md


def test_resolution_table_lists_sigma_f_at_each_peak(rendered):
    store, r = rendered
    rows = _rows(r.markdown, "Case")
    n = store.cases["sweep-u"].result.attrs["scalogram_n_cycles"].value
    assert n == 12.0
    assert {row[0] for row in rows} == {"`sweep-u`", "`sweep-d`"}
    # the stored readings, in the table's order (the printed ones: to their bounds)
    stored = [r["frequency"] for c in store.cases_of_kind("ring_sweep")
              for r in c.result.tables["response_frequencies"].rows()]
    assert len(stored) == len(rows)
    for row, f in zip(rows, stored, strict=True):
        sf, st = float(row[4]), float(row[5])
        assert sf == pytest.approx(f / n, abs=0.006)
        assert st == pytest.approx(n / (2 * math.pi * f), abs=6e-4)


def _unit(token: str) -> float:
    return 10.0 ** -len(token.split(".")[1]) if "." in token else 1.0


def test_printed_frequencies_respect_their_stored_bounds(rendered):
    """Each response frequency's last printed digit is at least twice its stored
    grid-error bound (re-read on twice the analysis frequencies), each natural frequency's
    at least twice its beam bound (docs/reproducibility.md, "What the report's digits
    mean"); the bounds are stored, finite and positive."""
    store, r = rendered
    for cid in ("sweep-u", "sweep-d"):
        res = store.cases[cid].result
        t = res.tables["response_frequencies"]
        err = [float(e) for e in t["frequency_error"]]
        assert all(math.isfinite(e) and e > 0 for e in err[:2])   # the two modes crossed
        nat_err = res.arrays["natural_frequency_error"].value
        assert all(e > 0 for e in nat_err)
    stored = [r for c in store.cases_of_kind("ring_sweep")
              for r in c.result.tables["response_frequencies"].rows()]
    printed = _rows(r.markdown, "Case")            # the resolution table, in that order
    assert len(printed) == len(stored)
    for row, s in zip(printed, stored, strict=True):
        if math.isfinite(s["frequency_error"]):
            assert _unit(row[1]) >= 2 * s["frequency_error"], (row, s)
    damped = store.cases["sweep-d"].result
    nat = damped.arrays["natural_frequencies"].value
    nat_err = damped.arrays["natural_frequency_error"].value
    for row in _rows(r.markdown, "Natural freq."):
        i = int(abs(nat - float(row[0])).argmin())
        assert _unit(row[0]) >= 2 * nat_err[i]
