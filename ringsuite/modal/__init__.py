"""modal: the one eigensolver and the one modal result, for beam, solid and sweep.

``solve`` (K φ = ω² M φ, dense or sparse, by number or cut-off, rigid-body rule),
``result`` (:class:`~ringsuite.modal.result.ModalResult`), ``signs`` (a fixed sign and
degenerate basis for every mode), ``fractions`` (kinetic
shares of the centroid line), ``mac`` (modal assurance criterion).
"""

from ringsuite._exports import lazy_exports

#: Public names, re-exported flat (``from ringsuite.modal import ...``), loaded on first use.
EXPORTS = {
    "Eigenpairs": "solve",
    "solve_eigenproblem": "solve",
    "ModalResult": "result",
    "KINDS": "result",
    "CentroidLine": "fractions",
    "FRACTION_KEYS": "fractions",
    "mac": "mac",
}

__getattr__, __dir__, __all__ = lazy_exports(__name__, EXPORTS)
