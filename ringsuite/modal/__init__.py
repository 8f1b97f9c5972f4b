"""modal: the one eigensolver and the one modal result, for beam, solid and sweep.

``solve`` (K φ = ω² M φ, dense or sparse, by number or cut-off, rigid-body rule),
``result`` (:class:`~ringsuite.modal.result.ModalResult`), ``fractions`` (kinetic
shares of the centroid line), ``mac`` (modal assurance criterion).
"""
