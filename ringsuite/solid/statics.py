"""Linear statics of the free 3D solid: K u = f with the six rigid motions held.

A free solid's K is singular (the six rigid motions r: three translations, three
rotations ω × x). The static answer to a load f is defined up to a rigid motion and
exists only for the load's self-equilibrated part (rᵀ f = 0): a load that comes from a
discretised contact is self-equilibrated only approximately. The solve is the saddle
system with Lagrange multipliers on the rigid content, mass-orthogonality as the beam's
installed ring holds it (docs/bore.md),

    [ K      M R ] [u]   [f]
    [ (M R)ᵀ  0  ] [μ] = [0],      i.e.  u = Π K⁺ Πᵀ f,

    Πᵀ f = f − M R (Rᵀ M R)⁻¹ Rᵀ f   (inertia relief: the load freed of its resultants),
    Π  x = x − R (Rᵀ M R)⁻¹ Rᵀ M x    (the displacement freed of its rigid content),

μ = (Rᵀ M R)⁻¹ Rᵀ f being the rigid resultants the relief takes out (reported). The
relieved load is self-equilibrated exactly, so K is factorised once on six pinned DOFs
(a statically determinate 3-2-1 support: three components of one node, two of a second,
one of a third, chosen so that the six rigid motions restricted to them are
non-singular), which carry no reaction, and the result is projected by Π. The
factorisation is the eigensolver's (:func:`ringsuite.modal.factor.factorize`: CHOLMOD,
rslab's LDLᵀ or SuperLU on K's lower triangle). Tested against the saddle system solved
directly (tests/solid/test_statics.py).

A pre-stressed stiffness K + K_σ (:mod:`ringsuite.solid.prestress`) no longer annihilates
the rigid motions (the prescribed loads do work in a rigid rotation: their load stiffness
is not in it), so the relief above is no longer the saddle system's answer and depends on
the pins. :func:`solve_held` solves the saddle system itself: u = y + R a with y zero on
the pins, the free rows solved with the pinned factorisation (13 right-hand sides), the
pins' rows and the six orthogonality conditions as one 12 × 12 system (docs/bore.md, "The
second-order twist").
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from ringsuite.errors import RingsuiteError
from ringsuite.modal.factor import factorize
from ringsuite.modal.storage import KroneckerMass, lower_csc
from ringsuite.solid.mesh import SolidMesh
from ringsuite.solid.modes import free_block


@dataclass(frozen=True, eq=False)
class StaticSolution:
    """The static displacement of a free solid (SI).

    Attributes
    ----------
    displacement : numpy.ndarray (n_dof,) or (n_dof, k)
        u [m], global (X, Y, Z) components, DOF 3·node + i; mass-orthogonal to the six
        rigid motions.
    rigid_resultant : numpy.ndarray (6,) or (6, k)
        (Rᵀ M R)⁻¹ Rᵀ f: the rigid content taken out of the load by the relief
        [m/s² for the translations, rad/s² for the rotations] (0 for a balanced load).
    unbalance : numpy.ndarray (6,) or (6, k)
        Rᵀ f: the load's resultant force [N] (X, Y, Z) and moment about the origin [N·m].
    pins : numpy.ndarray (6,)
        The DOFs held while factorising (no reaction: the relieved load is balanced).
    factorization : str
        Which factorisation ran (``cholmod``, ``ldlt``, ``superlu``).
    timings_s : dict
        ``factor`` and ``solve`` wall times [s].
    """

    displacement: np.ndarray
    rigid_resultant: np.ndarray
    unbalance: np.ndarray
    pins: np.ndarray
    factorization: str
    timings_s: dict = field(default_factory=dict)


def rigid_motions(mesh: SolidMesh) -> np.ndarray:
    """The six rigid motions (n_dof, 6): translations along X, Y, Z, then rotations
    e_i × x about the X, Y, Z axes through the origin [m per m or per rad]."""
    x = mesh.nodes
    n = len(x)
    R = np.zeros((n, 3, 6))
    for i in range(3):
        R[:, i, i] = 1.0
        e = np.zeros(3)
        e[i] = 1.0
        R[:, :, 3 + i] = np.cross(e, x)
    return R.reshape(3 * n, 6)


def _pins(mesh: SolidMesh, R: np.ndarray) -> np.ndarray:
    """Six DOFs (3-2-1) on which the rigid motions are non-singular: the section node
    nearest the centroid at the first station (X, Y, Z), at the station a half-arc on
    (the two components across the line joining them), at a quarter-arc (Z)."""
    m, n_st = len(mesh.section_points), len(mesh.theta)
    a = int(np.argmin(np.hypot(*mesh.section_points.T)))
    nodes = [j * m + a for j in (0, n_st // 2, n_st // 4)]
    d = mesh.nodes[nodes[1]] - mesh.nodes[nodes[0]]
    across = [i for i in np.argsort(np.abs(d[:2]))[:1]] + [2]  # in-plane, smaller, and Z
    pins = np.array([3 * nodes[0] + i for i in range(3)]
                    + [3 * nodes[1] + i for i in across] + [3 * nodes[2] + 2])
    s = np.linalg.svd(R[pins], compute_uv=False)
    if s[-1] < 1e-8 * s[0]:
        raise RingsuiteError("the solid's 3-2-1 support is singular on this mesh (too few "
                             "stations)")
    return pins


def solve_static(mesh: SolidMesh, K_upper: sp.csr_matrix, M_node: sp.csr_matrix,
                 loads: np.ndarray, factorization: str = "auto") -> StaticSolution:
    """u = Π K⁺ Πᵀ f for loads ``loads`` (n_dof,) or (n_dof, k) [N per DOF].

    Parameters
    ----------
    mesh : SolidMesh
        A free (split or closed) ring: six rigid motions.
    K_upper, M_node : scipy.sparse.csr_matrix
        :func:`ringsuite.solid.model.assemble_upper`'s upper triangle of K [N/m] and node
        mass M_s [kg] (M = M_s ⊗ I₃).
    loads : numpy.ndarray
        Nodal forces [N], global components.
    factorization : {"auto", "cholmod", "ldlt", "superlu"}
        As the eigensolver's (:mod:`ringsuite.modal.factor`).
    """
    f = np.asarray(loads, dtype=float)
    if f.shape[0] != mesh.n_dof or not np.all(np.isfinite(f)):
        raise RingsuiteError(f"loads must be finite with {mesh.n_dof} rows (3 per node), "
                             f"got shape {f.shape}")
    R = rigid_motions(mesh)
    MR = KroneckerMass(M_node) @ R
    gram = R.T @ MR
    unbalance = R.T @ f
    mu = np.linalg.solve(gram, unbalance)
    relieved = f - MR @ mu
    pins = _pins(mesh, R)
    keep = np.ones(mesh.n_dof, dtype=bool)
    keep[pins] = False
    t0 = time.perf_counter()
    held = [lower_csc(free_block(K_upper, keep), "upper")]
    solve, name, _ = factorize(held, factorization)
    t1 = time.perf_counter()
    x = np.zeros_like(relieved)
    rhs = relieved[keep]
    x[keep] = solve(rhs) if rhs.ndim == 1 else np.column_stack(
        [solve(np.ascontiguousarray(c)) for c in rhs.T])
    x -= R @ np.linalg.solve(gram, MR.T @ x)
    return StaticSolution(x, mu, unbalance, pins, name,
                          {"factor": t1 - t0, "solve": time.perf_counter() - t1})


def solve_held(mesh: SolidMesh, K_upper: sp.csr_matrix, M_node: sp.csr_matrix,
               load: np.ndarray, factorization: str = "auto") -> np.ndarray:
    """u [m] of the saddle system [K, M R; (M R)ᵀ, 0] [u; μ] = [f; 0] for a ``K_upper``
    (upper triangle [N/m]) that need not annihilate the rigid motions (K + K_σ): the six
    rigid motions held by mass orthogonality with multipliers, exactly and independently
    of the pins (module docstring). ``load``: (n_dof,) nodal forces [N]."""
    f = np.asarray(load, dtype=float)
    if f.shape != (mesh.n_dof,) or not np.all(np.isfinite(f)):
        raise RingsuiteError(f"the load must be finite with {mesh.n_dof} entries, got shape "
                             f"{f.shape}")
    R = rigid_motions(mesh)
    MR = KroneckerMass(M_node) @ R
    K = (K_upper + sp.triu(K_upper, 1).T).tocsr()
    pins = _pins(mesh, R)
    keep = np.ones(mesh.n_dof, dtype=bool)
    keep[pins] = False
    solve, _, _ = factorize([lower_csc(free_block(K_upper, keep), "upper")], factorization)
    G = np.column_stack([K @ R, MR])                       # the columns of a and μ
    Y = np.column_stack([solve(np.ascontiguousarray(c))
                         for c in np.column_stack([f[keep], G[keep]]).T])
    y0, Y1 = Y[:, 0], Y[:, 1:]
    K_pk = K[pins][:, keep]
    A = np.vstack([G[pins] - K_pk @ Y1,
                   np.column_stack([R.T @ MR, np.zeros((6, 6))]) - MR[keep].T @ Y1])
    z = np.linalg.solve(A, np.r_[f[pins] - K_pk @ y0, -MR[keep].T @ y0])
    u = R @ z[:6]
    u[keep] += y0 - Y1 @ z
    return u
