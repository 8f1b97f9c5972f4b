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

Section input is plain arrays in SI: ``outer`` (n, 2) counter-clockwise,
``holes`` a list of (k, 2) arrays (a :class:`ringsuite.section.Section` gives
them as ``section.outer``, ``section.holes``; see
:func:`ringsuite.solid.modes.solid_modes_for_section`). Triangular section
meshes come from :func:`ringsuite.section.mesh.triangulate_section` (P2 by
:func:`ringsuite.section.mesh.quadratic_mesh`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ringsuite.errors import RingsuiteError
from ringsuite.section.mesh import quadratic_mesh, triangulate_section
from ringsuite.section.shape import Section

#: Mesh presets: (quadratic elements across the section's thinnest extent,
#: quadratic elements along the arc).
MESH_PRESETS: dict[str, tuple[int, int]] = {
    "coarse": (1, 36),
    "medium": (2, 64),
    "fine": (2, 100),
}

#: Boundary simplification tolerance of triangulated sections, as a fraction of the
#: in-section element size: drawn arcs come as many short chords (paper_table3's
#: barrel face: 34 chords of 33 µm), which a constrained triangulation must keep as
#: element edges; Douglas-Peucker at 1e-3 h (0.5 µm on the paper ring) removes them
#: (196 -> 60 triangles there) and changes A, Izz by 6e-5, 2e-4 (vanishing with h).
BOUNDARY_TOL = 1e-3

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
        Number of quadratic elements along the arc.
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
        return "tri6" if self.section_cells.shape[1] == 6 else "quad9"


# --------------------------------------------------------------------------- section input


def _as_polygon(points: object, what: str) -> np.ndarray:
    try:
        p = np.asarray(points, dtype=float)
    except (TypeError, ValueError) as exc:
        raise RingsuiteError(f"{what} must be an (n, 2) array of (y, z) points") from exc
    if p.ndim != 2 or p.shape[1] != 2:
        raise RingsuiteError(f"{what} must be an (n, 2) array of (y, z) points, got {p.shape}")
    if not np.all(np.isfinite(p)):
        raise RingsuiteError(f"{what} contains non-finite coordinates")
    if len(p) > 1 and np.allclose(p[0], p[-1]):
        p = p[:-1]  # closed polyline given: drop the repeated point
    if len(p) < 3:
        raise RingsuiteError(f"{what} needs at least 3 distinct points, got {len(p)}")
    return p


def _signed_area(p: np.ndarray) -> float:
    y, z = p[:, 0], p[:, 1]
    return 0.5 * float(np.sum(y * np.roll(z, -1) - np.roll(y, -1) * z))


def check_section(outer: object, holes: Sequence[object] = ()) -> tuple[np.ndarray, list]:
    """Validate and normalise a section polygon: outer CCW, holes CW.

    Raises
    ------
    RingsuiteError
        For too few points, non-finite values, zero area, a self-intersecting
        boundary or a hole outside the outer boundary.
    """
    from shapely.geometry import Polygon

    out = _as_polygon(outer, "section outer boundary")
    hs = [_as_polygon(h, f"section hole {i}") for i, h in enumerate(holes or ())]
    scale = float(np.ptp(out, axis=0).max())
    if scale <= 0 or abs(_signed_area(out)) <= 1e-12 * scale * scale:
        raise RingsuiteError("degenerate section: the outer boundary encloses no area")
    if _signed_area(out) < 0:
        out = out[::-1]
    hs = [h[::-1] if _signed_area(h) > 0 else h for h in hs]
    poly = Polygon(out, hs)
    if not poly.is_valid:
        from shapely.validation import explain_validity

        raise RingsuiteError(f"invalid section polygon: {explain_validity(poly)}")
    if poly.area <= 1e-12 * scale * scale:
        raise RingsuiteError("degenerate section: zero net area")
    return out, hs


def rectangle(width_radial: float, height_axial: float) -> np.ndarray:
    """Outer boundary (CCW, centred on the origin) of a width x height rectangle [m]."""
    b, h = float(width_radial), float(height_axial)
    if not (math.isfinite(b) and math.isfinite(h) and b > 0 and h > 0):
        raise RingsuiteError(f"rectangle sides must be positive, got {b!r} x {h!r}")
    return np.array([[-b / 2, -h / 2], [b / 2, -h / 2], [b / 2, h / 2], [-b / 2, h / 2]])


def _axis_rectangle(outer: np.ndarray, holes: list) -> tuple[float, float, float, float] | None:
    """(y0, y1, z0, z1) if the section is an axis-aligned rectangle without holes."""
    if holes or len(outer) != 4:
        return None
    y0, z0 = outer.min(axis=0)
    y1, z1 = outer.max(axis=0)
    corners = {(y0, z0), (y1, z0), (y1, z1), (y0, z1)}
    tol = 1e-9 * max(y1 - y0, z1 - z0)
    for y, z in outer:
        if not any(abs(y - a) <= tol and abs(z - b) <= tol for a, b in corners):
            return None
    return float(y0), float(y1), float(z0), float(z1)


# --------------------------------------------------------------------------- section meshes


def _quad9_grid(y0: float, y1: float, z0: float, z1: float, ny: int, nz: int):
    """Structured Q2 mesh of a rectangle: (points, quad9 cells)."""
    ys = np.linspace(y0, y1, 2 * ny + 1)
    zs = np.linspace(z0, z1, 2 * nz + 1)
    yy, zz = np.meshgrid(ys, zs, indexing="xy")  # row = z index
    pts = np.column_stack([yy.ravel(), zz.ravel()])
    nrow = 2 * ny + 1
    ci, cj = np.meshgrid(np.arange(ny), np.arange(nz), indexing="xy")
    base = (2 * cj * nrow + 2 * ci).ravel()
    local = np.array([j * nrow + i for j in range(3) for i in range(3)])
    return pts, base[:, None] + local[None, :]


def _section_area_centroid(pts: np.ndarray, cells: np.ndarray) -> tuple[float, np.ndarray]:
    """Area and centroid from the vertex corners of the cells (exact for straight edges)."""
    if cells.shape[1] == 6:
        p0, p1, p2 = pts[cells[:, 0]], pts[cells[:, 1]], pts[cells[:, 2]]
        a = 0.5 * ((p1 - p0)[:, 0] * (p2 - p0)[:, 1] - (p1 - p0)[:, 1] * (p2 - p0)[:, 0])
        c = (p0 + p1 + p2) / 3.0
    else:
        lo, hi = pts[cells[:, 0]], pts[cells[:, 8]]
        a = np.prod(hi - lo, axis=1)
        c = 0.5 * (lo + hi)
    area = float(a.sum())
    return area, (a[:, None] * c).sum(axis=0) / area


def mesh_section(
    outer: object,
    holes: Sequence[object] = (),
    size: float | None = None,
    max_area: float | None = None,
    cell: str = "auto",
) -> tuple[np.ndarray, np.ndarray]:
    """Quadratic mesh of a section in its own (y, z) frame.

    Parameters
    ----------
    outer, holes
        Section boundary [m], see :func:`check_section`.
    size : float, optional
        Target in-section element size [m] (edge length).
    max_area : float, optional
        Maximum triangle area [m²] (triangle path); overrides ``size`` there.
    cell : {"auto", "tri", "quad"}
        ``"quad"`` (structured Q2, only for an axis-aligned rectangle),
        ``"tri"`` (P2 triangles from ``triangle``), ``"auto"`` = quad when possible.
        Triangulated boundaries are first simplified to within ``BOUNDARY_TOL`` × size.

    Returns
    -------
    points : ndarray (m, 2)
    cells : ndarray (n_cells, 6 | 9)
    """
    out, hs = check_section(outer, holes)
    ext = np.ptp(out, axis=0)
    if size is None and max_area is None:
        size = float(ext.min()) / MESH_PRESETS["medium"][0]
    if size is not None and not (math.isfinite(size) and size > 0):
        raise RingsuiteError(f"mesh size must be positive, got {size!r}")
    rect = _axis_rectangle(out, hs)
    if cell not in ("auto", "tri", "quad"):
        raise RingsuiteError(f"section cell must be auto, tri or quad, got {cell!r}")
    if cell == "quad" and rect is None:
        raise RingsuiteError("the structured quad mesh needs an axis-aligned rectangle section")
    if rect is not None and cell in ("auto", "quad") and size is not None:
        y0, y1, z0, z1 = rect
        ny = max(1, math.ceil((y1 - y0) / size - 1e-9))
        nz = max(1, math.ceil((z1 - z0) / size - 1e-9))
        return _quad9_grid(y0, y1, z0, z1, ny, nz)
    if max_area is None:
        max_area = math.sqrt(3.0) / 4.0 * size * size
    if not (math.isfinite(max_area) and max_area > 0):
        raise RingsuiteError(f"max_area must be positive, got {max_area!r}")
    sec = Section(out, tuple(hs))
    h = size if size is not None else math.sqrt(max_area / (math.sqrt(3.0) / 4.0))
    simple = sec.to_shapely().simplify(BOUNDARY_TOL * h, preserve_topology=True)
    if simple.is_valid and abs(simple.area - sec.to_shapely().area) < 1e-3 * simple.area:
        try:
            sec = Section.from_shapely(simple)
        except RingsuiteError:  # simplification touched a hole: keep the drawn polygon
            pass
    p1, t1 = triangulate_section(sec, max_area)
    return quadratic_mesh(p1, t1)


# --------------------------------------------------------------------------- the sweep


def check_ring(radius: float, gap: float) -> float:
    """Validate R > 0, 0 ≤ g < 2πR; return the arc angle Θ = 2π − g/R [rad]."""
    if not (isinstance(radius, (int, float)) and math.isfinite(radius) and radius > 0):
        raise RingsuiteError(f"ring radius must be a positive number, got {radius!r}")
    if not (isinstance(gap, (int, float)) and math.isfinite(gap) and gap >= 0):
        raise RingsuiteError(f"ring gap must be a non-negative number, got {gap!r}")
    if gap >= 2 * math.pi * radius:
        raise RingsuiteError(
            f"ring gap {gap!r} m must be smaller than the circumference 2πR = "
            f"{2 * math.pi * radius!r} m"
        )
    return 2 * math.pi - gap / radius


def sweep_mesh(
    outer: object,
    holes: Sequence[object] | None,
    radius: float,
    gap: float,
    n_arc: int | None = None,
    max_area: float | None = None,
    size: float | None = None,
    cell: str = "auto",
) -> SolidMesh:
    """Sweep a quadratic section mesh around the ring axis.

    Parameters
    ----------
    outer : array (n, 2)
        Outer section boundary (y radial, z axial) [m], counter-clockwise
        (clockwise input is reversed).
    holes : list of arrays (k, 2)
        Holes [m].
    radius : float
        Centroid radius R [m] (see :meth:`ringsuite.ring.Ring.from_section`).
    gap : float
        Gap arc length g at R [m]; 0 gives a closed, periodic ring.
    n_arc : int, optional
        Quadratic elements along the arc (default: arc element length
        ``ARC_ASPECT * size``, at least 8).
    max_area : float, optional
        Maximum section triangle area [m²] (triangle path).
    size : float, optional
        In-section element size [m]; default half the section's thinnest extent.
    cell : {"auto", "tri", "quad"}
        Section cell family, see :func:`mesh_section`.

    Returns
    -------
    SolidMesh
    """
    theta_max = check_ring(radius, gap)
    out, hs = check_section(outer, holes)
    if size is None and max_area is None:
        size = float(np.ptp(out, axis=0).min()) / MESH_PRESETS["medium"][0]
    pts, cells = mesh_section(out, hs, size=size, max_area=max_area, cell=cell)
    _, cen = _section_area_centroid(pts, cells)
    loc = pts - cen
    r_in = radius + float(loc[:, 0].min())
    if r_in <= 0:
        raise RingsuiteError(
            f"ring radius {radius!r} m is smaller than the section's inner extent: the ring "
            "would cross its axis"
        )
    arc_len = radius * theta_max
    if n_arc is None:
        h = size if size is not None else math.sqrt(max_area)
        n_arc = max(8, math.ceil(arc_len / (ARC_ASPECT * h)))
    if not (isinstance(n_arc, (int, np.integer)) and n_arc >= 1):
        raise RingsuiteError(f"n_arc must be a positive integer, got {n_arc!r}")
    n_arc = int(n_arc)
    closed = gap == 0.0
    if closed and n_arc < 3:
        raise RingsuiteError("a closed ring needs at least 3 elements along the arc")
    n_st = 2 * n_arc + (0 if closed else 1)
    theta = np.arange(n_st) * theta_max / (2 * n_arc)
    m = len(loc)
    r = radius + loc[:, 0]
    nodes = np.empty((n_st, m, 3))
    nodes[:, :, 0] = np.cos(theta)[:, None] * r[None, :]
    nodes[:, :, 1] = np.sin(theta)[:, None] * r[None, :]
    nodes[:, :, 2] = loc[None, :, 1]
    station = np.repeat(np.arange(n_st), m)
    layers = (2 * np.arange(n_arc)[:, None] + np.arange(3)[None, :]) % n_st  # (n_arc, 3)
    conn = layers[:, None, :, None] * m + cells[None, :, None, :]  # (n_arc, nc, 3, nsec)
    elements = conn.reshape(n_arc * len(cells), 3 * cells.shape[1])
    if closed:
        faces = (np.empty(0, np.int64), np.empty(0, np.int64))
    else:
        faces = (np.arange(m), (n_st - 1) * m + np.arange(m))
    return SolidMesh(
        nodes=nodes.reshape(-1, 3),
        elements=elements.astype(np.int64),
        element_type="wedge18" if cells.shape[1] == 6 else "hex27",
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
    )
