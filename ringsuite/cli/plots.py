"""``--plot PREFIX``, once for every command that draws; ``--animate PREFIX``, the modes as GIFs.

Every command writes ``PREFIX-<what>.<ext>`` (``ext`` png unless PREFIX ends in another
format matplotlib writes, e.g. ``out/ring.svg`` → ``out/ring-modes.svg``). The prefix is
checked before any computing (:func:`plot_prefix`): its folder must exist and be
writable (:func:`ringsuite.cli.outputs.check_folder_writable`) and its extension, if
any, must be one matplotlib can write. After computing, :meth:`Plots.draw` writes each
figure; a figure that fails is reported (one ``error:`` line) by
:meth:`Plots.finish` after the command has printed its table or JSON, with exit status 1
(the numbers were computed; an output could not be written). Figures are rendered
deterministically (:func:`ringsuite.report.figures.save_figure`).

``--animate PREFIX`` (``modes``, ``fea``) is the same object for GIF files only
(:meth:`Plots.animations`): ``PREFIX-mode01.gif`` … one per mode, checked the same way
before computing, written after the results were printed.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Iterable
from pathlib import Path

from ringsuite.cli.outputs import check_folder_writable
from ringsuite.errors import RingsuiteError
from ringsuite.report.figures import save_figure

#: Exit status of a command whose numbers were printed but a figure failed.
PLOT_FAILED = 1

#: Formats ``--plot`` accepts as PREFIX's extension (matplotlib's Agg/PDF/SVG/PS writers;
#: jpg/tif/webp through Pillow, a matplotlib dependency). Listed here, not asked of
#: matplotlib, so that the check runs before matplotlib is imported.
FORMATS = ("png", "pdf", "svg", "svgz", "eps", "ps", "jpg", "jpeg", "tif", "tiff", "webp",
           "pgf", "raw", "rgba")


def add_plot_option(p: argparse.ArgumentParser, writes: str) -> None:
    """``--plot PREFIX``; ``writes`` lists the files the command writes (help text)."""
    p.add_argument("--plot", metavar="PREFIX", default=None,
                   help=f"write {writes} (PREFIX may end in a format, e.g. out/ring.svg; "
                        "default png; its folder must exist)")


def add_animate_option(p: argparse.ArgumentParser) -> None:
    """``--animate PREFIX``: one GIF per mode (:func:`animate_modes`)."""
    p.add_argument("--animate", metavar="PREFIX", default=None,
                   help="write PREFIX-mode01.gif, PREFIX-mode02.gif, ...: each mode through "
                        "one cycle along the centroid line, in mm (its folder must exist)")


def animation_paths(anim: Plots, n_modes: int) -> list[str]:
    """The files :func:`animate_modes` writes for ``n_modes`` modes (empty when off)."""
    return [str(anim.path(f"mode{i:02d}")) for i in range(1, n_modes + 1)] if anim.enabled \
        else []


def animate_modes(anim: Plots, result, radius: float, gap: float) -> None:
    """One GIF per elastic mode of ``result`` (a ``ModalResult``, beam or solid), drawn
    from its centroid line as ``--plot`` draws the modes
    (:func:`ringsuite.report.plot_modes.animate_mode`); ``radius`` and ``gap`` [m]."""
    if not anim.enabled:
        return
    from ringsuite.report.plot_modes import animate_mode, centroid_shapes

    s, shapes = centroid_shapes(result)
    for i in range(shapes.shape[0]):
        anim.draw(f"mode{i + 1:02d}", lambda p, i=i: animate_mode(
            s, shapes[i], result.frequencies_hz[i], result.kinds[i], radius, gap, p,
            index=i + 1))


def plot_prefix(text: str | None, option: str = "--plot", formats: tuple[str, ...] = FORMATS,
                default: str = "png") -> tuple[str, str] | None:
    """``(prefix, extension)`` of ``--plot PREFIX``, checked: the folder exists and the
    extension (if any) is one of ``formats`` (``default`` without one). None when
    ``text`` is None."""
    if text is None:
        return None
    if not text or text.endswith(("/", "\\")):
        raise RingsuiteError(f"{option} {text!r}: expected a file prefix, e.g. out/ring")
    path = Path(text)
    check_folder_writable(path.parent, option, text)
    ext = path.suffix.lstrip(".").lower()
    if not ext:
        return text, default
    if ext not in formats:
        if formats != FORMATS:
            raise RingsuiteError(f"{option} {text}: writes .{' or .'.join(formats)} files "
                                 f"only, not '.{ext}' (or give no extension)")
        raise RingsuiteError(f"{option} {text}: matplotlib cannot write '.{ext}' figures "
                             f"(use one of {', '.join(FORMATS[:4])}, ... or no extension "
                             "for png)")
    return str(path.with_suffix("")), ext


class Plots:
    """The figures of one command run: checked prefix, paths written, failures."""

    def __init__(self, text: str | None, option: str = "--plot",
                 formats: tuple[str, ...] = FORMATS, default: str = "png") -> None:
        checked = plot_prefix(text, option, formats, default)
        self.enabled = checked is not None
        self.prefix, self.ext = checked if checked is not None else ("", default)
        self.option = option
        self.written: list[str] = []
        self.failed: list[str] = []

    @classmethod
    def from_args(cls, args: argparse.Namespace) -> Plots:
        """The ``--plot`` of a parsed command line, checked (call before computing)."""
        return cls(getattr(args, "plot", None))

    @classmethod
    def animations(cls, args: argparse.Namespace) -> Plots:
        """The ``--animate PREFIX`` of a parsed command line (GIF files), checked."""
        return cls(getattr(args, "animate", None), "--animate", ("gif",), "gif")

    def path(self, what: str) -> Path:
        """``PREFIX-<what>.<ext>``."""
        return Path(f"{self.prefix}-{what}.{self.ext}")

    def draw(self, what: str, render: Callable[[Path], object]) -> None:
        """Call ``render(path)`` for ``PREFIX-<what>``; a failure is recorded, not raised."""
        if not self.enabled:
            return
        path = self.path(what)
        try:
            render(path)
        except Exception as exc:
            path.unlink(missing_ok=True)
            self.failed.append(f"{path}: {type(exc).__name__}: {exc}")
            return
        self.written.append(str(path))
        print(f"wrote {path}", file=sys.stderr)

    def save(self, figures: dict | Iterable, *, dpi: int = 120) -> None:
        """Save ``{what: Figure}`` (deterministic metadata)."""
        items = figures.items() if isinstance(figures, dict) else figures
        for what, fig in items:
            self.draw(what, lambda p, fig=fig: save_figure(fig, p, dpi=dpi))

    def finish(self, status: int = 0) -> int:
        """The exit status: ``status``, or :data:`PLOT_FAILED` with one ``error:`` line
        when a figure could not be written."""
        if not self.failed:
            return status
        print(f"error: {self.option}: could not write {len(self.failed)} figure(s): "
              + "; ".join(self.failed), file=sys.stderr)
        return PLOT_FAILED
