"""Analysis room: what a response record says, and how two models compare.

* :mod:`~ringsuite.analysis.records` -- measured time records (CSV, HDF5) read into SI;
* :mod:`~ringsuite.analysis.wavelet` -- the Morlet scalogram and its spectral peaks;
* :mod:`~ringsuite.analysis.frf` -- H1 estimates and coherence;
* :mod:`~ringsuite.analysis.response_frequencies` -- response frequencies of a sweep,
  tagged by direction (the paper's Table 5 list);
* :mod:`~ringsuite.analysis.beam_vs_solid` -- the beam's modes paired with the solid's
  by MAC on the centroid line.
"""

from ringsuite._exports import lazy_exports

#: Public names, re-exported flat (``from ringsuite.analysis import ...``), loaded on first use.
EXPORTS = {
    "Scalogram": "wavelet",
    "scalogram": "wavelet",
    "find_spectral_peaks": "wavelet",
    "FRF": "frf",
    "h1_estimate": "frf",
    "ResponseFrequency": "response_frequencies",
    "SignalAnalysis": "response_frequencies",
    "analyse_signals": "response_frequencies",
    "response_frequencies": "response_frequencies",
    "classify_response": "response_frequencies",
    "AnalysedSweep": "sweep_pipeline",
    "run_sweep_pipeline": "sweep_pipeline",
    "RecordAnalysis": "record_analysis",
    "analyse_record": "record_analysis",
    "Record": "records",
    "read_record": "records",
    "ModalIdentification": "modal_identification",
    "identify_modes": "modal_identification",
    "ModePairs": "beam_vs_solid",
    "compare_beam_solid": "beam_vs_solid",
}

__getattr__, __dir__, __all__ = lazy_exports(__name__, EXPORTS)
