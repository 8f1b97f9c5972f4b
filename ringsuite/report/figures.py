"""Writing a figure to a file, the one way: format from the extension, no metadata that
changes between runs (matplotlib version, creation date), and every drawn coordinate on
a fixed grid, so the same figure gives the same bytes — on this machine and on one whose
last bits differ (docs/reproducibility.md, "Figures across machines"). The report
(:func:`ringsuite.report.writer.write_report`), every ``plot_*`` function and the command
line's ``--plot`` save through :func:`save_figure`. Values below a stated floor (errors
at the reference's round-off) are drawn as such by :func:`plot_floored`.
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np

from ringsuite.report.numbers import snapped
from ringsuite.resources.files import written_whole

#: Every data coordinate is rounded to a grid of at most this fraction of a pixel (a power
#: of two in data units, or in decades on a log axis, so the grid itself does not move
#: with the data's last bits). Agg places vertices to 1/256 px: a grid 32 times coarser
#: cuts the chance that a last-bit difference moves a drawn point by that factor, and
#: moves nothing by more than 1/16 px.
GRID_PX = 1.0 / 8.0

#: Colours are looked up from values rounded to this fraction of one of the colour map's
#: levels (of the norm's range, linear or in decades), the norm's limits on the same grid.
GRID_LEVEL = 1.0 / 8.0

#: The attribute of an artist that asks for a coarser grid than :data:`GRID_PX` (in
#: pixels, :func:`set_resolution`): data whose own machine-to-machine spread is a sizeable
#: fraction of 1/8 px are drawn on a grid of a pixel, not of 1/8 of one.
RESOLUTION_ATTR = "_ringsuite_resolution_px"

#: A record of many samples per pixel column is drawn as the band between its smallest and
#: largest value in each of this many equal bins of its abscissa (:func:`plot_envelope`):
#: the ink of the dense line. A bin longer than the periods in it has extremes that do not
#: depend on the phase (to second order): the late response of the 10 s sweep, whose
#: phase differs between machines, moves them 11 times less at 250 bins than at 1000.
ENVELOPE_BINS = 250


def figure_metadata(fmt: str) -> dict:
    """``savefig`` metadata for format ``fmt`` with no version and no date in the file."""
    fmt = fmt.lower()
    if fmt == "png":
        return {"Software": None}
    if fmt == "pdf":
        return {"Creator": None, "Producer": None, "CreationDate": None}
    if fmt in ("svg", "svgz"):
        return {"Creator": None, "Date": None}
    if fmt in ("ps", "eps"):
        return {"Creator": None}
    return {}


def save_figure(fig, path: str | Path, *, dpi: int = 120) -> Path:
    """Write ``fig`` to ``path`` (format from its extension, png without one) with
    :func:`figure_metadata`, its coordinates on the grid of :func:`snap_figure` and no
    path simplification (which keeps or drops a vertex by a threshold: a last-bit
    decision); return the path."""
    import matplotlib as mpl

    path = Path(path)
    fmt = path.suffix.lstrip(".").lower() or "png"
    snap_figure(fig, dpi)
    with mpl.rc_context({"path.simplify": False}), written_whole(path) as tmp:
        fig.savefig(tmp, dpi=dpi, format=fmt, metadata=figure_metadata(fmt))
    return path


# ---------------------------------------------------------------------------- the floor
#: How a value below its floor is drawn: at the floor, an open triangle pointing down.
BELOW_FLOOR_STYLE = {"marker": "v", "mfc": "none", "ms": 5, "ls": "none"}


def plot_floored(ax, x, y, floor: float, **kw):
    """Plot ``y`` against ``x`` (``ax.plot`` keywords), the values below ``floor`` (what
    the computation does not determine, e.g. an error below the reference's round-off)
    at the floor as open down-triangles (:data:`BELOW_FLOOR_STYLE`, the line's colour),
    the line through max(y, floor). Returns the line."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    below = np.isfinite(y) & (y < floor)
    (line,) = ax.plot(x, np.where(below, floor, y), markevery=np.flatnonzero(~below).tolist(),
                      **kw)
    if below.any():
        ax.plot(x[below], np.full(below.sum(), floor), color=line.get_color(),
                **BELOW_FLOOR_STYLE)
    return line


def floor_line(ax, floor: float, what: str) -> None:
    """The floor drawn across ``ax`` and labelled "``what`` floor ``floor`` (▽: below it)"."""
    ax.axhline(floor, color="0.35", lw=0.8, ls="-.", label=f"{what} floor {floor:g} (▽: below it)")


# ------------------------------------------------------------ data with a platform spread
def set_resolution(artist, px: float):
    """Draw ``artist`` (a line or a filled area) on a grid of a power of two in data units
    between ``px``/2 and ``px`` pixels instead of :data:`GRID_PX`; returns the artist."""
    setattr(artist, RESOLUTION_ATTR, float(px))
    return artist


def envelope(x, y, bins: int = ENVELOPE_BINS
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(edges, lo, hi, dense, idx) of the record ``y`` against ``x`` (ascending, more samples
    than ``bins``) cut into ``bins`` bins of equal sample counts (by index: a sample does
    not change bin with the last bits of ``x``): the bins' edges in ``x`` (``bins`` + 1),
    the smallest and largest ``y`` in each bin, whether the bin holds an oscillation (``y``
    crosses the bin's mid-range at least twice: its extremes are the oscillation's, not
    the bin's ends) and each sample's bin. The extremes move by at most the data's own
    change; a crossing is counted where ``y`` is steepest, so that another machine's bits
    (or phase) change the count only if a sample lies within their change of the
    mid-range (the count of local extrema changed at 1e-12 where two samples were equal).
    A run of bins of one crossing each between two dense bins is dense too (a period near
    the bin's length: the 20 Hz clamp motion and the 27.8 Hz response in 40 ms bins)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    idx = np.arange(y.size) * bins // y.size
    starts = np.searchsorted(idx, np.arange(bins))
    edges = np.r_[x[starts], x[-1]]
    lo, hi = np.minimum.reduceat(y, starts), np.maximum.reduceat(y, starts)
    above = y >= 0.5 * (lo + hi)[idx]
    cross = (above[1:] != above[:-1]) & (idx[1:] == idx[:-1])
    crossings = np.bincount(idx[1:], weights=cross, minlength=bins)
    return edges, lo, hi, _dense(crossings, lo, hi), idx


def _dense(crossings: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Bins drawn as a band: two crossings or more, and every run of one-crossing bins
    between two such bins whose ranges each overlap both neighbours' by at least half
    their own (a period near the bin's length, where a bin can hold one crossing of
    its mid-range: drawn as the line of its one stroke, such a run read as a white
    break in the band). The overlap keeps a slow record's stroke from one turning point
    to the next (ranges side by side, not overlapping) a line."""
    dense = crossings >= 2
    over = np.minimum(hi[1:], hi[:-1]) - np.maximum(lo[1:], lo[:-1])   # bins b, b + 1
    half = 0.5 * (hi - lo)
    one = (crossings == 1) & (np.r_[-np.inf, over] >= half) & (np.r_[over, -np.inf] >= half)
    i = np.arange(crossings.size)
    left = np.maximum.accumulate(np.where(one, -1, i))            # nearest bin not in a run
    right = np.minimum.accumulate(np.where(one, crossings.size, i)[::-1])[::-1]
    inside = one & (left >= 0) & (right < crossings.size)
    inside[inside] &= dense[left[inside]] & dense[right[inside]]
    return dense | inside


def plot_envelope(ax, x, y, *, bins: int = ENVELOPE_BINS, resolution_px: float = 1.0,
                  lw: float = 0.4, **kw):
    """Plot the record ``y`` against ``x`` (``color``, ``label`` and other keywords of
    ``ax.plot`` / ``fill_between``). With more than 4 samples a bin of ``bins``, the bins
    of its :func:`envelope` that hold a full oscillation as the band [min, max] (outlined
    with ``lw``) on a grid of ``resolution_px`` pixels, the others as the line through
    every k-th sample (32 a bin) on a grid of half that (:func:`set_resolution`); the
    line runs on into the band at each join (:func:`envelope_line`), so the ink has no
    break where the record has none. For records whose last samples carry a
    machine-to-machine spread (a long integration's phase); measured on the 10 s sweep
    in docs/reproducibility.md. Returns the line (its colour and label are the record's)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.size <= 4 * bins:
        (line,) = ax.plot(x, y, lw=lw, **kw)
        return line
    edges, lo, hi, dense, idx = envelope(x, y, bins)
    xl, yl = envelope_line(x, y, dense, idx)
    (line,) = ax.plot(xl, yl, lw=lw, **kw)   # all NaN without sparse bins: it takes the colour
    set_resolution(line, 0.5 * resolution_px)
    if dense.any():
        kw = {k: v for k, v in kw.items() if k not in ("label", "color", "c")}
        xb, lob, hib, on = envelope_band(edges, lo, hi, dense)
        band = ax.fill_between(xb, lob, hib, where=on, lw=lw, color=line.get_color(), **kw)
        set_resolution(band, resolution_px)
    return line


def envelope_band(edges, lo, hi, dense) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                 np.ndarray]:
    """(x, lo, hi, where) for ``fill_between`` (without ``step``): every bin as its two
    corners [edges[b], edges[b + 1]] at its own extremes, ``where`` its ``dense`` flag
    twice. A run of dense bins is one area from its first bin's left edge to its last
    bin's right edge, a single dense bin its full width; ``fill_between(edges, ...,
    where=dense, step="post")`` ends each run at its last bin's left edge (a lone dense
    bin had no width: a white break in the band)."""
    return (np.column_stack([edges[:-1], edges[1:]]).ravel(), np.repeat(lo, 2),
            np.repeat(hi, 2), np.repeat(np.asarray(dense, dtype=bool), 2))


def envelope_line(x, y, dense, idx, per_bin: int = 32) -> tuple[np.ndarray, np.ndarray]:
    """(x, y) of the line :func:`plot_envelope` draws: every k-th sample (``per_bin`` a
    bin) and each bin's first and last sample, NaN in the dense bins except where the line
    joins a band: the dense bin's first sample after a sparse bin (on the band's left
    edge, within its extremes) and its last sample before one (inside the band, the next
    segment crossing its right edge). Without them the line stopped up to k samples short
    of the band and read as a gap in the signal."""
    x, y, idx = np.asarray(x, dtype=float), np.asarray(y, dtype=float), np.asarray(idx)
    dense = np.asarray(dense, dtype=bool)
    bins = dense.size
    starts = np.searchsorted(idx, np.arange(bins))
    keep = np.unique(np.r_[np.arange(0, x.size, max(1, x.size // (per_bin * bins))),
                           starts, starts[1:] - 1, x.size - 1])
    b = idx[keep]
    sparse = ~dense
    enters = (keep == starts[b]) & (b > 0) & sparse[np.maximum(b - 1, 0)]
    nxt = np.minimum(b + 1, bins - 1)
    leaves = (b + 1 < bins) & (keep == starts[nxt] - 1) & sparse[nxt]
    shown = sparse[b] | enters | leaves
    return x[keep], np.where(shown, y[keep], np.nan)


def on_log_grid(value: float, per_decade: int = 4) -> float:
    """``value`` > 0 rounded down to a grid of ``per_decade`` steps a decade: where a guide
    (a slope line, a label) is anchored on data, so that it does not move with their last
    bits (a value within its spread of a step boundary still does)."""
    k = math.floor(snapped(math.log10(value)) * per_decade)
    return 10.0 ** (k / per_decade)


# ------------------------------------------------------------------- an exact log scale
#: An exact log transform rounds its result to a multiple of this (a power of two, in
#: decades: 2e-10, far below a pixel).
LOG_QUANTUM = 2.0 ** -32


def _exact_log(log):
    """``log`` (numpy's log10, log2 or log) with its result rounded to a multiple of
    :data:`LOG_QUANTUM`: the same doubles on every machine. numpy's log loops take another
    SIMD path on another CPU and may differ in the last bit; the rounding removes that
    unless a result lies within it of a half-multiple. A coordinate on a log axis's grid
    (:func:`snap_figure`: k · 2⁻ᵐ decades) is a multiple itself, its log a few ulps from it:
    it comes back exactly. (Rounding to 10 significant digits instead was itself a tie for
    such a k · 2⁻ᵐ with 11 decimals ending in 5: 26 of H1's 199 points.)"""
    def exact(values, *args, **kw):
        with np.errstate(invalid="ignore"):
            return np.round(log(values, *args, **kw) / LOG_QUANTUM) * LOG_QUANTUM
    exact.ringsuite_exact = True
    return exact


def _exact_log_transforms(fig) -> None:
    """Make every log transform that places or colours something in ``fig`` exact
    (:func:`_exact_log`): the log axes' scales (lines, markers, meshes and their dashes
    are placed through them at draw time) and the colour norms of log colour scales. A
    1-ulp difference of log10 there moved a dashed line's dashes and H1's curve on
    another CPU (docs/reproducibility.md, "Figures across machines"). matplotlib keeps the
    log function in ``LogTransform._log_funcs``; where it does not (another version), the
    transform is left as it is and the determinism test says so."""
    from matplotlib.scale import LogTransform

    def exact(trf) -> None:
        funcs = getattr(trf, "_log_funcs", None)
        if isinstance(trf, LogTransform) and isinstance(funcs, dict):
            trf._log_funcs = {b: f if getattr(f, "ringsuite_exact", False) else _exact_log(f)
                              for b, f in funcs.items()}

    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            exact(axis.get_transform())
        for m in list(ax.collections) + list(ax.images):
            exact(getattr(getattr(m, "norm", None), "_trf", None))
        ax.stale = True


# ----------------------------------------------------------------------------- the grid
class _Grid:
    """Rounding of one axis' data coordinates to :data:`GRID_PX` of its pixels."""

    def __init__(self, scale: str, lo: float, hi: float, pixels: float) -> None:
        self.log = scale == "log"
        self.step = math.nan
        if scale not in ("linear", "log") or pixels <= 0:
            return
        if self.log:
            if not (lo > 0 and hi > 0):
                return
            lo, hi = math.log10(lo), math.log10(hi)
        span = abs(hi - lo)
        if math.isfinite(span) and span > 0:
            self.step = 2.0 ** math.floor(math.log2(span / pixels * GRID_PX))

    def coarser(self, px: float) -> _Grid:
        """This grid with its step doubled until it is at least ``px``/2 pixels."""
        out = _Grid("none", 0, 0, 0)
        out.log, out.step = self.log, self.step
        if math.isfinite(self.step) and px > GRID_PX:
            out.step = self.step * 2.0 ** math.floor(math.log2(px / GRID_PX))
        return out

    def __call__(self, x):
        """``x`` on the grid (the input itself where the axis has none or x is not a
        finite positive number on a log axis)."""
        try:
            a = np.array(x, dtype=float)
        except (TypeError, ValueError):
            return x
        if not math.isfinite(self.step):
            return a
        a = snapped(a)        # a decimal value's tie on the grid goes one way everywhere
        with np.errstate(divide="ignore", invalid="ignore"):
            if self.log:
                ok = np.isfinite(a) & (a > 0)
                out = np.where(ok, 10.0 ** (np.round(np.log10(np.where(ok, a, 1.0))
                                                    / self.step) * self.step), a)
            else:
                out = np.round(a / self.step) * self.step
        return np.where(np.isfinite(a), out, a)


def _grids(ax, dpi: float) -> tuple[_Grid, _Grid]:
    box = ax.get_position()
    w, h = ax.figure.get_size_inches() * dpi
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    return (_Grid(ax.get_xscale(), x0, x1, box.width * w),
            _Grid(ax.get_yscale(), y0, y1, box.height * h))


def _snap_xy(xy, gx: _Grid, gy: _Grid):
    a = np.array(xy, dtype=float).reshape(-1, 2)
    return np.column_stack([gx(a[:, 0]), gy(a[:, 1])]) if a.size else a


def _snap_lines(ax, gx: _Grid, gy: _Grid) -> None:
    ident = _Grid("none", 0, 0, 0)
    by_transform = {id(ax.transData): (gx, gy), id(ax.get_xaxis_transform()): (gx, ident),
                    id(ax.get_yaxis_transform()): (ident, gy)}
    for line in ax.lines:
        fx, fy = by_transform.get(id(line.get_transform()), (None, None))
        px = getattr(line, RESOLUTION_ATTR, None)
        if fx is not None and px is not None:
            fx, fy = fx.coarser(px), fy.coarser(px)
        if fx is not None:
            x, y = line.get_data(orig=True)
            line.set_data(fx(x), fy(y))
    for text in ax.texts:
        if id(text.get_transform()) == id(ax.transData):
            text.set_position(tuple(_snap_xy(text.get_position(), gx, gy)[0]))
        xy = getattr(text, "xy", None)
        if xy is not None and getattr(text, "xycoords", None) == "data":
            text.xy = tuple(_snap_xy(xy, gx, gy)[0])


def _snap_collections(ax, gx0: _Grid, gy0: _Grid) -> None:
    from matplotlib.collections import LineCollection, PolyCollection, QuadMesh

    for c in ax.collections:
        px = getattr(c, RESOLUTION_ATTR, None)
        gx, gy = (gx0, gy0) if px is None else (gx0.coarser(px), gy0.coarser(px))
        if isinstance(c, QuadMesh):
            if id(c.get_transform()) == id(ax.transData):
                coords = c.get_coordinates()
                c._coordinates = _snap_xy(coords, gx, gy).reshape(coords.shape)
        elif isinstance(c, LineCollection):
            if id(c.get_transform()) == id(ax.transData):
                c.set_segments([_snap_xy(s, gx, gy) for s in c.get_segments()])
        elif isinstance(c, PolyCollection) and id(c.get_transform()) == id(ax.transData):
            for p in c.get_paths():
                if not p.readonly:
                    p.vertices = _snap_xy(p.vertices, gx, gy)
        if (c.get_offsets() is not None and len(c.get_offsets())
                and id(c.get_offset_transform()) == id(ax.transData)):
            c.set_offsets(_snap_xy(c.get_offsets(), gx, gy))


def _snap_colours(ax) -> None:
    """Colour-mapped arrays and their norm's limits on :data:`GRID_LEVEL` of a level."""
    from matplotlib.colors import LogNorm, Normalize

    for m in list(ax.collections) + list(ax.images):
        norm, arr = getattr(m, "norm", None), m.get_array()
        if arr is None or type(norm) not in (Normalize, LogNorm) or norm.vmin is None:
            continue
        scale = "log" if isinstance(norm, LogNorm) else "linear"
        levels = getattr(m.get_cmap(), "N", 256)
        g = _Grid(scale, norm.vmin, norm.vmax, levels * GRID_PX / GRID_LEVEL)
        lo, hi = g([norm.vmin, norm.vmax])
        m.set_clim(float(lo), float(hi))
        data = np.ma.masked_invalid(np.ma.getdata(arr), copy=False)
        m.set_array(np.ma.array(g(data.filled(np.nan)), mask=np.ma.getmaskarray(arr)))


def snap_figure(fig, dpi: float) -> None:
    """Round every data coordinate of ``fig`` (lines, markers, texts and annotations at
    data positions, filled areas, line and quad meshes, scatter offsets, the axes' view
    limits) to the grid of :data:`GRID_PX` pixels at ``dpi``, and colour-mapped values to
    :data:`GRID_LEVEL` of a colour level: a value that differs in its last bits then draws
    the same pixels, unless it lies within that difference of a grid boundary.

    The grid's step is a power of two, from the axes' size and view limits as they are
    before the layout; a colour bar's own axes are left to its norm, axes other than
    rectilinear (polar, 3D) as they are. In place.
    """
    _exact_log_transforms(fig)
    for ax in fig.axes:
        if hasattr(ax, "_colorbar") or ax.name != "rectilinear":
            continue
        gx, gy = _grids(ax, dpi)
        _snap_lines(ax, gx, gy)
        _snap_collections(ax, gx, gy)
        _snap_colours(ax)
        for grid, get, set_ in ((gx, ax.get_xlim, ax.set_xlim), (gy, ax.get_ylim, ax.set_ylim)):
            if math.isfinite(grid.step):
                lo, hi = grid(list(get()))
                with warnings.catch_warnings():
                    # a constant curve (to its round-off) collapses onto one grid value:
                    # matplotlib then widens the axis around it, as it does for any
                    # constant; that value is on the grid, so is the widening
                    warnings.filterwarnings("ignore", "Attempting to set identical",
                                            UserWarning)
                    set_(float(lo), float(hi), auto=False)


__all__ = ["BELOW_FLOOR_STYLE", "ENVELOPE_BINS", "GRID_LEVEL", "GRID_PX", "RESOLUTION_ATTR",
           "envelope", "envelope_band", "envelope_line", "figure_metadata", "floor_line",
           "on_log_grid", "plot_envelope", "plot_floored", "save_figure", "set_resolution",
           "snap_figure"]
