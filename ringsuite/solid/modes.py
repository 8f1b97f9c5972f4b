"""Natural modes of the 3D solid ring: shift-invert Lanczos, rigid-body separation, classification.

Solve K φ = ω² M φ with ``scipy.sparse.linalg.eigsh`` in shift-invert mode
around a *negative* shift σ = −(2π·10 Hz)²: K − σM is then positive definite
even for the singular free-free K, so one sparse LU factorisation serves and
the eigenvalues nearest σ are the lowest ones (rigid-body modes first).

**Rigid-body modes.** Free-free, the six rigid motions have ω ≈ 0 up to
round-off; they are the leading modes whose frequency is below
``RIGID_RATIO`` times the first mode above them (see :func:`count_rigid`).

**Centroid-line samples and energy shares.** At each node station (angle θ,
arc s = Rθ) the section's displacement field is reduced to the beam DOFs of
the curved formulation (DESIGN.md): centroid displacement u (radial), v
(tangential), w (axial) as area means, and the twist φ as the
least-squares rotation of the section in its plane,

    φ = ∫ (ζ u_r − η u_z) dA / I_p,   I_p = ∫ (η² + ζ²) dA,

with (η, ζ) the radial/axial offsets from the centroid. The sign makes the
rigid rotation about the X axis read w = R sin θ, φ = −sin θ, which the
curved strain measures κ_op = w'' − φ/R and τ = φ' + w'/R annihilate.
The kinetic-energy shares of a mode are those of this beam reduction,

    E_u = ∫ ρA u² ds,  E_v = ∫ ρA v² ds,  E_w = ∫ ρA w² ds,  E_φ = ∫ ρ I_p φ² ds,

normalised to sum 1 (Simpson's rule on the quadratic stations). A mode is
"in-plane" when E_u + E_v > E_w + E_φ, else "out-of-plane". The share of
the full 3D kinetic energy the beam reduction misses (section deformation,
warping) is reported as ``residual_fraction``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla

from ringsuite.errors import RingsuiteError
from ringsuite.materials import Material
from ringsuite.modal.eigen import mac  # noqa: F401  (re-exported: pairs solid and beam modes)
from ringsuite.section.shape import Section
from ringsuite.solid.elements import gll_points, lagrange_line, section_cell
from ringsuite.solid.mesh import (
    MESH_PRESETS,
    MeshSpec,
    SolidMesh,
    build_mesh,
    check_section,
    section_centroid_radius,
    sweep_mesh,
)
from ringsuite.solid.model import assemble

#: A leading mode is rigid if its frequency is below this fraction of the next one's.
RIGID_RATIO = 1e-2

#: Shift of the shift-invert Lanczos iteration: σ = −(2π · SHIFT_HZ)² [rad²/s²].
SHIFT_HZ = 10.0


@dataclass(frozen=True)
class SolidModalResult:
    """Elastic modes of the 3D solid ring, lowest first.

    Attributes
    ----------
    frequencies_hz : ndarray (k,)
        Natural frequencies of the elastic modes [Hz].
    rigid_body_count : int
        Leading near-zero modes separated off (6 free-free, 0 clamped).
    rigid_frequencies_hz : ndarray
        Their computed frequencies [Hz] (round-off; signed sqrt of ω²).
    mode_shapes : ndarray (k, n_nodes, 3)
        Mass-normalised displacement (global X, Y, Z) at the mesh nodes [kg^-1/2].
    fractions : list of dict
        Per mode kinetic-energy shares ``radial``, ``tangential``, ``axial``,
        ``twist`` (sum 1) of the beam reduction.
    residual_fraction : ndarray (k,)
        Share of the 3D kinetic energy not captured by the beam reduction.
    kinds : list of str
        ``"in-plane"`` or ``"out-of-plane"`` per mode.
    s : ndarray (n_stations,)
        Arc coordinate of the centroid-line samples [m].
    u, v, w : ndarray (k, n_stations)
        Centroid displacement radial / tangential / axial [kg^-1/2].
    phi : ndarray (k, n_stations)
        Section twist about the tangent [rad kg^-1/2] (sign as in DESIGN.md).
    n_dof : int
        Free DOFs of the solved problem.
    element_type : str
        ``"wedge18"`` or ``"hex27"``.
    n_elements : int
        Solid elements in the mesh.
    bc : str
        ``"free-free"`` or ``"clamped-free"``.
    timings : dict
        Wall time [s] of ``mesh``, ``assemble``, ``solve``, ``post``.
    mesh : SolidMesh
        The mesh the modes live on.
    """

    frequencies_hz: np.ndarray
    rigid_body_count: int
    rigid_frequencies_hz: np.ndarray
    mode_shapes: np.ndarray
    fractions: list
    residual_fraction: np.ndarray
    kinds: list
    s: np.ndarray
    u: np.ndarray
    v: np.ndarray
    w: np.ndarray
    phi: np.ndarray
    n_dof: int
    element_type: str
    n_elements: int
    bc: str
    timings: dict = field(default_factory=dict)
    mesh: SolidMesh | None = None

    def to_json(self) -> dict:
        """The ``modes`` JSON schema shared with ``ringsuite modes`` (SI units)."""
        return {
            "modes": [
                {
                    "frequency_hz": float(f),
                    "kind": k,
                    "fractions": {a: float(b) for a, b in fr.items()},
                }
                for f, k, fr in zip(self.frequencies_hz, self.kinds, self.fractions, strict=True)
            ],
            "rigid_body_modes": int(self.rigid_body_count),
            "n_dof": int(self.n_dof),
            "element_type": self.element_type,
            "n_elements": int(self.n_elements),
            "bc": self.bc,
            "timings_s": {k: float(v) for k, v in self.timings.items()},
        }


def count_rigid(freqs: np.ndarray, max_rigid: int = 6) -> int:
    """Number of leading rigid-body modes in ascending ``freqs`` [Hz].

    The largest k ≤ ``max_rigid`` such that every |f_i|, i < k, is below
    ``RIGID_RATIO`` · f_k (the first elastic frequency).
    """
    f = np.abs(np.asarray(freqs, dtype=float))
    for k in range(min(max_rigid, len(f) - 1), 0, -1):
        if np.all(f[:k] < RIGID_RATIO * f[k]):
            return k
    return 0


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


def centroid_line(mesh: SolidMesh, shapes: np.ndarray) -> tuple[np.ndarray, ...]:
    """Beam reduction of displacement fields at every node station.

    Parameters
    ----------
    mesh : SolidMesh
    shapes : ndarray (k, n_nodes, 3)
        Displacement fields in global (X, Y, Z).

    Returns
    -------
    s, u, v, w, phi, area, ip
        Arc coordinate (n_st,); radial, tangential, axial centroid displacement
        and twist (k, n_st); section area A and polar moment I_p about the centroid.
    """
    P, wq, eta_zeta = _section_quadrature(mesh)
    n_st, m = len(mesh.theta), len(mesh.section_points)
    c, s_ = np.cos(mesh.theta), np.sin(mesh.theta)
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
    return mesh.theta * mesh.radius, u, v, w, phi, area, ip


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


def _progress(cb, msg: str) -> None:
    if cb is not None:
        cb(msg)


def solid_modes(
    outer: object,
    holes: Sequence[object] | None,
    radius: float,
    gap: float,
    bc: str = "free-free",
    n_modes: int = 8,
    mesh: str | MeshSpec | None = "medium",
    size: float | None = None,
    material: Material | None = None,
    clamp_arc: float | None = None,
    n_arc: int | None = None,
    cell: str = "auto",
    progress=None,
) -> SolidModalResult:
    """Lowest elastic modes of the 3D solid incomplete ring.

    Parameters
    ----------
    outer, holes
        Section boundary (y radial, z axial) [m]; see :func:`ringsuite.solid.mesh.sweep_mesh`.
    radius : float
        Centroid radius R [m].
    gap : float
        Gap arc length at R [m] (0: closed ring, free only).
    bc : {"free-free", "clamped-free"}
        Clamped-free fixes every node of the face θ = 0 (and, with
        ``clamp_arc``, every node with arc coordinate s ≤ clamp_arc).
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
    material : Material, optional
        E, ν, ρ (G = E/2(1+ν) is implied; see :mod:`ringsuite.solid.model`).
    clamp_arc : float, optional
        Clamped arc length from θ = 0 [m] (the experiment's clamp block).
    n_arc : int, optional
        Override the number of arc elements (of the uniform part, with a preset).
    cell : {"auto", "tri", "quad"}
        Section cell family (auto: structured quad for a rectangle).
    progress : callable(str), optional
        Receives progress messages (the CLI prints them on stderr).

    Returns
    -------
    SolidModalResult
    """
    if bc not in ("free-free", "clamped-free"):
        raise RingsuiteError(f"bc must be 'free-free' or 'clamped-free', got {bc!r}")
    if not (isinstance(n_modes, (int, np.integer)) and n_modes >= 1):
        raise RingsuiteError(f"n_modes must be a positive integer, got {n_modes!r}")
    material = material or Material()
    out, hs = check_section(outer, holes or ())
    h, spec = _preset(mesh, size)
    timings: dict[str, float] = {}
    t0 = time.perf_counter()
    _progress(progress, "meshing ...")
    if spec is not None:
        m = build_mesh(spec, out, hs, radius, gap, bc=bc, n_arc=n_arc, cell=cell)
    else:
        m = sweep_mesh(out, hs, radius, gap, n_arc=n_arc, size=h, cell=cell)
    if bc == "clamped-free" and m.closed:
        raise RingsuiteError("a closed ring (gap = 0) has no end face to clamp")
    timings["mesh"] = time.perf_counter() - t0
    _progress(
        progress,
        f"mesh: {len(m.elements)} {m.element_type} elements, {m.n_nodes} nodes, "
        f"{len(m.section_cells)} section cells x {m.n_arc} arc elements",
    )
    t0 = time.perf_counter()
    _progress(progress, f"assembling K and M ({m.n_dof} DOF) ...")
    K, M = assemble(m, material)
    timings["assemble"] = time.perf_counter() - t0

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
    free = np.flatnonzero(~np.repeat(fixed, 3))
    Kf, Mf = K[free][:, free].tocsc(), M[free][:, free].tocsc()
    n_rigid_max = 6 if bc == "free-free" else 0
    k = n_modes + n_rigid_max
    if k >= len(free) - 1:
        raise RingsuiteError(f"{n_modes} modes requested but the mesh has only {len(free)} DOF")

    t0 = time.perf_counter()
    _progress(progress, f"solving for {k} modes (shift-invert Lanczos, {len(free)} DOF) ...")
    sigma = -((2 * math.pi * SHIFT_HZ) ** 2)
    lu = sla.splu((Kf - sigma * Mf).tocsc(), permc_spec="MMD_AT_PLUS_A")
    opinv = sla.LinearOperator(Kf.shape, matvec=lu.solve, dtype=float)
    try:
        # a fixed start vector: ARPACK's random one makes repeated solves differ at 1e-7
        v0 = np.random.default_rng(0).standard_normal(Kf.shape[0])
        lam, vec = sla.eigsh(Kf, k=k, M=Mf, sigma=sigma, which="LM", OPinv=opinv, v0=v0)
    except sla.ArpackNoConvergence as exc:
        raise RingsuiteError(
            f"the eigen solver did not converge for {k} modes on {len(free)} DOF; "
            "try fewer modes or a different mesh"
        ) from exc
    order = np.argsort(lam)
    lam, vec = lam[order], vec[:, order]
    timings["solve"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    f_all = np.sign(lam) * np.sqrt(np.abs(lam)) / (2 * math.pi)
    n_rigid = count_rigid(f_all, n_rigid_max) if n_rigid_max else 0
    shapes = np.zeros((k, m.n_dof))
    shapes[:, free] = vec.T
    elastic = shapes[n_rigid : n_rigid + n_modes].reshape(-1, m.n_nodes, 3)
    s, u, v, w, phi, area, ip = centroid_line(m, elastic)
    wts = _station_weights(m)
    rho = material.rho
    e_parts = np.stack(
        [
            rho * area * (u**2) @ wts,
            rho * area * (v**2) @ wts,
            rho * area * (w**2) @ wts,
            rho * ip * (phi**2) @ wts,
        ],
        axis=1,
    )
    total_beam = e_parts.sum(axis=1)
    # mass-normalised shapes: full kinetic "energy" φᵀMφ = 1
    flat = elastic.reshape(len(elastic), -1)
    full = np.einsum("ki,ki->k", flat, (M @ flat.T).T)
    shares = e_parts / total_beam[:, None]
    names = ("radial", "tangential", "axial", "twist")
    fractions = [dict(zip(names, map(float, row), strict=True)) for row in shares]
    kinds = ["in-plane" if r[0] + r[1] > r[2] + r[3] else "out-of-plane" for r in shares]
    timings["post"] = time.perf_counter() - t0
    _progress(progress, "done")
    return SolidModalResult(
        frequencies_hz=f_all[n_rigid : n_rigid + n_modes].copy(),
        rigid_body_count=n_rigid,
        rigid_frequencies_hz=f_all[:n_rigid].copy(),
        mode_shapes=elastic,
        fractions=fractions,
        residual_fraction=1.0 - total_beam / full,
        kinds=kinds,
        s=s,
        u=u,
        v=v,
        w=w,
        phi=phi,
        n_dof=len(free),
        element_type=m.element_type,
        n_elements=len(m.elements),
        bc=bc,
        timings=timings,
        mesh=m,
    )


def solid_modes_for_section(
    section: Section,
    radius: float,
    gap: float,
    radius_is: str = "centroid",
    **kwargs,
) -> SolidModalResult:
    """:func:`solid_modes` of a :class:`ringsuite.section.Section`.

    Parameters
    ----------
    section : Section
        The validated section polygon [m] (e.g. ``ringsuite.section.load_section(path)``
        or ``library_section("paper_table3")``).
    radius : float
        Ring radius [m]: the centroid radius, or the outer radius when
        ``radius_is = "outer"`` (converted with the section's exact centroid).
    gap : float
        Gap arc length at the centroid radius [m].
    radius_is : {"centroid", "outer"}
        What ``radius`` measures.
    **kwargs
        Passed on to :func:`solid_modes` (``bc``, ``n_modes``, ``mesh``, ``size``,
        ``material``, ``clamp_arc``, ``n_arc``, ``cell``, ``progress``).

    Returns
    -------
    SolidModalResult
        Its ``mesh.radius`` is the centroid radius used.
    """
    if not isinstance(section, Section):
        raise RingsuiteError(f"expected a Section, got {type(section).__name__}")
    if radius_is not in ("centroid", "outer"):
        raise RingsuiteError(f"radius_is must be 'centroid' or 'outer', got {radius_is!r}")
    if radius_is == "outer":
        radius = section_centroid_radius(radius, section)
    return solid_modes(section.outer, list(section.holes), radius, gap, **kwargs)
