"""A fixed sign (and, for a degenerate set, a fixed basis) for every mode shape.

An eigenvector is determined up to its sign, and the modes of a degenerate set (a closed
ring's cos nθ / sin nθ pairs, the rigid-body modes) up to an orthogonal rotation within
their span. Which one an eigensolver returns depends on the LAPACK or ARPACK path, so on
the machine: a figure of mode shapes drawn from the raw vectors flips from one machine to
the next (docs/reproducibility.md, "Figures across machines").

The convention, applied once where modes are made (:func:`ringsuite.modal.solve.
solve_eigenproblem`): with W a fixed n × m matrix of pseudo-random signs ±1
(:func:`ringsuite.reproducibility.signs.fixed_signs`, the same bits on every machine), the modes Φ
(n × m) of one set are replaced by Φ Q, Q orthogonal, such that Wᵀ Φ Q is lower
triangular with a positive diagonal. For a simple mode that is "wᵀφ > 0". The result
depends only on the span of the set, not on the basis the solver returned, and Q is
orthogonal, so the shapes stay mass-normalised and mutually M-orthogonal.

Why not "largest entry positive": a symmetric or antisymmetric mode of a ring has equal
largest entries at its two tips, and round-off picks one. A generic W has no such ties:
wᵀφ is of the order of ‖φ‖ for every mode, and comes within the round-off of φ (≈ 1e-12
relative) of zero with a probability of that order.
"""

from __future__ import annotations

import numpy as np

from ringsuite.modal.mac import degenerate_groups
from ringsuite.reproducibility.signs import fixed_signs

__all__ = ["canonical_modes", "mode_sets", "reference_weights"]

#: Key of the reference weights' signs (:func:`ringsuite.reproducibility.signs.fixed_signs`).
WEIGHTS_KEY = "modal.signs"


def reference_weights(n: int, m: int) -> np.ndarray:
    """The fixed n × m matrix W of signs ±1 the modes are oriented against (column j
    depends on n and j only)."""
    return np.stack([_weight(n, j) for j in range(m)], axis=1)


def _weight(n: int, j: int) -> np.ndarray:
    """Column j of :func:`reference_weights` (n signs ±1)."""
    return fixed_signs(f"{WEIGHTS_KEY}.{j}", n)


def mode_sets(frequencies_hz: np.ndarray, rigid_modes: int) -> list[np.ndarray]:
    """The sets whose span is all a solve determines: the ``rigid_modes`` lowest as one set
    (their frequencies are round-off around 0), then the elastic ones grouped by
    :func:`ringsuite.modal.mac.degenerate_groups` (relative spread below 1e-6)."""
    r = int(rigid_modes)
    sets = [np.arange(r)] if r else []
    return sets + [g + r for g in degenerate_groups(np.asarray(frequencies_hz)[r:])]


def canonical_modes(X: np.ndarray, sets: list[np.ndarray]) -> np.ndarray:
    """The columns of ``X`` (n × k float, one mode a column) with each set rotated to its
    canonical basis (module docstring), in place (a solid's k modes of 10⁶ DOF are not
    copied; one set's columns are); returns ``X``."""
    if X.size == 0 or not sets:
        return X
    n = X.shape[0]
    weights: list[np.ndarray] = []       # W's columns, as int8: n bytes each, made once
    for s in sets:
        while len(weights) < len(s):
            weights.append(_weight(n, len(weights)).astype(np.int8))
        Xs = X[:, s]
        A = np.stack([w.astype(float) @ Xs for w in weights[:len(s)]])   # (m, m) = Wᵀ Xs
        Q, R = np.linalg.qr(A.T)                   # A Q = Rᵀ, lower triangular
        d = np.sign(np.diag(R))
        d[d == 0] = 1.0
        X[:, s] = Xs @ (Q * d)
    return X
