"""``ringsuite analyse FILE``: wavelet response frequencies, H1 and modal identification.

Modes (natural frequency, damping ratio, direction, coherence) come from
:func:`ringsuite.analysis.modal_identification.identify_modes`: LSCF on H1 with a
stability diagram when the record has an excitation column, the output-only LSCF on the
responses' half-spectra otherwise (no scaling, forcing spectrum assumed smooth).
"""

from __future__ import annotations

import json
import math
from contextlib import contextmanager

from ringsuite.analysis.frf import FRFRangeError
from ringsuite.analysis.modal_identification import format_modes, identify_modes
from ringsuite.analysis.records import read_record, signal_scale, time_scale
from ringsuite.analysis.response_frequencies import (
    analyse_signals,
    check_band_content,
    format_table,
)
from ringsuite.analysis.wavelet import KERNEL_SIGMAS
from ringsuite.cli import budget
from ringsuite.cli.budget import add_memory_option
from ringsuite.cli.interrupt import interruptible
from ringsuite.cli.options import add_quiet_option, naming, progress_printer
from ringsuite.cli.parser import int_at_least, positive_float
from ringsuite.cli.plots import Plots, add_plot_option
from ringsuite.errors import RingsuiteError
from ringsuite.study.progress import phase_bars
from ringsuite.units import parse_quantity

#: Highest model order of the stability diagram unless --max-order says.
DEFAULT_MAX_ORDER = 40

UNIT_NAMES = {"displacement": "m", "velocity": "m/s", "acceleration": "m/s^2"}


#: The response directions a record can carry (the ring frame: axial z, radial y).
DIRECTIONS = ("axial", "radial")


def _parse_response(spec: str) -> tuple[str, str]:
    if "=" in spec:
        name, col = spec.split("=", 1)
        if not name or not col:
            raise RingsuiteError(f"--response must be NAME=COLUMN or COLUMN, got {spec!r}")
        if name not in DIRECTIONS:
            raise RingsuiteError(f"--response {spec}: unknown direction {name!r}; a response "
                                 f"is one of {', '.join(DIRECTIONS)} (NAME=COLUMN)")
        return name, col
    return "axial", spec


def _check_unused(args) -> None:
    """Options that would be ignored by this combination are refused, by name."""
    if args.excitation is None and args.excitation_units is not None:
        raise RingsuiteError("--excitation-units needs --excitation (the column it applies to)")
    if args.no_modes and args.max_order is not None:
        raise RingsuiteError("--max-order sets the modal identification, which --no-modes "
                             "skips: drop one")
    if args.no_modes and args.excitation is None and args.nperseg is not None:
        raise RingsuiteError("--nperseg sets the Welch segments of H1 (needs --excitation) "
                             "and of the modal identification (skipped by --no-modes)")


#: Fewest Morlet cycles the wavelet takes (:func:`ringsuite.analysis.wavelet.morlet_cwt`).
MIN_CYCLES = 3.0


def _check_units(args) -> None:
    """``--time-units``, ``--response-units``, ``--excitation-units`` read before the
    record, each error naming its option."""
    with naming("--time-units", args.time_units):
        time_scale(args.time_units)
    with naming("--response-units", args.response_units):
        signal_scale(args.response_units)
    if args.excitation_units is not None:
        with naming("--excitation-units", args.excitation_units):
            signal_scale(args.excitation_units)


def _check_band(args, rec) -> None:
    """The band below half the record's sample rate (a time column in ms read as s
    shows here)."""
    if args.band[1] >= rec.sample_rate / 2:
        in_ms = args.time_units == "s" and 1e3 * rec.sample_rate / 2 > args.band[1]
        hint = "; is the time column in ms? give --time-units ms" if in_ms else ""
        raise RingsuiteError(f"--band {args.band[0]:g} {args.band[1]:g} Hz: the upper edge must "
                             f"lie below half the sample rate of {args.file} "
                             f"({rec.sample_rate:g} Hz / 2){hint}")


def _check_content(args, rec, responses: dict[str, str]) -> None:
    """Every signal moves in the band: a constant response would list the record's edges
    as response frequencies, a constant excitation give H1 of noise; a record too short
    for the band is refused here too (before the analysis)."""
    signals = [(f"--response {col}", rec.columns[name], "nothing to analyse (a constant "
                "lists the record's edges as frequencies): is it the right column?")
               for name, col in responses.items()]
    if args.excitation:
        signals.append((f"--excitation {args.excitation}", rec.columns["excitation"],
                        "H1 = S_xy/S_xx needs an excitation that moves in the band"))
    try:
        for what, x, need in signals:
            check_band_content(x, rec.sample_rate, args.band, what=f"{what} of {args.file}",
                               need=need)
    except RingsuiteError as exc:     # a record in s read with --time-units ms shows here
        if "too short" not in str(exc) or args.time_units == "s":
            raise
        raise RingsuiteError(f"{args.file}: {exc} (--time-units {args.time_units} read its "
                             f"time column as {args.time_units}: is it in s?)") from None


def add_parser(subparsers) -> None:
    """Register ``analyse``."""
    p = subparsers.add_parser(
        "analyse", help="scalogram, H1 and response frequencies of a measured record",
        description="Wavelet (complex Morlet) response frequencies, tagged by the response "
                    "that carries them, and H1 = S_xy/S_xx of each response against the "
                    "excitation, from a CSV or HDF5 record.")
    p.add_argument("file", help="record (.csv with a header row, or .h5)")
    p.add_argument("--time", default="t", help="time column / dataset (default: t)")
    p.add_argument("--time-units", default="s", help="s or ms (default: s)")
    p.add_argument("--excitation", help="excitation column / dataset (for H1)")
    p.add_argument("--excitation-units", default=None,
                   help="units of the excitation, e.g. mm, m/s, mm/s^2, g (default: m; "
                        "needs --excitation)")
    p.add_argument("--response", action="append", required=True, metavar="[NAME=]COLUMN",
                   help="response column; NAME is its direction (axial|radial, default "
                        "axial); repeat for several")
    p.add_argument("--response-units", default="m",
                   help="units of the responses, e.g. mm, m/s, mm/s (default: m)")
    p.add_argument("--band", nargs=2, default=("1Hz", "100Hz"), metavar=("F_LO", "F_HI"),
                   help="band, e.g. 1Hz 0.1kHz (bare numbers are Hz; default: 1 100)")
    p.add_argument("--n-cycles", type=positive_float, default=12.0,
                   help="Morlet parameter; σ_f = f / n_cycles (default: 12)")
    p.add_argument("--nperseg", type=int_at_least(8),
                   help="Welch segment length [samples] for H1 and the modal identification "
                        "(default: n/4)")
    p.add_argument("--max-order", type=int_at_least(2), default=None,
                   help="highest model order of the modal identification's stability "
                        f"diagram (default: {DEFAULT_MAX_ORDER})")
    p.add_argument("--no-modes", action="store_true",
                   help="skip the modal identification")
    add_plot_option(p, "PREFIX-scalogram-<name>.png per response, PREFIX-h1.png (with "
                       "--excitation) and, with the modal identification, "
                       "PREFIX-stability.png and PREFIX-h1-fit.png (PREFIX-spectrum-fit.png "
                       "for a response-only record)")
    p.add_argument("--json", action="store_true", help="print one JSON object (SI units)")
    add_memory_option(p)
    add_quiet_option(p)
    p.set_defaults(func=run)


def _columns(args) -> tuple[dict[str, str], dict[str, tuple[str, str]]]:
    """``--response`` NAME=COLUMN pairs and the record's columns to read (the excitation's
    too), each column used once and none the time column."""
    pairs = [_parse_response(s) for s in args.response]
    names = [n for n, _ in pairs]
    cols = [c for _, c in pairs]
    if len(set(cols)) != len(cols):
        raise RingsuiteError(f"--response: each direction needs its own column, got {cols}")
    if len(set(names)) != len(names):
        raise RingsuiteError(f"response names must be distinct (use NAME=COLUMN), got {names}")
    responses = dict(pairs)
    if args.time in cols or args.time == args.excitation:
        which = "--excitation" if args.time == args.excitation else "--response"
        raise RingsuiteError(f"{which} {args.time} is the time column (--time {args.time}): "
                             "name a signal column")
    columns = {name: (col, args.response_units) for name, col in responses.items()}
    if args.excitation:
        same = [name for name, col in responses.items() if col == args.excitation]
        if same:
            raise RingsuiteError(f"--excitation {args.excitation} is also the {same[0]} "
                                 "--response: H1 of a column against itself is 1")
        columns["excitation"] = (args.excitation, args.excitation_units or "m")
    return responses, columns


def _draw(plots: Plots, res, ident, exc, unit: str) -> None:
    """The figures ``--plot`` asks for: a scalogram per response, H1, the stability diagram
    and the fit."""
    if not plots.enabled:
        return
    from ringsuite.report.plot_time import plot_frf, plot_scalogram

    for name, sc in res.scalograms.items():
        mine = [r for r in res.response_frequencies if r.direction == name]
        plots.draw(f"scalogram-{name}",
                   lambda p, sc=sc, name=name, mine=mine: plot_scalogram(
                       sc, p, title=f"{name} response", unit=unit, peaks=mine))
    if res.frf:
        plots.draw("h1", lambda p: plot_frf(res.frf, p, band=res.band, peaks=res.frf_peaks))
    if ident is not None:
        from ringsuite.cli.plot_modal import plot_fit, plot_stability

        plots.draw("stability", lambda p: plot_stability(ident, p))
        plots.draw(f"{'h1' if exc is not None else 'spectrum'}-fit",
                   lambda p: plot_fit(ident, p))


@contextmanager
def _naming_range(args, responses: dict[str, str]):
    """An H1 or modal fit beyond the float range, said with the columns at fault."""
    try:
        yield
    except FRFRangeError as exc:
        name = exc.response
        col = f"--response {name}={responses[name]}" if name in responses else "a response"
        raise RingsuiteError(f"{col} against --excitation {args.excitation} of {args.file}: "
                             f"{str(exc).split(': ', 1)[-1]}") from None


def _analyse(args, sig: dict, rate: float, exc):
    """The wavelet analysis and H1, then the LSCF identification (None with
    ``--no-modes``), one bar per phase on stderr."""
    with phase_bars("analyse", quiet=args.quiet) as bars:
        res = analyse_signals(sig, rate, excitation=exc, band=tuple(args.band),
                              n_cycles=args.n_cycles, nperseg=args.nperseg,
                              progress=bars.part("wavelet analysis, H1"))
        if args.no_modes:
            return res, None
        return res, identify_modes(
            sig, rate, excitation=exc, band=tuple(args.band), max_order=args.max_order,
            nperseg=args.nperseg, progress=bars.part(
                f"identifying modes (LSCF, stability diagram to order {args.max_order})"))


def run(args) -> int:
    """Handler of ``ringsuite analyse``."""
    plots = Plots.from_args(args)   # checked before any computing
    _check_unused(args)
    if args.max_order is None:
        args.max_order = DEFAULT_MAX_ORDER
    if not args.no_modes:
        budget.check(args, f"the modal identification to order {args.max_order}",
                     budget.lscf_bytes(args.max_order, len(args.response)), "a lower --max-order")
    try:
        args.band = tuple(parse_quantity(f, "frequency") for f in args.band)
    except RingsuiteError as exc:
        raise RingsuiteError(f"--band: {exc}") from None
    if not 0 < args.band[0] < args.band[1]:
        raise RingsuiteError(f"--band {args.band[0]:g} {args.band[1]:g} Hz: needs "
                             "0 < F_LO < F_HI")
    if args.n_cycles < MIN_CYCLES:
        raise RingsuiteError(f"--n-cycles {args.n_cycles:g}: the Morlet wavelet needs at "
                             f"least {MIN_CYCLES:g} (below, its negative-frequency leak "
                             "spoils the amplitudes)")
    _check_units(args)
    responses, columns = _columns(args)
    progress = progress_printer(args, "analyse")
    progress(f"reading {args.file}")
    rec = read_record(args.file, args.time, columns, time_units=args.time_units,
                      memory=budget.memory_budget(args, "a shorter record (or a part of it)"))
    exc = rec.columns.get("excitation")
    _check_band(args, rec)
    _check_content(args, rec, responses)
    if args.nperseg is not None and args.nperseg > rec.t.size:
        raise RingsuiteError(f"--nperseg {args.nperseg} is longer than the record "
                             f"({rec.t.size} samples in {args.file})")
    # the FFT is padded by 8 sigma_t of the lowest frequency (analysis/wavelet.py)
    pad = KERNEL_SIGMAS * args.n_cycles / (2 * math.pi * args.band[0]) * rec.sample_rate
    span = rec.t.size / rec.sample_rate
    short = "" if span * args.band[0] >= 1 else (
        f"; the record ({span:.3g} s) is shorter than one period of F_LO {args.band[0]:g} Hz: "
        + (f"are --time-units {args.time_units} right?" if args.time_units != "s" else
           f"it shows frequencies above about {1 / span:.3g} Hz"))
    budget.check(args, f"the wavelet analysis of {rec.t.size} samples (padded by {pad:.3g} "
                       f"for --n-cycles {args.n_cycles:g} at {args.band[0]:g} Hz)",
                 budget.scalogram_bytes(rec.t.size + pad, len(rec.columns)),
                 "a shorter record (or a part of it), a smaller --n-cycles or a higher "
                 "--band F_LO" + short)
    sig = {k: v for k, v in rec.columns.items() if k != "excitation"}
    progress(f"{len(sig)} response(s), {rec.t.size} samples at {rec.sample_rate:g} Hz")
    # a bar per phase; Ctrl-C at once (the bars drawn where the work runs: cli/interrupt.py)
    with _naming_range(args, responses):
        res, ident = interruptible(_analyse, args, sig, rec.sample_rate, exc)
    kind = rec.kinds[next(iter(sig))]
    unit = UNIT_NAMES[kind]
    _draw(plots, res, ident, exc, unit)
    if args.json:
        out = {
            "file": str(args.file),
            "sample_rate_hz": rec.sample_rate,
            "n_samples": int(rec.t.size),
            "band_hz": list(res.band),
            "n_cycles": args.n_cycles,
            "response_quantity": kind,
            "response_unit": unit,
            "response_frequencies": [r.to_dict() for r in res.response_frequencies],
            "h1_peaks": {name: [{"frequency_hz": p.frequency_hz, "magnitude": p.magnitude,
                                 "coherence": p.coherence} for p in peaks]
                         for name, peaks in res.frf_peaks.items()},
            "plots": plots.written,
        }
        if ident is not None:
            out["modes"] = [m.to_dict() for m in ident.modes]
            out["modal_identification"] = {
                "method": ident.method, "max_order": args.max_order,
                "fit_band_hz": [float(ident.frequencies_hz[0]),
                                float(ident.frequencies_hz[-1])],
                "window_decay_per_s": ident.damping_shift_per_s}
        print(json.dumps(out))
        return plots.finish()
    print(f"Response frequencies of {args.file} (wavelet, {res.band[0]:g}–{res.band[1]:g} Hz, "
          f"n_cycles = {args.n_cycles:g}):")
    print(format_table(res.response_frequencies, unit))
    for name, peaks in res.frf_peaks.items():
        listed = ", ".join(f"{p.frequency_hz:.2f} Hz (γ² {p.coherence:.2f})" for p in peaks)
        print(f"H1 peaks, {name}: {listed or 'none'}")
    if ident is not None:
        how = ("LSCF on H1 with transient term" if ident.method == "lscf-h1" else
               "output-only LSCF on half-spectra: no scaling, forcing assumed smooth")
        print(f"Modes ({how}; stability diagram to order {args.max_order}):")
        print(format_modes(ident.modes) if ident.modes else "  none found")
    return plots.finish()
