"""The 3D solid's in-bore modes: the installed solid linearised about its installed state.

The beam's in-bore modes (:mod:`ringsuite.bore.modes`) on the 3D solid of the same ring
(docs/bore.md, "The 3D solid in the bore"). The solid is meshed on the installed circle
(:func:`ringsuite.bore.solid_check.installed_circle_ring`; its stress-free state the free
shape's fibre eigenstrain) and vibrates about the static state of the beam's installed
load on it (:func:`ringsuite.solid.statics.solve_static`). To the solid's K join:

* the liner: the beam's k [N/m²] per unit bore length spread as a pressure stiffness
  k / h_f over the running face's height h_f, radial (e_r, as the beam's liner term), on
  the contact arcs (where the beam's q > 0); or on a crowned face's pressed patch only,
  k/(2b) over |z − z_c| < b(θ) = √(3 q ρ / k) (:func:`patch_rows`: the beam's radial k and
  twist stiffness q ρ), or on the beam's contact line; each in the beam's contact state
  (where the statics rest a flat face on an edge, k on that edge's node line:
  :func:`~ringsuite.bore.solid_liner.on_contact_state`); or (``unilateral``, the
  reference) the solid's own contact, k / h_f where its face presses into the liner
  (:func:`unilateral_state`), about which it is then linearised instead of the beam's load;
* with the pre-stress: K_σ of the installed stress (:mod:`ringsuite.solid.prestress`) and
  the stiffness of the contact load, directed at the bore's axis from the face's points,
  ½ ∫ (q / h_f) u_t² / r dA (u_t the face's tangential motion), the tips' forces alike;
* a gas pressure p behind the ring: its load on the inner face in the installed state
  (:func:`ringsuite.solid.loads.inner_face_load`) and, with the pre-stress, its stiffness
  as a follower pressure normal to the deformed face
  (:func:`ringsuite.solid.loads.inner_face_stiffness`; in the ring's plane the beam's);
* a pressing tip: a point contact as in the beam, the tip edge's mean radial motion held
  (one constraint per tip, eliminated);
* optionally the groove's axial support, a line at the lower flank's radial middle.

The mass is the free solid's. One eigensolver (:func:`ringsuite.modal.solve.solve_eigenproblem`).
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.interpolate import CubicSpline

from ringsuite.bore.modes import InBoreSettings
from ringsuite.bore.solid_check import fibre_eigenstrain, free_curvature, installed_circle_ring
from ringsuite.bore.solid_liner import (
    FLUSH,
    contact_state_at,
    flank_point,
    installed_line_load_at,
    line_operator,
    liner_rows,
    tip_operator,
    tip_rolling,
    weighted_gram,
)
from ringsuite.errors import RingsuiteError
from ringsuite.modal.result import ModalResult
from ringsuite.modal.solve import solve_eigenproblem
from ringsuite.resources.memory import MemoryBudget, budget_or_default, resident_bytes
from ringsuite.solid.loads import (
    eigenstrain_load,
    inner_face_load,
    inner_face_stiffness,
)
from ringsuite.solid.memory import plan_solid
from ringsuite.solid.mesh import MeshSpec, SolidMesh, build_mesh, mesh_level
from ringsuite.solid.model import assemble_upper
from ringsuite.solid.modes import modal_result, shift_scale
from ringsuite.solid.prestress import initial_stress_stiffness
from ringsuite.solid.statics import rigid_motions, solve_static


def _elimination(rows: sp.csr_matrix, n: int) -> sp.csr_matrix:
    """T (n, n − c) with C T = 0 for c constraint rows on disjoint DOFs: each row's
    largest entry's DOF expressed by the others."""
    C = rows.tocsr()
    pivots = [C.indices[C.indptr[i] + np.argmax(np.abs(C.data[C.indptr[i]:C.indptr[i + 1]]))]
              for i in range(C.shape[0])]
    keep = np.setdiff1d(np.arange(n), pivots)
    col_of = -np.ones(n, dtype=int)
    col_of[keep] = np.arange(keep.size)
    T = sp.lil_matrix((n, keep.size))
    T[keep, np.arange(keep.size)] = 1.0
    for i, d in enumerate(pivots):
        row = C.getrow(i).tocoo()
        piv = row.data[row.col == d][0]
        others = row.col != d
        T[d, col_of[row.col[others]]] = -row.data[others] / piv
    return T.tocsr()


@dataclass(frozen=True, eq=False)
class InBoreSolid:
    """The solid's in-bore model before its eigen-solve (SI).

    Attributes
    ----------
    mesh : SolidMesh
        The solid on the installed circle.
    K, M : scipy.sparse.csr_matrix
        The in-bore stiffness [N/m] and the mass [kg] over the kept DOFs.
    T : scipy.sparse.csr_matrix
        Kept DOFs → all DOFs (the tips' point contacts eliminated; identity without).
    foundation : scipy.sparse.csr_matrix
        The liner's K_f over all DOFs [N/m].
    rigid_modes : int
        Rigid-body modes left (the rotation about the bore axis; the axial translation
        without the groove; on the contact line without the pre-stress the two tilts; the
        patch holds them).
    held : numpy.ndarray (n_kept, 3), (n_kept, 1) or None
        On the contact line, pre-stressed, without the groove: the groove holds the ring's
        mean plane, the modes are mass-orthogonal to the axial translation and the two
        tilts (each with the translation that keeps the contact line still), Cᵀ x = 0. On
        the face, pre-stressed, with the gas behind a split ring and without the groove:
        mass-orthogonal to the axial translation (the gas's symmetrised follower couples it
        to the tilts by half the gas's net force, which the exact follower does not).
    timings_s : dict
        ``mesh``, ``assemble``, ``statics``, ``stiffness`` wall times [s].
    """

    mesh: SolidMesh
    K: sp.csr_matrix
    M: sp.csr_matrix
    T: sp.csr_matrix
    foundation: sp.csr_matrix
    rigid_modes: int
    held: np.ndarray | None
    timings_s: dict


def _full(K_upper: sp.csr_matrix) -> sp.csr_matrix:
    return (K_upper + sp.triu(K_upper, 1).T).tocsr()


def in_bore_solid(inst, installed, spec: MeshSpec | None = None,
                  settings: InBoreSettings | None = None, contact: str = "face"
                  ) -> InBoreSolid:
    """The in-bore solid of the beam installation ``inst`` in the state ``installed``
    (:meth:`~ringsuite.bore.install.Installation.solve`), mesh ``spec`` (default rung 1),
    the liner on ``contact`` (:func:`contact_points`)."""
    settings = settings or InBoreSettings(installed.bore.contact_stiffness or math.nan)
    ring, ref = inst.ring, inst.ref
    t0 = time.perf_counter()
    mesh = build_mesh(installed_circle_ring(ring, ref.radius), spec or mesh_level(1),
                      "closed" if ring.gap == 0.0 and ring.free_shape is None else "free-free")
    t1 = time.perf_counter()
    t_mesh = t1 - t0
    # the liner's rows first: a section the contact refuses costs no assembly
    if contact == "unilateral" and mesh.closed:
        raise RingsuiteError("contact 'unilateral' closes a split ring's free shape onto the "
                             "liner; this ring is closed (gap 0)")
    rows = liner_rows(mesh, contact, inst, installed, settings.liner_stiffness)
    t_rows = time.perf_counter() - t1
    t1 = time.perf_counter()
    K_upper, M_node = assemble_upper(mesh, ring.material)
    K = _full(K_upper)
    del K_upper
    t2 = time.perf_counter()
    statics, u0 = 0.0, None
    if contact == "unilateral":       # the solid's own contact state: no beam load, no tips
        ts = time.perf_counter()
        load = (eigenstrain_load(mesh, ring.material, fibre_eigenstrain(
            free_curvature(ring), ref.radius))[0]
            + inner_face_load(mesh, installed.bore.gas_pressure))
        own = unilateral_state(mesh, K, M_node, rows, settings.liner_stiffness, load,
                               installed.bore.deviation(ref.theta_tip + rows.theta))
        u0, q = own.displacement, own.line_load
        rows = dataclasses.replace(rows, line_z=own.line_z)
        P, tip_r = np.zeros(2), None
        statics = time.perf_counter() - ts
    else:
        q = installed_line_load_at(inst, installed, rows.theta)
        P = np.zeros(2) if mesh.closed else np.asarray(installed.tip_forces, dtype=float)
        tip_r = None if mesh.closed else tip_operator(mesh, rows, "radial")
    Bs, th_s, w_s = rows.spring_rows()      # a lifted flat face: its pressed strip's
    q_s = q if rows.springs is None else installed_line_load_at(inst, installed, th_s)
    Kf = settings.liner_stiffness * weighted_gram(Bs, w_s * (q_s > 0.0))
    if settings.prestress:
        if u0 is None:
            u0 = _installed_displacement(mesh, ring, ref, installed, M_node, K,
                                         (rows.radial, rows.theta, rows.measure), tip_r, P)
        ts = time.perf_counter()
        strain = (None if mesh.closed else
                  fibre_eigenstrain(free_curvature(ring), ref.radius))
        K_sigma, _ = initial_stress_stiffness(mesh, ring.material, u0, strain)
        statics += time.perf_counter() - ts
        K = K + K_sigma + weighted_gram(rows.tangential,
                                        rows.measure * np.maximum(q, 0.0) / rows.radius)
        if installed.bore.gas_pressure:
            K = K + inner_face_stiffness(mesh, installed.bore.gas_pressure)
        if np.any(P):
            Btt, wt, tip, r_t = tip_operator(mesh, rows, "tangential")
            K = K + weighted_gram(Btt, P[tip] * wt / r_t)
            if rows.rolling is not None:
                K = K + tip_rolling(mesh, rows.rolling, P)
    K = K + Kf
    # the rotation about the axis and the axial translation; on the contact line also the
    # two tilts (each with the translation that keeps the line still; the patch's springs
    # hold them, q ρ against the section's twist; a lifted face's strip k c³/(12 h_f):
    # the bevel's tilts at 61 Hz without the pre-stress, rung 1)
    rigid = 2 if rows.holds_tilts or rows.springs is not None else 4
    M = sp.kron(M_node, sp.identity(3), format="csr")
    held = None
    if settings.groove_stiffness > 0.0:
        Bg, _, wg = line_operator(mesh, flank_point(mesh), "axial")
        K = K + settings.groove_stiffness * weighted_gram(Bg, wg)
        rigid = 1
    elif settings.prestress and (contact in ("line", "patch", "unilateral")
                                 or not rows.holds_tilts):
        # the tilts, unstable under the pre-stress on a line (the liner's load points at the
        # axis): the groove holds the mean plane, as the beam's (bore/modes.py)
        held, rigid = M @ _mean_plane(mesh, rows.line_z), 1
    elif settings.prestress and installed.bore.gas_pressure and not mesh.closed:
        # the gas on a split ring's open inner face: its exact follower stiffness moves no
        # force under a translation (K t = 0) but tilts the net gas force F (an axial force
        # F β); the symmetric part puts F/2 into both, coupling the axial translation nothing
        # holds to the tilts (measured: exactly F/2, 2 bar on the paper's rectangle: the
        # translation at 11.2i Hz). The modes are taken mass-orthogonal to it, where the
        # exact stiffness's translation column vanishes (docs/bore.md)
        held, rigid = M @ rigid_motions(mesh)[:, [2]], 1
    T = sp.identity(mesh.n_dof, format="csr")
    pressing = np.flatnonzero(P > 0.0)
    if pressing.size:   # a pressing tip: its edge's mean radial motion held (point contact)
        Bt_r, wt, tip, _ = tip_r
        C = sp.vstack([sp.csr_matrix(wt[tip == j]) @ Bt_r[tip == j]
                       for j in pressing]).tocsr()
        C.eliminate_zeros()
        T = _elimination(C, mesh.n_dof)
        K, M = (T.T @ K @ T).tocsr(), (T.T @ M @ T).tocsr()
        held = None if held is None else T.T @ held
    K = ((K + K.T) * 0.5).tocsr()
    return InBoreSolid(mesh, K, M, T, Kf, rigid, held,
                       {"mesh": t_mesh, "assemble": t2 - t1, "statics": statics,
                        "stiffness": time.perf_counter() - t2 - statics + t_rows})


#: Active-set passes of the unilateral contact at most (:func:`unilateral_state`).
UNILATERAL_PASSES = 30


@dataclass(frozen=True, eq=False)
class UnilateralState:
    """The solid's own installed state on a unilateral Winkler liner over its running face
    (SI; ``contact="unilateral"``, the reference of docs/bore.md, "The liner follows the
    statics' contact state").

    Attributes
    ----------
    displacement : numpy.ndarray (n_dof,)
        u [m] from the installed circle, mass-orthogonal to the rotation about the bore's
        axis, the axial translation and the two tilts (the held mean plane).
    penetration : numpy.ndarray (rows,)
        e_r · u less the bore's distortion at each liner row [m] (positive: into the liner).
    line_load : numpy.ndarray (rows,)
        k × the penetration where it presses, 0 elsewhere [N/m of bore]: a row's pressure
        k/h_f × penetration times h_f (the rows' measure carries dz/h_f).
    line_z : float
        The contact load's mean axial position [m] from the centroid.
    passes : int
        Active-set solves; ``settled``: whether the last one's pressed set was its start.
    """

    displacement: np.ndarray
    penetration: np.ndarray
    line_load: np.ndarray
    line_z: float
    passes: int
    settled: bool


def _null_pins(mesh: SolidMesh) -> np.ndarray:
    """Two DOFs that hold the rotation about the bore's axis and the axial translation (the
    radial liner's null motions): the tangential and axial components of the section node
    nearest the centroid at the arc's middle station."""
    m = len(mesh.section_points)
    station = int(np.argmin(np.abs(mesh.theta - 0.5 * mesh.arc_angle)))
    node = station * m + int(np.argmin(np.hypot(*mesh.section_points.T)))
    x, y = mesh.nodes[node, :2]
    return np.array([3 * node + (0 if abs(y) > abs(x) else 1), 3 * node + 2])


def unilateral_state(mesh: SolidMesh, K: sp.csr_matrix, M_node: sp.csr_matrix, rows,
                     k: float, load: np.ndarray, gap: np.ndarray | None = None
                     ) -> UnilateralState:
    """u of K u + k Σ_pressed measure (e_r·u − g) B_rᵀ = ``load`` [N per DOF] (``K`` whole
    [N/m], ``rows`` the running face's liner rows, ``k`` [N/m²] the liner's per unit length
    over the face's height, ``gap`` g [m] the bore's radius over D/2 at each row, the
    distortion; None: round): springs only where the face presses into the liner,
    e_r·u > g (the face lies on D/2 in the installed circle). The ring's mean plane held as the
    beam's statics hold it (mass-orthogonal to the rotation about the axis, the axial
    translation and the two tilts, each with the in-plane translation that keeps the
    contact load's mean line still): the groove's, where the liner holds the tilts only by
    its pressed strip. Active sets from the whole face pressed (a semi-smooth Newton on the
    convex energy: each pass one factorisation), until the pressed set repeats
    (:data:`UNILATERAL_PASSES` at most); the radial liner's two null motions pinned
    (:func:`_null_pins`) and the mean plane's four held by multipliers."""
    from ringsuite.modal.factor import factorize
    from ringsuite.modal.storage import lower_csc
    from ringsuite.solid.modes import free_block

    B, meas = rows.radial, rows.measure
    gap = np.zeros(meas.size) if gap is None else np.asarray(gap, dtype=float)
    pins = _null_pins(mesh)
    keep = np.ones(mesh.n_dof, dtype=bool)
    keep[pins] = False
    face = rows.tips[0]
    z = np.tile(face.interp @ mesh.section_points[:, 1], meas.size // face.weights.size)
    R = rigid_motions(mesh)
    null = R[:, [2, 5]]
    M = sp.kron(M_node, sp.identity(3), format="csr")
    pressed, seen, settled, passes, z_c = meas > 0.0, set(), False, 0, float(meas @ z / meas.sum())
    while passes < UNILATERAL_PASSES:
        passes += 1
        Kt = (K + k * weighted_gram(B, meas * pressed)).tocsr()
        f = load + k * (B.T @ (meas * pressed * gap))
        solve, _, _ = factorize([lower_csc(free_block(sp.triu(Kt).tocsr(), keep), "upper")],
                                "auto")
        MN = M @ np.column_stack([R[:, 5], _mean_plane(mesh, z_c)])
        Y = np.column_stack([solve(np.ascontiguousarray(c))
                             for c in np.column_stack([f[keep], MN[keep]]).T])
        y0, Y1 = Y[:, 0], Y[:, 1:]
        K_pf = Kt[pins][:, keep]
        A = np.block([[np.zeros((2, 2)), MN[pins] - K_pf @ Y1],
                      [MN.T @ null, -MN[keep].T @ Y1]])
        x = np.linalg.solve(A, np.r_[f[pins] - K_pf @ y0, -MN[keep].T @ y0])
        u = null @ x[:2]
        u[keep] += y0 - Y1 @ x[2:]
        pen = B @ u - gap
        now = (pen > 0.0) & (meas > 0.0)
        q = np.where(now, k * pen, 0.0)
        z_c = float((meas * q) @ z / (meas @ q))
        if np.array_equal(now, pressed) or now.tobytes() in seen:
            settled = bool(np.array_equal(now, pressed))
            break
        seen.add(pressed.tobytes())
        pressed = now
    q = np.where(pressed, k * pen, 0.0)
    return UnilateralState(u, pen, q, float((meas * q) @ z / (meas @ q)), passes, settled)


def _mean_plane(mesh: SolidMesh, z_c: float) -> np.ndarray:
    """The axial translation and the tilts about X and Y, each tilt with the in-plane
    translation that keeps the contact line (its mean axial position ``z_c`` [m]) still
    (n_dof, 3)."""
    R = rigid_motions(mesh)
    return np.column_stack([R[:, 2], R[:, 3] + z_c * R[:, 1], R[:, 4] - z_c * R[:, 0]])


def _installed_displacement(mesh, ring, ref, installed, M_node, K, face_rows, tip_r, P):
    """u₀: the solid's static answer to the beam's installed load (the free shape's
    eigenstrain, the contact line load over the face's height, the tip forces, the gas on
    the inner face)."""
    Br, th, w = face_rows
    s = ref.radius * (installed.angle - ref.theta_tip)
    q = CubicSpline(s, installed.line_load)(mesh.radius * th)
    f = -(Br.T @ (w * q))
    if np.any(P):
        Bt_r, wt, tip, _ = tip_r
        f = f - Bt_r.T @ (wt * P[tip])
    if not mesh.closed:
        strain = fibre_eigenstrain(free_curvature(ring), ref.radius)
        f = f + eigenstrain_load(mesh, ring.material, strain)[0]
    f = f + inner_face_load(mesh, installed.bore.gas_pressure)
    return solve_static(mesh, sp.triu(K).tocsr(), M_node, f).displacement


#: The in-bore solid holds K whole (not one triangle), K_σ and M whole beside it, and
#: factorises K for its installed state first: its peak is taken as this many times the
#: free solid's planned heap (measured within it: docs/bore.md, docs/resources.md).
IN_BORE_MEMORY_FACTOR = 3


def _check_in_bore_memory(budget: MemoryBudget, inst, spec: MeshSpec | None,
                          n_modes: int) -> None:
    """Refuse the in-bore solid before its mesh when :data:`IN_BORE_MEMORY_FACTOR` times
    the free solid's planned heap is above ``budget``."""
    ring = inst.ring
    bc = "closed" if ring.gap == 0.0 and ring.free_shape is None else "free-free"
    now = resident_bytes()
    plan = plan_solid(installed_circle_ring(ring, inst.ref.radius), spec or mesh_level(1),
                      bc, n_modes)
    need = now + IN_BORE_MEMORY_FACTOR * max(plan["estimate_bytes"] - now, 0.0)
    budget.check(f"the in-bore 3D solid of {plan['n_dof']:,} DOF "
                 f"({IN_BORE_MEMORY_FACTOR}x the free solid's planned heap)", need,
                 "a coarser mesh")


def solid_in_bore_modes(inst, installed, n_modes: int = 8, *, spec: MeshSpec | None = None,
                        stiffness: float | None = None, groove_stiffness: float = 0.0,
                        prestress: bool = True, contact: str = "face",
                        memory: MemoryBudget | None = None) -> ModalResult:
    """The lowest ``n_modes`` elastic modes of the 3D solid installed as ``installed``.

    Arguments as :func:`ringsuite.bore.modes.in_bore_modes`; ``spec`` the solid's mesh
    (default rung 1); ``contact``: the liner over the running face's height (``face``,
    k / h_f), on the beam's contact line (``line``) or on a crown's pressed patch under the
    installed load (``patch``, :func:`patch_rows`). ``model = "solid"``; ``bc`` the
    reference solid's. ``memory`` (None: :func:`ringsuite.resources.memory.default_budget`): before
    the mesh is swept, :data:`IN_BORE_MEMORY_FACTOR` times the free solid's planned heap
    (:func:`ringsuite.solid.memory.plan_solid`) is checked against it, and the eigen
    solve's factorisation before its numeric phase.

    Raises
    ------
    RingsuiteError
        Without a liner stiffness, on a section without a cylindrical running face (``face``)
        or a face neither crowned nor flat (``patch``), or when
        the pre-stressed solid is unstable (ω² < 0);
        :class:`ringsuite.resources.memory.MemoryBudgetError` above ``memory``.
    """
    k = stiffness if stiffness is not None else installed.bore.contact_stiffness
    if k is None:
        raise RingsuiteError("in-bore modes need the liner's contact stiffness (N/m^2): the "
                             "bore's liner is rigid (a constraint, not modelled)")
    settings = InBoreSettings(float(k), float(groove_stiffness), bool(prestress))
    budget = budget_or_default(memory)
    _check_in_bore_memory(budget, inst, spec, n_modes)
    model = in_bore_solid(inst, installed, spec, settings, contact)
    t0 = time.perf_counter()
    mesh, material = model.mesh, inst.ring.material
    try:
        eig = solve_eigenproblem(model.K, model.M, n_modes=n_modes,
                                 rigid_modes=model.rigid_modes,
                                 shift_scale=shift_scale(mesh, material),
                                 constraints=model.held, memory=budget)
    except RingsuiteError as err:
        raise RingsuiteError(f"the solid in the bore: {err} (ω² < 0 means the installed "
                             "solid buckles: give the groove's axial support, or leave out "
                             "the pre-stress)") from err
    if eig.frequencies_hz.size and eig.frequencies_hz[0] < 0.0:
        raise RingsuiteError(f"the installed solid is unstable in the bore (a mode at "
                             f"{-eig.frequencies_hz[0]:.3g}i Hz): give the groove's axial "
                             "support, or leave out the pre-stress")
    timings = dict(model.timings_s, solve=time.perf_counter() - t0)
    shapes = (model.T @ eig.shapes.T).T
    kinetic = np.einsum("ki,ki->k", eig.shapes, (model.M @ eig.shapes.T).T)
    return modal_result(mesh, material, eig, shapes, kinetic,
                        "closed" if mesh.closed else "free-free", timings)


def unlike_beam(inst, installed, contact: str, groove_stiffness: float,
                stiffness: float | None = None, prestress: bool = True) -> tuple[str, ...]:
    """What the solid's in-bore model on ``contact`` (``installed`` of ``inst``) has that
    the beam's like-for-like one has not, one sentence each (empty: like for like). The
    liner follows the beam's contact state on every contact (:func:`contact_state_at`);
    what is left is the ring's tilts: without the groove the beam holds its mean plane
    (``prestress``) or counts the tilts rigid (without it), where the solid's face pressed
    over its height (or a crown's patch, without the pre-stress) holds them elastically
    (docs/bore.md, "The liner follows the statics' contact state"; a lifted face's strip
    holds them in both, "The solid's liner on the lifted face's strip")."""
    if contact == "unilateral":
        return ("the solid rests on the liner in its own contact state (springs over the "
                "face's height where it presses: the reference both models approximate), "
                "not the beam's",)
    if contact == "line" or groove_stiffness > 0.0 or (prestress and contact != "face"):
        return ()
    k = stiffness if stiffness is not None else installed.bore.contact_stiffness
    m, ref = inst.mult, inst.ref
    code, _ = contact_state_at(inst, installed, k, ref.angle(m.quad_s) - ref.theta_tip)
    touching = np.interp(ref.angle(m.quad_s), installed.angle, installed.line_load) > 0.0
    if not np.any((code == FLUSH) & touching):
        return ()
    held = "holds its mean plane" if prestress else "counts them rigid (no pre-stress)"
    return (f"the solid's liner over the face's height (where it is flush) or the crown's "
            f"patch holds the ring's tilts elastically, the beam (no groove) {held}: the "
            "modes with a tilt's share pair poorly (MAC < 0.9) and differ by the tilts' "
            "support" + ("; --solid-contact patch holds the mean plane as the beam"
                         if prestress else ""),)
