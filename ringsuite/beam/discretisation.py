"""What every beam discretisation hands to the model builder.

A discretisation turns the per-unit-length energies of
:mod:`ringsuite.beam.strain_operators` into matrices over its DOF vector ``q`` and
knows how to evaluate each field (and its arc-length derivatives) from ``q``.
Two exist: :mod:`ringsuite.beam.fd` (energy-consistent central finite
differences, second order) and :mod:`ringsuite.beam.hermite` (Hermite finite
elements, cubic or quintic).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

DISCRETISATIONS: tuple[str, ...] = ("fd", "hermite3", "hermite5")


@dataclass(frozen=True)
class Discretisation:
    """Full (unconstrained) matrices of one discretisation.

    Attributes
    ----------
    K, M : scipy.sparse.csr_matrix
        Stiffness and mass matrices over ``q`` (SI per DOF).
    K_parts : dict
        The strain-energy parts of K (keys of
        :data:`ringsuite.beam.strain_operators.STIFFNESS_PARTS`); they sum to K.
    name : str
        ``fd``, ``hermite3`` or ``hermite5``.
    nodes : ndarray
        Arc-length positions of the grid points [m].
    periodic : bool
        True for the closed ring (the last point wraps to the first).
    evaluate : callable
        ``evaluate(s, field, order) -> sparse (len(s), ndof)`` operator giving
        the ``order``-th arc-length derivative of ``field`` at ``s`` [m]
        (order 0 anywhere; orders 1-2 at any s for Hermite, at nodes for FD).
    interpolate : callable
        ``interpolate(fields) -> q``: DOF vector of given smooth fields,
        ``fields[name](s, order)`` returning the ``order``-th derivative.
    clamp_slopes_builtin : bool
        True when the zero slopes of a clamp at s = 0 are part of the
        stencils (finite differences); the model then constrains only the
        clamp's translations and twist.
    """

    K: sp.csr_matrix
    M: sp.csr_matrix
    K_parts: dict
    name: str
    nodes: np.ndarray
    periodic: bool
    evaluate: Callable[[np.ndarray, str, int], sp.csr_matrix]
    interpolate: Callable[[dict], np.ndarray]
    clamp_slopes_builtin: bool = False

    @property
    def ndof(self) -> int:
        """Number of DOFs of the unconstrained discretisation."""
        return self.K.shape[0]
