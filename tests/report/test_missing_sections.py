"""``report`` never shortens a report silently (issue 20): a section of the previous
REPORT.md whose store is gone is named on stderr and in the new report, and stays named
on the next run."""

from ringsuite.report.writer import REPORT_NAME, write_report
from ringsuite.study.runner import run_study
from tests.synthetic_studies import EULER_STUDY

STUDY = EULER_STUDY


def test_a_missing_store_is_named_not_dropped(tmp_path, capsys):
    out = tmp_path / "res"
    for name in ("alpha", "beta"):
        (tmp_path / f"{name}.toml").write_text(STUDY.format(name=name, length=0.26))
        run_study(tmp_path / f"{name}.toml", out, jobs=1, progress=False)
    report = write_report(out)
    text = report.read_text()
    assert "## alpha" in text and "## beta" in text and "Not in this folder" not in text
    capsys.readouterr()

    (out / "beta.h5").unlink()
    write_report(out)
    err = capsys.readouterr().err
    assert "beta" in err and "lacks them" in err
    text = (out / REPORT_NAME).read_text()
    assert "## beta" not in text
    assert "missing): beta." in text

    write_report(out)                 # the next run still says so
    assert "missing): beta." in (out / REPORT_NAME).read_text()
    assert "beta" in capsys.readouterr().err


def test_a_subsection_alone_is_not_taken_for_its_missing_parent(tmp_path, capsys):
    """A conformability store alone writes its parent's heading ('The ring in the bore')
    itself; rendered again over its own report, that heading is not a section whose store
    went missing (a warning on every run before)."""
    (tmp_path / "cf.toml").write_text(
        '[study]\nname = "cf"\nkind = "conformability"\n[[case]]\nid = "a"\n'
        'section = "paper_table3"\nbore = 0.089\nft = 12.0\norders = [2]\nrtol = 0.1\n')
    out = tmp_path / "res"
    run_study(tmp_path / "cf.toml", out, jobs=1, progress=False)
    write_report(out)
    assert "## The ring in the bore" in (out / REPORT_NAME).read_text()
    capsys.readouterr()
    write_report(out)
    assert "lacks them" not in capsys.readouterr().err
    assert "Not in this folder" not in (out / REPORT_NAME).read_text()
