"""The one sweep pipeline: run the ring's sweep, analyse it, classify what it found.

:func:`run_sweep_pipeline` is what the Python API (``ringsuite.sweep``), the
``ringsuite sweep`` command and the ``ring_sweep`` study kind all call: from the
clamped-free modes of a beam model (a :class:`~ringsuite.modal.result.ModalResult`, which
carries its model and its cut-off) it

1. runs the sweep (:func:`~ringsuite.dynamics.ring_sweep.run_ring_sweep`, RKN12);
2. analyses the free-end response relative to the clamp (Morlet scalogram and H1 against
   the mean clamp motion, :func:`~ringsuite.analysis.response_frequencies.analyse_signals`);
3. classifies every response frequency (``mode``, ``end_of_sweep``, ``edge``, ``other``,
   :func:`~ringsuite.analysis.response_frequencies.classify_response`) against the natural
   frequencies the sweep crossed, its swept band being the excitation's instantaneous
   frequency at the record's ends;
4. decimates the scalograms in time for storage (:meth:`AnalysedSweep.stored_scalograms`).

The result keeps the swept band and the sweep's rate with it, so a store written from it
holds what a figure needs (the report reads stores only).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ringsuite.analysis.response_frequencies import (
    ResponseFrequency,
    SignalAnalysis,
    analyse_signals,
    classify_response,
    swept_band,
)
from ringsuite.analysis.wavelet import Scalogram, decay_rate
from ringsuite.dynamics.base_excitation import ProgressHook, progress_phase
from ringsuite.dynamics.excitation import paper_sweep
from ringsuite.dynamics.ring_sweep import RingSweep, run_ring_sweep
from ringsuite.errors import RingsuiteError
from ringsuite.modal.result import ModalResult

#: Scalogram columns kept in a store (time decimation of the stored map only).
STORED_COLUMNS = 1000


@dataclass(frozen=True)
class AnalysedSweep:
    """A sweep of the ring, its analysis and its classified response frequencies.

    Attributes
    ----------
    sweep : RingSweep
        The run: the sampled free-end response (``sweep.result``), the modes it ran on.
    analysis : SignalAnalysis
        Scalograms and H1 of the free-end ``axial`` and ``radial`` relative response.
    response_frequencies : tuple of ResponseFrequency
        Tagged wavelet peaks in the band, ascending, each with its ``kind``
        (:data:`~ringsuite.analysis.response_frequencies.RESPONSE_KINDS`).
    excitation : ndarray, shape (N,)
        Mean clamp motion over the excited directions, the H1 input [m].
    swept_band_hz : (float, float)
        Instantaneous excitation frequency at the record's start and end [Hz].
    sweep_rate_hz_per_s : float or None
        Rate of a linear sweep [Hz/s] (None for another excitation).
    band_hz : (float, float)
        Analysis band [Hz].
    rate_hz : float
        Sample rate [Hz].
    duration_s : float
        Record length [s].
    """

    sweep: RingSweep
    analysis: SignalAnalysis
    response_frequencies: tuple
    excitation: np.ndarray
    swept_band_hz: tuple
    sweep_rate_hz_per_s: float | None
    band_hz: tuple
    rate_hz: float
    duration_s: float

    @property
    def natural_frequencies_hz(self) -> np.ndarray:
        """Clamped-free natural frequencies of the modes the sweep ran on [Hz]."""
        return self.sweep.natural_frequencies_hz

    def frequencies(self, kind: str | None = "mode") -> list[float]:
        """Response frequencies [Hz] of one ``kind`` (``None``: all of them)."""
        return [r.frequency_hz for r in self.response_frequencies
                if kind is None or r.kind == kind]

    def stored_scalograms(self, columns: int = STORED_COLUMNS) -> dict[str, Scalogram]:
        """The scalograms decimated in time to at most about ``columns`` columns."""
        out = {}
        for name, sc in self.analysis.scalograms.items():
            step = max(1, sc.t.size // columns)
            out[name] = replace(sc, t=sc.t[::step], magnitude=sc.magnitude[:, ::step])
        return out

    def decay_rates(self, columns: int = STORED_COLUMNS) -> dict[str, np.ndarray]:
        """Decay rate of |W| after each passage [1/s], per response, per natural frequency.

        For every natural frequency f_n inside the swept band of a linear sweep: the slope
        of ln|W| on the row of f_n of the stored scalogram (:meth:`stored_scalograms`,
        :func:`~ringsuite.analysis.wavelet.decay_rate`), fitted from when the sweep is
        4 σ_f past f_n to 3 σ_t before the record ends; a free vibration decays there at
        ζω_n. NaN where that window is shorter than 0.5 s or f_n was not crossed.
        """
        nat = np.asarray(self.natural_frequencies_hz, dtype=float)
        out = {}
        f0, rate, T = self.swept_band_hz[0], self.sweep_rate_hz_per_s, self.duration_s
        for name, sc in self.stored_scalograms(columns).items():
            rates = np.full(nat.size, np.nan)
            for i, fn in enumerate(nat):
                if rate is None or not self.swept_band_hz[0] < fn < self.swept_band_hz[1]:
                    continue
                n = sc.n_cycles
                sf, st = fn / n, n / (2 * np.pi * fn)
                t_from, t_to = float((fn + 4 * sf - f0) / rate), T - 3 * st
                if t_to - t_from >= 0.5:
                    rates[i] = decay_rate(sc, fn, t_from, t_to)[0]
            out[name] = rates
        return out

    def table(self) -> str:
        """The response frequencies as a text table (Table-5 style, with their kind)."""
        return response_table((r.frequency_hz, r.direction, r.magnitude, r.time_s, r.kind)
                              for r in self.response_frequencies)

    def summary(self) -> str:
        """One screen: what was swept, the natural frequencies crossed, the table."""
        lo, hi = self.swept_band_hz
        res = self.sweep.result
        nat = [f for f in self.natural_frequencies_hz if lo <= f <= hi]
        return "\n".join([
            f"sweep ({self.sweep.excite}): {lo:.2f} -> {hi:.2f} Hz in {self.duration_s:g} s, "
            f"sampled at {self.rate_hz:g} Hz, damping {res.damping.describe()}",
            "natural frequencies crossed: " + (", ".join(f"{f:.2f}" for f in nat) or "none")
            + " Hz", self.table(),
            f"integrator: RKN12 propagator, {res.nfev} forcing evaluations, {res.nsteps} "
            f"steps, {res.truncation.n_modes_kept} modes kept"])

    def __repr__(self) -> str:
        found = ", ".join(f"{r.frequency_hz:.2f} ({r.kind})" for r in self.response_frequencies)
        return (f"AnalysedSweep(excite={self.sweep.excite!r}, swept={self.swept_band_hz[0]:.2f}"
                f"-{self.swept_band_hz[1]:.2f} Hz, response_frequencies=[{found}] Hz)")

    def to_dict(self) -> dict:
        """JSON-ready summary (SI units): inputs, response frequencies, integrator."""
        res = self.sweep.result
        return {"excite": self.sweep.excite, "duration_s": self.duration_s,
                "rate_hz": self.rate_hz, "band_hz": list(self.band_hz),
                "swept_band_hz": list(self.swept_band_hz),
                "sweep_rate_hz_per_s": self.sweep_rate_hz_per_s,
                "damping": res.damping.describe(),
                "natural_frequencies_hz": [float(f) for f in self.natural_frequencies_hz],
                "response_frequencies": [r.to_dict() for r in self.response_frequencies],
                "integrator": res.summary()}


def run_sweep_pipeline(modes: ModalResult, excite: str = "both", *, duration: float = 10.0,
                       rate: float = 8000.0, band=(1.0, 100.0), excitation=None,
                       damping=None, truncation_window: float | None = None,
                       static_correction: bool = True,
                       progress: ProgressHook | None = None) -> AnalysedSweep:
    """Sweep the clamp of the ring whose clamped-free ``modes`` are given, and analyse it.

    Parameters
    ----------
    modes : ModalResult
        Clamped-free modes of a beam model (``solve_modes(model, cutoff_hz=...)``): they
        carry the model and the cut-off of the modal basis.
    excite : {'axial', 'radial', 'both'}
        Directions the clamp moves in.
    duration, rate : float
        Record length [s] and sample rate [Hz].
    band : (float, float)
        Analysis band [Hz] (default the paper's 1-100 Hz).
    excitation : object, optional
        Clamp motion with ``displacement/velocity/acceleration/instantaneous_frequency(t)``
        (default the paper's eq. 5 sweep).
    damping : ModalDamping or str, optional
        Modal damping (default undamped, the paper's model).
    truncation_window : float, optional
        Measure the modal-truncation error over this window [s].
    static_correction : bool
        Add the dropped modes' quasi-static response (default).
    progress : callable(str, float), optional
        Told each phase (the integration, the truncation check, the analysis) and the
        share of it done (:data:`~ringsuite.dynamics.base_excitation.ProgressHook`).
    """
    exc = paper_sweep() if excitation is None else excitation
    if not callable(getattr(exc, "instantaneous_frequency", None)):
        raise RingsuiteError("the sweep pipeline classifies against the swept band: the "
                             "excitation needs instantaneous_frequency(t) (a LinearSweep or "
                             "LogSweep has it); for another clamp motion use run_ring_sweep "
                             "and response_frequencies")
    sw = run_ring_sweep(modes, excite, exc, duration=duration, rate=rate,
                        truncation_window=truncation_window,
                        static_correction=static_correction, damping=damping,
                        progress=progress)
    res = sw.result
    z = np.sum([res.excitation[d] for d in res.excitation], axis=0) / len(res.excitation)
    rel = res.displacement_relative
    analyse = progress_phase(progress, "analysing the response (scalograms, H1)")
    analyse(0.0)
    analysis = analyse_signals({"axial": rel["axial"], "radial": rel["radial"]}, rate,
                               excitation=z, band=band, progress=analyse)
    swept, sweep_rate = swept_band(exc, duration)
    found = tuple(replace(r, kind=classify_response(r.frequency_hz, sw.natural_frequencies_hz,
                                                    swept, r.frequency_resolution_hz))
                  for r in analysis.response_frequencies)
    return AnalysedSweep(sweep=sw, analysis=analysis, response_frequencies=found,
                         excitation=z, swept_band_hz=swept, sweep_rate_hz_per_s=sweep_rate,
                         band_hz=analysis.band, rate_hz=float(rate), duration_s=float(duration))


__all__ = ["STORED_COLUMNS", "AnalysedSweep", "ResponseFrequency", "run_sweep_pipeline",
           "swept_band"]


def response_table(rows) -> str:
    """Response frequencies as a text table (Table-5 style): ``rows`` of (frequency [Hz],
    direction, wavelet magnitude |W| [m], time [s], kind); |W| is printed in mm."""
    lines = [f"{'#':>3}  {'f [Hz]':>8}  {'direction':<9}  {'|W| [mm]':>10}  "
             f"{'t [s]':>6}  kind"]
    for i, (f, direction, w, t, kind) in enumerate(rows, 1):
        lines.append(f"{i:>3}  {f:>8.2f}  {direction:<9}  {w * 1e3:>10.3e}  {t:>6.2f}  {kind}")
    return "\n".join(lines)
