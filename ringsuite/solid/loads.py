"""Consistent nodal loads on the 3D solid ring: a fibre eigenstrain, a running-face traction.

**Eigenstrain.** A stress-free state other than the mesh's is an initial strain ε*: the
stress is σ = C (ε(u) − ε*), and the weak form gives the load f* = ∫ Bᵀ C ε* dV. Here ε*
is a strain along the arc's fibres, ε* = e*(s, η) t ⊗ t (t the unit tangent of the mesh's
arc lines, s the arc coordinate, η and ζ the section offsets from the centroid), so
C ε* = e* (λ I + 2μ t ⊗ t) and, with g_a = ∇N_a,

    f*_a = ∫ e* (λ g_a + 2μ (g_a · t) t) dV,

by the stiffness's own quadrature (exact in the sense of the element: the six rigid
motions, strain-free, take no work from it to round-off). docs/bore.md ("The 3D solid
check") gives the fibre strain of a free shape on its installed circle.

**Running-face traction.** A line load q(s) [N per m of the running face's length] spread
uniformly over the running face's axial height h_f, pressing inward along the face's
normal: the traction −(q/h_f) n̂ on the face, integrated with the face's own isoparametric
map (the section cell's edge basis × the arc element's Lagrange line), so its consistent
nodal forces carry the resultant q per unit face length at the face's axial middle. On a
ring swept around the axis the face is a cylinder and n̂ is taken as the exact radial
direction e_r of each quadrature point (the polynomial arc's own normal is ~1e-3 rad off
at the ends of a cubic 45° arc element, measured on a tip force); along a free shape it is
the mapped face's normal. A
concentrated force P at a tip (the beam's tip contact force) is spread the same way along
the tip's edge of the face, −(P/h_f) n̂ per unit axial length. The running face is the set
of section cell edges at the section's outermost radius (a cylindrical face; a taper or a
barrel face has none and is refused).

**Gas on the inner face.** A gauge pressure p [Pa] behind the ring, in the groove: the
*inner face* is the set of the section's boundary edges whose outward normal points
towards the bore's axis (n_η < 0: the back of the ring, and a bevel's or a step's faces
seen from the axis). Each pushes the ring radially outward with p per unit of its axial
projection, the traction p (−n_r) e_r on the swept face, i.e. p |dz| r dθ e_r: the radial
part of the pressure, whose resultant per unit angle p ∫ r |dz| is the beam's p h r_i
(:meth:`ringsuite.bore.install.Installation.gas_load`) where the inner face is one
cylinder of height h at r_i. The pressure's axial part on a bevel belongs with the gas on
the flanks, which neither model carries (docs/bore.md, "Gas pressure").
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ringsuite.errors import RingsuiteError
from ringsuite.materials import Material
from ringsuite.solid.elements import QUAD_ORDER, gll_points, lagrange_line
from ringsuite.solid.mesh import SolidMesh
from ringsuite.solid.model import _CHUNK_ENTRIES, element_geometry, lame

#: Sub-intervals per arc element and Gauss points in each for the face traction (the
#: line load of the beam is a quadratic B-spline with ~15 knots per arc element).
ARC_SUBDIVISIONS = 48
ARC_GAUSS = 4


def fibre_points(mesh: SolidMesh, strain: Callable | None = None):
    """Per chunk of elements, the quadrature data a fibre eigenstrain needs: (elements
    (e, nen), basis gradients (e, q, nen, 3) [1/m], weights × det J (e, q) [m³], unit arc
    tangents t (e, q, 3), e* (e, q) [-] of ``strain(s, η, ζ)`` (None: zeros)).

    s [m] is the arc coordinate (``mesh.arc``'s, from the first tip), η and ζ the radial and
    axial section offsets from the centroid [m], all at the quadrature points.
    """
    ne, nen = mesh.elements.shape
    m = len(mesh.section_points)
    theta_layers = _layer_angles(mesh)
    n_cells = len(mesh.section_cells)
    chunk = max(1, _CHUNK_ENTRIES // (9 * nen * nen))
    for start in range(0, ne, chunk):
        el = mesh.elements[start:start + chunk]
        grad, wdet, ref = element_geometry(mesh, el)
        tang = np.einsum("qa,eai->eqi", ref.dN[:, :, 2], mesh.nodes[el])
        tang /= np.linalg.norm(tang, axis=-1, keepdims=True)
        if strain is None:
            yield el, grad, wdet, tang, np.zeros_like(wdet)
            continue
        sec = mesh.section_points[el % m]                     # (e, nen, 2)
        eta = np.einsum("qa,ea->eq", ref.N, sec[:, :, 0])
        zeta = np.einsum("qa,ea->eq", ref.N, sec[:, :, 1])
        arc_el = np.arange(start, start + len(el)) // n_cells
        s_nodes = mesh.radius * theta_layers[arc_el]           # (e, p + 1) at the layers
        s_el = np.repeat(s_nodes, nen // theta_layers.shape[1], axis=1)  # node k·n_sec + a
        s = np.einsum("qa,ea->eq", ref.N, s_el)
        yield el, grad, wdet, tang, np.asarray(strain(s, eta, zeta), dtype=float)


def eigenstrain_load(mesh: SolidMesh, material: Material,
                     strain: Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]
                     ) -> tuple[np.ndarray, float]:
    """f* = ∫ Bᵀ C ε* dV [N per DOF] of the fibre eigenstrain ε* = e*(s, η, ζ) t ⊗ t, and
    the energy ½ ∫ ε* : C : ε* dV [J] of that strain held fully (the elastic energy of
    the mesh's state if nothing moved).

    ``strain(s, eta, zeta)`` takes arrays of the arc coordinate s [m] (``mesh.arc``'s,
    from the first tip) and the section offsets η (radial), ζ (axial) from the centroid
    [m] at the quadrature points and returns e* [-] (:func:`fibre_points`).
    """
    lam, mu = lame(material)
    out = np.zeros(mesh.n_dof)
    energy = 0.0
    for el, grad, wdet, tang, es in fibre_points(mesh, strain):
        e = es * wdet
        gt = np.einsum("eqai,eqi->eqa", grad, tang)
        fe = lam * np.einsum("eq,eqai->eai", e, grad)
        fe += 2 * mu * np.einsum("eq,eqa,eqi->eai", e, gt, tang)
        dofs = 3 * el[:, :, None] + np.arange(3)
        out += np.bincount(dofs.ravel(), weights=fe.ravel(), minlength=mesh.n_dof)
        energy += 0.5 * (lam + 2 * mu) * float(np.sum(es * e))
    return out, energy


def _layer_angles(mesh: SolidMesh) -> np.ndarray:
    """θ = s/R [rad] of each arc layer of each arc element (n_arc, p + 1), increasing
    along the element (a closed ring's last layer at 2π, not at its seam's 0)."""
    e = mesh.element_edges()
    zeta = 0.5 * (gll_points(mesh.arc_order) + 1.0)
    return e[:-1, None] + zeta[None, :] * np.diff(e)[:, None]


def _cell_edges(name: str) -> tuple[np.ndarray, np.ndarray]:
    """Local node indices (edges, k) of a section cell's edges, in order along each edge,
    and the reference positions (k,) of those nodes on [-1, 1]."""
    if name == "tri6":
        return np.array([[0, 3, 1], [1, 4, 2], [2, 5, 0]]), np.array([-1.0, 0.0, 1.0])
    q = QUAD_ORDER[name]
    i = np.arange(q + 1)
    return (np.array([i, q + (q + 1) * i, i + (q + 1) * q, (q + 1) * i]), gll_points(q))


def running_face(mesh: SolidMesh) -> tuple[np.ndarray, np.ndarray, float]:
    """The running face's section edges: node indices (n_edges, k) ordered along each, the
    reference positions of those nodes (k,), and the face's axial height h_f [m].

    Raises
    ------
    RingsuiteError
        If no section edge lies at the outermost radius (no cylindrical running face).
    """
    pts = mesh.section_points
    edges, ref = _cell_edges(mesh.section_cell_type)
    y_out = pts[:, 0].max()
    tol = 1e-9 * np.ptp(pts[:, 0])
    cand = mesh.section_cells[:, edges].reshape(-1, edges.shape[1])
    on = np.all(pts[cand, 0] >= y_out - tol, axis=1)
    face = cand[on]
    height = float(np.abs(pts[face[:, -1], 1] - pts[face[:, 0], 1]).sum())
    if not face.size or height <= 0.0:
        raise RingsuiteError("the section has no cylindrical running face (no straight edge "
                             "at its outermost radius): the face traction needs one")
    return face, ref, height


def boundary_edges(mesh: SolidMesh) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The section's boundary edges (those of one cell only): node indices (n_edges, k)
    ordered along each, the cell each belongs to (n_edges,), and the reference positions of
    the edge's nodes (k,)."""
    edges, ref = _cell_edges(mesh.section_cell_type)
    cells = mesh.section_cells
    cand = cells[:, edges].reshape(-1, edges.shape[1])
    key = np.sort(cand[:, [0, -1]], axis=1)
    _, inv, count = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    boundary = count[inv.ravel()] == 1
    owner = np.repeat(np.arange(len(cells)), edges.shape[0])[boundary]
    return cand[boundary], owner, ref


def inner_faces(mesh: SolidMesh) -> tuple[np.ndarray, np.ndarray, float]:
    """The inner face's section edges (boundary edges whose outward normal has a negative
    radial component, facing the bore's axis): node indices (n_edges, k) ordered along each,
    the reference positions of those nodes (k,), and the face's axial projection h_g [m]
    (Σ |Δz| over the edges; the section's full height for a convex-backed section)."""
    pts = mesh.section_points
    cells = mesh.section_cells
    cand, owner, ref = boundary_edges(mesh)
    a, b = pts[cand[:, 0]], pts[cand[:, -1]]
    d = b - a
    normal = np.column_stack([d[:, 1], -d[:, 0]])          # ⟂ to the edge
    centre = pts[cells[owner]].mean(axis=1)
    out = np.sign(np.einsum("ei,ei->e", normal, 0.5 * (a + b) - centre))
    n_eta = out * normal[:, 0] / np.linalg.norm(d, axis=1)
    face = cand[n_eta < -1e-9]
    return face, ref, float(np.abs(pts[face[:, -1], 1] - pts[face[:, 0], 1]).sum())


def inner_face_load(mesh: SolidMesh, pressure: float) -> np.ndarray:
    """Consistent nodal forces [N per DOF] of a gas pressure ``pressure`` [Pa] on the inner
    face (:func:`inner_faces`): the traction p (−n_r) e_r, radially outward, on the swept
    edges (the arc rule of :func:`running_face_load`); zeros for p = 0.

    Raises
    ------
    RingsuiteError
        On a mesh swept along a free shape (the inner face's radial direction is the
        installed circle's; the gas is applied on the installed circle only).
    """
    out = np.zeros((mesh.n_nodes, 3))
    if pressure == 0.0:
        return out.ravel()
    if not mesh.circular:
        raise RingsuiteError("the gas on the inner face is applied on a solid swept around "
                             "the axis (the installed circle), not along a free shape")
    face, ref, _ = inner_faces(mesh)
    g, gw = np.polynomial.legendre.leggauss(ref.size + 1)
    lx, dlx = lagrange_line(g, ref)
    chi, wchi = _arc_rule()
    m = len(mesh.section_points)
    for k in range(mesh.n_arc):
        lay = mesh.element_layers()[k]
        L, dL = lagrange_line(chi, gll_points(mesh.arc_order))
        Xn = mesh.nodes[lay[:, None, None] * m + face[None]]       # (p+1, edges, k, 3)
        X = np.einsum("cl,gk,lekd->cegd", L, lx, Xn)
        area = np.cross(np.einsum("cl,gk,lekd->cegd", L, dlx, Xn),
                        np.einsum("cl,gk,lekd->cegd", dL, lx, Xn))
        e_r = X.copy()
        e_r[..., 2] = 0.0
        e_r /= np.linalg.norm(e_r, axis=-1, keepdims=True)
        proj = np.abs(np.einsum("cegd,cegd->ceg", area, e_r))       # |dz| r dθ per dξ dχ
        t = pressure * (wchi[:, None, None] * gw[None, None, :] * proj)[..., None] * e_r
        np.add.at(out, (lay[:, None, None] * m + face[None]),
                  np.einsum("cegd,cl,gk->lekd", t, L, lx))
    return out.ravel()


def inner_face_stiffness(mesh: SolidMesh, pressure: float):
    """The load stiffness [N/m] (sparse, n_dof × n_dof) of a gas ``pressure`` [Pa] on the
    inner face as a follower pressure, normal to the deformed face: Π = p ΔV₂, the second
    order of the volume the face sweeps,

        ΔV₂ = ½ ∫ u · (u_ξ × X_χ + X_ξ × u_χ) dξ dχ

    (ξ along the section edge, χ along the arc, oriented so X_ξ × X_χ is the body's outward
    normal), its symmetric part (the antisymmetric end terms of an open face dropped, as the
    beam's). In the ring's plane it is the beam's V = −p ΔA
    (:func:`ringsuite.bore.prestress.follower_load_stiffness`); the face's turning with
    the section's twist is the beam's "its line of action stays through the shear centre".
    """
    import scipy.sparse as sp

    n = mesh.n_dof
    if pressure == 0.0:
        return sp.csr_matrix((n, n))
    face, ref, _ = inner_faces(mesh)
    g, gw = np.polynomial.legendre.leggauss(ref.size + 1)
    lx, dlx = lagrange_line(g, ref)
    chi, wchi = np.polynomial.legendre.leggauss(2 * mesh.arc_order + 2)
    L, dL = lagrange_line(chi, gll_points(mesh.arc_order))
    m, p1, k = len(mesh.section_points), mesh.arc_order + 1, ref.size
    eps = np.zeros((3, 3, 3))
    eps[0, 1, 2] = eps[1, 2, 0] = eps[2, 0, 1] = 1.0
    eps[0, 2, 1] = eps[2, 1, 0] = eps[1, 0, 2] = -1.0
    N = np.einsum("cl,gk->cglk", L, lx).reshape(chi.size, g.size, -1)     # (c, g, nodes)
    N_xi = np.einsum("cl,gk->cglk", L, dlx).reshape(chi.size, g.size, -1)
    N_chi = np.einsum("cl,gk->cglk", dL, lx).reshape(chi.size, g.size, -1)
    w = wchi[:, None] * gw[None, :]
    rows, cols, vals = [], [], []
    for e_arc in range(mesh.n_arc):
        lay = mesh.element_layers()[e_arc]
        nodes = (lay[None, :, None] * m + face[:, None, :]).reshape(face.shape[0], -1)
        X = mesh.nodes[nodes]                                       # (edges, nodes, 3)
        X_xi = np.einsum("cga,ead->ecgd", N_xi, X)
        X_chi = np.einsum("cga,ead->ecgd", N_chi, X)
        Xq = np.einsum("cga,ead->ecgd", N, X)
        outward = -Xq.copy()
        outward[..., 2] = 0.0                    # the inner face's normal faces the axis
        s = np.sign(np.einsum("ecgd,ecgd->ecg", np.cross(X_xi, X_chi), outward))
        # A_(ai)(bj) = ∫ s N_a (N_b,ξ ε_ijk X_χ,k − N_b,χ ε_ijk X_ξ,k)
        t1 = np.einsum("ijk,ecgk->ecgij", eps, X_chi)
        t2 = np.einsum("ijk,ecgk->ecgij", eps, X_xi)
        ws = (s * w[None])
        A = (np.einsum("ecg,cga,cgb,ecgij->eaibj", ws, N, N_xi, t1)
             - np.einsum("ecg,cga,cgb,ecgij->eaibj", ws, N, N_chi, t2))
        dof = 3 * nodes[:, :, None] + np.arange(3)                 # (edges, nodes, 3)
        nd = p1 * k * 3
        rows.append(np.repeat(dof.reshape(-1, nd), nd, axis=1).ravel())
        cols.append(np.tile(dof.reshape(-1, nd), (1, nd)).ravel())
        vals.append(A.reshape(-1, nd * nd).ravel())
    A = sp.csr_matrix((pressure * np.concatenate(vals),
                       (np.concatenate(rows), np.concatenate(cols))), shape=(n, n))
    return ((A + A.T) * 0.5).tocsr()


def _arc_rule() -> tuple[np.ndarray, np.ndarray]:
    """χ on [−1, 1] and weights of the arc rule: ARC_SUBDIVISIONS × ARC_GAUSS Gauss points."""
    sub = np.linspace(-1.0, 1.0, ARC_SUBDIVISIONS + 1)
    c, cw = np.polynomial.legendre.leggauss(ARC_GAUSS)
    half = 0.5 * np.diff(sub)[:, None]
    return (sub[:-1, None] + half * (c + 1.0)).ravel(), (half * cw).ravel()


def _face_geometry(mesh: SolidMesh, face: np.ndarray, lx, dlx, arc_el: int, chi):
    """On arc element ``arc_el`` at arc points ``chi``: for every face edge and edge
    quadrature point, the positions X, the oriented area vector X_ξ × X_χ (outward), the
    arc basis L (nχ, p + 1) and the station angles θ at χ."""
    m = len(mesh.section_points)
    lay = mesh.element_layers()[arc_el]
    L, dL = lagrange_line(chi, gll_points(mesh.arc_order))
    Xn = mesh.nodes[lay[:, None, None] * m + face[None]]     # (p+1, edges, k, 3)
    X = np.einsum("cl,gk,lekd->cegd", L, lx, Xn)
    X_chi = np.einsum("cl,gk,lekd->cegd", dL, lx, Xn)
    X_xi = np.einsum("cl,gk,lekd->cegd", L, dlx, Xn)
    area = np.cross(X_xi, X_chi)
    radial = X.copy()
    radial[..., 2] = 0.0
    if mesh.circular:     # the face is a cylinder about the axis: its normal is e_r
        radial /= np.linalg.norm(radial, axis=-1, keepdims=True)
        area = radial * np.linalg.norm(area, axis=-1, keepdims=True)
    sign = np.sign(np.einsum("cegd,cegd->ceg", area, radial))
    return X, area * sign[..., None], L, L @ _layer_angles(mesh)[arc_el], lay


def running_face_load(mesh: SolidMesh, line_load: Callable[[np.ndarray], np.ndarray],
                      tip_forces: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    """Consistent nodal forces [N per DOF] of a line load q(s) on the running face.

    ``line_load(s)`` [N per m of the running face's length] at the arc coordinate s [m]
    (``mesh.arc``'s), positive pressing inward; ``tip_forces`` [N] at the first (s = 0)
    and the last tip, spread along the tip edges of the face (ignored for a closed ring).
    """
    face, ref, h = running_face(mesh)
    g, gw = np.polynomial.legendre.leggauss(ref.size + 1)
    lx, dlx = lagrange_line(g, ref)
    chi, wchi = _arc_rule()
    m = len(mesh.section_points)
    out = np.zeros((mesh.n_nodes, 3))
    for k in range(mesh.n_arc):
        _, area, L, theta, lay = _face_geometry(mesh, face, lx, dlx, k, chi)
        q = np.asarray(line_load(mesh.radius * theta), dtype=float) / h   # (nχ,)
        t = -(q * wchi)[:, None, None, None] * gw[None, None, :, None] * area
        f = np.einsum("cegd,cl,gk->lekd", t, L, lx)
        np.add.at(out, (lay[:, None, None] * m + face[None]), f)
    if not mesh.closed:
        for last, P in enumerate(tip_forces):
            if P == 0.0:
                continue
            k = mesh.n_arc - 1 if last else 0
            _, area, _, _, lay = _face_geometry(mesh, face, lx, dlx, k,
                                                np.array([1.0 if last else -1.0]))
            n = area[0] / np.linalg.norm(area[0], axis=-1, keepdims=True)  # (edges, g, 3)
            node = lay[-1 if last else 0] * m + face                       # (edges, k)
            dz = np.linalg.norm(np.einsum("gk,ekd->egd", dlx, mesh.nodes[node]), axis=-1)
            t = -(P / h) * gw[None, :, None] * dz[..., None] * n
            np.add.at(out, node, np.einsum("egd,gk->ekd", t, lx))
    return out.ravel()
