"""Outputs written whole or not at all (``resources.files.written_whole``)."""

import pytest

from ringsuite.resources.files import written_whole


def test_a_finished_write_replaces_the_file_and_leaves_no_temporary(tmp_path):
    out = tmp_path / "fig.png"
    out.write_bytes(b"old")
    with written_whole(out) as tmp:
        assert tmp.parent == out.parent and tmp.suffix == ".png" and tmp != out
        tmp.write_bytes(b"new")
        assert out.read_bytes() == b"old"            # not yet: only when whole
    assert out.read_bytes() == b"new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fig.png"]


@pytest.mark.parametrize("error", [KeyboardInterrupt, OSError])
def test_an_interrupted_write_leaves_the_old_file_and_nothing_else(tmp_path, error):
    """A Ctrl-C (or a failed write) half way: the previous file as it was, no half of the
    new one under any name."""
    out = tmp_path / "mesh.vtu"
    out.write_bytes(b"old")
    with pytest.raises(error), written_whole(out) as tmp:
        tmp.write_bytes(b"half")
        raise error
    assert out.read_bytes() == b"old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mesh.vtu"]


def test_a_figure_interrupted_in_savefig_leaves_no_file(tmp_path, monkeypatch):
    """``save_figure`` through it: matplotlib stopped inside ``savefig`` (as by a Ctrl-C)
    leaves no PNG (it wrote in place before: a half-written file under the user's name)."""
    from matplotlib.figure import Figure

    from ringsuite.report.figures import save_figure

    fig = Figure()
    fig.subplots().plot([0, 1], [0, 1])

    def stopped(self, fname, **kwargs):
        with open(fname, "wb") as f:
            f.write(b"\x89PNG half")
        raise KeyboardInterrupt

    monkeypatch.setattr(Figure, "savefig", stopped)
    with pytest.raises(KeyboardInterrupt):
        save_figure(fig, tmp_path / "a.png")
    assert list(tmp_path.iterdir()) == []
