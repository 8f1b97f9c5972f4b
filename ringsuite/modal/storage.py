"""The matrix forms the one eigensolver takes, and the index work on them.

The 3D solid's matrices are the large ones: K has 400–1 000 entries per row and is
symmetric, its consistent mass repeats one scalar node mass on each displacement
component. :func:`ringsuite.modal.solve.solve_eigenproblem` therefore accepts K as one
triangle (an upper triangle in CSR has the arrays of the lower one in CSC, which
CHOLMOD reads, so it is taken without a copy), M as :class:`KroneckerMass`, and may
form K − σM in K's own arrays. The functions here do that index work on CSC lower
triangles, a column chunk at a time, so that no index array wider than the matrix's
own is ever made (docs/solid_fea.md measures what it saves).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ringsuite.errors import RingsuiteError

__all__ = ["K_TRIANGLES", "KroneckerMass", "add_into", "check_lower", "full_from_lower",
           "lower", "lower_csc", "permuted_lower", "shifted_lower"]


@dataclass(frozen=True)
class KroneckerMass:
    """A mass matrix M = M_s ⊗ I_b held by its scalar part (the 3D solid's node mass).

    The solid's consistent mass couples equal components of two nodes only, with the
    scalar ∫ ρ N_a N_b dV, so the full matrix repeats M_s on each of the b components;
    holding M_s alone stores a third of the entries (b = 3). The eigensolver applies it
    as ``M @ X`` without forming the full matrix.

    Attributes
    ----------
    scalar : scipy.sparse.csr_matrix, shape (m, m)
        Symmetric scalar (node) mass M_s [kg], or (``upper``) its upper triangle,
        diagonal included.
    block : int
        Components per node b [-]: DOF b·a + i is component i of node a.
    upper : bool
        ``scalar`` holds M_s's upper triangle only, standing for the symmetric M_s (half
        its entries: the two-level solve's; docs/solid_fea.md); products apply
        U + Uᵀ − diag.
    """

    scalar: sp.csr_matrix
    block: int = 3
    upper: bool = False

    def symmetric_scalar(self) -> sp.csr_matrix:
        """M_s itself, both triangles (a copy when ``upper``)."""
        if not self.upper:
            return self.scalar
        U = sp.csr_matrix(self.scalar)
        return (U + sp.triu(U, 1).T).tocsr()

    def station_block(self, start: int, stop: int) -> KroneckerMass:
        """The diagonal block of nodes ``start``..``stop`` − 1, of the same form."""
        return KroneckerMass(self.scalar[start:stop, start:stop], self.block, self.upper)

    @property
    def shape(self) -> tuple[int, int]:
        """(n, n) of the full matrix, n = b·m."""
        n = self.scalar.shape[0] * self.block
        return (n, n)

    @property
    def dtype(self) -> np.dtype:
        """The entries' type (float)."""
        return np.dtype(float)

    def __matmul__(self, X: np.ndarray) -> np.ndarray:
        """M X for a vector (n,) or a stack of columns (n, k)."""
        X = np.asarray(X, dtype=float)
        m = self.scalar.shape[0]
        Xs = X.reshape(m, -1)
        Y = self.scalar @ Xs
        if self.upper:
            Y += self.scalar.T @ Xs
            Y -= self.scalar.diagonal()[:, None] * Xs
        return Y.reshape(X.shape)

    def diagonal(self) -> np.ndarray:
        """diag(M) (n,) [kg]."""
        return np.repeat(self.scalar.diagonal(), self.block)

    def tocsr(self) -> sp.csr_matrix:
        """The full matrix M_s ⊗ I_b (a copy of three times the entries)."""
        return sp.kron(self.symmetric_scalar(), sp.identity(self.block), format="csr")

    def toarray(self) -> np.ndarray:
        """The full matrix, dense."""
        return self.tocsr().toarray()

    def lower_csc(self) -> sp.csc_matrix:
        """The lower triangle (diagonal included) of the full matrix, CSC, sorted."""
        L = self.scalar.T if self.upper else sp.tril(self.scalar)
        A = sp.kron(L, sp.identity(self.block), format="csc")
        A.sort_indices()
        return A


#: Forms of K :func:`solve_eigenproblem` takes: the whole symmetric matrix or one triangle.
K_TRIANGLES = ("full", "lower", "upper")


def lower_csc(K, triangle: str) -> sp.csc_matrix:
    """The lower triangle, as CSC, of the symmetric matrix a triangle ``K`` stands for.

    An upper triangle in CSR has the arrays of the lower triangle in CSC (the transpose
    of a symmetric matrix is itself): it is read as such without a copy, as is a lower
    triangle in CSC; the two other layouts are converted (a copy).
    """
    if triangle == "upper":
        if K.format == "csr":
            return sp.csc_matrix((K.data, K.indices, K.indptr), shape=K.shape)
        return K.T.tocsc()
    if K.format == "csc":  # a new object on the same arrays
        return sp.csc_matrix((K.data, K.indices, K.indptr), shape=K.shape)
    return K.tocsc()


def check_lower(A: sp.csc_matrix, name: str, chunk: int = 2**22) -> None:
    """Every entry of the CSC matrix ``A`` on or below the diagonal (in column chunks)."""
    n = A.shape[1]
    c0 = 0
    while c0 < n:
        c1 = _chunk_end(A.indptr, c0, chunk)
        cols = np.repeat(np.arange(c0, c1, dtype=A.indices.dtype),
                         np.diff(A.indptr[c0:c1 + 1]))
        if np.any(A.indices[A.indptr[c0]:A.indptr[c1]] < cols):
            raise RingsuiteError(f"{name} was given as one triangle but has entries in the "
                                 "other")
        c0 = c1


def _chunk_end(indptr: np.ndarray, c0: int, chunk: int) -> int:
    """End column c1 > c0 of a chunk of at most ``chunk`` entries (or one column)."""
    c1 = int(np.searchsorted(indptr, indptr[c0] + chunk, side="right")) - 1
    return min(max(c1, c0 + 1), len(indptr) - 1)


def full_from_lower(A: sp.csc_matrix) -> sp.csc_matrix:
    """The symmetric matrix A + tril(A, −1)ᵀ of a lower triangle A, CSC, sorted."""
    F = (A + sp.tril(A, -1).T).tocsc()
    F.sort_indices()
    return F


def lower(A: sp.csc_matrix) -> sp.csc_matrix:
    """The lower triangle (diagonal included) of a CSC matrix.

    Index work in the matrix's own (int32) index type: a matrix of 5·10⁷ entries needs
    no int64 array of that length.
    """
    n = A.shape[1]
    idx = A.indices.dtype
    col = np.repeat(np.arange(n, dtype=idx), np.diff(A.indptr))
    keep = A.indices >= col
    upper = np.bincount(col[~keep], minlength=n).astype(A.indptr.dtype)  # dropped per column
    del col
    indptr = A.indptr - np.concatenate([[0], np.cumsum(upper)]).astype(A.indptr.dtype)
    return sp.csc_matrix((A.data[keep], A.indices[keep], indptr), shape=A.shape)


def add_into(A: sp.csc_matrix, B: sp.csc_matrix, alpha: float, chunk: int = 2**22) -> bool:
    """A += α B in A's own arrays when B's pattern lies inside A's; else False, A untouched.

    Both CSC with sorted indices and no duplicates. B's entries are located in A's
    columns by a sorted search, column chunk by column chunk (index work of at most
    ``chunk`` entries at a time), before anything is written.
    """
    n_rows, n = A.shape
    pos = np.empty(B.nnz, dtype=np.int64)
    c0 = 0
    while c0 < n:
        c1 = _chunk_end(A.indptr, c0, chunk)
        a0, a1, b0, b1 = A.indptr[c0], A.indptr[c1], B.indptr[c0], B.indptr[c1]
        local = np.arange(c1 - c0, dtype=np.int64) * n_rows
        ka = np.repeat(local, np.diff(A.indptr[c0:c1 + 1])) + A.indices[a0:a1]
        kb = np.repeat(local, np.diff(B.indptr[c0:c1 + 1])) + B.indices[b0:b1]
        p = np.searchsorted(ka, kb)
        if p.size and (p[-1] >= ka.size or np.any(ka[np.minimum(p, ka.size - 1)] != kb)):
            return False
        pos[b0:b1] = a0 + p
        c0 = c1
    A.data[pos] += alpha * B.data
    return True


def release_arrays(A) -> None:
    """Turn the CSR/CSC matrix ``A`` into an all-zero matrix of its shape, in place.

    What ``overwrite_k`` leaves of a caller's K (and of a two-level coarse K) once its
    arrays are taken over: the caller's object no longer keeps them alive, and is a valid
    (zero) matrix.
    """
    A.data = np.empty(0)
    A.indices = np.empty(0, dtype=A.indices.dtype)
    A.indptr = np.zeros(A.indptr.size, dtype=A.indptr.dtype)


def shifted_lower(K: sp.csc_matrix, M, sigma: float, k_lower: bool,
                   overwrite_k: bool) -> sp.csc_matrix:
    """The lower triangle of K − σM in CSC with sorted indices.

    ``K`` is the full matrix (its lower triangle is copied out) or, with ``k_lower``,
    already the lower triangle, which is overwritten with the result when
    ``overwrite_k`` (no second matrix of K's size). M's entries are added into K's
    pattern when they lie in it (the solid's M has K's node-block pattern), else
    SciPy's sum makes a new matrix.
    """
    if k_lower:
        A = K if overwrite_k else K.copy()
    else:
        A = lower(K)
    A.sort_indices()
    ML = M.lower_csc() if isinstance(M, KroneckerMass) else lower(M)
    ML.sort_indices()
    ML.sum_duplicates()
    A.sum_duplicates()
    if not add_into(A, ML, -sigma):
        A = (A - sigma * ML).tocsc()
        A.sort_indices()
    return A


def permuted_lower(A: sp.csc_matrix, perm: np.ndarray, chunk: int = 2**22,
                    overwrite: bool = False) -> sp.csc_matrix:
    """The lower triangle of A(p, p) (entry (i, j) is A's (p_i, p_j)) of a lower-stored A.

    CSC with sorted indices and A's index types. Each entry's new (row, column) is
    written into two index arrays of A's index type, A's columns a chunk at a time (no
    index array wider than A's own), then SciPy's linear-time COO → CSC conversion
    groups them by column and sorts each column. With ``overwrite`` the new rows go into
    A's own index array (one array fewer; A is garbage afterwards).
    """
    n = A.shape[0]
    it = A.indices.dtype
    pinv = np.empty(n, dtype=it)
    pinv[perm] = np.arange(n, dtype=it)
    rows = A.indices if overwrite else np.empty(A.nnz, dtype=it)
    cols = np.empty(A.nnz, dtype=it)
    c0 = 0
    while c0 < n:
        c1 = _chunk_end(A.indptr, c0, chunk)
        a0, a1 = A.indptr[c0], A.indptr[c1]
        i = pinv[A.indices[a0:a1]]
        j = np.repeat(pinv[c0:c1], np.diff(A.indptr[c0:c1 + 1]))
        np.maximum(i, j, out=rows[a0:a1])
        np.minimum(i, j, out=cols[a0:a1])
        c0 = c1
    B = sp.coo_matrix((A.data, (rows, cols)), shape=A.shape).tocsc()
    del rows, cols
    B.sort_indices()
    return B
