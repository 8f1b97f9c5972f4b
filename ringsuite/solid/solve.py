"""A shift-invert operator for the solid's eigen solve with a fill-reducing node ordering.

:func:`ringsuite.solid.modes.solid_modes` factors K − σM with SuperLU's
``MMD_AT_PLUS_A`` column ordering and partial pivoting. K − σM is symmetric positive
definite for σ < 0, so no pivoting is needed and a symmetric ordering of the *nodes*
(3x3 blocks) can be computed once on the mesh graph, which is 9x smaller than the
matrix graph:

* nested dissection of the node graph by METIS (``pymetis``, when it is installed),
  else SciPy's reverse Cuthill-McKee; both expanded to the three DOFs of each node;
* SuperLU on the permuted matrix with ``NATURAL`` column order, ``SymmetricMode``
  and ``diag_pivot_thresh = 0`` (no row interchanges: the factor keeps the ordering's
  fill).

docs/solid_fea.md measures it against the current factorisation (factor entries,
time, the largest mesh that fits). :func:`shift_invert` returns the operator that
``scipy.sparse.linalg.eigsh(K, M=M, sigma=σ, OPinv=...)`` takes.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla
from scipy.sparse.csgraph import reverse_cuthill_mckee


def node_ordering(A: sp.spmatrix, method: str = "auto") -> np.ndarray:
    """Fill-reducing permutation of the DOFs of a 3-DOF-per-node matrix.

    Parameters
    ----------
    A : sparse (3n, 3n)
        Matrix whose DOF 3·k + i is component i of node k.
    method : {"auto", "metis", "rcm"}
        Nested dissection (METIS through ``pymetis``), reverse Cuthill-McKee, or METIS
        when importable else RCM.

    Returns
    -------
    ndarray (3n,)
        DOF permutation (new position -> old DOF).
    """
    n = A.shape[0] // 3
    C = sp.csr_matrix(A)
    rows = np.repeat(np.arange(C.shape[0]), np.diff(C.indptr)) // 3
    cols = C.indices // 3
    G = sp.csr_matrix((np.ones(len(rows), dtype=np.int8), (rows, cols)), shape=(n, n))
    G.setdiag(0)
    G.eliminate_zeros()
    perm = None
    if method in ("auto", "metis"):
        try:
            import pymetis
        except ImportError:
            if method == "metis":
                raise
        else:
            adj = pymetis.CSRAdjacency(G.indptr.astype(np.int64), G.indices.astype(np.int64))
            perm = np.asarray(pymetis.nested_dissection(adj)[0], dtype=np.int64)
    if perm is None:
        perm = reverse_cuthill_mckee(G.tocsr(), symmetric_mode=True).astype(np.int64)
    return (3 * perm[:, None] + np.arange(3)[None, :]).ravel()


def shift_invert(K: sp.spmatrix, M: sp.spmatrix, sigma: float, method: str = "auto"):
    """(K − σM)⁻¹ as a LinearOperator, factored once with a node ordering.

    Parameters
    ----------
    K, M : sparse (N, N)
        Stiffness and mass (free DOFs, 3 per node).
    sigma : float
        Shift [rad²/s²], negative so that K − σM is positive definite.
    method : str
        Ordering, see :func:`node_ordering`.

    Returns
    -------
    op : LinearOperator
    factor_entries : int
        Entries of the L and U factors (their memory is 12 bytes each).
    """
    perm = node_ordering(K, method)
    inv = np.empty_like(perm)
    inv[perm] = np.arange(len(perm))
    A = (K - sigma * M).tocsr()[perm][:, perm].tocsc()
    lu = sla.splu(A, permc_spec="NATURAL", diag_pivot_thresh=0.0,
                  options={"SymmetricMode": True})

    def matvec(x: np.ndarray) -> np.ndarray:
        x = np.asarray(x)
        return lu.solve(x[perm])[inv]

    op = sla.LinearOperator(K.shape, matvec=matvec, matmat=matvec, dtype=float)
    return op, int(lu.L.nnz + lu.U.nnz)
