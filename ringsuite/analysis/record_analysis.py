"""The analysis of a measured record in one call: response frequencies, H1, f and ζ.

:func:`analyse_record` runs what ``ringsuite analyse`` runs on a record's columns: the
wavelet response frequencies and H1
(:func:`~ringsuite.analysis.response_frequencies.analyse_signals`), then the modal
identification (:func:`~ringsuite.analysis.modal_identification.identify_modes`: LSCF on
H1 with a stability diagram; output-only without an excitation).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ringsuite.analysis.modal_identification import ModalIdentification, identify_modes
from ringsuite.analysis.response_frequencies import SignalAnalysis, analyse_signals
from ringsuite.errors import RingsuiteError, checked_call


@dataclass(frozen=True)
class RecordAnalysis:
    """What a record says.

    Attributes
    ----------
    signals : SignalAnalysis
        Scalograms, H1 and the wavelet response frequencies [Hz] in the band.
    identification : ModalIdentification or None
        Identified modes (frequency [Hz], damping ratio ζ [-], direction), None when not
        asked for.
    """

    signals: SignalAnalysis
    identification: ModalIdentification | None

    @property
    def modes(self) -> list:
        """The identified modes (``IdentifiedMode``: frequency, damping ratio, direction)."""
        return [] if self.identification is None else list(self.identification.modes)

    def table(self) -> str:
        """The identified modes (f, ζ, direction) and the wavelet peaks, as text."""
        lines = [f"{'#':>3}  {'f [Hz]':>9}  {'zeta [%]':>8}  direction"]
        lines += [f"{i:>3}  {m.frequency_hz:>9.3f}  {100 * m.damping_ratio:>8.3f}  {m.direction}"
                  for i, m in enumerate(self.modes, 1)]
        lines.append("wavelet response frequencies: " + ", ".join(
            f"{r.frequency_hz:.2f} ({r.direction})" for r in self.signals.response_frequencies)
            + " Hz")
        return "\n".join(lines)

    summary = table

    def __repr__(self) -> str:
        modes = ", ".join(f"{m.frequency_hz:.2f} Hz/ζ={m.damping_ratio:.4f}" for m in self.modes)
        peaks = ", ".join(f"{r.frequency_hz:.2f}" for r in self.signals.response_frequencies)
        return f"RecordAnalysis(modes=[{modes}], response_frequencies_hz=[{peaks}])"

    def to_dict(self) -> dict:
        """JSON-ready (SI): ``response_frequencies``, ``h1_peaks``, ``modes``, ``band_hz``."""
        return {"band_hz": list(self.signals.band), "sample_rate_hz": self.signals.sample_rate,
                "response_frequencies": [r.to_dict() for r in self.signals.response_frequencies],
                "h1_peaks": {k: [{"frequency_hz": p.frequency_hz, "magnitude": p.magnitude,
                                  "coherence": p.coherence} for p in v]
                             for k, v in self.signals.frf_peaks.items()},
                "modes": [m.to_dict() for m in self.modes]}


@checked_call
def analyse_record(responses: Mapping[str, np.ndarray], sample_rate: float, excitation=None,
                   band=(1.0, 100.0), *, identify: bool = True, **identify_options
                   ) -> RecordAnalysis:
    """Response frequencies, H1 and (``identify``) the modes' f and ζ of a record.

    Parameters
    ----------
    responses : dict[str, ndarray]
        Response records (same length and sampling), e.g. ``{"axial": x}`` (a
        :class:`~ringsuite.analysis.records.Record`'s ``columns``).
    sample_rate : float
        Sample rate [Hz].
    excitation : ndarray, optional
        The excitation record (H1, input/output identification).
    band : (float, float)
        Band [Hz].
    identify : bool
        Run the modal identification (default).
    **identify_options
        Keywords of :func:`~ringsuite.analysis.modal_identification.identify_modes`
        (``max_order``, ``nperseg``, ...).
    """
    unused = sorted(set(identify_options) - {"nperseg"}) if not identify else []
    if unused:      # never read without the identification: refused, not ignored
        raise RingsuiteError(f"analyse_record: {', '.join(unused)} belong(s) to the modal "
                             "identification; with identify=False leave them out")
    signals = analyse_signals(responses, sample_rate, excitation=excitation, band=band,
                              nperseg=identify_options.get("nperseg"))
    ident = (identify_modes(responses, sample_rate, excitation=excitation, band=band,
                            **identify_options) if identify else None)
    return RecordAnalysis(signals, ident)
