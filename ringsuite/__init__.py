"""ringsuite: coupled elastodynamics of piston compression rings.

Data flow (see ``docs/`` and the README)::

    drawing -> Section -> Ring(section, material, radius, gap) -> Model(M, K, dofs, bc)
                                                               -> modes (modal.solve -> ModalResult)
                                                               -> sweep (RKN12) -> wavelet

All quantities inside the library are SI (m, kg, s, N, Pa, rad).
"""

from ringsuite.errors import RingsuiteError
from ringsuite.materials import PAPER_MATERIAL, Material

__version__ = "0.1.0"

__all__ = ["PAPER_MATERIAL", "Material", "RingsuiteError", "__version__"]
