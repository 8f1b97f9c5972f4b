"""The initial-stress (geometric) stiffness of a pre-stressed solid: K_σ.

A body carrying a stress σ₀ (here the installed ring's: the free shape's eigenstrain
closed into the bore) stores, to second order in a further displacement u, the extra
energy ½ ∫ σ₀ : (∇u)ᵀ ∇u dV (the quadratic part of the Green strain worked through by σ₀),

    K_σ,(a i)(b j) = δ_ij ∫ ∇N_a · σ₀ · ∇N_b dV,

so that (K + K_σ) u = f is the static answer linearised about the pre-stressed state
instead of the stress-free one. It matters where a deformation costs little strain: the
installed ring's twist (an eversion of the section about the tangent) is resisted by
E I_yy / R² per unit length and the in-plane bending prestress M takes M / R of it away
(docs/bore.md, "The installed prestress and the twist"; tested against the closed ring's
1/(1 − M R / (E I_yy))). σ₀ = C (ε(u₀) − ε*) at the stiffness's quadrature points, with
ε* the fibre eigenstrain of :func:`ringsuite.solid.loads.fibre_points`.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.sparse as sp

from ringsuite.materials import Material
from ringsuite.solid.loads import fibre_points
from ringsuite.solid.mesh import SolidMesh
from ringsuite.solid.model import lame


def initial_stress_stiffness(mesh: SolidMesh, material: Material, u: np.ndarray,
                             strain: Callable | None = None) -> tuple[sp.csr_matrix, float]:
    """K_σ [N/m] (n_dof, n_dof), both triangles, of the stress σ₀ = C (ε(u) − ε*) of the
    displacement ``u`` [m] (global components) and the fibre eigenstrain ``strain``
    (:func:`ringsuite.solid.loads.fibre_points`; None: no eigenstrain), and the largest
    |σ₀| component at a quadrature point [Pa]."""
    lam, mu = lame(material)
    uu = np.asarray(u, dtype=float).reshape(-1, 3)
    rows, cols, vals, peak = [], [], [], 0.0
    for el, grad, wdet, tang, es in fibre_points(mesh, strain):
        H = np.einsum("eai,eqaj->eqij", uu[el], grad)
        eps = 0.5 * (H + H.transpose(0, 1, 3, 2))
        eps -= es[..., None, None] * np.einsum("eqi,eqj->eqij", tang, tang)
        sig = 2 * mu * eps
        sig += (lam * np.trace(eps, axis1=2, axis2=3))[..., None, None] * np.eye(3)
        peak = max(peak, float(np.abs(sig).max()))
        vals.append(np.einsum("eqai,eqij,eqbj,eq->eab", grad, sig, grad, wdet).ravel())
        n = el.shape[1]
        rows.append(np.repeat(el, n, axis=1).ravel())
        cols.append(np.tile(el, (1, n)).ravel())
    S = sp.coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(mesh.n_nodes, mesh.n_nodes)).tocsr()
    return sp.kron(S, sp.identity(3), format="csr"), peak
