"""Analysis room: what a response record says, and how two models compare.

* :mod:`~ringsuite.analysis.records` -- measured time records (CSV, HDF5) read into SI;
* :mod:`~ringsuite.analysis.wavelet` -- the Morlet scalogram and its spectral peaks;
* :mod:`~ringsuite.analysis.frf` -- H1 estimates and coherence;
* :mod:`~ringsuite.analysis.response_frequencies` -- response frequencies of a sweep,
  tagged by direction (the paper's Table 5 list);
* :mod:`~ringsuite.analysis.beam_vs_solid` -- the beam's modes paired with the solid's
  by MAC on the centroid line.
"""
