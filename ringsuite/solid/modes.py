"""Natural modes of the 3D solid ring: the one eigensolver, centroid-line reduction, classification.

K φ = ω² M φ is solved on the free DOFs by :func:`ringsuite.modal.solve.solve_eigenproblem`
(sparse shift-invert Lanczos; the shift scale is the first Euler–Bernoulli bending ω²
of the developed ring, with A and I_min of the meshed section and L the centroid arc
length, as for the beam; the closed ring takes the free-free value of L = 2πR).
Free-free and closed the structure has six rigid-body modes and clamped none; the
solver checks that they come out so and splits them off.

**Centroid-line samples and energy shares.** At each node station (angle θ,
arc s = Rθ) the section's displacement field is reduced to the beam DOFs of
the curved formulation (docs/beam_models.md): centroid displacement u (radial), v
(tangential), w (axial) as area means, and the twist φ as the
least-squares rotation of the section in its plane,

    φ = ∫ (ζ u_r − η u_z) dA / I_p,   I_p = ∫ (η² + ζ²) dA,

with (η, ζ) the radial/axial offsets from the centroid. The sign makes the
rigid rotation about the X axis read w = R sin θ, φ = −sin θ, which the
curved strain measures κ_op = w'' − φ/R and τ = φ' + w'/R annihilate.
The kinetic-energy shares of a mode are those of this beam reduction
(:mod:`ringsuite.modal.fractions`, Simpson's rule on the quadratic stations),

    E_u = ∫ ρA u² ds,  E_v = ∫ ρA v² ds,  E_w = ∫ ρA w² ds,  E_φ = ∫ ρ I_p φ² ds,

normalised to sum 1. A mode is "in-plane" when E_u + E_v > E_w + E_φ, else
"out-of-plane". The share of the full 3D kinetic energy the beam reduction misses
(section deformation, warping) is reported as ``residual_fraction`` in the extras.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace

import numpy as np
import scipy.sparse as sp

from ringsuite.errors import RingsuiteError, checked_call
from ringsuite.materials import Material
from ringsuite.modal.fractions import CentroidLine
from ringsuite.modal.result import ModalResult
from ringsuite.modal.solve import first_bending_omega2, solve_eigenproblem
from ringsuite.modal.storage import KroneckerMass, lower
from ringsuite.resources.memory import MemoryBudget, budget_or_default
from ringsuite.ring import Ring
from ringsuite.solid import two_level
from ringsuite.solid.elements import gll_points, lagrange_line, section_cell
from ringsuite.solid.memory import check_solid, check_uniform_sweep, coarse_counts, swept_share
from ringsuite.solid.mesh import MESH_PRESETS, MeshSpec, SolidMesh, build_mesh, sweep_mesh
from ringsuite.solid.model import assemble_upper, swept_stiffness_and_mass


@dataclass(frozen=True)
class SolidExtras:
    """What only the solid reports about its modes.

    Attributes
    ----------
    mesh : SolidMesh
        The mesh the modes live on (``mesh.radius`` is the centroid radius used).
    residual_fraction : ndarray, shape (k,)
        Share of each mode's 3D kinetic energy the centroid-line reduction misses [-].
    element_type : str
        ``"wedge18"`` or ``"hex27"``.
    n_elements : int
        Solid elements in the mesh.
    timings : dict
        Wall time [s] of ``mesh``, ``assemble``, ``solve``, ``post``.
    solver : dict
        The eigensolver's report (:attr:`ringsuite.modal.solve.Eigenpairs.solver`):
        factorisation used, factor entries, factorisation and Lanczos times [s].
    """

    mesh: SolidMesh
    residual_fraction: np.ndarray
    element_type: str
    n_elements: int
    timings: dict = field(default_factory=dict)
    solver: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        """Element type, element count, wall times [s] and the eigensolver's report."""
        return {"element_type": self.element_type, "n_elements": int(self.n_elements),
                "timings_s": {k: float(v) for k, v in self.timings.items()},
                "solver": dict(self.solver)}

    def mode_dict(self, i: int) -> dict:
        """The residual kinetic fraction of mode ``i``."""
        return {"residual_fraction": float(self.residual_fraction[i])}


def _station_weights(mesh: SolidMesh) -> np.ndarray:
    """Quadrature weights along the arc for the station samples [m].

    The stations of an arc element of order p sit at the GLL points, so the weights are
    the GLL weights scaled to each element's length (Simpson's 1/6, 4/6, 1/6 for p = 2).
    """
    p = mesh.arc_order
    x = gll_points(p)
    g, gw = np.polynomial.legendre.leggauss(p + 1)
    basis, _ = lagrange_line(g, x)
    ref = gw @ basis  # ∫ l_k over [-1, 1]
    lengths = mesh.radius * np.diff(mesh.element_edges())
    wts = np.zeros(len(mesh.theta))
    np.add.at(wts, mesh.element_layers().ravel(), (0.5 * lengths[:, None] * ref[None, :]).ravel())
    return wts


def _section_quadrature(mesh: SolidMesh) -> tuple[sp.csr_matrix, np.ndarray, np.ndarray]:
    """Interpolation P (nq_all, m) to section quadrature points, weights dA, and (η, ζ) there."""
    cell = section_cell(mesh.section_cell_type)
    pts, cells = mesh.section_points, mesh.section_cells
    xe = pts[cells]  # (nc, nsec, 2)
    J = np.einsum("cad,qae->cqde", xe, cell.dN)
    det = np.abs(np.linalg.det(J))
    wq = (det * cell.weights[None, :]).ravel()
    nc, nq = det.shape
    rows = np.repeat(np.arange(nc * nq), cell.n_nodes)
    cols = np.repeat(cells, nq, axis=0).ravel()
    vals = np.tile(cell.N, (nc, 1)).ravel()
    P = sp.csr_matrix((vals, (rows, cols)), shape=(nc * nq, len(pts)))
    return P, wq, P @ pts


def centroid_line(mesh: SolidMesh, shapes: np.ndarray) -> CentroidLine:
    """Beam reduction of displacement fields at every node station.

    Parameters
    ----------
    mesh : SolidMesh
    shapes : ndarray (k, n_nodes, 3)
        Displacement fields in global (X, Y, Z).

    Returns
    -------
    CentroidLine
        Arc coordinate s (n_st,); radial, tangential, axial centroid displacement u, v, w
        and twist φ (k, n_st); Simpson weights along the arc; the section area A and polar
        moment I_p about the centroid, by the section mesh's quadrature.
    """
    P, wq, eta_zeta = _section_quadrature(mesh)
    n_st, m = len(mesh.theta), len(mesh.section_points)
    psi = mesh.station_angle()  # the radial direction of each station (θ on a circle)
    c, s_ = np.cos(psi), np.sin(psi)
    d = shapes.reshape(len(shapes), n_st, m, 3)
    ur = d[..., 0] * c[None, :, None] + d[..., 1] * s_[None, :, None]
    ut = -d[..., 0] * s_[None, :, None] + d[..., 1] * c[None, :, None]
    uz = d[..., 2]
    area = float(wq.sum())
    eta, zeta = eta_zeta[:, 0], eta_zeta[:, 1]
    ip = float(np.sum(wq * (eta**2 + zeta**2)))

    def at_q(f: np.ndarray) -> np.ndarray:  # (k, n_st, m) -> (k, n_st, nq_all)
        return (P @ f.reshape(-1, m).T).T.reshape(f.shape[0], n_st, -1)

    qr, qt, qz = at_q(ur), at_q(ut), at_q(uz)
    u = np.einsum("ksq,q->ks", qr, wq) / area
    v = np.einsum("ksq,q->ks", qt, wq) / area
    w = np.einsum("ksq,q->ks", qz, wq) / area
    phi = np.einsum("ksq,q->ks", zeta[None, None, :] * qr - eta[None, None, :] * qz, wq) / ip
    return CentroidLine(s=mesh.theta * mesh.radius, u=u, v=v, w=w, phi=phi,
                        weights=_station_weights(mesh), area=area, polar_moment=ip)


def shift_scale(mesh: SolidMesh, material: Material, bc: str = "free-free") -> float:
    """The eigensolver's shift scale [rad²/s²]: the developed ring's first bending ω².

    :func:`~ringsuite.modal.solve.first_bending_omega2` with A and the smaller second
    moment about the centroid from the section mesh's quadrature, L the arc length of
    the centroid circle, and the supports of ``bc``.
    """
    _, wq, eta_zeta = _section_quadrature(mesh)
    area = float(wq.sum())
    off = eta_zeta - (wq @ eta_zeta) / area
    i_min = float(min(wq @ off[:, 0] ** 2, wq @ off[:, 1] ** 2))
    supports = "clamped-free" if bc == "clamped-free" else "free-free"  # closed: as the beam
    return first_bending_omega2(material.E, material.rho, area, i_min,
                                mesh.radius * mesh.arc_angle, supports)


def free_block(A: sp.csr_matrix, keep: np.ndarray) -> sp.csr_matrix:
    """The rows and columns ``keep`` (a boolean mask) of a CSR matrix, in one pass.

    Equal to ``A[keep][:, keep]`` (tested) without its intermediate copy of the kept
    rows; the whole matrix itself when every DOF is kept.
    """
    if keep.all():
        return A
    new = np.cumsum(keep) - 1  # old DOF -> new DOF
    sel = np.repeat(keep, np.diff(A.indptr)) & keep[A.indices]
    kept = np.concatenate([[0], np.cumsum(sel)])  # kept entries before each entry
    indptr = kept[A.indptr[np.concatenate([[0], np.flatnonzero(keep) + 1])]]
    indptr = indptr.astype(A.indptr.dtype)
    n = int(keep.sum())
    return sp.csr_matrix((A.data[sel], new[A.indices[sel]].astype(A.indices.dtype), indptr),
                         shape=(n, n))


#: The boundary conditions of the solid: the split ring free or clamped at θ = 0, and the
#: closed ring (gap 0, the sweep over 2π with the seam's nodes shared).
SOLID_BCS: tuple[str, ...] = ("free-free", "clamped-free", "closed")


def rigid_body_count(bc: str) -> int:
    """Rigid-body modes of the solid under ``bc``: six free (split or closed), none clamped."""
    return 0 if bc == "clamped-free" else 6


def check_bc(ring: Ring, bc: str) -> None:
    """``bc`` is one of :data:`SOLID_BCS` and fits the ring's gap: ``closed`` ⇔ gap 0.

    The same rule as the beam's :func:`ringsuite.beam.model.build_model`: a ring of gap 0
    is the closed ring (``bc = "closed"``); a split ring (gap > 0) is free-free or
    clamped-free.
    """
    if bc not in SOLID_BCS:
        raise RingsuiteError(f"bc must be one of {', '.join(SOLID_BCS)}, got {bc!r}")
    if not isinstance(ring, Ring):
        raise RingsuiteError(f"the 3D solid takes a Ring (ringsuite.ring.Ring.from_section), "
                             f"got {type(ring).__name__}")
    if bc == "closed" and ring.gap != 0.0:
        raise RingsuiteError(f"a closed ring has no gap: bc 'closed' needs gap 0, got gap = "
                             f"{ring.gap:g} m")
    if bc != "closed" and ring.gap == 0.0:
        raise RingsuiteError(f"gap 0 is the closed ring: use bc 'closed' (bc {bc!r} needs a "
                             "split ring, gap > 0)")


def _preset(mesh, size: float | None) -> tuple[float | None, MeshSpec | None]:
    """(in-section size, None) for an explicit ``size``, else (None, the preset's MeshSpec)."""
    if size is not None:
        if not (isinstance(size, (int, float)) and math.isfinite(size) and size > 0):
            raise RingsuiteError(f"mesh size must be a positive length, got {size!r}")
        return float(size), None
    if isinstance(mesh, MeshSpec):
        return None, mesh
    if mesh not in MESH_PRESETS:
        raise RingsuiteError(f"mesh must be one of {', '.join(MESH_PRESETS)}, got {mesh!r}")
    return None, MESH_PRESETS[mesh]


def _check_mode_count(n_modes: int, n_rigid: int, n_free: int) -> None:
    """Refuse ``n_modes`` elastic modes (beyond ``n_rigid``) of a mesh of ``n_free`` DOF:
    the sparse solver finds at most n − 2."""
    if n_modes + n_rigid >= n_free - 1:
        raise RingsuiteError(
            f"{n_modes} elastic modes asked of a mesh with {n_free} free DOF, which gives "
            f"at most {n_free - 2 - n_rigid}; ask for fewer or refine the mesh")


def _fixed_nodes(m: SolidMesh, bc: str, clamp_arc: float | None) -> np.ndarray:
    """The clamped nodes (n_nodes,) bool: the face θ = 0 and, with ``clamp_arc``, every
    node with arc coordinate s ≤ clamp_arc (clamped-free); none otherwise."""
    fixed = np.zeros(m.n_nodes, dtype=bool)
    if bc == "clamped-free":
        fixed[m.end_faces[0]] = True
        if clamp_arc is not None:
            if not (math.isfinite(clamp_arc) and 0 <= clamp_arc < m.radius * m.arc_angle):
                raise RingsuiteError(
                    f"clamp_arc must lie in [0, arc length {m.radius * m.arc_angle!r}) m, "
                    f"got {clamp_arc!r}"
                )
            fixed |= m.arc <= clamp_arc * (1 + 1e-12) + 1e-15
    elif clamp_arc is not None:
        raise RingsuiteError("clamp_arc only applies to bc='clamped-free'")
    return fixed


#: The solid's eigensolvers: shift-invert Lanczos on K − σM's factor, or the two-level
#: block iteration (:mod:`ringsuite.modal.block`, :mod:`ringsuite.solid.two_level`).
EIGENSOLVERS: tuple[str, ...] = ("direct", "two-level")

#: The two-level solve of a sweep around the axis applies K from one matrix per arc
#: element length (:mod:`ringsuite.solid.swept_stiffness`) instead of the assembled K;
#: False assembles K (the reference the tests compare it with).
SWEPT_STIFFNESS = True


def stiffness_swept(ring: Ring, eigensolver: str) -> bool:
    """Whether the solve of ``ring`` applies K swept (:data:`SWEPT_STIFFNESS`): the
    two-level solve of a sweep around the axis (no free shape). The one rule of the solve
    and of its memory plan (:func:`ringsuite.solid.memory.swept_share`)."""
    return SWEPT_STIFFNESS and eigensolver == "two-level" and ring.free_shape is None


def _two_level(ring: Ring, m: SolidMesh, spec: MeshSpec | None, bc: str, n_arc, cell: str,
               clamp_arc, fixed: np.ndarray, n_rigid: int):
    """The two-level solve's coarse data for mesh ``m``, or None where it has no coarse
    mesh (:func:`ringsuite.solid.two_level.applies`: the direct solve is used)."""
    if not two_level.applies(m, spec):
        return None
    mc = build_mesh(ring, two_level.coarse_spec(spec), bc=bc, n_arc=n_arc, cell=cell)
    Kc, Mc = assemble_upper(mc, ring.material)
    return two_level.two_level_data(m, mc, Kc, Mc, fixed, _fixed_nodes(mc, bc, clamp_arc),
                                    n_rigid)


def _progress(cb, msg: str) -> None:
    if cb is not None:
        cb(msg)


@checked_call
def solid_modes(
    ring: Ring,
    bc: str = "free-free",
    n_modes: int = 8,
    *,
    mesh: str | MeshSpec | None = "medium",
    size: float | None = None,
    clamp_arc: float | None = None,
    n_arc: int | None = None,
    cell: str = "auto",
    eigensolver: str = "direct",
    progress=None,
    memory: MemoryBudget | None = None,
) -> ModalResult:
    """Lowest elastic modes of the 3D solid ring, split (incomplete) or closed.

    Parameters
    ----------
    ring : Ring
        The ring (:meth:`ringsuite.ring.Ring.from_section` of a section polygon): its
        ``shape`` (y radial, z axial) [m], centroid ``radius`` R [m], ``gap`` at R [m]
        (0: the closed ring, ``bc = "closed"``) and ``material`` (E, ν, ρ; G = E/2(1+ν) is implied,
        see :mod:`ringsuite.solid.model`).
    bc : {"free-free", "clamped-free", "closed"}
        Clamped-free fixes every node of the face θ = 0 (and, with
        ``clamp_arc``, every node with arc coordinate s ≤ clamp_arc). ``closed``: the
        closed ring (``ring.gap`` must be 0; the split ring's bcs need a gap > 0), swept
        over 2π with the seam's nodes shared, six rigid-body modes split off; its
        cos nθ / sin nθ modes come in exactly double pairs (docs/solid_fea.md, "Closed
        rings"): ask for an even number of modes to get whole pairs.
    n_modes : int
        Elastic modes wanted.
    mesh : {"coarse", "medium", "fine", "finer"} or MeshSpec
        Mesh preset or recipe (ignored when ``size`` is given): rungs of the
        p-refinement ladder :func:`ringsuite.solid.mesh.mesh_level`, sized by the
        local wall thickness, graded at re-entrant corners and, clamped-free, along
        the arc toward the clamp (see ``MESH_PRESETS``; measured errors in
        docs/solid_fea.md).
    size : float, optional
        In-section element size [m] of a uniform quadratic mesh (the former
        presets); arc elements are ``ARC_ASPECT`` times longer unless ``n_arc`` is
        given.
    clamp_arc : float, optional
        Clamped arc length from θ = 0 [m] (the experiment's clamp block).
    n_arc : int, optional
        Override the number of arc elements (of the uniform part, with a preset).
    cell : {"auto", "tri", "quad"}
        Section cell family (auto: structured quad for a rectangle).
    eigensolver : {"direct", "two-level"}
        ``direct``: shift-invert Lanczos on the factor of K − σM. ``two-level``: the
        block iteration preconditioned by the factor of the same ring at section order 2
        (:mod:`ringsuite.solid.two_level`; half the memory on the L section's 44k-DOF
        mesh, docs/solid_fea.md); meshes without that coarse mesh (section order 2,
        triangulated sections, ``size``) are solved directly (``extras.solver`` says
        which ran).
    progress : callable(str), optional
        Receives progress messages (the CLI prints them on stderr).
    memory : ringsuite.resources.memory.MemoryBudget, optional
        The budget the solve's estimated peak is checked against before the sweep, the
        assembly and the numeric factorisation (:mod:`ringsuite.solid.memory`); None:
        :func:`ringsuite.resources.memory.default_budget`.

    Returns
    -------
    ModalResult
        ``model = "solid"``; ``extras`` is a :class:`SolidExtras` (its ``solver`` has the
        estimates: ``memory_plan_bytes`` from the mesh, ``memory_estimate_bytes``
        before the numeric factorisation [B]).

    Raises
    ------
    ringsuite.resources.memory.MemoryBudgetError
        When an estimate exceeds ``memory`` (before the allocation it estimates).
    """
    check_bc(ring, bc)
    if not (isinstance(n_modes, (int, np.integer)) and n_modes >= 1):
        raise RingsuiteError(f"n_modes must be a positive integer, got {n_modes!r}")
    if eigensolver not in EIGENSOLVERS:
        raise RingsuiteError(f"eigensolver must be one of {', '.join(EIGENSOLVERS)}, got "
                             f"{eigensolver!r}")
    material = ring.material
    h, spec = _preset(mesh, size)
    budget = budget_or_default(memory)  # (one limit for the whole solve)
    plan: dict = {}

    def before_sweep(cells, n_section, layers, n_stations):
        # (a mesh of too few DOF for the modes is refused as such, not for its memory:
        # the free DOF are at most 3 per node)
        _check_mode_count(n_modes, rigid_body_count(bc), 3 * n_section * n_stations)
        coarse = (coarse_counts(ring, spec, cells, bc, n_arc=n_arc, cell=cell)
                  if eigensolver == "two-level" else None)   # (None: the direct solve)
        share = swept_share(ring, bc, layers, eigensolver) if coarse else 1.0
        plan.update(check_solid(budget, cells, n_section, layers, n_stations,
                                n_modes + rigid_body_count(bc), coarse, share))

    timings: dict[str, float] = {}
    t0 = time.perf_counter()
    _progress(progress, "meshing ...")
    if spec is not None:
        m = build_mesh(ring, spec, bc=bc, n_arc=n_arc, cell=cell, before_sweep=before_sweep)
    else:
        check_uniform_sweep(budget, ring, h, n_arc)  # (before its section is meshed)
        m = sweep_mesh(ring, n_arc=n_arc, size=h, cell=cell, before_sweep=before_sweep)
    timings["mesh"] = time.perf_counter() - t0
    _progress(
        progress,
        f"mesh: {len(m.elements)} {m.element_type} elements, {m.n_nodes} nodes, "
        f"{len(m.section_cells)} section cells x {m.n_arc} arc elements",
    )
    fixed = _fixed_nodes(m, bc, clamp_arc)
    free_dof = ~np.repeat(fixed, 3)
    free = np.flatnonzero(free_dof)
    t0 = time.perf_counter()
    swept = stiffness_swept(ring, eigensolver) and two_level.applies(m, spec)
    _progress(progress, f"assembling {'M and K per arc element' if swept else 'K and M'} "
                        f"({m.n_dof} DOF) ...")
    if swept:  # K applied from one matrix per arc-element length, never assembled
        Kf, M = swept_stiffness_and_mass(m, material, fixed)
        M = lower(M.T).T  # M_s's upper triangle (CSR): half its memory (KroneckerMass.upper)
        held = {"stiffness": "swept", "stiffness_bytes": Kf.nbytes}
    else:
        K, M = assemble_upper(m, material)  # K's upper triangle, the scalar node mass
        Kf, held = free_block(K, free_dof), {}
        del K  # (the free block is K itself when nothing is fixed)
    Mf = KroneckerMass(free_block(M, ~fixed), 3, upper=swept)
    del M
    timings["assemble"] = time.perf_counter() - t0
    n_rigid = rigid_body_count(bc)
    k = n_modes + n_rigid
    _check_mode_count(n_modes, n_rigid, len(free))

    t0 = time.perf_counter()
    tl = (_two_level(ring, m, spec, bc, n_arc, cell, clamp_arc, fixed, n_rigid)
          if eigensolver == "two-level" else None)
    how = "two-level block iteration" if tl is not None else "shift-invert Lanczos"
    _progress(progress, f"solving for {k} modes ({how}, {len(free)} DOF) ...")
    eig = solve_eigenproblem(Kf, Mf, n_modes=n_modes, rigid_modes=n_rigid,
                             shift_scale=shift_scale(m, material, bc),
                             k_triangle="upper", overwrite_k=True, two_level=tl,
                             memory=budget)
    del tl
    del Kf  # (an assembled K: overwritten with K − σM's triangle)
    timings["solve"] = time.perf_counter() - t0
    eig = replace(eig, solver={**eig.solver, "memory_plan_bytes": plan.get("estimate_bytes"),
                               **held})

    shapes = np.zeros((eig.frequencies_hz.size, m.n_dof))
    shapes[:, free] = eig.shapes
    # mass-normalised shapes: full kinetic "energy" φᵀMφ = 1
    full = np.einsum("ki,ki->k", eig.shapes, (Mf @ eig.shapes.T).T)
    result = modal_result(m, material, eig, shapes, full, bc, timings)
    _progress(progress, "done")
    return result


def modal_result(mesh: SolidMesh, material: Material, eig, shapes: np.ndarray,
                 kinetic: np.ndarray, bc: str, timings: dict) -> ModalResult:
    """The solid's :class:`ModalResult` of eigenpairs ``eig`` (their elastic ``shapes``
    (k, n_dof) on all of the mesh's DOFs, and each one's φᵀ M φ ``kinetic`` [-]): the
    centroid-line reduction, kinetic shares, kinds and residual fractions (``timings``
    gets ``post``)."""
    t0 = time.perf_counter()
    elastic = shapes.reshape(-1, mesh.n_nodes, 3)
    line = centroid_line(mesh, elastic)
    parts = line.kinetic_parts()
    fractions = line.fractions()
    kinds = tuple("in-plane" if r[0] + r[1] > r[2] + r[3] else "out-of-plane"
                  for r in fractions)
    timings["post"] = time.perf_counter() - t0
    extras = SolidExtras(mesh=mesh,
                         residual_fraction=1.0 - material.rho * parts.sum(axis=1) / kinetic,
                         element_type=mesh.element_type, n_elements=len(mesh.elements),
                         timings=timings, solver=dict(eig.solver))
    return ModalResult(model="solid", bc=bc, frequencies_hz=eig.frequencies_hz.copy(),
                       shapes=elastic, kinds=kinds, kind_rule="kinetic energy",
                       fractions=fractions, centroid_line=line,
                       rigid_frequencies_hz=eig.rigid_frequencies_hz.copy(),
                       n_dof=int(eig.shapes.shape[1]), cutoff_hz=eig.cutoff_hz, extras=extras)
