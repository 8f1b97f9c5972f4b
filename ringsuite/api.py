"""The front door: the notebook path through ringsuite, one import away.

    >>> import ringsuite as rs
    >>> ring = rs.Ring.from_section(rs.load_section("paper_table3"), "44.5mm", "11.8mm",
    ...                             radius_is="outer")
    >>> modes = rs.beam_modes(ring, "clamped-free", cutoff_hz=2000.0)
    >>> rs.sweep(modes).frequencies("mode")          # doctest: +SKIP

Everything here is a re-export of the room that owns it, or a wrapper of a few lines
that calls it (the beam's modes are :func:`~ringsuite.beam.model.build_model` then
:func:`~ringsuite.beam.modes.solve_modes`). ``import ringsuite`` stays cheap: the names
below load on first use (``ringsuite.__getattr__``).

* sections: :func:`load_section` (a drawing or a shipped name), :func:`section_properties`,
  :func:`library_names`, :class:`Section`, :class:`SectionProperties`;
* the ring: :class:`Ring` (``Ring.from_section``, lengths as SI numbers or ``"44.5mm"``,
  material by name), :class:`BeamSection`, :class:`Material`, :func:`material`;
* modes, beam and solid in one shape of call and result: :func:`beam_modes`,
  :func:`solid_modes` (both ``(ring, bc, n_modes=8, ...)`` to a
  :class:`~ringsuite.modal.result.ModalResult`), :func:`compare_beam_solid`;
* the sweep: :func:`sweep` (from a clamped-free beam ``ModalResult`` alone: the one
  pipeline, its response frequencies classified), :func:`paper_sweep`;
* records: :func:`read_record`, :func:`analyse_record` (wavelet, H1, f and ζ);
* studies: :func:`run_study`, :func:`open_study`.
"""

from __future__ import annotations

from ringsuite.analysis.beam_vs_solid import compare_beam_solid
from ringsuite.analysis.record_analysis import RecordAnalysis, analyse_record
from ringsuite.analysis.records import read_record
from ringsuite.analysis.sweep_pipeline import AnalysedSweep
from ringsuite.analysis.sweep_pipeline import run_sweep_pipeline as sweep
from ringsuite.beam.model import build_model
from ringsuite.beam.modes import solve_modes
from ringsuite.dynamics.excitation import LinearSweep, paper_sweep
from ringsuite.errors import RingsuiteError
from ringsuite.materials import Material
from ringsuite.materials import material_from as material
from ringsuite.modal.result import ModalResult
from ringsuite.ring import BeamSection, Ring
from ringsuite.section import (
    Section,
    SectionProperties,
    library_names,
    library_section,
    load_section,
    section_properties,
)
from ringsuite.solid.modes import solid_modes
from ringsuite.study.runner import run_study
from ringsuite.study.store import open_study

#: Elastic modes asked for when no number and no cut-off is given, beam and solid alike.
DEFAULT_MODES = 8


def beam_modes(ring: Ring, bc: str = "free-free", n_modes: int | None = None, *,
               cutoff_hz: float | None = None, **model_options) -> ModalResult:
    """Lowest elastic modes of the beam model of ``ring`` (the call shape of :func:`solid_modes`).

    Parameters
    ----------
    ring : Ring
        The ring (:meth:`Ring.from_section`).
    bc : {'free-free', 'clamped-free', 'closed'}
        Boundary condition.
    n_modes : int, optional
        Elastic modes wanted (default :data:`DEFAULT_MODES`, as the solid); or give
        ``cutoff_hz`` [Hz] for every mode below it (what a sweep needs).
    **model_options
        Keywords of :func:`~ringsuite.beam.model.build_model` (``formulation``,
        ``discretisation``, ``n``, ``shear``, ``clamp_springs``, ``clamp_arc``, ...).

    Returns
    -------
    ModalResult
        ``model = "beam"``; ``extras.model`` is the :class:`~ringsuite.beam.model.BeamModel`.
    """
    if n_modes is None and cutoff_hz is None:
        n_modes = DEFAULT_MODES
    return solve_modes(build_model(ring, bc, **model_options), n_modes, cutoff_hz=cutoff_hz)


__all__ = [
    "DEFAULT_MODES",
    "AnalysedSweep",
    "BeamSection",
    "LinearSweep",
    "Material",
    "ModalResult",
    "RecordAnalysis",
    "Ring",
    "RingsuiteError",
    "Section",
    "SectionProperties",
    "analyse_record",
    "beam_modes",
    "build_model",
    "compare_beam_solid",
    "library_names",
    "library_section",
    "load_section",
    "material",
    "open_study",
    "paper_sweep",
    "read_record",
    "run_study",
    "section_properties",
    "solid_modes",
    "solve_modes",
    "sweep",
]
