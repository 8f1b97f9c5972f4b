"""Structured 3D mesh of the incomplete ring: a quadratic section mesh swept around the axis.

The section (any polygon with holes, or a structured rectangle) is meshed with
quadratic cells in its (y, z) plane and swept around the ring axis Z over the
arc θ ∈ [0, Θ], Θ = 2π − g/R (the gap g is an arc length at the centroid
radius R). The section is placed so that its centroid lies at radius R and
axial position 0: a section point (y, z) goes to the cylindrical position

    r = R + (y − y_c),   Z = z − z_c,   (X, Y) = r (cos θ, sin θ).

Arc stations θ_j = j Θ / (2 n_arc), j = 0 … 2 n_arc, carry the vertex and
mid-edge node layers of the quadratic arc elements. ``gap = 0`` gives the
closed (periodic) ring: the last station is the first one.

A ring with a free shape (``ring.free_shape``, a :class:`~ringsuite.free_shape.FreeShape`,
docs/free_shape.md) is swept along its free centroid line instead (:func:`station_frames`,
the one mapping): a section point goes to

    X(s) + (y − y_c) n(s) + (z − z_c) e_Z,

X(s) the centroid line at arc length s from the first tip (the clamp end) and n(s) its
outward normal, the shape turned about the axis so that n(0) = e_X. The stations stay
uniform in θ = s/R (R the free shape's equivalent radius, so the arc coordinate is s and
the element rules and clamp grading are those of the circle, in arc length); each station
carries its frame angle ψ (n = (cos ψ, sin ψ), t = (−sin ψ, cos ψ)), which is θ on a circle.
A circle free shape gives today's mesh to round-off.

The input is the :class:`ringsuite.ring.Ring` (the one hand-off from a section to the
models, :meth:`ringsuite.ring.Ring.from_section`): its ``shape`` is the validated section
polygon, its ``radius`` the centroid radius and its ``gap`` the gap, all checked there.
Triangular section
meshes come from :func:`ringsuite.section.mesh.triangulate_section` (P2 by
:func:`ringsuite.section.mesh.quadratic_mesh`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ringsuite.errors import RingsuiteError
from ringsuite.ring import Ring
from ringsuite.section.shape import Section
from ringsuite.solid.elements import element_name, gll_points, section_cell_name
from ringsuite.solid.section_mesh import (
    DEFAULT_N_THICK,
    _loops,
    _rectilinear,
    _section_area_centroid,
    graded_section_mesh,
    mesh_section,
)


@dataclass(frozen=True)
class MeshSpec:
    """A swept-mesh recipe that scales with the section (no absolute lengths).

    Attributes
    ----------
    level : int
        Rung of the refinement ladder the spec sits on (:func:`mesh_level`; 0 for a
        hand-made spec).
    n_thick : int
        Elements across the local wall thickness (:func:`local_thickness`) [-].
    section_order : int
        Order q of the Lagrange quadrilaterals of rectilinear sections [-]; other
        sections use P2 triangles with ``tri_n_thick`` elements across a wall.
    tri_n_thick : int
        Elements across the local wall thickness of triangulated sections [-].
    arc_order : int
        Order p of the arc elements [-].
    n_arc : int
        Arc elements over the whole arc, before the clamp grading [-].
    clamp_size : float or None
        Clamped-free only: first arc element at the clamp, as a fraction of the
        section depth (largest extent) [-]; the next ones grow by ``clamp_growth``
        up to the uniform length (:func:`graded_arc_edges`). None: uniform arc.
    clamp_growth : float
        Growth factor of the graded arc elements [-].
    corner_layers : int
        Geometric layers toward each re-entrant corner [-] (0: no grading).
    corner_ratio : float
        Size ratio between successive layers toward a corner [-].
    max_aspect : float
        Largest cell aspect ratio along a wall of a tensor grid [-].
    """

    level: int = 0
    n_thick: int = 1
    section_order: int = 3
    tri_n_thick: int = 2
    arc_order: int = 4
    n_arc: int = 8
    clamp_size: float | None = 0.5
    clamp_growth: float = 2.0
    corner_layers: int = 2
    corner_ratio: float = 0.2
    max_aspect: float = 3.0

    def refined(self) -> MeshSpec:
        """The next rung: section order + 1 (triangles: one more across a wall), arc order + 1."""
        return replace(self, level=self.level + 1 if self.level else 0,
                       section_order=min(8, self.section_order + 1),
                       tri_n_thick=self.tri_n_thick + 1, arc_order=min(10, self.arc_order + 1))

    def coarsened(self) -> MeshSpec:
        """The rung below (orders and triangle count at least 2, 2 and 1)."""
        return replace(self, level=max(0, self.level - 1) if self.level else 0,
                       section_order=max(2, self.section_order - 1),
                       tri_n_thick=max(1, self.tri_n_thick - 1),
                       arc_order=max(2, self.arc_order - 1))


def mesh_level(level: int) -> MeshSpec:
    """Rung ``level`` ≥ 1 of the p-refinement ladder of the presets.

    A fixed geometric mesh (one element across each wall, two geometric layers of
    ratio 0.2 at re-entrant corners, 8 arc elements plus the clamp grading) whose
    orders rise with the level: section order q = level + 1, arc order p = level + 2
    (both capped), triangulated sections ``level`` P2 elements across a wall. Nested
    in the orders on quadrilateral sections, so the frequencies fall monotonically with
    the level there; triangulated sections are re-meshed per rung (not nested).
    """
    if not (isinstance(level, (int, np.integer)) and level >= 1):
        raise RingsuiteError(f"mesh level must be a positive integer, got {level!r}")
    return MeshSpec(level=int(level), section_order=min(8, level + 1),
                    tri_n_thick=level, arc_order=min(10, level + 2))


#: Mesh presets: rungs of :func:`mesh_level` (docs/solid_fea.md has their measured errors).
MESH_PRESETS: dict[str, MeshSpec] = {
    "coarse": mesh_level(1),
    "medium": mesh_level(2),
    "fine": mesh_level(3),
    "finer": mesh_level(4),
}


def rung_name(spec: MeshSpec) -> str:
    """What a message calls ``spec``: its preset's name (``fine``), else ``rung N`` of
    :func:`mesh_level`, else its orders (``section order 2, arc order 2``: a rung below
    ``coarse``, or a recipe off the ladder)."""
    name = next((k for k, v in MESH_PRESETS.items() if v == spec), None)
    if name is not None:
        return name
    if spec.level:
        return f"rung {spec.level}"
    return f"section order {spec.section_order}, arc order {spec.arc_order}"


#: Default ratio of arc element length to in-section element size when only
#: ``size`` is given (quadratic elements tolerate long arc elements well for
#: bending along the ring).
ARC_ASPECT = 8.0


@dataclass(frozen=True)
class SolidMesh:
    """Swept quadratic solid mesh of an (incomplete or closed) ring.

    Attributes
    ----------
    nodes : ndarray (n_nodes, 3)
        Global Cartesian node positions [m]; the ring axis is Z.
    elements : ndarray (n_elements, n_element_nodes)
        Node indices per element, local order ``k * n_sec + a`` (arc layer k,
        section node a), see :mod:`ringsuite.solid.elements`.
    element_type : str
        ``"wedge18"`` or ``"hex27"``.
    arc : ndarray (n_nodes,)
        Arc coordinate s = R θ of each node at the centroid radius [m].
    theta : ndarray (n_stations,)
        Angle of each node station [rad].
    station : ndarray (n_nodes,)
        Station index of each node.
    end_faces : tuple of ndarray
        Node indices on the face θ = 0 and on the face θ = Θ (both empty for
        a closed ring).
    section_points : ndarray (m, 2)
        Section nodes (y, z) relative to the centroid [m]; node ``j*m + i``
        of the mesh is section node i at station j.
    section_cells : ndarray (n_cells, 6 | 9)
        Quadratic section cells (``tri6`` or ``quad9`` ordering).
    radius : float
        Centroid radius R [m].
    gap : float
        Gap arc length g at R [m] (0 for a closed ring).
    arc_angle : float
        Θ = 2π − g/R [rad].
    n_arc : int
        Number of elements along the arc.
    arc_order : int
        Order p of the Lagrange line of the arc elements (p + 1 node layers each;
        2 = quadratic).
    arc_edges : ndarray (n_arc + 1,) or None
        Angles of the arc element boundaries [rad] (None: uniform, j Θ / n_arc).
    frame_angle : ndarray (n_stations,) or None
        Along a free shape: the angle ψ of each station's outward normal
        n = (cos ψ, sin ψ) [rad] (its radial, tangential, axial frame; θ and ``arc``
        then read s/R and s along the free centroid line). None: a circle, ψ = θ.
    """

    nodes: np.ndarray
    elements: np.ndarray
    element_type: str
    arc: np.ndarray
    theta: np.ndarray
    station: np.ndarray
    end_faces: tuple[np.ndarray, np.ndarray]
    section_points: np.ndarray
    section_cells: np.ndarray
    radius: float
    gap: float
    arc_angle: float
    n_arc: int
    arc_order: int = 2
    arc_edges: np.ndarray | None = None
    frame_angle: np.ndarray | None = None

    @property
    def circular(self) -> bool:
        """True for a sweep around the axis (every arc element of one length alike)."""
        return self.frame_angle is None

    def station_angle(self) -> np.ndarray:
        """Angle ψ [rad] of each station's outward normal (radial direction): θ on a
        circle, the free shape's frame along one."""
        return self.theta if self.frame_angle is None else self.frame_angle

    @property
    def closed(self) -> bool:
        """True for the periodic closed ring (gap = 0)."""
        return self.gap == 0.0

    @property
    def n_nodes(self) -> int:
        return self.nodes.shape[0]

    @property
    def n_dof(self) -> int:
        """Number of displacement DOFs before boundary conditions (3 per node)."""
        return 3 * self.nodes.shape[0]

    @property
    def section_cell_type(self) -> str:
        return section_cell_name(self.section_cells.shape[1])

    def element_edges(self) -> np.ndarray:
        """Angles of the arc element boundaries [rad], (n_arc + 1,)."""
        if self.arc_edges is not None:
            return self.arc_edges
        return np.arange(self.n_arc + 1) * self.arc_angle / self.n_arc

    def element_layers(self) -> np.ndarray:
        """Station index of each arc layer of each arc element, (n_arc, p + 1)."""
        p, n_st = self.arc_order, len(self.theta)
        return (p * np.arange(self.n_arc)[:, None] + np.arange(p + 1)[None, :]) % n_st


def graded_arc_edges(
    arc_angle: float, radius: float, n_arc: int, clamp_size: float | None = None,
    growth: float = 2.0,
) -> np.ndarray:
    """Arc element boundaries [rad]: uniform, or refined toward the clamp at θ = 0.

    With ``clamp_size`` the first element is ``clamp_size`` long (arc length at the
    centroid radius [m]) and each next one ``growth`` times longer until the uniform
    length of ``n_arc`` elements over the whole arc is reached; the rest of the arc is
    divided uniformly at that length. The clamp's end effects (warping restraint,
    section distortion) decay over a length of the order of the section depth, which
    uniform arc elements many depths long cannot follow.

    Returns
    -------
    ndarray (n + 1,)
        From 0 to ``arc_angle``.
    """
    length = radius * arc_angle
    h = length / n_arc
    if clamp_size is None or clamp_size >= h:
        return np.arange(n_arc + 1) * arc_angle / n_arc
    sizes = []
    g = clamp_size
    while g < h:
        sizes.append(g)
        g *= growth
    graded = np.cumsum(sizes)
    rest = length - graded[-1]
    n_rest = max(1, math.ceil(rest / h - 1e-9))
    s = np.concatenate([[0.0], graded, graded[-1] + np.arange(1, n_rest + 1) * rest / n_rest])
    return s / radius


# --------------------------------------------------------------------------- the sweep


def _shape(ring: Ring) -> Section:
    """The section polygon of ``ring`` (the solid needs the drawing, not only properties)."""
    if not isinstance(ring, Ring):
        raise RingsuiteError(f"the 3D solid takes a Ring (ringsuite.ring.Ring.from_section), "
                             f"got {type(ring).__name__}")
    if ring.shape is None:
        raise RingsuiteError("the 3D solid needs the section's polygon: build the ring with "
                             "Ring.from_section(a Section, ...), not from properties alone")
    return ring.shape


#: Bytes per arc element of the arc's layout and its node pattern in the memory plan, per
#: node layer of an element (the stations' angles, the layers, the arc graph), an upper
#: bound: what exists before the memory budget can be checked from the counts.
ARC_LAYOUT_BYTES = 200.0

#: Share of the available memory the arc's layout may take before the budget's check.
ARC_LAYOUT_SHARE = 0.1


def _check_sweep_size(n_section: int, p: int, n_stations: int, n_arc: int) -> None:
    """Refuse, before the arc's layout is made, an arc whose layout alone (the arrays that
    exist before ``before_sweep``'s memory check, :data:`ARC_LAYOUT_BYTES` per node layer
    of an element) would take more than :data:`ARC_LAYOUT_SHARE` of the available memory;
    below that the memory budget proper is checked from the counts."""
    from ringsuite.resources.memory import available_memory, format_bytes

    need, have = ARC_LAYOUT_BYTES * (p + 1) * n_arc, available_memory()
    if need > ARC_LAYOUT_SHARE * have:
        raise RingsuiteError(
            f"{n_arc:,} arc elements (n_arc, --n-arc) make a 3D solid of "
            f"{3.0 * n_section * n_stations:,.0f} DOF; the arc's layout alone would need "
            f"{format_bytes(need)}, more than a tenth of the {format_bytes(have)} this "
            f"machine has available: fewer arc elements")


def sweep_mesh(
    ring: Ring,
    n_arc: int | None = None,
    max_area: float | None = None,
    size: float | None = None,
    cell: str = "auto",
    *,
    arc_order: int = 2,
    arc_edges: np.ndarray | None = None,
    section_mesh: tuple[np.ndarray, np.ndarray] | None = None,
    before_sweep=None,
) -> SolidMesh:
    """Sweep a section mesh around the ring axis.

    Parameters
    ----------
    ring : Ring
        The ring: its section polygon ``shape`` (y radial, z axial) [m], centroid
        radius ``radius`` R [m] and ``gap`` g at R [m] (0 gives a closed, periodic
        ring).
    n_arc : int, optional
        Elements along the arc (default: arc element length
        ``ARC_ASPECT * size``, at least 8, made odd for a closed ring by
        :func:`closed_n_arc`; ignored with ``arc_edges``).
    max_area : float, optional
        Maximum section triangle area [m²] (triangle path).
    size : float, optional
        In-section element size [m]; default half the section's thinnest extent.
    cell : {"auto", "tri", "quad"}
        Section cell family, see :func:`mesh_section`.
    arc_order : int, keyword-only
        Order p of the Lagrange line along the arc (p + 1 node layers per element at
        the GLL points; default 2, quadratic).
    arc_edges : array (n + 1,), keyword-only, optional
        Angles of the arc element boundaries [rad], increasing from 0 to Θ (see
        :func:`graded_arc_edges`); default uniform.
    section_mesh : (points (m, 2), cells (c, 6 | 9 | 16 | 25)), keyword-only, optional
        A ready section mesh [m] in the frame of the section polygon (e.g.
        :func:`graded_section_mesh`); replaces ``size``, ``max_area`` and ``cell``.
    before_sweep : callable, keyword-only, optional
        Called as ``before_sweep(cells, m, layers, n_stations)`` (the section cells over
        m section nodes, the arc elements' station layers (n_arc, p + 1)) before any
        array of the mesh's size is made: a memory check
        (:func:`ringsuite.solid.memory.check_solid`) may refuse there.

    Returns
    -------
    SolidMesh
    """
    section = _shape(ring)
    radius, gap, theta_max = ring.radius, ring.gap, ring.opening_angle
    out, _ = _loops(section)
    if section_mesh is not None:
        pts, cells = (np.asarray(section_mesh[0], float), np.asarray(section_mesh[1], np.int64))
        section_cell_name(cells.shape[1])  # validates the cell kind
        if size is None and max_area is None:
            size = float(np.ptp(pts[cells[:, :3]], axis=1).max())
    else:
        if size is None and max_area is None:
            size = float(np.ptp(out, axis=0).min()) / DEFAULT_N_THICK
        pts, cells = mesh_section(section, size=size, max_area=max_area, cell=cell)
    _, cen = _section_area_centroid(pts, cells)
    loc = pts - cen
    if not (isinstance(arc_order, (int, np.integer)) and 1 <= arc_order <= 16):
        raise RingsuiteError(f"arc_order must be an integer in [1, 16], got {arc_order!r}")
    p = int(arc_order)
    closed = gap == 0.0
    arc_len = radius * theta_max
    if arc_edges is not None:
        edges = np.asarray(arc_edges, dtype=float)
        if (edges.ndim != 1 or len(edges) < 2 or np.any(np.diff(edges) <= 0)
                or not np.isclose(edges[0], 0.0) or not np.isclose(edges[-1], theta_max)):
            raise RingsuiteError("arc_edges must increase from 0 to the arc angle Θ")
        edges = edges.copy()
        edges[0], edges[-1] = 0.0, theta_max
        n_arc = len(edges) - 1
    else:
        if n_arc is None:
            h = size if size is not None else math.sqrt(max_area)
            n_arc = max(8, math.ceil(arc_len / (ARC_ASPECT * h)))
            if closed:  # odd: every cos nθ / sin nθ pair double (closed_n_arc)
                n_arc = closed_n_arc(n_arc)
        if not (isinstance(n_arc, (int, np.integer)) and n_arc >= 1):
            raise RingsuiteError(f"n_arc must be a positive integer, got {n_arc!r}")
        edges = None
    n_arc = int(n_arc)
    if closed and n_arc * p < 6:
        raise RingsuiteError("a closed ring needs at least 3 quadratic elements along the arc")
    _check_sweep_size(len(loc), p, p * n_arc + (0 if closed else 1), n_arc)
    e = edges if edges is not None else np.arange(n_arc + 1) * theta_max / n_arc
    zeta = 0.5 * (gll_points(p) + 1.0)  # (p + 1,) in [0, 1]
    layer_theta = e[:-1, None] + zeta[None, :] * np.diff(e)[:, None]  # (n_arc, p + 1)
    theta = np.concatenate([layer_theta[:, :-1].ravel(), [theta_max]])
    n_st = p * n_arc + (0 if closed else 1)
    theta = theta[:n_st]
    m = len(loc)
    layers = (p * np.arange(n_arc)[:, None] + np.arange(p + 1)[None, :]) % n_st
    if before_sweep is not None:
        before_sweep(cells, m, layers, n_st)
    nodes = np.empty((n_st, m, 3))
    frame = None
    if ring.free_shape is None:
        r = radius + loc[:, 0]
        nodes[:, :, 0] = np.cos(theta)[:, None] * r[None, :]
        nodes[:, :, 1] = np.sin(theta)[:, None] * r[None, :]
    else:
        centre, frame = station_frames(ring.free_shape, radius * theta)
        normal = np.stack([np.cos(frame), np.sin(frame)], axis=-1)
        nodes[:, :, :2] = centre[:, None, :] + loc[None, :, 0, None] * normal[:, None, :]
    nodes[:, :, 2] = loc[None, :, 1]
    station = np.repeat(np.arange(n_st), m)
    conn = layers[:, None, :, None] * m + cells[None, :, None, :]  # (n_arc, nc, p+1, nsec)
    elements = conn.reshape(n_arc * len(cells), (p + 1) * cells.shape[1])
    if closed:
        faces = (np.empty(0, np.int64), np.empty(0, np.int64))
    else:
        faces = (np.arange(m), (n_st - 1) * m + np.arange(m))
    return SolidMesh(
        nodes=nodes.reshape(-1, 3),
        elements=elements.astype(np.int64),
        element_type=element_name(section_cell_name(cells.shape[1]), p),
        arc=radius * theta[station],
        theta=theta,
        station=station,
        end_faces=faces,
        section_points=loc,
        section_cells=cells,
        radius=float(radius),
        gap=float(gap),
        arc_angle=theta_max,
        n_arc=n_arc,
        arc_order=p,
        arc_edges=edges,
        frame_angle=frame,
    )


def station_frames(free_shape, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The free centroid line at arc lengths ``s`` [m] from the first tip, placed for the
    sweep: points X(s) (n, 2) [m] and the angle ψ(s) (n,) [rad] of the outward normal
    n = (cos ψ, sin ψ), the shape turned about its frame's origin (the centre of its
    least-squares circle, :class:`~ringsuite.free_shape.FreeShape`) so that ψ(0) = 0.

    The one mapping of the solid along a free shape; a circle of radius R with a gap
    gives X = R (cos s/R, sin s/R), ψ = s/R to round-off (the circle sweep).
    """
    s = np.asarray(s, dtype=float)
    psi = free_shape.tangent_angle(s) - 0.5 * math.pi      # n = (sin φ, −cos φ)
    turn = float(free_shape.tangent_angle(0.0)) - 0.5 * math.pi
    c, sn = math.cos(turn), math.sin(turn)
    x = free_shape.points(s)
    return np.stack([c * x[:, 0] + sn * x[:, 1], -sn * x[:, 0] + c * x[:, 1]], axis=-1), psi - turn


def closed_n_arc(n_arc: int) -> int:
    """Arc elements of a closed ring's preset mesh: ``n_arc``, made odd (one more if even).

    A closed ring of N equal arc elements is invariant under the dihedral group D_N
    (rotations by 2π/N, the reflection θ → −θ). Its real irreducible representations
    are two-dimensional except at the wavenumbers n ≡ 0 and, N even, n ≡ N/2 (mod N):
    every cos nθ / sin nθ pair is exactly double except those, which the mesh splits
    by its discretisation error (measured: N = 8 splits the out-of-plane n = 4 pair by
    0.8 % on the medium rung, docs/solid_fea.md). An odd N leaves only n ≡ 0 (mod N):
    with N = 9 the orders 1 to 8 stay double.
    """
    return int(n_arc) + 1 - int(n_arc) % 2


def build_mesh(
    ring: Ring,
    spec: MeshSpec,
    bc: str = "free-free",
    n_arc: int | None = None,
    cell: str = "auto",
    before_sweep=None,
) -> SolidMesh:
    """The swept mesh of ``spec`` for a ring (graded at the clamp when clamped-free).

    Parameters
    ----------
    ring : Ring
        As :func:`sweep_mesh`.
    spec : MeshSpec
    bc : {"free-free", "clamped-free", "closed"}
        The arc is graded toward θ = 0 for a clamp.
    n_arc : int, optional
        Override ``spec.n_arc`` (a closed ring, gap 0, takes :func:`closed_n_arc` of
        ``spec.n_arc`` unless given).
    cell : {"auto", "quad", "tri"}
        Section cell family (auto: quadrilaterals for rectilinear sections).
    before_sweep : callable, optional
        As :func:`sweep_mesh`'s (a memory check before the sweep).
    """
    section = _shape(ring)
    radius, gap, theta_max = ring.radius, ring.gap, ring.opening_angle
    out, hs = _loops(section)
    tri = cell == "tri" or not _rectilinear(out, hs)
    sec = graded_section_mesh(
        section, n_thick=spec.tri_n_thick if tri else spec.n_thick,
        order=2 if tri else spec.section_order, corner_ratio=spec.corner_ratio,
        corner_layers=spec.corner_layers, max_aspect=spec.max_aspect,
        cell="tri" if tri else "quad",
    )
    n = int(n_arc or (closed_n_arc(spec.n_arc) if gap == 0.0 else spec.n_arc))
    edges = None
    if bc == "clamped-free" and spec.clamp_size is not None and gap > 0:
        depth = float(np.ptp(out, axis=0).max())
        edges = graded_arc_edges(theta_max, radius, n, clamp_size=spec.clamp_size * depth,
                                 growth=spec.clamp_growth)
    return sweep_mesh(ring, n_arc=n, arc_order=spec.arc_order,
                      arc_edges=edges, section_mesh=sec, before_sweep=before_sweep)
