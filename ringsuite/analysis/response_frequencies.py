"""Response frequencies of a sweep: wavelet peaks tagged by direction, and H1 next to them.

:func:`response_frequencies` analyses a :class:`~ringsuite.dynamics.base_excitation.SweepResult`
(``ringsuite sweep`` calls it); :func:`analyse_signals` does the same for any
excitation/response records (``ringsuite analyse`` calls it).

Tagging: every output's scalogram gives its peaks
(:func:`~ringsuite.analysis.wavelet.find_spectral_peaks`); peaks of different outputs
closer than half the wavelet's frequency resolution σ_f are one response frequency. It is
tagged with the output that carries it more strongly (larger time-maximum |W| at that
frequency), e.g. ``axial`` (out-of-plane) or ``radial`` (in-plane), and its frequency is
that output's peak.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np
from scipy.signal import welch

from ringsuite.analysis.frf import (
    FRF,
    FRFPeak,
    FRFRangeError,
    binary_scale,
    check_band,
    frf_peaks,
    h1_estimate,
)
from ringsuite.analysis.wavelet import Scalogram, find_spectral_peaks, scalogram, time_marginal
from ringsuite.errors import RingsuiteError


@dataclass(frozen=True)
class ResponseFrequency:
    """One response frequency of a record (a Table-5 row).

    Attributes
    ----------
    frequency_hz : float
        Frequency (Hz).
    direction : str
        Output that carries it more strongly (``"axial"`` = out-of-plane,
        ``"radial"`` = in-plane for the ring).
    magnitude : float
        Time-maximum |W| at the frequency in that output (signal units, e.g. m).
    time_s : float
        Time of that maximum (s).
    frequency_resolution_hz : float
        Wavelet frequency resolution σ_f there (Hz).
    magnitudes : dict[str, float]
        Time-maximum |W| at the frequency in every output.
    kind : str or None
        What it is in a sweep (:data:`RESPONSE_KINDS`: ``mode``, ``end_of_sweep``, ``edge``,
        ``other``; :func:`classify_response`), set by the sweep pipeline
        (:mod:`ringsuite.analysis.sweep_pipeline`); None for a record analysed without
        the model's natural frequencies.
    """

    frequency_hz: float
    direction: str
    magnitude: float
    time_s: float
    frequency_resolution_hz: float
    magnitudes: dict = field(default_factory=dict)
    kind: str | None = None

    def to_dict(self) -> dict:
        """JSON-ready dict (SI units); ``kind`` only when it was classified."""
        out = {"frequency_hz": self.frequency_hz, "direction": self.direction,
               "magnitude": self.magnitude, "time_s": self.time_s,
               "frequency_resolution_hz": self.frequency_resolution_hz,
               "time_resolution_s": self.time_resolution_s,
               "magnitudes": dict(self.magnitudes)}
        if self.kind is not None:
            out["kind"] = self.kind
        return out

    def __repr__(self) -> str:
        kind = f", kind={self.kind!r}" if self.kind is not None else ""
        return (f"ResponseFrequency({self.frequency_hz:.3f} Hz, {self.direction!r}, "
                f"|W| = {self.magnitude:.3e}, t = {self.time_s:.3f} s{kind})")

    @property
    def time_resolution_s(self) -> float:
        """Wavelet time resolution σ_t = 1 / (2π σ_f) there (s)."""
        return 1.0 / (2.0 * np.pi * self.frequency_resolution_hz)


@dataclass(frozen=True)
class SignalAnalysis:
    """Wavelet and H1 analysis of one or more responses to one excitation.

    Attributes
    ----------
    response_frequencies : list of ResponseFrequency
        Tagged wavelet peaks inside the band, ascending.
    scalograms : dict[str, Scalogram]
        Per response.
    frf : dict[str, FRF]
        H1 of each response against the excitation (empty without an excitation).
    frf_peaks : dict[str, list of FRFPeak]
        Peaks of |H1| inside the band.
    band : (float, float)
        Analysed band (Hz).
    sample_rate : float
        Sample rate (Hz).
    """

    response_frequencies: list
    scalograms: dict
    frf: dict
    frf_peaks: dict
    band: tuple
    sample_rate: float

    def __repr__(self) -> str:
        found = ", ".join(f"{r.frequency_hz:.2f} ({r.direction})"
                          for r in self.response_frequencies)
        return (f"SignalAnalysis(band={self.band[0]:g}-{self.band[1]:g} Hz, responses="
                f"{sorted(self.scalograms)}, h1={sorted(self.frf)}, "
                f"response_frequencies=[{found}] Hz)")

    def table(self) -> str:
        """The response frequencies as text (:func:`format_table`)."""
        return format_table(self.response_frequencies)


def tag_peaks(scalograms: Mapping[str, Scalogram], band=None) -> list[ResponseFrequency]:
    """Merge the scalogram peaks of several outputs and tag each with its strongest output."""
    if not scalograms:
        raise RingsuiteError("no responses to analyse")
    marg = {name: time_marginal(sc, "max") for name, sc in scalograms.items()}
    cands = []
    for name, sc in scalograms.items():
        for p in find_spectral_peaks(sc, band=band):
            cands.append((p.frequency_hz, name, p))
    cands.sort(key=lambda c: c[0])
    clusters: list[list] = []
    for c in cands:
        if clusters and (c[0] - clusters[-1][-1][0]) < 0.5 * c[2].frequency_resolution_hz:
            clusters[-1].append(c)
        else:
            clusters.append([c])
    out = []
    for cl in clusters:
        f_ref = max(cl, key=lambda c: c[2].magnitude)[0]
        mags = {name: float(np.interp(np.log(f_ref), np.log(sc.frequencies_hz), marg[name]))
                for name, sc in scalograms.items()}
        direction = max(mags, key=mags.get)
        own = [c for c in cl if c[1] == direction]
        peak = (max(own, key=lambda c: c[2].magnitude) if own
                else max(cl, key=lambda c: c[2].magnitude))[2]
        out.append(ResponseFrequency(
            frequency_hz=peak.frequency_hz, direction=direction, magnitude=mags[direction],
            time_s=peak.time_s, frequency_resolution_hz=peak.frequency_resolution_hz,
            magnitudes=mags))
    return out


def _grid(band, fs, n_freqs):
    lo, hi = band
    # analyse a little beyond the band so peaks at its edges are interior maxima
    f = np.geomspace(lo / 1.15, min(hi * 1.15, 0.45 * fs), n_freqs)
    return f


#: Log-spaced analysis frequencies of :func:`analyse_signals` by default.
N_FREQS = 300


def analyse_signals(responses: Mapping[str, np.ndarray], fs: float, excitation=None,
                    band=(1.0, 100.0), n_cycles: float = 12.0, n_freqs: int = N_FREQS,
                    nperseg: int | None = None,
                    progress: Callable[[float], None] | None = None) -> SignalAnalysis:
    """Wavelet response frequencies (tagged by response) and H1 of each response.

    Parameters
    ----------
    responses : dict[str, ndarray]
        Response records (same length and sampling), keyed by direction name.
    fs : float
        Sample rate (Hz).
    excitation : ndarray, optional
        Excitation record for H1 (same length).
    band : (float, float)
        Frequency band (Hz) of the analysis.
    n_cycles : float
        Morlet parameter (σ_f = f / n_cycles).
    n_freqs : int
        Log-spaced analysis frequencies.
    nperseg : int, optional
        Welch segment length for H1 (default: record length / 4).
    progress : callable(float), optional
        Told the share done: the scalograms (their frequency batches, the bulk of the
        work), then 1 when H1 is done too.
    """
    band = check_band(band)
    responses = checked_responses(responses)
    if not (np.isfinite(fs) and fs > 0):
        raise RingsuiteError(f"sample rate must be positive, got {fs}")
    if band[1] >= fs / 2:
        raise RingsuiteError(f"band upper edge {band[1]} Hz must be below fs/2 = {fs / 2} Hz")
    if excitation is not None:     # before the scalograms: a refusal costs nothing
        check_band_content(excitation, fs, band)
    f = _grid(band, fs, n_freqs)
    scs = {name: scalogram(np.asarray(x, dtype=float), fs, f, n_cycles=n_cycles,
                           progress=_share(progress, i, len(responses)))
           for i, (name, x) in enumerate(responses.items())}
    found = tag_peaks(scs, band=band)
    frfs: dict[str, FRF] = {}
    fpk: dict[str, list[FRFPeak]] = {}
    if excitation is not None:
        for name, x in responses.items():
            try:
                frfs[name] = h1_estimate(excitation, x, fs, nperseg=nperseg)
            except FRFRangeError as exc:
                raise FRFRangeError(f"the response {name!r}: {exc}", name) from None
            fpk[name] = frf_peaks(frfs[name], band=band)
    if progress is not None:
        progress(1.0)
    return SignalAnalysis(found, scs, frfs, fpk, band, float(fs))


def checked_responses(responses: object) -> dict[str, np.ndarray]:
    """``responses`` as ``{name: 1-D float array}``: a mapping of records of one length,
    each of a few samples at least and finite; else the error names the record."""
    if not isinstance(responses, Mapping):
        raise RingsuiteError(f"responses must be a dict of records, e.g. {{'axial': x}}, got "
                             f"{type(responses).__name__}")
    if not responses:
        raise RingsuiteError("no responses to analyse")
    out = {}
    for name, x in responses.items():
        try:
            a = np.asarray(x, dtype=float)
        except (TypeError, ValueError):
            raise RingsuiteError(f"the response {name!r} is not an array of numbers") from None
        if a.ndim != 1 or a.size < 8:
            raise RingsuiteError(f"the response {name!r} must be a 1-D record of 8 samples or "
                                 f"more, got shape {a.shape}")
        if not np.all(np.isfinite(a)):
            raise RingsuiteError(f"the response {name!r} has a non-finite value at sample "
                                 f"{int(np.flatnonzero(~np.isfinite(a))[0])}")
        out[name] = a
    sizes = {a.size for a in out.values()}
    if len(sizes) > 1:
        raise RingsuiteError(f"the responses differ in length ({sorted(sizes)} samples): one "
                             "record, one sampling")
    return out


def _share(progress: Callable[[float], None] | None, i: int, n: int
           ) -> Callable[[float], None] | None:
    """The ``i``-th of ``n`` equal parts of ``progress``: fraction f -> (i + f) / n."""
    if progress is None:
        return None
    return lambda f: progress((i + f) / n)


def grid_errors(responses: Mapping[str, np.ndarray], fs: float, found, band=(1.0, 100.0),
                n_cycles: float = 12.0, n_freqs: int = N_FREQS) -> np.ndarray:
    """The bound on each response frequency's error from the analysis grid [Hz].

    The responses are analysed again on twice the frequencies; each of ``found`` (the
    :class:`ResponseFrequency` list of the ``n_freqs`` grid) meets the nearest peak there,
    and its bound is 2 |f(n) − f(2n)| (an error that at least halves with the spacing,
    docs/reproducibility.md); NaN where no peak of the finer grid lies within half the
    frequency's resolution σ_f.
    """
    fine = analyse_signals(responses, fs, band=band, n_cycles=n_cycles,
                           n_freqs=2 * n_freqs).response_frequencies
    ff = np.array([r.frequency_hz for r in fine], dtype=float)
    out = np.full(len(found), np.nan)
    for i, r in enumerate(found):
        if ff.size:
            d = float(np.min(np.abs(ff - r.frequency_hz)))
            if d <= 0.5 * r.frequency_resolution_hz:
                out[i] = 2.0 * d
    return out


def _welch_segment(n_samples: int) -> int:
    """The Welch segment of the content check: a quarter of the record, >= 8 samples."""
    return min(n_samples, max(8, n_samples // 4))


def welch_band_bins(n_samples: int, fs: float, band) -> tuple[int, float]:
    """``(bins, spacing)``: how many frequencies of the Welch grid H1 and the content check
    use (segments of a quarter of the record, at least 8 samples) lie inside ``band``
    [Hz], and that grid's spacing [Hz]. No bin: the record is too short for the band (a
    quarter of it must span a period of the band's top, about 4/F_HI seconds)."""
    nper = _welch_segment(n_samples)
    df = fs / nper        # the grid k df, k = 0 .. nper // 2, counted without building it
    k_lo, k_hi = math.ceil(band[0] / df), min(math.floor(band[1] / df), nper // 2)
    return max(0, k_hi - k_lo + 1), df


def check_band_content(signal, fs: float, band, what: str = "the excitation",
                       need: str = "H1 = S_xy/S_xx needs an excitation that moves in the "
                                   "band") -> None:
    """Refuse a signal with no content in ``band`` (zero, constant), or a record too short
    for the band: its H1 is noise, its response frequencies the record's edges.

    The signal's Welch power inside the band (mean removed) must carry an RMS above
    1e-9 of the signal's peak magnitude (round-off of a constant sits near 1e-16).

    Parameters
    ----------
    what : str
        The signal, for the message (``"the excitation"``, ``"--response y"``).
    need : str
        Why it must move, for the message.

    Raises
    ------
    RingsuiteError
        For a signal whose band-limited RMS is below that floor, or a record whose Welch
        grid has no frequency inside the band.
    """
    x = np.asarray(signal, dtype=float)
    bins, spacing = welch_band_bins(x.size, fs, band)
    if bins == 0:
        raise RingsuiteError(
            f"the record of {x.size} samples ({x.size / fs:.3g} s) is too short for the band "
            f"{band[0]:g}-{band[1]:g} Hz: its Welch segments resolve only every {spacing:.3g} "
            f"Hz, no frequency inside the band; a record of about {4 / band[1]:.3g} s or "
            "more is needed")
    scale = float(np.max(np.abs(x))) if x.size else 0.0
    e = binary_scale(x)      # (the power in units of the peak: no under- or overflow)
    f, sxx = welch(np.ldexp(x, -e), fs, nperseg=_welch_segment(x.size))
    sel = (f >= band[0]) & (f <= band[1])
    rms = float(np.sqrt(np.sum(sxx[sel]) * (f[1] - f[0]))) if np.any(sel) and f.size > 1 else 0.0
    if not rms > 1e-9 * np.ldexp(scale, -e) or scale == 0.0:
        kind = "zero" if scale == 0.0 else "constant or outside the band"
        raise RingsuiteError(f"{what} has no content in the band {band[0]:g}-{band[1]:g} "
                             f"Hz (it is {kind}): {need}")


def _signals_of(sweep_result, quantity: str, frame: str) -> dict:
    if quantity not in ("displacement", "velocity"):
        raise RingsuiteError(f"quantity must be 'displacement' or 'velocity', got {quantity!r}")
    if frame not in ("relative", "absolute"):
        raise RingsuiteError(f"frame must be 'relative' or 'absolute', got {frame!r}")
    attr = quantity + ("_relative" if frame == "relative" else "")
    data = getattr(sweep_result, attr)
    out = {}
    for name, x in data.items():
        x = np.asarray(x)
        if x.ndim == 1:
            out[name] = x
        else:  # a selection matrix: each row is its own signal of that direction
            for i, row in enumerate(x):
                out[f"{name}[{i}]"] = row
    return out


def response_frequencies(sweep_result, band=(1.0, 100.0), *, quantity: str = "displacement",
                         frame: str = "relative", n_cycles: float = 12.0,
                         n_freqs: int = 300) -> list[ResponseFrequency]:
    """Response frequencies of a sweep, each tagged by the output that carries it most.

    Parameters
    ----------
    sweep_result : SweepResult
        From :func:`~ringsuite.dynamics.base_excitation.run_base_excitation`, with outputs named
        by direction (e.g. ``{"axial": ..., "radial": ...}``).
    band : (float, float)
        Band (Hz); default the paper's 1–100 Hz.
    quantity : {"displacement", "velocity"}
    frame : {"relative", "absolute"}
        ``relative`` (default) analyses the elastic response without the clamp motion.
    n_cycles, n_freqs
        Wavelet parameters.

    Returns
    -------
    list of ResponseFrequency, ascending in frequency. Rows of a matrix output are named
    ``"name[i]"``; their direction is reported as ``"name"``. Each is classified
    (``kind``, :func:`classify_response`) against the result's modal frequencies and the
    band its excitations swept (``None`` when they do not give an instantaneous
    frequency). The ring's sweep with its analysis in one call:
    :func:`ringsuite.analysis.sweep_pipeline.run_sweep_pipeline`.
    """
    sig = _signals_of(sweep_result, quantity, frame)
    t = np.asarray(sweep_result.t)
    if t.size < 16:
        raise RingsuiteError("sweep result too short to analyse")
    fs = 1.0 / float(t[1] - t[0])
    res = analyse_signals(sig, fs, band=band, n_cycles=n_cycles, n_freqs=n_freqs)
    swept = _swept_band_of(sweep_result, t.size / fs)
    nat = getattr(sweep_result, "modal_frequencies_hz", None)
    out = []
    for rf in res.response_frequencies:
        base = rf.direction.split("[", 1)[0]
        kind = (classify_response(rf.frequency_hz, nat, swept, rf.frequency_resolution_hz)
                if swept is not None and nat is not None else None)
        out.append(ResponseFrequency(rf.frequency_hz, base, rf.magnitude, rf.time_s,
                                     rf.frequency_resolution_hz, rf.magnitudes, kind))
    return out


def swept_band(excitation, duration: float) -> tuple[tuple[float, float], float | None]:
    """((f_start, f_end) [Hz], linear rate [Hz/s] or None) of a clamp motion over a record
    of ``duration`` [s]: its instantaneous frequency at the record's ends."""
    f = np.asarray(excitation.instantaneous_frequency(np.array([0.0, float(duration)])),
                   dtype=float)
    rate = getattr(excitation, "rate_hz_per_s", None)
    return (float(f[0]), float(f[1])), (None if rate is None else float(rate))


def _swept_band_of(sweep_result, duration: float):
    """The band a sweep result's excitations swept (the widest over its directions), or
    None when they do not say (no ``instantaneous_frequency``)."""
    bands = [swept_band(e, duration)[0] for e in getattr(sweep_result, "excitations",
                                                         {}).values()
             if callable(getattr(e, "instantaneous_frequency", None))]
    if not bands:
        return None
    return min(b[0] for b in bands), max(b[1] for b in bands)


def format_table(freqs: list[ResponseFrequency], unit: str = "m") -> str:
    """Table-5-style text listing of response frequencies."""
    lines = [f"{'#':>3}  {'f [Hz]':>9}  {'direction':<10}  {'|W| [' + unit + ']':>12}  "
             f"{'t [s]':>7}  {'±σ_f [Hz]':>9}"]
    for i, r in enumerate(freqs, 1):
        lines.append(f"{i:>3}  {r.frequency_hz:>9.2f}  {r.direction:<10}  {r.magnitude:>12.4e}  "
                     f"{r.time_s:>7.3f}  {r.frequency_resolution_hz:>9.2f}")
    return "\n".join(lines)


#: What a response frequency of a sweep is.
RESPONSE_KINDS = ("mode", "end_of_sweep", "edge", "other")


def classify_response(frequency_hz: float, natural_frequencies_hz, swept: tuple[float, float],
                      resolution_hz: float) -> str:
    """What a sweep's response frequency is (one of :data:`RESPONSE_KINDS`).

    ``mode``: a natural frequency of the model that the sweep crossed (inside ``swept`` =
    (f_start, f_end) [Hz]) lies within 2 σ_f of it (``resolution_hz``, the wavelet's
    frequency resolution there). Otherwise it is not a resonance the sweep passed and is
    never to be matched with a measured peak: ``end_of_sweep`` within max(2 σ_f, 5 %) of
    the sweep's final frequency (the forced response when the sweep stops; a mode above
    f_end was never crossed, however close), ``edge`` within 2 σ_f of its start, else
    ``other``.
    """
    f0, f1 = float(swept[0]), float(swept[1])
    tol = 2.0 * float(resolution_hz)
    nat = np.asarray(natural_frequencies_hz, dtype=float)
    inside = nat[(nat >= f0) & (nat <= f1)]
    if inside.size and np.min(np.abs(inside - frequency_hz)) <= tol:
        return "mode"
    if abs(frequency_hz - f1) <= max(tol, 0.05 * f1):
        return "end_of_sweep"
    if frequency_hz <= f0 + tol:
        return "edge"
    return "other"
