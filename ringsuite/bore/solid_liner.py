"""The liner on the 3D solid: where its springs act on the running face and their rows.

The section points the liner holds (the running face, its contact line, a crowned face's
pressed patch whose half-width follows the installed load q(θ)), swept along the arc as
sparse rows of the solid's DOFs, with the rolling of a pressing tip, in the beam's contact
state: the node line of the edge a lifted flat face rests on where the statics put it there,
its springs on the pressed strip next to that edge (docs/bore.md, "The 3D solid in the
bore", "The crowned face rolls: the liner's patch", "The liner follows the statics'
contact state", "The solid's liner on the lifted face's strip").
:mod:`ringsuite.bore.solid_modes` joins them to the solid's K.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ringsuite.errors import RingsuiteError
from ringsuite.solid.elements import gll_points, lagrange_line
from ringsuite.solid.loads import (
    _cell_edges,
    boundary_edges,
    running_face,
)
from ringsuite.solid.mesh import SolidMesh

#: Sub-intervals per arc element and Gauss points in each for the face integrals (the
#: contact indicator and q are not polynomial within an arc element).
ARC_SUBDIVISIONS = 48
ARC_GAUSS = 4


@dataclass(frozen=True, eq=False)
class SectionLine:
    """Points of the section swept along the arc, with weights (a line or a face).

    Attributes
    ----------
    interp : scipy.sparse.csr_matrix (n_points, m)
        The section basis at the points (rows) over the section nodes.
    weights : numpy.ndarray (n_points,)
        Each point's share [-] (summing to 1 over a face of height h_f: dz / h_f).
    eta : numpy.ndarray (n_points,)
        Radial offsets of the points from the centroid [m].
    """

    interp: sp.csr_matrix
    weights: np.ndarray
    eta: np.ndarray


def running_face_points(mesh: SolidMesh, gauss: int | None = None) -> SectionLine:
    """The running face's height by Gauss points on its edges (``gauss`` per edge, default
    one more than the edge's nodes: exact for the squared edge fields), weights dz / h_f."""
    face, ref, h = running_face(mesh)
    g, gw = np.polynomial.legendre.leggauss(gauss or ref.size + 1)
    lx, _ = lagrange_line(g, ref)                       # (n_g, k)
    z = mesh.section_points[face, 1]
    dz = np.abs(z[:, -1] - z[:, 0])                     # straight edges
    rows = np.repeat(np.arange(face.shape[0] * g.size), ref.size)
    vals = np.tile(lx, (face.shape[0], 1)).ravel()
    cols = np.repeat(face, g.size, axis=0).ravel()
    m = len(mesh.section_points)
    interp = sp.csr_matrix((vals, (rows, cols)), shape=(face.shape[0] * g.size, m))
    w = (0.5 * dz[:, None] * gw[None, :] / h).ravel()
    return SectionLine(interp, w, interp @ mesh.section_points[:, 0])


def _edge_point(mesh: SolidMesh, axis: int, outermost: bool, at: float, what: str
                ) -> SectionLine:
    """The point at coordinate ``at`` (along the other section axis) on the straight section
    edges where coordinate ``axis`` (0: η, 1: ζ) is extreme (largest or smallest)."""
    pts = mesh.section_points
    edges, ref = _cell_edges(mesh.section_cell_type)
    c = pts[:, axis] if outermost else -pts[:, axis]
    tol = 1e-9 * np.ptp(pts, axis=0).max()
    cand = mesh.section_cells[:, edges].reshape(-1, edges.shape[1])
    side = cand[np.all(c[cand] >= c.max() - tol, axis=1)]
    other = 1 - axis
    a0, a1 = pts[side[:, 0], other], pts[side[:, -1], other]
    on = np.flatnonzero((np.minimum(a0, a1) <= at + tol) & (at <= np.maximum(a0, a1) + tol)
                        & (np.abs(a1 - a0) > tol))
    if not on.size:
        raise RingsuiteError(f"{what} needs a straight section edge there; this section "
                             "has none")
    e = on[0]
    xi = 2.0 * (at - a0[e]) / (a1[e] - a0[e]) - 1.0
    lx, _ = lagrange_line(np.array([xi]), ref)
    interp = sp.csr_matrix((lx[0], (np.zeros(ref.size, int), side[e])), shape=(1, len(pts)))
    return SectionLine(interp, np.ones(1), np.array([pts[side[e], 0] @ lx[0]]))


def flank_point(mesh: SolidMesh) -> SectionLine:
    """The lower flank's point at the section's radial middle (the groove's line, as the
    beam's :func:`ringsuite.bore.modes.groove_support`), weight 1."""
    pts = mesh.section_points
    return _edge_point(mesh, 1, False, 0.5 * (pts[:, 0].max() + pts[:, 0].min()),
                       "the groove's support (a line on the lowest flank at its radial middle)")


def contact_line_point(mesh: SolidMesh) -> SectionLine:
    """The beam's contact line: the running face's point at the axial middle of the
    section's outermost points (a crowned face's crown), weight 1."""
    pts = mesh.section_points
    y = pts[:, 0]
    top = pts[y >= y.max() - 1e-9 * np.ptp(y)]
    z = 0.5 * (top[:, 1].max() + top[:, 1].min())
    if np.ptp(top[:, 1]) == 0.0:      # one outermost node: the crown itself
        a = int(np.flatnonzero(y >= y.max() - 1e-9 * np.ptp(y))[0])
        return SectionLine(sp.csr_matrix(([1.0], ([0], [a])), shape=(1, len(pts))),
                           np.ones(1), np.array([y[a]]))
    return _edge_point(mesh, 0, True, z, "the contact line (the running face's middle)")


#: How the solid meets the liner: over the running face's height, on the beam's line, or
#: on the crown's pressed patch (:func:`patch_rows`), each in the beam's contact state;
#: ``unilateral``: the solid's own contact, springs over the face's height where it presses
#: (:func:`ringsuite.bore.solid_modes.unilateral_state`, the reference).
SOLID_CONTACTS = ("face", "line", "patch", "unilateral")

#: Gauss points per running-face edge of the unilateral contact: its pressed strip (2-13 %
#: of a twisted flat face's height) resolved to ~1/UNILATERAL_GAUSS of an edge.
UNILATERAL_GAUSS = 24


def contact_points(mesh: SolidMesh, contact: str) -> SectionLine:
    """The liner's points on the section: ``face`` (the running face's height, weights
    dz/h_f) or ``line`` (the beam's contact line, weight 1; ``patch``'s too: its points
    follow the load along the arc, :func:`patch_rows`, and its tips are the line's)."""
    if contact not in SOLID_CONTACTS:
        raise RingsuiteError(f"contact must be one of {', '.join(SOLID_CONTACTS)}, "
                             f"got {contact!r}")
    if contact in ("line", "patch"):
        return contact_line_point(mesh)
    try:
        return running_face_points(mesh, UNILATERAL_GAUSS if contact == "unilateral" else None)
    except RingsuiteError as err:
        raise RingsuiteError(f"{err}; a crowned or tapered face touches the liner on a line: "
                             "contact 'line' (--solid-contact line)") from err


def _arc_points(mesh: SolidMesh):
    """Arc quadrature per element: χ (n_χ,), its weights, the basis (n_χ, p + 1)."""
    sub = np.linspace(-1.0, 1.0, ARC_SUBDIVISIONS + 1)
    c, cw = np.polynomial.legendre.leggauss(ARC_GAUSS)
    half = 0.5 * np.diff(sub)[:, None]
    chi = (sub[:-1, None] + half * (c + 1.0)).ravel()
    L, _ = lagrange_line(chi, gll_points(mesh.arc_order))
    return chi, (half * cw).ravel(), L


def _arc_rows(mesh: SolidMesh, at: np.ndarray | None):
    """The arc's points: their element (n,), the element's Lagrange basis there (n, p + 1),
    θ [rad] (n,) and dθ weights (n,) (``None`` at given angles ``at``, the tips)."""
    edges = mesh.element_edges()
    if at is None:
        chi, wchi, L = _arc_points(mesh)
        arc_el = np.repeat(np.arange(mesh.n_arc), chi.size)
        theta = (edges[:-1, None] + 0.5 * (chi + 1.0)[None, :] * np.diff(edges)[:, None]).ravel()
        dth = (0.5 * np.diff(edges)[:, None] * wchi[None, :]).ravel()
        return arc_el, np.tile(L, (mesh.n_arc, 1)), theta, dth
    at = np.asarray(at, dtype=float)
    arc_el = np.clip(np.searchsorted(edges, at, side="right") - 1, 0, mesh.n_arc - 1)
    chi = 2.0 * (at - edges[arc_el]) / np.diff(edges)[arc_el] - 1.0
    basis, _ = lagrange_line(chi, gll_points(mesh.arc_order))
    return arc_el, basis, at, None


def _swept_operator(mesh: SolidMesh, arc, sec_row: np.ndarray, sec_col: np.ndarray,
                    sec_val: np.ndarray, n_pts: int, direction: str) -> sp.csr_matrix:
    """The component ``direction`` of the displacement at ``n_pts`` section points per arc
    point (``arc``: :func:`_arc_rows`); the section basis as entries (row, node, value), the
    values (nnz,) the same at every arc point or (n_arc_pts, nnz) one set per arc point."""
    arc_el, basis, theta, _ = arc
    m, p1 = len(mesh.section_points), mesh.arc_order + 1
    n_arc_pts = theta.size
    c, s_ = np.cos(theta), np.sin(theta)
    comps = {"radial": [(0, c), (1, s_)], "tangential": [(0, -s_), (1, c)],
             "axial": [(2, np.ones_like(c))]}[direction]
    lay = mesh.element_layers()[arc_el]                    # (n_arc_pts, p + 1)
    val = np.atleast_2d(sec_val)
    rows, cols, vals = [], [], []
    r = np.arange(n_arc_pts)[:, None] * n_pts + sec_row[None, :]
    for i, d in comps:
        for k in range(p1):
            node = lay[:, k][:, None] * m + sec_col[None, :]
            rows.append(r.ravel())
            cols.append((3 * node + i).ravel())
            vals.append((basis[:, k, None] * d[:, None] * val).ravel())
    return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(n_arc_pts * n_pts, mesh.n_dof))


def line_operator(mesh: SolidMesh, line: SectionLine, direction: str,
                  at: np.ndarray | None = None):
    """The component ``direction`` (``radial``, ``tangential``, ``axial``) of the
    displacement at the swept points of ``line``: the sparse operator B (rows, n_dof), the
    mesh angle θ [rad] of each row, and each row's measure [m] (the point's weight × its
    arc length r dθ; with ``at`` (θ values at element ends, the tips): the weight alone).
    """
    arc = _arc_rows(mesh, at)
    S = line.interp.tocoo()
    n_pts = S.shape[0]
    B = _swept_operator(mesh, arc, S.row, S.col, S.data, n_pts, direction)
    theta, dth = arc[2], arc[3]
    w = np.tile(line.weights, theta.size)
    if dth is not None:
        w = w * np.outer(dth, mesh.radius + line.eta).ravel()
    return B, np.repeat(theta, n_pts), w


@dataclass(frozen=True, eq=False)
class LinerRows:
    """The liner's points swept along the arc: the rows of its operators (SI).

    Attributes
    ----------
    radial, tangential : scipy.sparse.csr_matrix (rows, n_dof)
        The radial and tangential displacement at each point.
    theta : numpy.ndarray (rows,)
        Each point's mesh angle [rad].
    measure : numpy.ndarray (rows,)
        Each point's share of the section [-] times its arc length r dθ [m].
    radius : numpy.ndarray (rows,)
        Each point's distance from the bore's axis [m].
    tips : (SectionLine, SectionLine)
        The points of each tip's point contact (θ = 0, then the arc's end): the same
        section points, the crown's line on ``patch``, the pressed edge's node where the
        beam's statics put that tip on an edge.
    line_z : float
        The contact line's mean axial position [m] from the centroid over the arc (the
        face's middle, or the pressed edges' share of the arc): the held mean plane's tilts
        keep it still.
    rolling : (SectionLine, float) or None
        On a crowned ``patch``: the face's rotation at a tip and the crown radius ρ [m]
        (:func:`tip_rolling`); otherwise None (a knife edge at the tips).
    springs : (scipy.sparse.csr_matrix, numpy.ndarray, numpy.ndarray) or None
        Where the liner's springs are not the load's points: their radial rows
        (springs, n_dof), mesh angles θ [rad] and measures [m] (k × measure is each
        spring), a lifted flat face's pressed strip (:func:`lifted_strip_rows`) in place
        of its edge's line; None: the springs on ``radial`` with ``measure``.
    holds_tilts : bool
        Whether the liner holds the ring's tilts elastically: it presses the face over its
        height (or its patch) somewhere, or acts on more than one axial line. False on one
        line all round (the beam's contact line, or one edge everywhere): each tilt with
        the in-plane translation that keeps that line still is rigid, as the beam's.
    """

    radial: sp.csr_matrix
    tangential: sp.csr_matrix
    theta: np.ndarray
    measure: np.ndarray
    radius: np.ndarray
    tips: tuple[SectionLine, SectionLine]
    line_z: float
    rolling: tuple[SectionLine, float] | None = None
    holds_tilts: bool = True
    springs: tuple[sp.csr_matrix, np.ndarray, np.ndarray] | None = None

    def spring_rows(self) -> tuple[sp.csr_matrix, np.ndarray, np.ndarray]:
        """The springs' radial rows, θ [rad] and measures [m] (``springs``, or the load's
        points)."""
        return self.springs or (self.radial, self.theta, self.measure)


def _line_rows(mesh: SolidMesh, line: SectionLine, holds_tilts: bool = True) -> LinerRows:
    Br, th, w = line_operator(mesh, line, "radial")
    Bt, _, _ = line_operator(mesh, line, "tangential")
    r = np.tile(mesh.radius + line.eta, th.size // line.eta.size)
    return LinerRows(Br, Bt, th, w, r, (line, line), _line_z(mesh), holds_tilts=holds_tilts)


def _line_z(mesh: SolidMesh) -> float:
    """The axial position [m] of the beam's contact line at the face's middle (the crown)."""
    return float((contact_line_point(mesh).interp @ mesh.section_points[:, 1])[0])


def crown_face_edges(mesh: SolidMesh, drop: float) -> tuple[np.ndarray, np.ndarray]:
    """The section's boundary edges on a crowned running face (both ends within 1.05 ×
    its ``drop`` [m] of the outermost radius, an axial extent): node indices (n, k) ordered
    along each, and the edge nodes' reference positions (k,)."""
    edges, _, ref = boundary_edges(mesh)
    pts = mesh.section_points
    y, z = pts[:, 0], pts[:, 1]
    tol = max(1.05 * drop, 1e-9 * np.ptp(y))
    on = (np.all(y[edges[:, [0, -1]]] >= y.max() - tol, axis=1)
          & (np.abs(z[edges[:, -1]] - z[edges[:, 0]]) > 1e-9 * np.ptp(z)))
    return edges[on], ref


def patch_half_width(q: np.ndarray, k: float, rho: float, room: float) -> np.ndarray:
    """The half-width b [m] of the liner's patch on a crown of radius ``rho`` [m] under the
    line load ``q`` [N/m] (an array), for the liner's tangent line stiffness ``k`` [N/m²]:
    b = √(3 q ρ / k), at most ``room`` (the face's edge; a flat face, ρ = ∞, all of it);
    0 where q ≤ 0. A Winkler patch of modulus k_a and half-width b has the tangent line
    stiffness 2 k_a b and the twist stiffness (2/3) k_a b³ = q ρ; with 2 k_a b = k that is
    k b²/3 = q ρ."""
    q = np.maximum(np.asarray(q, dtype=float), 0.0)
    b = np.sqrt(3.0 * q * rho / k) if np.isfinite(rho) else np.full(q.shape, np.inf)
    return np.where(q > 0.0, np.minimum(b, room), 0.0)


def _edge_points(pts: np.ndarray, edges: np.ndarray, ref: np.ndarray, lo: np.ndarray,
                 hi: np.ndarray):
    """Gauss points on each edge's part inside [lo, hi] (one interval per row of ``lo``,
    ``hi``: (A,)): the edge basis there (A, E·G, k), dz [m] (A, E·G) (0 off the interval),
    z and η [m] (A, E·G) of each point; exact for the squared edge fields."""
    g, gw = np.polynomial.legendre.leggauss(ref.size + 1)
    z0, z1 = pts[edges[:, 0], 1], pts[edges[:, -1], 1]
    a = np.maximum(np.minimum(z0, z1)[None, :], lo[:, None])          # (A, E)
    b = np.minimum(np.maximum(z0, z1)[None, :], hi[:, None])
    span = np.maximum(b - a, 0.0)
    z = 0.5 * (a + b)[..., None] + 0.5 * span[..., None] * g           # (A, E, G)
    xi = 2.0 * (z - z0[None, :, None]) / (z1 - z0)[None, :, None] - 1.0
    n_a, n_pts = lo.size, edges.shape[0] * g.size
    lx = lagrange_line(xi.ravel(), ref)[0].reshape(n_a, n_pts, ref.size)
    eta = np.einsum("apk,pk->ap", lx, pts[np.repeat(edges, g.size, axis=0), 0])
    dz = (0.5 * span[..., None] * gw).reshape(n_a, n_pts)
    return lx, dz, z.reshape(n_a, n_pts), eta


def patch_rows(mesh: SolidMesh, ring, q_at, k: float) -> LinerRows:
    """The liner on the crown's pressed patch (``contact="patch"``): at each arc point the
    springs k/(2b) per unit height over |z − z_c| < b, b from the line load there
    (:func:`patch_half_width`; ``q_at(θ)`` [N/m] at the mesh angles θ), integrated exactly
    (Gauss points on each face edge's part inside the patch), the installed load spread
    over the same patch. Its radial line stiffness is the beam's k, its twist stiffness q ρ
    (k h_f²/12 on a flat face, where it is the ``face`` contact): the beam's
    ``liner="patch"`` (:func:`ringsuite.bore.face.liner_twist_support`). A pressing tip
    is a point contact on the crown's line (:func:`contact_line_point`) whose force rolls
    with the crown (``rolling``).

    Raises
    ------
    RingsuiteError
        If the running face is neither a circle arc nor flat (a taper: no patch by a crown
        radius).
    """
    from ringsuite.bore.face import face_profile

    profile = face_profile(ring)
    rho = profile.crown_radius
    if np.isnan(rho):
        raise RingsuiteError("contact 'patch' needs a crowned (circle-arc) or flat running "
                             "face; this section's face is neither: contact 'line' "
                             "(--solid-contact line)")
    top = profile.z[profile.gap <= profile.gap.min()]         # a flat face: all of it
    z_c = 0.5 * float(top.min() + top.max())
    room = min(z_c - profile.z[0], profile.z[-1] - z_c)
    edges, ref = crown_face_edges(mesh, float(profile.gap.max()))
    arc = _arc_rows(mesh, None)
    theta, dth = arc[2], arc[3]
    b = patch_half_width(q_at(theta), k, rho, room)                      # (A,)
    pts = mesh.section_points
    z0, z1 = pts[edges[:, 0], 1], pts[edges[:, -1], 1]
    near = (np.maximum(z0, z1) > z_c - b.max()) & (np.minimum(z0, z1) < z_c + b.max())
    if not near.any():
        raise RingsuiteError("contact 'patch': the installed ring carries no line load on "
                             "its running face (nothing presses a patch)")
    lx, dz, _, eta = _edge_points(pts, edges[near], ref, z_c - b, z_c + b)
    n_pts = lx.shape[1]
    share = np.divide(dz, 2.0 * b[:, None], out=np.zeros(dz.shape), where=b[:, None] > 0.0)
    sec_row = np.repeat(np.arange(n_pts), ref.size)
    sec_col = np.repeat(edges[near], n_pts // int(near.sum()), axis=0).ravel()
    val = lx.reshape(theta.size, n_pts * ref.size)
    B = {d: _swept_operator(mesh, arc, sec_row, sec_col, val, n_pts, d)
         for d in ("radial", "tangential")}
    r = (mesh.radius + eta).ravel()
    rolling = None
    if np.isfinite(rho):
        rolling = (_face_rotation_line(mesh, edges, ref, z_c, room), float(rho))
    tip = contact_line_point(mesh)
    return LinerRows(B["radial"], B["tangential"], np.repeat(theta, n_pts),
                     (share * dth[:, None]).ravel() * r, r, (tip, tip), _line_z(mesh),
                     rolling)


def _face_rotation_line(mesh: SolidMesh, edges: np.ndarray, ref: np.ndarray, z_c: float,
                        room: float) -> SectionLine:
    """The running face's rotation about the tangent, ψ = −∫ (z − z_c) u_r dz / ∫ (z − z_c)²
    dz over |z − z_c| < room (the least-squares slope of its radial motion; a rigid
    section twist φ gives ψ = φ): Gauss points on the face's edges with those weights."""
    pts = mesh.section_points
    lx, dz, z, eta = _edge_points(pts, edges, ref, np.array([z_c - room]),
                                  np.array([z_c + room]))
    arm = z[0] - z_c
    keep = dz[0] > 0.0
    n_g = lx.shape[1] // edges.shape[0]
    cols = np.repeat(edges, n_g, axis=0)[keep]
    rows = np.repeat(np.arange(int(keep.sum())), ref.size)
    interp = sp.csr_matrix((lx[0][keep].ravel(), (rows, cols.ravel())),
                           shape=(int(keep.sum()), len(pts)))
    w = -(arm * dz[0])[keep] / float(np.sum(arm**2 * dz[0]))
    return SectionLine(interp, w, eta[0][keep])


def tip_rolling(mesh: SolidMesh, rolling: tuple[SectionLine, float], tip_forces: np.ndarray
                ) -> sp.csr_matrix:
    """P ρ ψ² at each tip pressing with P [N] on a crown of radius ρ: the point force rolls
    with the crown (its line of action through the crown's centre), as the beam's
    ``liner="patch"`` tip term; ψ the face's rotation at the tip (``rolling``'s line)."""
    line, rho = rolling
    B, _, w = line_operator(mesh, line, "radial", at=np.array([0.0, mesh.arc_angle]))
    n = line.weights.size
    C = sp.vstack([sp.csr_matrix(w[j * n:(j + 1) * n]) @ B[j * n:(j + 1) * n]
                   for j in range(2)]).tocsr()
    return weighted_gram(C, np.maximum(tip_forces, 0.0) * rho)


def weighted_gram(B: sp.csr_matrix, w: np.ndarray) -> sp.csr_matrix:
    """Bᵀ diag(w) B, symmetric."""
    G = (B.T @ sp.diags(w) @ B).tocsr()
    return ((G + G.T) * 0.5).tocsr()


def liner_rows(mesh: SolidMesh, contact: str, inst, installed, k: float) -> LinerRows:
    """The liner's rows on ``contact`` (:data:`SOLID_CONTACTS`) in the beam's contact state
    (:func:`contact_state_at`): the section points of :func:`contact_points` swept along
    the arc, or on ``patch`` the crown's pressed patch under the installed line load
    (:func:`patch_rows`, the liner ``k`` [N/m²]), where the face is flush (a crown: always);
    the node line of the edge a flat face rests on where the beam's statics put its
    contact line there, and the face's middle where its twist lifted the face but the
    statics kept the middle (the beam's knife edge there), weight 1 per unit length:
    the springs' total there is the beam's k per length; on ``face`` and ``patch`` the
    springs of a face the installed load and twist lift onto its edge on the pressed strip
    instead (:func:`lifted_strip_rows`, the beam's ``liner="patch"``), the load on the edge
    line (docs/bore.md, "The 3D solid in the bore", "The liner follows the statics' contact
    state", "The solid's liner on the lifted face's strip")."""
    line = contact_points(mesh, contact)
    if contact == "unilateral":                  # its own contact state, not the beam's
        return _line_rows(mesh, line)
    if contact != "patch":
        rows = _line_rows(mesh, line, holds_tilts=contact != "line")
    else:
        rows = patch_rows(mesh, inst.ring,
                          lambda th: installed_line_load_at(inst, installed, th), k)
    return on_contact_state(mesh, rows, contact, inst, installed, k)


#: :func:`contact_state_at`'s code of a face pressed over its height (or a crown's patch).
FLUSH = 2


def contact_state_at(inst, installed, k: float | None, theta: np.ndarray
                     ) -> tuple[np.ndarray, np.ndarray]:
    """Where the beam's installed state ``installed`` (of ``inst``) has its liner contact at
    the solid mesh's angles ``theta`` [rad] and at its two tips: −1 / +1 on the running
    face's lower / upper edge (the statics' contact line there,
    ``InstalledRing.contact_edge``), :data:`FLUSH` where the face is pressed over its height
    (the beam's patch holds, :func:`ringsuite.bore.face.pressed_edge` on the installed
    twist, the rule the beam's in-bore modes take; a crowned face always), 0 where the
    twist lifts the face but the statics kept the line at its middle (a knife edge there).
    The nearest of the beam's contact quadrature points; the tips their own (FLUSH: a
    point contact on the face's mean, or on the crown's line)."""
    from ringsuite.bore.face import face_profile, pressed_edge

    m, ref = inst.mult, inst.ref
    n = m.quad_s.size
    edge = np.asarray(installed.contact_edge, dtype=int)
    if edge.size != n + (2 if m.tips else 0):
        edge = np.zeros(n + (2 if m.tips else 0), dtype=int)
    ang = ref.angle(m.quad_s)
    profile = inst.__dict__.get("_face_profile") or face_profile(inst.ring)
    code = edge[:n].copy()
    if np.isinf(profile.crown_radius):
        q = np.interp(ang, installed.angle, installed.line_load)
        phi = np.interp(ang, installed.angle, installed.twist)
        held = (code == 0) & (pressed_edge(profile, q, k, phi) == 0)
    else:
        held = code == 0
    code[held] = FLUSH
    at = ref.theta_tip + np.asarray(theta, dtype=float)
    j = np.clip(np.searchsorted(ang, at), 1, n - 1)
    j = np.where(np.abs(at - ang[j - 1]) <= np.abs(ang[j] - at), j - 1, j)
    tips = edge[n:] if m.tips else np.zeros(2, dtype=int)
    return code[j], np.where(tips == 0, FLUSH, tips)


def face_edge_point(mesh: SolidMesh, side: int) -> SectionLine:
    """The running face's lower (``side`` −1) or upper (+1) edge: the section node a flat
    face rests on where its twist lifts it, weight 1."""
    face, _, _ = running_face(mesh)
    z = mesh.section_points[face, 1]
    return _edge_point(mesh, 0, True, float(z.max() if side > 0 else z.min()),
                       "the running face's edge")


def lifted_strip_rows(mesh: SolidMesh, inst, installed, k: float, code: np.ndarray
                      ) -> tuple[sp.csr_matrix, np.ndarray, np.ndarray, np.ndarray]:
    """The springs of a lifted flat face's pressed strip (the beam's ``liner="patch"``,
    :func:`ringsuite.bore.modes.contact_foundation` with ``strip``): at each arc point
    whose statics' contact line is on an edge (``code`` ±1, :func:`contact_state_at`) and
    whose installed load and twist there lift the face onto that edge
    (:func:`ringsuite.bore.face.lifted_strip`, q and φ interpolated as the beam's), springs
    k/h_f per unit area over [pressed edge, pressed edge + c] on the running face's
    section edges (Gauss points on each edge's part inside, :func:`_edge_points`): k c/h_f
    per unit length, k c²/(2 h_f) about the edge, k c³/(12 h_f) about the strip's centre.
    Returns the radial rows, θ [rad], measures (dz/h_f × r dθ [m]) and where (arc points)
    the strip holds."""
    from ringsuite.bore.face import face_profile, lifted_strip

    profile = inst.__dict__.get("_face_profile") or face_profile(inst.ring)
    arc = _arc_rows(mesh, None)
    theta, dth = arc[2], arc[3]
    on = lifted_strip(profile, np.maximum(installed_line_load_at(inst, installed, theta), 0.0),
                      k, installed_line_load_at(inst, installed, theta, "twist"))
    keep = on.lifted & (code != 0) & (code == np.sign(on.centre))
    edges, ref, _ = running_face(mesh)
    pts = mesh.section_points
    z0, z1 = pts[edges[:, 0], 1], pts[edges[:, -1], 1]
    lo_z, hi_z = float(min(z0.min(), z1.min())), float(max(z0.max(), z1.max()))
    c = np.where(keep, on.width, 0.0)
    lo = np.where(code > 0, hi_z - c, lo_z)
    hi = np.where(code > 0, hi_z, lo_z + c)
    near = (np.maximum(z0, z1) > lo.min()) & (np.minimum(z0, z1) < hi.max())
    if not keep.any():
        near[:] = False
        near[0] = True
    lx, dz, _, eta = _edge_points(pts, edges[near], ref, lo, hi)
    n_pts = lx.shape[1]
    sec_row = np.repeat(np.arange(n_pts), ref.size)
    sec_col = np.repeat(edges[near], n_pts // int(near.sum()), axis=0).ravel()
    B = _swept_operator(mesh, arc, sec_row, sec_col, lx.reshape(theta.size, -1), n_pts,
                        "radial")
    measure = dz / profile.height * dth[:, None] * (mesh.radius + eta)
    return B, np.repeat(theta, n_pts), measure.ravel(), keep


def on_contact_state(mesh: SolidMesh, rows: LinerRows, contact: str, inst, installed,
                     k: float) -> LinerRows:
    """``rows`` (the liner on ``contact`` over the whole arc) in the beam's contact state
    (:func:`contact_state_at`): kept where the face is flush (on ``line``: where the line is
    at the face's middle), the node line of the pressed edge (or the face's middle) with
    weight 1 elsewhere, the springs there on the pressed strip where it holds (not on
    ``line``: the knife edge, like for like with the beam's ``point``); ``rows`` itself
    where the state is flush all round (a crowned face, a face pressed all over:
    unchanged)."""
    chi = _arc_rows(mesh, None)[2]
    code, tip_code = contact_state_at(inst, installed, k, chi)
    base = 0 if contact == "line" else FLUSH
    if contact == "line":
        code, tip_code = np.where(code == FLUSH, 0, code), np.where(tip_code == FLUSH, 0, tip_code)
    if np.all(code == base) and np.all(tip_code == base):
        return rows
    lines = {c: (contact_line_point(mesh) if c == 0 else face_edge_point(mesh, c))
             for c in np.unique(np.r_[code, tip_code]) if c != base}
    parts = [(rows, np.repeat(code == base, rows.theta.size // code.size))]
    for c, line in lines.items():
        parts.append((_line_rows(mesh, line), code == c))
    z_of = {c: float((line.interp @ mesh.section_points[:, 1])[0]) for c, line in lines.items()}
    z_of[base] = rows.line_z
    dth = _arc_rows(mesh, None)[3]
    line_z = float(sum(z_of[c] * dth[code == c].sum() for c in z_of) / dth.sum())
    tips = tuple(rows.tips[i] if tip_code[i] == base else lines[tip_code[i]]
                 for i in range(2))
    used = set(np.unique(code).tolist()) - ({base} if rows.holds_tilts else set())
    holds = bool((rows.holds_tilts and np.any(code == base)) or len(used) > 1)
    radial = sp.vstack([p.radial for p, _ in parts]).tocsr()
    theta = np.concatenate([p.theta for p, _ in parts])
    measure = np.concatenate([p.measure * on for p, on in parts])
    springs = None
    if contact != "line" and np.any(code != 0):   # a lifted face: the springs on its strip
        Bs, th_s, w_s, strip = lifted_strip_rows(mesh, inst, installed, k, code)
        if strip.any():
            edge_line = np.concatenate([np.zeros(p.theta.size, bool) if c is None else
                                        np.repeat(on & strip, p.theta.size // on.size)
                                        for (p, on), c in zip(parts, [None, *lines],
                                                              strict=True)])
            springs = (sp.vstack([radial, Bs]).tocsr(), np.r_[theta, th_s],
                       np.r_[np.where(edge_line, 0.0, measure),
                             w_s * np.repeat(strip, th_s.size // strip.size)])
    return LinerRows(radial, sp.vstack([p.tangential for p, _ in parts]).tocsr(), theta,
                     measure, np.concatenate([p.radius for p, _ in parts]), tips, line_z,
                     rows.rolling, holds, springs)


def tip_operator(mesh: SolidMesh, rows: LinerRows, direction: str):
    """The component ``direction`` of the displacement at the two tips' contact points
    (``rows.tips`` at θ = 0 and the arc's end): B (rows, n_dof), each row's weight, its
    tip (0, 1) and its distance from the bore's axis [m]."""
    parts = [line_operator(mesh, line, direction, at=np.array([at]))
             for line, at in zip(rows.tips, (0.0, mesh.arc_angle), strict=True)]
    return (sp.vstack([p[0] for p in parts]).tocsr(), np.concatenate([p[2] for p in parts]),
            np.concatenate([np.full(p[2].size, i) for i, p in enumerate(parts)]),
            np.concatenate([mesh.radius + line.eta for line in rows.tips]))


def installed_line_load_at(inst, installed, theta: np.ndarray, field: str = "line_load"
                           ) -> np.ndarray:
    """The installed line load [N/m of bore] at the solid mesh's angles ``theta`` [rad]
    (``field``: another of the state's samples at ``installed.angle``, its ``twist``
    [rad]), interpolated as the beam's in-bore modes take it at their quadrature points."""
    return np.interp(inst.ref.theta_tip + theta, installed.angle, getattr(installed, field))
