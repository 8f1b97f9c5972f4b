"""The solid's data for the two-level eigensolver (``solid_modes(eigensolver="two-level")``).

:class:`ringsuite.modal.block.TwoLevel` needs a coarse pencil, the interpolation from it
and K's null space. For a mesh of section order q ≥ 3 on a quadrilateral section the
coarse mesh is the same ring at section order 2: the same geometric section cells (the
tensor grid does not depend on the order) and the same arc, so the coarse space is
nested in the fine one (Q₂ ⊂ Q_q on each straight-sided cell) and the interpolation is
exact: the Q₂ basis of each cell evaluated at its Q_q nodes, at every station alike.
The null space of the free and closed ring is the six rigid motions u = t + ω × x of
the node positions, exactly in K's null space (the elements are isoparametric).
The smoother's blocks are the node stations: the section's 3 m DOFs at one arc point.
docs/solid_fea.md ("A solve without the answer's factor") measures it.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import scipy.sparse as sp

from ringsuite.modal.block import TwoLevel
from ringsuite.modal.storage import KroneckerMass
from ringsuite.solid.elements import QUAD_ORDER, gll_points, lagrange_line
from ringsuite.solid.mesh import MeshSpec, SolidMesh

#: Section order of the coarse mesh.
COARSE_ORDER = 2


def applies(mesh: SolidMesh, spec: MeshSpec | None) -> bool:
    """True when the two-level solve has a coarse mesh: a preset or recipe mesh of
    quadrilateral section cells of order above :data:`COARSE_ORDER`."""
    return applies_to(mesh.section_cell_type, spec)


def applies_to(section_cell_type: str, spec: MeshSpec | None) -> bool:
    """:func:`applies` from the section cell's name alone (a mesh counted, not swept)."""
    q = QUAD_ORDER.get(section_cell_type)
    return spec is not None and q is not None and q > COARSE_ORDER


def coarse_spec(spec: MeshSpec) -> MeshSpec:
    """The coarse mesh's recipe: section order :data:`COARSE_ORDER`, the same arc."""
    return replace(spec, level=0, section_order=COARSE_ORDER)


def section_prolongation(fine: SolidMesh, coarse: SolidMesh) -> sp.csr_matrix:
    """Interpolation (m_f, m_c) of a coarse section field at the fine section's nodes.

    Both sections are the same cells in the same order (Q_qc and Q_q quadrilaterals,
    straight-sided), so on each cell the fine nodes' values are the coarse cell's tensor
    Lagrange basis at the fine GLL points; a node shared by cells gets the same row from
    each, averaged.
    """
    qf, qc = QUAD_ORDER[fine.section_cell_type], QUAD_ORDER[coarse.section_cell_type]
    L, _ = lagrange_line(gll_points(qf), gll_points(qc))  # (qf + 1, qc + 1)
    local = np.einsum("jl,ik->jilk", L, L).reshape((qf + 1) ** 2, (qc + 1) ** 2)
    rows = np.repeat(fine.section_cells, (qc + 1) ** 2, axis=1).ravel()
    cols = np.tile(coarse.section_cells, (1, (qf + 1) ** 2)).ravel()
    vals = np.tile(local.ravel(), len(fine.section_cells))
    shape = (len(fine.section_points), len(coarse.section_points))
    P = sp.csr_matrix((vals, (rows, cols)), shape=shape)  # (duplicates summed)
    mult = np.bincount(fine.section_cells.ravel(), minlength=shape[0])
    P = sp.diags(1.0 / mult) @ P
    P.eliminate_zeros()
    return P.tocsr()


def rigid_motions(mesh: SolidMesh) -> np.ndarray:
    """The six rigid motions (n_dof, 6): translations along X, Y, Z, rotations about them."""
    x = mesh.nodes
    R = np.zeros((len(x), 3, 6))
    R[:, [0, 1, 2], [0, 1, 2]] = 1.0
    R[:, 1, 3], R[:, 2, 3] = -x[:, 2], x[:, 1]
    R[:, 0, 4], R[:, 2, 4] = x[:, 2], -x[:, 0]
    R[:, 0, 5], R[:, 1, 5] = -x[:, 1], x[:, 0]
    return R.reshape(3 * len(x), 6)


def two_level_data(fine: SolidMesh, coarse: SolidMesh, coarse_k: sp.csr_matrix,
                   coarse_m: sp.csr_matrix, fixed_fine: np.ndarray, fixed_coarse: np.ndarray,
                   n_rigid: int) -> TwoLevel:
    """The :class:`TwoLevel` of the fine mesh's free DOFs (``fixed_*``: fixed nodes, whole
    stations) from the coarse mesh's assembled upper K and scalar mass."""
    Ps = section_prolongation(fine, coarse)
    P = sp.kron(sp.kron(sp.identity(len(fine.theta)), Ps), sp.identity(3), format="csr")
    free_f, free_c = ~np.repeat(fixed_fine, 3), ~np.repeat(fixed_coarse, 3)
    P = P[free_f][:, free_c].tocsr()
    Kc = coarse_k[free_c][:, free_c].tocsr() if fixed_coarse.any() else coarse_k
    Mc = coarse_m[~fixed_coarse][:, ~fixed_coarse].tocsr() if fixed_coarse.any() else coarse_m
    Z = rigid_motions(fine)[free_f] if n_rigid else np.zeros((int(free_f.sum()), 0))
    return TwoLevel(prolongation=P, coarse_k=Kc, coarse_m=KroneckerMass(Mc, 3),
                    block=3 * len(fine.section_points), null_space=Z)
