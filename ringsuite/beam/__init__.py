"""Beam room: the ring as a curved (or the paper's straight) beam, assembled into M and K.

* :mod:`~ringsuite.beam.strain_operators` -- the strain measures of each formulation
  (curved: ε = v' + u/R, κ_ip = u'' − v'/R, κ_op = w'' − φ/R, τ = φ' + w'/R; the
  paper's eqs. 1–4), the section stiffness C and the inertia m;
* :mod:`~ringsuite.beam.discretisation` -- what every discretisation provides;
  :mod:`~ringsuite.beam.hermite` (cubic/quintic Hermite elements) and
  :mod:`~ringsuite.beam.fd` (energy-consistent finite differences, the paper's method);
* :mod:`~ringsuite.beam.model` -- :func:`~ringsuite.beam.model.build_model`: a
  :class:`~ringsuite.ring.Ring` and a boundary condition into ``BeamModel(M, K, T, ...)``;
* :mod:`~ringsuite.beam.euler` -- closed-form Euler–Bernoulli frequencies of a straight
  beam (the paper's "Euler ring model");
* :mod:`~ringsuite.beam.convergence` -- error and cost against grid size.

The modes of a model come from :mod:`ringsuite.modal`. Derivation: ``docs/beam_models.md``.
"""

from ringsuite._exports import lazy_exports

#: Public names, re-exported flat (``from ringsuite.beam import ...``), loaded on first use.
EXPORTS = {
    "BeamModel": "model",
    "build_model": "model",
    "DEFAULT_DISCRETISATION": "model",
    "BeamExtras": "modes",
    "solve_modes": "modes",
    "sample_shapes": "modes",
    "beam_centroid_line": "modes",
    "bending_frequencies": "euler",
    "length_for_frequency": "euler",
    "convergence_table": "convergence",
    "converged_mode_count": "convergence",
    "clamp_model_kwargs": "clamp",
    "beam_coefficients": "strain_operators",
}

__getattr__, __dir__, __all__ = lazy_exports(__name__, EXPORTS)
