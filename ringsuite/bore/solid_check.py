"""The 3D solid check of the installed ring (issue 22): the beam's contact load on the solid.

The beam's installation (:class:`~ringsuite.bore.install.Installation`, round bore) gives
the line load q(θ) on the liner and the tip forces. Here the same loads go onto the 3D
solid of the same free ring, and two things are measured: how close the loaded solid's
running face comes to the bore (it should touch it everywhere the beam says it does), and
its static twist against the beam's.

The solid is linear about the **installed circle** (centroid radius R = D/2 − e, the free
ring's developed length L, the beam's reference; docs/bore.md "The 3D solid check"): its
stress-free state is the free shape, held as the fibre eigenstrain of the free shape's
metric on that circle,

    ε* = e*(s, η) t ⊗ t,   e* = (1 + η κ_f(s)) / (1 + η/R) − 1 = −η (1/R − κ_f(s)) R / r,

exact for any rotation between the free and the installed ring (the only linearisation is
in the strain, ~1e-3, and in the micrometres of the installed state about the circle).
The contact load is the beam's q (per unit bore length: on this circle the running face
lies on the bore, so per unit face length too), spread over the running face's height,
plus the tip forces (:func:`ringsuite.solid.loads.running_face_load`); a gas pressure
behind the ring is on the beam (its installed state) and on the solid's inner face
(:func:`ringsuite.solid.loads.inner_face_load`) alike; the rigid motions are held by mass
orthogonality (:func:`ringsuite.solid.statics.solve_static`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import CubicSpline

from ringsuite.bore.bore import Bore
from ringsuite.bore.install import Installation
from ringsuite.bore.result import InstalledRing
from ringsuite.bore.solid_liner import _arc_points
from ringsuite.errors import RingsuiteError
from ringsuite.free_shape.shape import FreeShape
from ringsuite.ring import Ring
from ringsuite.solid.elements import gll_points, lagrange_line
from ringsuite.solid.loads import (
    eigenstrain_load,
    inner_face_load,
    running_face,
    running_face_load,
)
from ringsuite.solid.mesh import MeshSpec, SolidMesh, build_mesh, mesh_level
from ringsuite.solid.model import assemble_upper
from ringsuite.solid.modes import centroid_line
from ringsuite.solid.statics import solve_static

#: Samples of the running-face line per arc element.
FACE_SAMPLES = 24


@dataclass(frozen=True, eq=False)
class SolidCheck:
    """The beam's installed load on the 3D solid, one beam variant (SI).

    Attributes
    ----------
    shear : bool
        Whether the beam that gave the load (and the twist compared) had shear deformation.
    face_angle : numpy.ndarray
        Angles θ from the gap's centre [rad] of the running-face samples (axial middle).
    face_deviation : numpy.ndarray
        r − D/2 of the loaded solid's running face there [m], after the in-plane
        translation that fits it best (the bore's centring; least squares over the samples).
    face_deviation_raw : numpy.ndarray
        The same without the fitted translation (the mass-orthogonal position) [m].
    free_gap : float
        m: the free ring's tip-to-tip distance on the running face [m].
    closed_gap : float
        s₁: the beam's installed closed gap [m].
    station_angle : numpy.ndarray
        θ [rad] of the solid's node stations.
    twist_solid, twist_beam : numpy.ndarray
        Static twist φ [rad] (right-handed about e_θ) at the stations: the solid's
        least-squares section rotation, the beam's interpolated.
    twist_difference : numpy.ndarray
        φ_solid − φ_beam less its least-squares tilt a cos θ + b sin θ [rad] (a rigid tilt
        twists the ring by a first harmonic; each model holds its tilts by its own mass
        orthogonality).
    n_dof : int
        The solid's DOFs.
    timings_s : dict
        ``beam``, ``assemble``, ``loads``, ``solve`` wall times [s].
    """

    shear: bool
    face_angle: np.ndarray
    face_deviation: np.ndarray
    face_deviation_raw: np.ndarray
    free_gap: float
    closed_gap: float
    station_angle: np.ndarray
    twist_solid: np.ndarray
    twist_beam: np.ndarray
    twist_difference: np.ndarray
    n_dof: int
    timings_s: dict = field(default_factory=dict)

    @property
    def face_error(self) -> float:
        """max |r − D/2| over the running-face line / the free gap m [-]."""
        return float(np.abs(self.face_deviation).max() / self.free_gap)

    @property
    def twist_error(self) -> float:
        """max |φ_solid − φ_beam − tilt| / max |φ_beam| over the stations [-]."""
        return float(np.abs(self.twist_difference).max() / np.abs(self.twist_beam).max())

    @property
    def twist_error_raw(self) -> float:
        """max |φ_solid − φ_beam| / max |φ_beam|, each model's own tilts kept [-]."""
        return float(np.abs(self.twist_solid - self.twist_beam).max()
                     / np.abs(self.twist_beam).max())

    def at_back(self) -> tuple[float, float]:
        """(solid, beam) twist at the station nearest the back θ = π [rad]."""
        j = int(np.argmin(np.abs(self.station_angle - math.pi)))
        return float(self.twist_solid[j]), float(self.twist_beam[j])


def installed_circle_ring(ring: Ring, radius: float) -> Ring:
    """The ring as the circle of centroid radius ``radius`` [m] with its developed length
    (the installed reference the solid is meshed on)."""
    return Ring(ring.section, ring.material, radius, 2.0 * math.pi * radius - ring.length,
                ring.shape)


def free_curvature(ring: Ring):
    """κ_f(s) [1/m] of the free ring (its free shape, or its circle)."""
    fs = ring.free_shape or FreeShape.circle(ring.radius, ring.gap)
    return fs.kappa


def fibre_eigenstrain(kappa_f, radius: float):
    """e*(s, η, ζ) = −η (1/R − κ_f(s)) / (1 + η/R): the free shape's fibre strain on the
    circle R (docs/bore.md)."""
    def strain(s: np.ndarray, eta: np.ndarray, zeta: np.ndarray) -> np.ndarray:
        return -eta * (1.0 / radius - kappa_f(s)) / (1.0 + eta / radius)
    return strain


def _face_line(mesh: SolidMesh, z: float) -> tuple[np.ndarray, np.ndarray]:
    """Interpolation of the running face's line at axial offset ``z`` [m] from the
    centroid: per arc element the layers' weights (FACE_SAMPLES, p + 1) and, for the
    section, the face edge's nodes and weights."""
    face, ref, _ = running_face(mesh)
    pts = mesh.section_points
    z0, z1 = pts[face[:, 0], 1], pts[face[:, -1], 1]
    lo, hi = np.minimum(z0, z1), np.maximum(z0, z1)
    e = int(np.flatnonzero((lo <= z + 1e-12) & (z <= hi + 1e-12))[0])
    xi = 2.0 * (z - z0[e]) / (z1[e] - z0[e]) - 1.0
    lz, _ = lagrange_line(np.array([xi]), ref)
    chi = np.linspace(-1.0, 1.0, FACE_SAMPLES)
    la, _ = lagrange_line(chi, gll_points(mesh.arc_order))
    return face[e], lz[0], la


def face_line_load(mesh: SolidMesh, line_load, z: float,
                   tip_forces: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    """Consistent nodal forces [N per DOF] of a radial line load q(s) on the running face's
    line at axial offset ``z`` [m] from the centroid: the beam's contact line where a flat
    face rests on an edge (a section node line), where :func:`~ringsuite.solid.loads.
    running_face_load` spreads it over the face's height (the same resultant).
    ``line_load(s)`` [N per m of the line's length] at the arc coordinate s [m]
    (``mesh.arc``'s), pressing inward; ``tip_forces`` [N] at the line's two ends."""
    nodes, wz, _ = _face_line(mesh, z)
    m = len(mesh.section_points)
    chi, wchi, L = _arc_points(mesh)
    _, dL = lagrange_line(chi, gll_points(mesh.arc_order))
    edges, layers = mesh.element_edges(), mesh.element_layers()
    out = np.zeros((mesh.n_nodes, 3))
    for k in range(mesh.n_arc):
        idx = layers[k][:, None] * m + nodes[None, :]                 # (p + 1, k)
        X = np.einsum("cl,k,lkd->cd", L, wz, mesh.nodes[idx])
        ds = np.linalg.norm(np.einsum("cl,k,lkd->cd", dL, wz, mesh.nodes[idx]), axis=1)
        theta = edges[k] + 0.5 * (chi + 1.0) * (edges[k + 1] - edges[k])
        q = np.asarray(line_load(mesh.radius * theta), dtype=float)
        t = -(q * wchi * ds)[:, None] * _radial(X)                     # (nχ, 3)
        np.add.at(out, idx, np.einsum("cd,cl,k->lkd", t, L, wz))
    for k, at, P in ((0, -1.0, tip_forces[0]), (mesh.n_arc - 1, 1.0, tip_forces[1])):
        if P and not mesh.closed:
            La = lagrange_line(np.array([at]), gll_points(mesh.arc_order))[0][0]
            idx = layers[k][:, None] * m + nodes[None, :]
            X = np.einsum("l,k,lkd->d", La, wz, mesh.nodes[idx])
            np.add.at(out, idx, -P * np.einsum("d,l,k->lkd", _radial(X[None])[0], La, wz))
    return out.ravel()


def _radial(X: np.ndarray) -> np.ndarray:
    """The unit radial directions (n, 3) at the points ``X`` (n, 3)."""
    return X * [1.0, 1.0, 0.0] / np.hypot(X[:, 0], X[:, 1])[:, None]


def contact_load(mesh: SolidMesh, inst: Installation, res: InstalledRing) -> np.ndarray:
    """The beam's installed contact load [N per DOF] on the solid where the beam has it:
    over the running face's height where the contact line is at the face's middle (a
    flat face pressed all over, a crown's tip), on the face's edge line where a flat face
    rests on it (:func:`face_line_load`; ``res.contact_line_m``)."""
    R, theta_t = inst.ref.radius, inst.ref.theta_tip
    s = R * (res.angle - theta_t)
    line = np.asarray(res.contact_line_m, dtype=float)
    if not line.size or not np.any(line):
        return running_face_load(mesh, CubicSpline(s, res.line_load), res.tip_forces)
    z0 = inst.ref.geometry.z_contact
    tips = np.asarray(res.tip_forces, dtype=float)
    tip_line = np.asarray(inst.contact_offset[-2:] if inst.mult.tips else [0.0, 0.0])
    out = np.zeros(mesh.n_dof)
    for dz in np.unique(np.r_[line, tip_line]):
        at = (line == dz).astype(float)
        q = CubicSpline(s, res.line_load * at)
        P = tuple(np.where(tip_line == dz, tips, 0.0))
        out += (running_face_load(mesh, q, P) if dz == 0.0
                else face_line_load(mesh, q, z0 + dz, P))
    return out


def face_positions(mesh: SolidMesh, u: np.ndarray, z: float) -> np.ndarray:
    """Deformed positions X + u [m] (n, 3) of the running face's line at axial offset
    ``z`` from the centroid, FACE_SAMPLES per arc element."""
    nodes, wz, la = _face_line(mesh, z)
    m = len(mesh.section_points)
    x = (mesh.nodes + u.reshape(-1, 3))
    line = np.einsum("k,skd->sd", wz, x.reshape(-1, m, 3)[:, nodes])  # per station
    lay = mesh.element_layers()
    return np.einsum("cl,eld->ecd", la, line[lay]).reshape(-1, 3)


def _contact_line_positions(mesh: SolidMesh, u: np.ndarray, z: float,
                            res: InstalledRing, theta_tip: float) -> np.ndarray:
    """:func:`face_positions` on the beam's contact line of ``res``: the face's middle
    ``z`` [m], or the edge a flat face rests on (``res.contact_line_m``), sample by
    sample (the nearest of the beam's)."""
    p = face_positions(mesh, u, z)
    line = np.asarray(res.contact_line_m, dtype=float)
    if not line.size or not np.any(line):
        return p
    theta = theta_tip + np.unwrap(np.arctan2(p[:, 1], p[:, 0]))      # the beam's angle
    at = line[np.clip(np.searchsorted(res.angle, theta), 0, line.size - 1)]
    for dz in np.unique(at[at != 0.0]):
        p[at == dz] = face_positions(mesh, u, z + dz)[at == dz]
    return p


def _fit_translation(theta: np.ndarray, dev: np.ndarray) -> np.ndarray:
    A = np.column_stack([np.cos(theta), np.sin(theta)])
    return dev - A @ np.linalg.lstsq(A, dev, rcond=None)[0]


def _beam_twist(res: InstalledRing, theta: np.ndarray) -> np.ndarray:
    """The beam's linear twist at ``theta`` (the solid here is linear too)."""
    return CubicSpline(res.angle, res.linear_twist)(theta)


@dataclass(frozen=True, eq=False)
class InstalledSolid:
    """The installed circle's solid with the beam's installed loads on it (SI).

    Attributes
    ----------
    mesh : SolidMesh
        The solid on the installed circle (centroid radius R, the free length L).
    K_upper, M_node : scipy.sparse.csr_matrix
        K's upper triangle [N/m] and the node mass [kg] (:func:`assemble_upper`).
    strain : callable
        The free shape's fibre eigenstrain e*(s, η, ζ) [-] (:func:`fibre_eigenstrain`).
    loads : dict
        Per beam variant (shear False/True): f* + the face load (+ the gas on the inner
        face) [N per DOF].
    beams : dict
        Per beam variant: the beam's :class:`~ringsuite.bore.result.InstalledRing`.
    installation : Installation
        The first variant's installation (its reference: R, θ_tip, the geometry).
    gas_pressure : float
        Gauge gas pressure behind the ring [Pa] (0: none), on the beam and the solid.
    timings_s : dict
        ``beam``, ``assemble``, ``loads`` wall times [s].
    """

    mesh: SolidMesh
    K_upper: object
    M_node: object
    strain: object
    loads: dict
    beams: dict
    installation: Installation
    gas_pressure: float = 0.0
    timings_s: dict = field(default_factory=dict)


def installed_solid(ring: Ring, diameter: float, spec: MeshSpec | None = None,
                    shears: tuple[bool, ...] = (False, True), gas_pressure: float = 0.0,
                    edges: bool = True) -> InstalledSolid:
    """The beam's installation of ``ring`` in a round bore of ``diameter`` [m] (one per beam
    variant in ``shears``) and the solid of mesh ``spec`` (default rung 2) loaded by it;
    ``gas_pressure`` [Pa] behind the ring on both (the beam's installed state with it, the
    solid's inner face); ``edges``: the beam's contact line on the edge a flat face rests
    on (False: at the face's middle; ``Installation.solve``), the solid's load there
    (:func:`contact_load`)."""
    if ring.gap == 0.0 and ring.free_shape is None:
        raise RingsuiteError("the solid check closes a split ring into its bore; this ring is "
                             "closed (gap 0): it has no free shape to install")
    spec = spec or mesh_level(2)
    t0 = time.perf_counter()
    installs = {sh: Installation(ring, diameter, shear=sh) for sh in shears}
    bore = Bore(diameter, gas_pressure=gas_pressure)
    results = {sh: inst.solve(bore, second_order=False, edges=edges)   # linear, as the solid
               for sh, inst in installs.items()}
    inst = installs[shears[0]]
    R = inst.ref.radius
    mesh = build_mesh(installed_circle_ring(ring, R), spec, "free-free")
    t1 = time.perf_counter()
    K, Ms = assemble_upper(mesh, ring.material)
    t2 = time.perf_counter()
    strain = fibre_eigenstrain(free_curvature(ring), R)
    f_star, _ = eigenstrain_load(mesh, ring.material, strain)
    f_star = f_star + inner_face_load(mesh, bore.gas_pressure)
    loads = {}
    for sh, res in results.items():
        installs[sh].use_line_of(res)
        loads[sh] = f_star + contact_load(mesh, installs[sh], res)
    return InstalledSolid(mesh, K, Ms, strain, loads, results, inst, bore.gas_pressure,
                          {"beam": t1 - t0, "assemble": t2 - t1,
                           "loads": time.perf_counter() - t2})


def solid_check(ring: Ring, diameter: float, spec: MeshSpec | None = None,
                shears: tuple[bool, ...] = (False, True), gas_pressure: float = 0.0,
                edges: bool = True) -> dict[bool, SolidCheck]:
    """The beam's installed load (one per beam variant in ``shears``) on the 3D solid of
    ``ring`` in a round bore of ``diameter`` [m], mesh ``spec`` (default rung 2), with a gas
    pressure ``gas_pressure`` [Pa] behind the ring on both models."""
    sol_in = installed_solid(ring, diameter, spec, shears, gas_pressure, edges)
    mesh, ref = sol_in.mesh, sol_in.installation.ref
    t0 = time.perf_counter()
    sol = solve_static(mesh, sol_in.K_upper, sol_in.M_node,
                       np.column_stack([sol_in.loads[sh] for sh in shears]))
    timings = dict(sol_in.timings_s, solve=time.perf_counter() - t0)
    fs = ring.free_shape or FreeShape.circle(ring.radius, ring.gap)
    m_free = fs.gap(ref.geometry.outer)
    out = {}
    for i, sh in enumerate(shears):
        u = sol.displacement[:, i]
        p = _contact_line_positions(mesh, u, ref.geometry.z_contact, sol_in.beams[sh],
                                    ref.theta_tip)
        th = np.unwrap(np.arctan2(p[:, 1], p[:, 0]))
        raw = np.hypot(p[:, 0], p[:, 1]) - 0.5 * diameter
        phi = centroid_line(mesh, u.reshape(1, -1, 3)).phi[0]
        st = ref.theta_tip + mesh.theta
        beam = _beam_twist(sol_in.beams[sh], st)
        out[sh] = SolidCheck(sh, ref.theta_tip + th, _fit_translation(th, raw), raw, m_free,
                             sol_in.beams[sh].closed_gap, st, phi, beam,
                             _fit_translation(mesh.theta, phi - beam), mesh.n_dof, timings)
    return out


@dataclass(frozen=True, eq=False)
class PrestressedTwist:
    """The twist with the installed pre-stress, beam against 3D solid, under the same
    problem: the beam's linear installed loads held fixed (dead, at the face's material
    points), K + K_σ of the linear state, the six rigid motions held mass-orthogonally
    (SI; docs/bore.md, "The second-order twist").

    Attributes
    ----------
    station_angle : numpy.ndarray
        θ [rad] of the solid's node stations.
    twist_solid, twist_beam : numpy.ndarray
        The twist with the pre-stress [rad]: the solid's least-squares section rotation,
        the beam's (:func:`~ringsuite.bore.second_order.dead_load_displacement`).
    linear_solid, linear_beam : numpy.ndarray
        The same without it [rad].
    twist_difference : numpy.ndarray
        φ_solid − φ_beam less its least-squares tilt a cos θ + b sin θ [rad].
    installed : numpy.ndarray
        The beam's installed second-order twist there (in contact, the liner's load
        towards the bore's axis, the mean plane held) [rad].
    peak_stress : float
        Largest |σ₀| component at the solid's quadrature points [Pa].
    n_dof : int
        The solid's DOFs.
    """

    station_angle: np.ndarray
    twist_solid: np.ndarray
    twist_beam: np.ndarray
    linear_solid: np.ndarray
    linear_beam: np.ndarray
    twist_difference: np.ndarray
    installed: np.ndarray
    peak_stress: float
    n_dof: int

    @property
    def twist_error(self) -> float:
        """max |φ_solid − φ_beam − tilt| / max |φ_beam| over the stations [-]."""
        return float(np.abs(self.twist_difference).max() / np.abs(self.twist_beam).max())

    def back_factors(self) -> tuple[float, float]:
        """(solid, beam): the twist at the back over the linear one [-]."""
        j = int(np.argmin(np.abs(self.station_angle - math.pi)))
        return (float(self.twist_solid[j] / self.linear_solid[j]),
                float(self.twist_beam[j] / self.linear_beam[j]))


def prestressed_check(ring: Ring, diameter: float, spec: MeshSpec | None = None
                      ) -> PrestressedTwist:
    """The twist with the installed pre-stress of ``ring`` in a round bore of ``diameter``
    [m]: the solid's initial-stress stiffness K_σ (:mod:`ringsuite.solid.prestress`) of
    its linear installed state, (K + K_σ) u = f with the rigid motions held exactly
    (:func:`ringsuite.solid.statics.solve_held`), against the beam's same problem; the
    Euler beam's load (mesh ``spec``, default rung 2)."""
    import scipy.sparse as sp

    from ringsuite.bore.second_order import dead_load_displacement
    from ringsuite.solid.prestress import initial_stress_stiffness
    from ringsuite.solid.statics import solve_held

    sol_in = installed_solid(ring, diameter, spec, shears=(False,))
    mesh, U, Ms, f = sol_in.mesh, sol_in.K_upper, sol_in.M_node, sol_in.loads[False]
    u0 = solve_static(mesh, U, Ms, f).displacement
    Ks, peak = initial_stress_stiffness(mesh, ring.material, u0, sol_in.strain)
    u1 = solve_held(mesh, sp.triu(U + sp.triu(U, 1).T + Ks).tocsr(), Ms, f)
    phi0, phi1 = (centroid_line(mesh, u.reshape(1, -1, 3)).phi[0] for u in (u0, u1))
    inst, res = sol_in.installation, sol_in.beams[False]
    d = inst.ref.model.disc
    st = inst.ref.theta_tip + mesh.theta
    at = d.evaluate(inst.ref.radius * mesh.theta, "phi", 0)
    beam0, beam1 = (at @ dead_load_displacement(inst, res, p) for p in (False, True))
    return PrestressedTwist(st, phi1, beam1, phi0, beam0,
                            _fit_translation(mesh.theta, phi1 - beam1),
                            CubicSpline(res.angle, inst.solve(Bore(diameter)).twist)(st),
                            peak, mesh.n_dof)


@dataclass(frozen=True)
class GasContactLoad:
    """What the gas behind the ring adds to the contact line load, solid against beam (SI).

    Attributes
    ----------
    pressure : float
        Gauge gas pressure [Pa].
    solid : float
        The solid's: the uniform line load [N per m of bore] on the running face that holds
        the face where it is against the gas on the inner face (least squares over the
        face's line, its in-plane translation fitted out).
    solid_residual : float
        max |face motion left| / max |face motion under the gas alone| with that load [-].
    closed_form : float
        The gas's radial resultant per unit bore length, p ∫ r |dz| / (D/2) over the
        solid's inner face [N/m] (what carries it straight through the section).
    beam : numpy.ndarray
        The beam's q with the gas − q without, at its samples where it touches [N/m].
    beam_closed_form : float
        The beam's p h_g (R + y_g) / (D/2) [N/m] (docs/bore.md, "Gas pressure").
    """

    pressure: float
    solid: float
    solid_residual: float
    closed_form: float
    beam: np.ndarray
    beam_closed_form: float


def gas_contact_load(ring: Ring, diameter: float, pressure: float,
                     spec: MeshSpec | None = None) -> GasContactLoad:
    """The contact line load the gas ``pressure`` [Pa] adds, on the solid of mesh ``spec``
    (default rung 2) and on the (Euler) beam, ``ring`` in a round bore of ``diameter`` [m]."""
    from ringsuite.solid.loads import inner_faces

    inst = Installation(ring, diameter, shear=False)   # one contact line: the face's middle
    with_gas = inst.solve(Bore(diameter, gas_pressure=pressure), second_order=False,
                          edges=False)
    without = inst.solve(Bore(diameter), second_order=False, edges=False)
    touching = (with_gas.line_load > 0.0) & (without.line_load > 0.0)
    mesh = build_mesh(installed_circle_ring(ring, inst.ref.radius), spec or mesh_level(2),
                      "free-free")
    K, Ms = assemble_upper(mesh, ring.material)
    loads = np.column_stack([inner_face_load(mesh, pressure),
                             running_face_load(mesh, lambda s: np.ones_like(s))])
    u = solve_static(mesh, K, Ms, loads).displacement
    z = inst.ref.geometry.z_contact
    x0 = face_positions(mesh, np.zeros(mesh.n_dof), z)
    th = np.arctan2(x0[:, 1], x0[:, 0])
    # the linear radial motion u·e_r of the face's line (|X + u| would add the mm-sized
    # tangential motion's second order of the unbalanced loads alone)
    dev = [_fit_translation(th, np.einsum("pd,pd->p", face_positions(mesh, u[:, i], z) - x0,
                                          np.column_stack([np.cos(th), np.sin(th),
                                                           np.zeros_like(th)])))
           for i in range(2)]
    c = -float(dev[0] @ dev[1] / (dev[1] @ dev[1]))
    left = np.abs(dev[0] + c * dev[1]).max() / np.abs(dev[0]).max()
    face, _, _ = inner_faces(mesh)
    pts = mesh.section_points
    r_dz = np.abs(pts[face[:, -1], 1] - pts[face[:, 0], 1]) * (
        mesh.radius + 0.5 * (pts[face[:, 0], 0] + pts[face[:, -1], 0]))
    geo, R = inst.ref.geometry, inst.ref.radius
    half = 0.5 * diameter
    return GasContactLoad(pressure, c, float(left), pressure * float(r_dz.sum()) / half,
                          (with_gas.line_load - without.line_load)[touching],
                          pressure * geo.gas_height * (R + geo.gas_offset) / half)
