"""ringsuite: coupled elastodynamics of piston compression rings.

The front door, for notebooks (:mod:`ringsuite.api`, loaded on first use)::

    import ringsuite as rs
    ring = rs.Ring.from_section(rs.load_section("paper_table3"), "44.5mm", "11.8mm",
                                radius_is="outer")
    modes = rs.beam_modes(ring, "clamped-free", cutoff_hz=2000)   # or rs.solid_modes(ring, ...)
    rs.sweep(modes).frequencies("mode")                           # the paper's sweep, tagged

Data flow (see ``docs/architecture.md`` and the README)::

    drawing -> Section -> Ring(section, material, radius, gap) -> Model(M, K, dofs, bc)
                                                               -> modes (modal.solve -> ModalResult)
                                                               -> sweep (RKN12) -> wavelet

All quantities inside the library are SI (m, kg, s, N, Pa, rad).
"""

import importlib

from ringsuite.errors import RingsuiteError
from ringsuite.materials import PAPER_MATERIAL, Material

__version__ = "0.1.0"

#: Names of the front door, :mod:`ringsuite.api`, imported on first use (the command
#: line and the study kinds do not pay for them, nor do their cache keys depend on them).
API_NAMES = (
    "DEFAULT_MODES", "AnalysedSweep", "BeamSection", "Bore", "BoreProfile",
    "ConformabilityLimits", "ContourFit", "ConvergedModes", "FreeShape", "FreeShapeDesign",
    "InstalledRing",
    "Installation", "LinearSweep", "MemoryBudget", "ModalResult", "PressurePattern",
    "RecordAnalysis", "Ring", "Section", "SectionProperties", "analyse_record", "beam_modes",
    "build_model", "compare_beam_solid", "compare_in_bore", "converged_modes",
    "conformability", "design_free_shape", "in_bore_modes",
    "install", "library_names", "library_section", "load_section", "material", "material_names",
    "open_study",
    "paper_sweep", "pressure_pattern", "read_bore_profile", "read_free_shape", "read_record",
    "run_study", "section_properties", "solid_modes", "solve_modes", "sweep",
    "write_report",
)

__all__ = ["PAPER_MATERIAL", "Material", "RingsuiteError", "__version__", *API_NAMES]


def __getattr__(name: str):
    if name in API_NAMES:
        return getattr(importlib.import_module("ringsuite.api"), name)
    raise AttributeError(f"module 'ringsuite' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(API_NAMES))
