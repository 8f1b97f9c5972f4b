"""Modal assurance criterion: how alike two sets of sampled mode shapes are."""

from __future__ import annotations

import numpy as np

from ringsuite.errors import RingsuiteError


def mac(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Modal assurance criterion between two sets of sampled shapes.

    Parameters
    ----------
    a, b : ndarray, shape (ka, ...) and (kb, ...), or 1-D
        Mode shapes, one per row, sampled at the same points (any trailing
        shape; flattened). A 1-D array is one shape. Scale rotations to lengths
        first (e.g. φ·R) if they are mixed with displacements.

    Returns
    -------
    ndarray, shape (ka, kb)
        ``|aᵢ·bⱼ|² / (|aᵢ|² |bⱼ|²)`` in [0, 1].
    """
    A, B = (np.atleast_2d(np.asarray(x, dtype=float)) for x in (a, b))
    A, B = A.reshape(A.shape[0], -1), B.reshape(B.shape[0], -1)
    if A.shape[1] != B.shape[1]:
        raise RingsuiteError("MAC needs both mode sets sampled at the same points")
    num = np.abs(A @ B.T) ** 2
    den = np.outer(np.einsum("ij,ij->i", A, A), np.einsum("ij,ij->i", B, B))
    if np.any(den == 0):
        raise RingsuiteError("MAC of a zero shape is undefined")
    return num / den
