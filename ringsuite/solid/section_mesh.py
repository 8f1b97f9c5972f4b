"""Section meshes of the 3D solid: the section polygon's quadratic (or higher-order) cells.

Takes the validated :class:`ringsuite.section.Section` (the section module owns the
polygon checks), meshes an axis-aligned rectangle with structured Q2 cells and any other
section with P2 triangles (:func:`mesh_section`), and builds the graded,
wall-thickness-sized section meshes of the presets (:func:`graded_section_mesh`:
geometric toward re-entrant corners, tensor Lagrange cells of any order on rectilinear
sections). :mod:`ringsuite.solid.mesh` sweeps
these around the ring axis.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ringsuite.errors import RingsuiteError
from ringsuite.section.mesh import quadratic_mesh, triangulate_section
from ringsuite.section.shape import Section
from ringsuite.solid.elements import gll_points

#: Elements across the thinnest extent when only a size rule is needed (the default
#: ``size`` of :func:`sweep_mesh` / :func:`mesh_section` without one).
DEFAULT_N_THICK = 2

#: Boundary simplification tolerance of triangulated sections, as a fraction of the
#: in-section element size: drawn arcs come as many short chords (paper_table3's
#: barrel face: 34 chords of 33 µm), which a constrained triangulation must keep as
#: element edges; Douglas-Peucker at 1e-3 h (0.5 µm on the paper ring) removes them
#: (196 -> 60 triangles there) and changes A, Izz by 6e-5, 2e-4 (vanishing with h).
BOUNDARY_TOL = 1e-3


# --------------------------------------------------------------------------- section input


def _loops(section: Section, what: str = "section") -> tuple[np.ndarray, list]:
    """The validated polygon's outer boundary (CCW) and holes (CW) [m]."""
    if not isinstance(section, Section):
        raise RingsuiteError(f"the {what} must be a ringsuite Section (validated polygon), got "
                             f"{type(section).__name__}; build one with Section.from_points, "
                             "Section.rectangle or library_section")
    return section.outer, list(section.holes)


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
        lo, hi = pts[cells[:, 0]], pts[cells[:, -1]]
        a = np.prod(hi - lo, axis=1)
        c = 0.5 * (lo + hi)
    area = float(a.sum())
    return area, (a[:, None] * c).sum(axis=0) / area


def mesh_section(
    section: Section,
    size: float | None = None,
    max_area: float | None = None,
    cell: str = "auto",
) -> tuple[np.ndarray, np.ndarray]:
    """Quadratic mesh of a section in its own (y, z) frame.

    Parameters
    ----------
    section : Section
        The section polygon [m].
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
    out, hs = _loops(section)
    ext = np.ptp(out, axis=0)
    if size is None and max_area is None:
        size = float(ext.min()) / DEFAULT_N_THICK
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
    sec = section
    h = size if size is not None else math.sqrt(max_area / (math.sqrt(3.0) / 4.0))
    simple = sec.to_shapely().simplify(BOUNDARY_TOL * h, preserve_topology=True)
    if simple.is_valid and abs(simple.area - sec.to_shapely().area) < 1e-3 * simple.area:
        try:
            sec = Section.from_shapely(simple)
        except RingsuiteError:  # simplification touched a hole: keep the drawn polygon
            pass
    p1, t1 = triangulate_section(sec, max_area)
    return quadratic_mesh(p1, t1)


# --------------------------------------------------------------------------- graded section meshes


def local_thickness(section: Section, points: np.ndarray, n_samples: int = 4000) -> np.ndarray:
    """Local wall thickness of the section at ``points`` [m].

    The diameter of the largest inscribed disc that contains the point: 2 max d(c)
    over sample centres c with |x − c| ≤ d(c), d the distance to the boundary
    (shapely). In a flange of thickness t this is t, in a web of width w it is w,
    at a junction the larger of the two; a point outside every sampled disc (a
    sharp convex corner) takes the disc of its nearest centre.

    Parameters
    ----------
    section : Section
        The section polygon [m].
    points : ndarray (n, 2)
        Where the thickness is wanted [m].
    n_samples : int
        Approximate number of disc centres (a grid over the bounding box).

    Returns
    -------
    ndarray (n,)
    """
    import shapely

    outer, _ = _loops(section)
    shape = section.to_shapely()
    lo, hi = np.min(outer, axis=0), np.max(outer, axis=0)
    ext = hi - lo
    step = math.sqrt(ext[0] * ext[1] / n_samples)
    gy = np.arange(lo[0] + step / 2, hi[0], step)
    gz = np.arange(lo[1] + step / 2, hi[1], step)
    c = np.array(np.meshgrid(gy, gz, indexing="xy")).reshape(2, -1).T
    pts_c = shapely.points(c)
    inside = shapely.contains(shape, pts_c)
    c = c[inside]
    d = shapely.distance(shape.boundary, pts_c[inside])
    x = np.asarray(points, dtype=float)
    dist = np.linalg.norm(x[:, None, :] - c[None, :, :], axis=2)  # (n, nc)
    covered = dist <= d[None, :] + 0.5 * step
    best = np.where(covered, d[None, :], 0.0).max(axis=1)
    nearest = d[np.argmin(dist - d[None, :], axis=1)]
    return 2.0 * np.where(best > 0, best, nearest)


#: Smallest interior angle of a graded re-entrant corner [deg]: the vertices of a
#: polygonised concave arc turn by a few degrees each and are not singular points.
REENTRANT_MIN_DEG = 200.0


def _reentrant(outer: np.ndarray, holes: Sequence[np.ndarray]) -> np.ndarray:
    """Vertices of interior angle ≥ ``REENTRANT_MIN_DEG`` (outer CCW, holes CW)."""
    pts = []
    for ring in [outer, *holes]:
        prev = ring - np.roll(ring, 1, axis=0)
        nxt = np.roll(ring, -1, axis=0) - ring
        cross = prev[:, 0] * nxt[:, 1] - prev[:, 1] * nxt[:, 0]
        turn = np.arctan2(cross, np.sum(prev * nxt, axis=1))
        pts.append(ring[turn <= -math.radians(REENTRANT_MIN_DEG - 180.0)])  # clockwise turn
    return np.vstack(pts) if pts else np.empty((0, 2))


def _rectilinear(outer: np.ndarray, holes: Sequence[np.ndarray]) -> bool:
    """True if every edge of the section is parallel to the y or the z axis."""
    tol = 1e-9 * float(np.ptp(outer, axis=0).max())
    for ring in [outer, *holes]:
        d = np.abs(np.roll(ring, -1, axis=0) - ring)
        if np.any((d[:, 0] > tol) & (d[:, 1] > tol)):
            return False
    return True


def _graded_points(a: float, b: float, h: float, grade_a: bool, grade_b: bool,
                   ratio: float, layers: int, zone: float) -> np.ndarray:
    """Element boundaries on [a, b] of size ≤ h, geometric toward a graded end.

    A graded end gets a zone of length ℓ = min(``zone``, share of the interval) divided
    at ℓ·ratio^k, k = 1 … layers, from the end (the classical geometric mesh of hp
    refinement toward a singular point); the rest of the interval is uniform.
    """
    n_g = int(grade_a) + int(grade_b)
    zone = min(zone, h, (b - a) / max(n_g, 1)) if n_g else 0.0
    geo = zone * ratio ** np.arange(layers, 0, -1)  # ascending distances from the end
    inner = []
    lo, hi = a, b
    if grade_a:
        inner.append(a + geo)
        lo = a + zone
    if grade_b:
        hi = b - zone
    rest = hi - lo
    n = max(1, math.ceil(rest / h - 1e-9)) if rest > 1e-12 * (b - a) else 0
    middle = np.linspace(lo, hi, n + 1) if n else np.array([lo])
    inner.append(middle)
    if grade_b:
        inner.append((b - geo)[::-1])
    pts = np.concatenate([[a], *inner, [b]])
    return np.unique(np.clip(pts, a, b))


def _lagrange_grid(ys: np.ndarray, zs: np.ndarray, inside: np.ndarray, q: int):
    """Q_q cells (GLL nodes) on a tensor grid of element boundaries ys x zs, cells where
    ``inside[j, i]``; shared nodes merged. Returns (points, cells)."""
    x = 0.5 * (gll_points(q) + 1.0)
    fy = np.concatenate([(ys[:-1, None] + x[None, :-1] * np.diff(ys)[:, None]).ravel(), ys[-1:]])
    fz = np.concatenate([(zs[:-1, None] + x[None, :-1] * np.diff(zs)[:, None]).ravel(), zs[-1:]])
    ny, nz = len(ys) - 1, len(zs) - 1
    nrow = len(fy)
    ci, cj = np.meshgrid(np.arange(ny), np.arange(nz), indexing="xy")
    keep = inside.ravel()
    base = (q * cj * nrow + q * ci).ravel()[keep]
    local = np.array([j * nrow + i for j in range(q + 1) for i in range(q + 1)])
    cells = base[:, None] + local[None, :]
    used, inv = np.unique(cells, return_inverse=True)
    yy, zz = np.meshgrid(fy, fz, indexing="xy")
    pts = np.column_stack([yy.ravel(), zz.ravel()])[used]
    return pts, inv.reshape(cells.shape).astype(np.int64)


def graded_section_mesh(
    section: Section,
    n_thick: int = 2,
    order: int = 2,
    corner_ratio: float = 0.35,
    corner_layers: int = 3,
    max_aspect: float = 3.0,
    cell: str = "auto",
) -> tuple[np.ndarray, np.ndarray]:
    """Section mesh sized by the local wall thickness and graded at re-entrant corners.

    * Element size h(x) = t(x) / ``n_thick``, t the local wall thickness
      (:func:`local_thickness`): every flange and web gets ``n_thick`` elements across,
      however thin it is relative to the whole section.
    * At a re-entrant corner the size shrinks geometrically, by ``corner_ratio`` per
      element, over ``corner_layers`` elements (smallest ≈ h · ratio^layers): the
      displacement there behaves like r^λ, λ < 1 (0.54 for the in-plane stress
      singularity of a 270° corner), which uniform refinement resolves slowly.
    * Rectilinear sections (every edge parallel to an axis: rectangles, L, T, steps)
      get a tensor grid of Q_``order`` quadrilaterals (``quad9``, ``quad16``,
      ``quad25``): each interval between two vertex coordinates is divided to the
      smallest size its cells need, at most ``max_aspect`` times the local wall
      size in the long direction. Other sections get P2 triangles (``tri6``) with
      the same size field (``order`` must then be 2).

    Parameters
    ----------
    section : Section
        The section polygon [m].
    n_thick : int
        Elements across the local wall thickness.
    order : int
        Section cell order q (2, 3 or 4; triangles: 2).
    corner_ratio, corner_layers
        Geometric grading toward re-entrant corners (``corner_layers = 0``: none).
    max_aspect : float
        Largest element aspect ratio along a wall (tensor grids).
    cell : {"auto", "quad", "tri"}
        ``"tri"`` forces triangles; ``"quad"`` requires a rectilinear section.

    Returns
    -------
    points : ndarray (m, 2)
    cells : ndarray (c, 6 | (q+1)²)
    """
    out, hs = _loops(section)
    if not (isinstance(n_thick, (int, np.integer)) and n_thick >= 1):
        raise RingsuiteError(f"n_thick must be a positive integer, got {n_thick!r}")
    if order not in range(2, 9):
        raise RingsuiteError(f"section order must be an integer in [2, 8], got {order!r}")
    if not 0 < corner_ratio < 1:
        raise RingsuiteError(f"corner_ratio must lie in (0, 1), got {corner_ratio!r}")
    rect = _rectilinear(out, hs)
    if cell == "quad" and not rect:
        raise RingsuiteError("a quadrilateral section grid needs a rectilinear section")
    corners = _reentrant(out, hs) if corner_layers > 0 else np.empty((0, 2))
    if rect and cell != "tri":
        return _tensor_section(section, n_thick, order, corners, corner_ratio, corner_layers,
                               max_aspect)
    if order != 2:
        raise RingsuiteError("triangulated sections are P2 (order 2) only")
    return _triangle_section(section, n_thick, corners, corner_ratio, corner_layers)


def _tensor_section(section, n_thick, order, corners, ratio, layers, max_aspect):
    import shapely

    out, hs = _loops(section)
    shape = section.to_shapely()
    tol = 1e-9 * float(np.ptp(out, axis=0).max())
    allp = np.vstack([out, *hs])
    ys = np.unique(np.round(allp[:, 0] / tol)) * tol
    zs = np.unique(np.round(allp[:, 1] / tol)) * tol
    cy, cz = 0.5 * (ys[1:] + ys[:-1]), 0.5 * (zs[1:] + zs[:-1])
    cc = np.array(np.meshgrid(cy, cz, indexing="xy"))  # (2, nz, ny)
    inside = shapely.contains_xy(shape, cc[0], cc[1])
    # runs of material through each coarse cell, in y (rows) and z (columns)
    ny, nz = len(cy), len(cz)
    dy, dz = np.diff(ys), np.diff(zs)
    run_y = np.zeros((nz, ny))
    run_z = np.zeros((nz, ny))
    for j in range(nz):
        run_y[j] = _runs(inside[j], dy)
    for i in range(ny):
        run_z[:, i] = _runs(inside[:, i], dz)
    wall = np.minimum(run_y, run_z)
    big = np.inf
    hy = np.where(inside, np.minimum(run_y, max_aspect * wall) / n_thick, big).min(axis=0)
    hz = np.where(inside, np.minimum(run_z, max_aspect * wall) / n_thick, big).min(axis=1)
    # grading: an interval with a re-entrant corner coordinate at its end is graded there
    hmin_y = np.where(inside, wall / n_thick, big).min(axis=0)
    hmin_z = np.where(inside, wall / n_thick, big).min(axis=1)
    cy_set = corners[:, 0] if len(corners) else np.empty(0)
    cz_set = corners[:, 1] if len(corners) else np.empty(0)

    def near(v, s):
        return bool(len(s)) and bool(np.any(np.abs(s - v) <= tol))

    def axis_points(edges, h, hmin, cset):
        parts = [edges[:1]]
        for k in range(len(edges) - 1):
            a, b = edges[k], edges[k + 1]
            pts = _graded_points(a, b, h[k], near(a, cset) and layers > 0,
                                 near(b, cset) and layers > 0, ratio, layers, hmin[k])
            parts.append(pts[1:])
        return np.concatenate(parts)

    fy = axis_points(ys, hy, hmin_y, cy_set)
    fz = axis_points(zs, hz, hmin_z, cz_set)
    ccy, ccz = 0.5 * (fy[1:] + fy[:-1]), 0.5 * (fz[1:] + fz[:-1])
    fine_cc = np.array(np.meshgrid(ccy, ccz, indexing="xy"))
    fine_inside = shapely.contains_xy(shape, fine_cc[0], fine_cc[1])
    return _lagrange_grid(fy, fz, fine_inside, order)


def _runs(mask: np.ndarray, widths: np.ndarray) -> np.ndarray:
    """Length of the contiguous True run each True entry belongs to (0 elsewhere)."""
    out = np.zeros(len(mask))
    k = 0
    while k < len(mask):
        if not mask[k]:
            k += 1
            continue
        e = k
        while e < len(mask) and mask[e]:
            e += 1
        out[k:e] = widths[k:e].sum()
        k = e
    return out


def _triangle_section(section, n_thick, corners, ratio, layers):
    import triangle as tr

    from ringsuite.section.mesh import _area_switch, _ccw, _pslg, _snap, _unsnap

    sec = section
    eq = math.sqrt(3.0) / 4.0
    h_start = float(np.ptp(sec.outer, axis=0).min()) / n_thick
    # drawn arcs arrive as many short chords, which the triangulation would keep as
    # element edges: simplify to within BOUNDARY_TOL of the size, as mesh_section does
    simple = sec.to_shapely().simplify(BOUNDARY_TOL * h_start, preserve_topology=True)
    if simple.is_valid and abs(simple.area - sec.to_shapely().area) < 1e-3 * simple.area:
        try:
            sec = Section.from_shapely(simple)
        except RingsuiteError:
            pass
    # inputs rounded as section.mesh does (its "Deterministic meshes"): no last-bit effects
    scale = _snap(math.sqrt(abs(sec.to_shapely().area)))
    mesh = tr.triangulate(_pslg(sec, scale),
                          f"pq30{_area_switch(_snap(eq * (h_start / scale) ** 2))}")

    def target(cen: np.ndarray) -> np.ndarray:
        h = local_thickness(sec, cen) / n_thick
        if len(corners) and layers > 0:
            r = np.linalg.norm(cen[:, None, :] - corners[None, :, :], axis=2).min(axis=1)
            # geometric grading: layer k spans distances [σ^(k+1), σ^k] from the corner,
            # so an element's size is 2(1 − σ)/(1 + σ) times its centroid's distance
            h_c = np.maximum(2 * (1 - ratio) / (1 + ratio) * r, h * ratio**layers)
            h = np.minimum(h, h_c)
        return h

    for _ in range(40):
        v, t = mesh["vertices"], mesh["triangles"]
        p = v[t] * scale
        cen = p.mean(axis=1)
        goal = eq * target(cen) ** 2
        d1, d2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
        area = 0.5 * np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])
        if np.all(area <= 1.05 * goal):
            break
        limit = np.where(area > goal, goal / scale**2, -1.0)
        mesh = tr.triangulate({"vertices": v, "triangles": t, "segments": mesh["segments"],
                               "segment_markers": mesh["segment_markers"],
                               "vertex_markers": mesh["vertex_markers"],
                               "triangle_max_area": limit}, "rpq30a")
    p1, t1 = _ccw(_unsnap(sec, mesh, scale), mesh["triangles"])
    return quadratic_mesh(p1, t1)


