"""``--plot PREFIX``: one naming (``PREFIX-<what>.<ext>``), the files each command's help
lists, the prefix checked before computing, and the numbers printed when a figure fails."""

import json

import pytest

from ringsuite.cli.main import build_parser, main
from ringsuite.cli.plots import Plots, plot_prefix
from ringsuite.errors import RingsuiteError

RING = ["--section", "paper_table3", "--radius", "44.5mm", "--gap", "12mm"]


def _help(command):
    parser = build_parser([command])
    sub = next(a for a in parser._actions if a.dest == "command")
    return " ".join(sub.choices[command].format_help().split())


def test_prefix_keeps_a_known_format_and_defaults_to_png(tmp_path):
    assert plot_prefix(str(tmp_path / "ring")) == (str(tmp_path / "ring"), "png")
    assert plot_prefix(str(tmp_path / "ring.svg")) == (str(tmp_path / "ring"), "svg")
    assert Plots(str(tmp_path / "a.pdf")).path("modes") == tmp_path / "a-modes.pdf"
    with pytest.raises(RingsuiteError, match="does not exist"):
        plot_prefix(str(tmp_path / "missing" / "ring"))
    with pytest.raises(RingsuiteError, match=r"cannot write '\.docx'"):
        plot_prefix(str(tmp_path / "ring.docx"))


@pytest.mark.parametrize("command, argv", [
    ("modes", ["modes", *RING, "--modes", "3"]),
    ("section", ["section", "paper_rectangle", "--rtol", "1e-4"]),
])
def test_files_written_are_the_ones_the_help_lists(command, argv, tmp_path, capsys):
    assert main([*argv, "--plot", str(tmp_path / "p")]) == 0
    written = sorted(p.name for p in tmp_path.iterdir())
    assert written and all(n.startswith("p-") and n.endswith(".png") for n in written)
    text = _help(command)
    for name in written:
        assert name.replace("p-", "PREFIX-", 1) in text, (name, text)


def test_svg_prefix_writes_svg(tmp_path, capsys):
    assert main(["modes", *RING, "--modes", "3", "--plot", str(tmp_path / "m.svg")]) == 0
    assert (tmp_path / "m-modes.svg").read_text().lstrip().startswith("<?xml")


def test_bad_prefix_is_refused_before_computing(tmp_path, monkeypatch, capsys):
    def computing(*a, **k):
        raise AssertionError("computed before checking --plot")

    monkeypatch.setattr("ringsuite.cli.modes.ring_from_options", computing)
    monkeypatch.setattr("ringsuite.cli.sweep._params", computing)
    assert main(["modes", *RING, "--plot", str(tmp_path / "no" / "m")]) == 2
    assert main(["sweep", *RING, "--plot", str(tmp_path / "s.docx")]) == 2
    assert capsys.readouterr().err.count("error: --plot") == 2


def test_a_failing_figure_still_prints_the_json(tmp_path, monkeypatch, capsys):
    def broken(*a, **k):
        raise RuntimeError("renderer exploded")

    monkeypatch.setattr("ringsuite.report.plot_modes.plot_mode_shapes", broken)
    status = main(["modes", *RING, "--modes", "3", "--json", "--plot", str(tmp_path / "m")])
    cap = capsys.readouterr()
    assert status == 1
    assert len(json.loads(cap.out)["results"]["modes"]) == 3          # the numbers are there
    errors = [ln for ln in cap.err.splitlines() if ln.startswith("error:")]
    assert len(errors) == 1 and "m-modes.png" in errors[0] and "renderer exploded" in errors[0]
    assert list(tmp_path.iterdir()) == []


def _gif_frames(path):
    """The frames of a GIF as arrays (PIL reads it back)."""
    import numpy as np
    from PIL import Image

    with Image.open(path) as im:
        assert im.format == "GIF"
        frames = []
        for k in range(im.n_frames):
            im.seek(k)
            frames.append(np.asarray(im.convert("L"), dtype=float))
    return frames


@pytest.mark.parametrize("argv, n_modes", [
    (["modes", *RING, "--modes", "2"], 2),
    (["modes", "--section", "paper_table3", "--radius", "44.5mm", "--gap", "12mm",
      "--free-shape", "uniform", "--in-bore", "89mm", "--modes", "2"], 2),
    (["fea", "--rect", "3mm", "1mm", "--radius", "44.5mm", "--gap", "10mm", "--mesh",
      "coarse", "--no-estimate", "--quiet", "--modes", "1"], 1),
])
def test_animate_writes_one_gif_per_mode(argv, n_modes, tmp_path, capsys, monkeypatch):
    """``--animate PREFIX``: PREFIX-mode01.gif … one per mode asked for, each a cycle of
    more than one frame that moves (frames differ), the files named in the JSON. Four
    frames a cycle instead of 20 (phases 1, 0, −1, 0: consecutive frames differ, so the
    GIF keeps all four): the same path, a fifth of the drawing."""
    from functools import partial

    from ringsuite.report import plot_modes

    monkeypatch.setattr(plot_modes, "animate_mode", partial(plot_modes.animate_mode, frames=4))
    assert main([*argv, "--json", "--animate", str(tmp_path / "a")]) == 0
    cap = capsys.readouterr()
    want = [str(tmp_path / f"a-mode{i:02d}.gif") for i in range(1, n_modes + 1)]
    assert json.loads(cap.out)["results"]["animations"] == want
    assert sorted(str(p) for p in tmp_path.iterdir()) == want
    for path in want:
        assert f"wrote {path}" in cap.err
        frames = _gif_frames(path)
        assert len(frames) == 4
        assert max(abs(f - frames[0]).max() for f in frames[1:]) > 0
    assert "PREFIX-mode01.gif" in _help(argv[0])


def test_the_in_bore_modes_figure_says_it_is_in_the_bore(tmp_path, monkeypatch, capsys):
    """``modes --in-bore 89mm --plot``: the figure of the installed ring's modes was titled
    'beam, free-free, ...' (the result's own boundary condition), as if of the free ring."""
    from ringsuite.report import plot_modes

    seen = {}

    def capture(result, path, radius, gap, count=6, title=None, **kw):
        seen["title"] = title
        return path

    monkeypatch.setattr(plot_modes, "plot_mode_shapes", capture)
    assert main(["modes", "--section", "paper_table3", "--radius", "44.5mm", "--gap", "12mm",
                 "--free-shape", "uniform", "--in-bore", "89mm", "--modes", "2", "--nodes",
                 "24", "--quiet", "--plot", str(tmp_path / "b")]) == 0
    capsys.readouterr()
    assert seen["title"].startswith("beam, in-bore modes in a 89 mm bore, installed R = ")
    assert "free-free" not in seen["title"]
