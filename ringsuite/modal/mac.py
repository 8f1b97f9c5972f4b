"""Modal assurance criterion: how alike two sets of sampled mode shapes are, mode by mode
or (degenerate sets, such as a closed ring's cos nθ / sin nθ pairs) subspace by subspace."""

from __future__ import annotations

import itertools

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


#: Relative spread of frequencies below which modes count as one degenerate group (the
#: closed ring's cos nθ / sin nθ pairs come out equal to the eigensolver's tolerance,
#: ~1e-8; distinct modes of the ring lie far further apart).
DEGENERATE_RTOL = 1e-6


def degenerate_groups(frequencies: np.ndarray, rtol: float = DEGENERATE_RTOL) -> list:
    """Indices of ascending ``frequencies`` grouped into degenerate sets.

    Consecutive frequencies closer than ``rtol`` times their size join one group; a
    simple mode is a group of one.

    Returns
    -------
    list of ndarray
        The groups in order, each the ascending indices of its modes.
    """
    f = np.asarray(frequencies, dtype=float).ravel()
    if f.size == 0:
        return []
    close = np.abs(np.diff(f)) <= rtol * np.maximum(np.abs(f[1:]), np.abs(f[:-1]))
    starts = np.concatenate([[0], np.flatnonzero(~close) + 1, [f.size]])
    return [np.arange(a, b) for a, b in itertools.pairwise(starts)]


def subspace_mac(a: np.ndarray, b: np.ndarray, groups: list) -> np.ndarray:
    """Share of each shape of ``a`` in the span of each group of shapes of ``b``.

    ``|P_G a|² / |a|²`` with P_G the orthogonal projector onto the span of the shapes of
    ``b`` in group G (the rows of ``b`` listed in it): the MAC of a degenerate set, which
    does not depend on the basis an eigensolver happened to return for it. A group of one
    gives the ordinary :func:`mac`.

    Parameters
    ----------
    a, b : ndarray, shape (ka, ...) and (kb, ...)
        Shapes sampled at the same points, as for :func:`mac`.
    groups : list of sequences of int
        Row indices of ``b``, e.g. :func:`degenerate_groups` of its frequencies.

    Returns
    -------
    ndarray, shape (ka, len(groups))
        In [0, 1].
    """
    A, B = (np.atleast_2d(np.asarray(x, dtype=float)) for x in (a, b))
    A, B = A.reshape(A.shape[0], -1), B.reshape(B.shape[0], -1)
    if A.shape[1] != B.shape[1]:
        raise RingsuiteError("MAC needs both mode sets sampled at the same points")
    norm_a = np.einsum("ij,ij->i", A, A)
    if np.any(norm_a == 0):
        raise RingsuiteError("MAC of a zero shape is undefined")
    out = np.empty((A.shape[0], len(groups)))
    for j, g in enumerate(groups):
        q, r = np.linalg.qr(B[np.asarray(g, dtype=int)].T)
        if np.any(np.abs(np.diag(r)) == 0):
            raise RingsuiteError("MAC of a zero (or dependent) shape set is undefined")
        out[:, j] = np.sum((A @ q) ** 2, axis=1) / norm_a
    return out
