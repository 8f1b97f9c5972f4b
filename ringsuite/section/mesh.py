"""Quality triangle meshes of a section (the ``triangle`` engine).

* :func:`triangulate_section` — linear triangles (points, triangles) for any
  consumer, e.g. the 3D solid module that sweeps the section around the ring.
* :func:`graded_mesh` — a quality mesh whose size h(x) shrinks toward
  re-entrant corners, for the warping solver.
* :func:`quadratic_mesh` — six-node (P2) elements from a linear mesh.

Grading toward corners
----------------------
Near a corner of interior angle α > π the warping function behaves like
r^λ with λ = π/α < 1, so its derivatives are singular and uniform
refinement converges slowly (energy error ~ h^{2λ}, i.e. J ~ h^{4/3} at a
270° corner instead of h^4 for P2). Equidistributing the local interpolation
error of degree-p elements, h^{2(p+1)} r^{2(λ-p-1)} = const, gives the
graded size

    h(r) = h0 · (r / ρ)^β,   β = 1 − λ / (p + 1),   r < ρ,

which restores the optimal rate in the number of unknowns. ρ is the grading
radius (the section's characteristic thickness 2A/P). Convex corners wider
than 90° (λ < 2, e.g. 135° chamfers, λ = 4/3) limit P2 elements too, and a
right angle carries an r² log r term, so every corner with λ ≤ p is graded;
the radius shrinks as the corner straightens (see :func:`singular_corners`).
Measured on the paper rectangle: J to 1e-6 needs about 4 000 P2 nodes
graded, 8 000 uniform; on the chamfered paper_table3 section 3 000 versus
30 000.
The mesh is built by refining a uniform quality mesh with per-triangle area
limits until every triangle satisfies area ≤ (√3/4) h(r_centroid)².

Deterministic meshes
--------------------
Triangle's refinement is chaotic in its input: a relative change of 1e-12 in one vertex
(another machine's last bit) changes the node count of every shipped section (measured:
6879 → 6792 nodes on ``keystone``). So the mesh is made a function of its inputs rounded
far below the drawing's precision (docs/reproducibility.md): the length scale √A and every
size (h0, ρ, areas) and exponent to :data:`SNAP_DIGITS` significant digits, and the
vertices, in units of the snapped scale, to a grid of 10^-SNAP_DIGITS (0.02 nm on a 3 mm
ring section). The mesh, and what is computed on it, is then the same to the bit unless
a value lies within its last-bit difference of a rounding boundary (probability ~1e-5
per value for a 1e-12 difference).
"""

from __future__ import annotations

import math

import numpy as np
import triangle as tr

from ringsuite.errors import RingsuiteError
from ringsuite.section.shape import Section, signed_area

__all__ = [
    "graded_mesh",
    "quadratic_mesh",
    "reentrant_corners",
    "thickness_scale",
    "triangulate_section",
]

_EQUILATERAL = math.sqrt(3.0) / 4.0

#: Largest number of triangles a request may imply (section area / max_area).
MAX_TRIANGLES = 1e7

#: Significant digits of every mesh input (module doc, "Deterministic meshes").
SNAP_DIGITS = 8


def _snap(x: float) -> float:
    """``x`` rounded to :data:`SNAP_DIGITS` significant digits (correctly rounded decimal,
    the same on every platform)."""
    return float(f"{float(x):.{SNAP_DIGITS - 1}e}")


def _snap_array(a: np.ndarray) -> np.ndarray:
    """Each element of ``a`` rounded to :data:`SNAP_DIGITS` significant digits."""
    return np.array([_snap(v) for v in np.asarray(a, dtype=float).ravel()]).reshape(
        np.shape(a))


def _area_switch(rel_area: float) -> str:
    """Triangle's ``a`` switch for a relative (unit-size section) area.

    Triangle parses the number as a plain decimal and stops at an exponent
    (``a1e-4`` reads as ``a1``: silently no refinement), so the value is
    written in positional notation with 10 significant digits.
    """
    digits = max(1, 10 - math.floor(math.log10(rel_area)))
    return f"a{rel_area:.{digits}f}"


def _check_count(area: float, max_area: float) -> None:
    if area / max_area > MAX_TRIANGLES:
        raise RingsuiteError(
            f"max_area {max_area:.3g} m² would need more than {MAX_TRIANGLES:.0e} triangles on "
            f"a section of {area:.3g} m² (are the units right?)"
        )


def thickness_scale(section: Section) -> float:
    """Characteristic wall thickness 2A/P of a section [m]."""
    area = abs(sum(signed_area(r) for r in section.loops))
    perim = sum(float(np.linalg.norm(np.roll(r, -1, axis=0) - r, axis=1).sum())
                for r in section.loops)
    return 2.0 * area / perim


def _pslg(section: Section, scale: float) -> dict:
    """Triangle's input, coordinates divided by ``scale`` (Triangle's switches
    cannot carry exponents, so areas must be written as plain decimals) and rounded to a
    grid of 10^-SNAP_DIGITS (module doc)."""
    verts, segs, holes = [], [], []
    offset = 0
    for loop in section.loops:
        n = len(loop)
        verts.append(np.round(loop / scale, SNAP_DIGITS))
        idx = np.arange(n) + offset
        segs.append(np.column_stack([idx, np.roll(idx, -1)]))
        offset += n
    for h in section.holes:
        from shapely.geometry import Polygon

        p = Polygon(h).representative_point()
        holes.append([p.x / scale, p.y / scale])
    segments = np.vstack(segs)
    # each segment's own marker (2, 3, ...; Triangle reserves 0 and 1), so that the nodes
    # inserted on it can be moved onto the unsnapped segment (:func:`_unsnap`)
    out = {"vertices": np.vstack(verts), "segments": segments,
           "segment_markers": np.arange(2, len(segments) + 2)[:, None]}
    if holes:
        out["holes"] = np.asarray(holes)
    return out


def reentrant_corners(
    section: Section, min_angle_deg: float = 185.0
) -> tuple[np.ndarray, np.ndarray]:
    """Vertices whose interior angle exceeds ``min_angle_deg``.

    Returns
    -------
    points : (k, 2) float
        Corner coordinates [m].
    angles : (k,) float
        Interior angles [rad].
    """
    pts, angs = _corners(section)
    mask = angs > math.radians(min_angle_deg)
    return pts[mask], angs[mask]


def _corners(section: Section) -> tuple[np.ndarray, np.ndarray]:
    """All polygon vertices and their interior angles [rad] (material on the left)."""
    pts, angs = [], []
    for loop in section.loops:
        prev = loop - np.roll(loop, 1, axis=0)
        nxt = np.roll(loop, -1, axis=0) - loop
        turn = np.arctan2(prev[:, 0] * nxt[:, 1] - prev[:, 1] * nxt[:, 0],
                          np.sum(prev * nxt, axis=1))
        pts.append(loop)
        angs.append(math.pi - turn)
    return np.vstack(pts), np.concatenate(angs)


def singular_corners(
    section: Section, degree: int = 2
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Corners whose warping singularity r^λ (λ = π/α) limits degree-p elements.

    Every vertex with λ ≤ p (interior angle α ≥ π/p: right angles and wider
    for P2; a right angle carries an r² log r term) is returned, except
    nearly straight vertices (within 2° of 180°, e.g. polygonised arcs). ``strength`` in (0, 1]
    scales the grading radius: the singular coefficient vanishes as α → π,
    so s = min(1, |α − π| / (π/2)) and ρ_c = ρ s^{1/(p+1−λ)} (equidistribution
    with a coefficient proportional to s).

    Returns
    -------
    points : (k, 2), lam : (k,), strength : (k,)
    """
    pts, angs = _corners(section)
    lam = math.pi / angs
    keep = (lam < degree + 0.1) & (np.abs(angs - math.pi) > math.radians(2.0))
    pts, angs, lam = pts[keep], angs[keep], lam[keep]
    strength = np.minimum(1.0, np.abs(angs - math.pi) / (0.5 * math.pi))
    return pts, lam, strength


def triangulate_section(
    section: Section, max_area: float | None = None, min_angle: float = 30.0
) -> tuple[np.ndarray, np.ndarray]:
    """Quality-mesh a section into linear triangles.

    Parameters
    ----------
    section : Section
        The polygon [m].
    max_area : float, optional
        Largest triangle area [m²]; default A/200.
    min_angle : float
        Smallest triangle angle [deg] (Triangle's ``q``; ≤ 34 is guaranteed).

    Returns
    -------
    points : (n, 2) float
        Node coordinates (y, z) [m]; the polygon vertices come first.
    triangles : (m, 3) int
        Counter-clockwise node indices.
    """
    if not 0.0 < min_angle <= 34.0:
        raise RingsuiteError(f"min_angle must lie in (0, 34] degrees, got {min_angle}")
    area = abs(section.to_shapely().area)
    if max_area is None:
        max_area = area / 200.0
    if not (math.isfinite(max_area) and max_area > 0):
        raise RingsuiteError(f"max_area must be a positive number, got {max_area}")
    _check_count(area, max_area)
    scale = _snap(math.sqrt(area))
    out = tr.triangulate(_pslg(section, scale),
                         f"pq{min_angle:g}{_area_switch(_snap(max_area / scale**2))}")
    return _ccw(_unsnap(section, out, scale), out["triangles"])


def _unsnap(section: Section, out: dict, scale: float) -> np.ndarray:
    """The mesh nodes [m] on the exact polygon: a node Triangle put on segment A'B' of the
    snapped polygon moves to the same fraction of the exact segment AB, and the polygon's
    own vertices (Triangle keeps them first, in order) replace their snapped copies."""
    exact = np.vstack(section.loops)
    snapped = np.vstack([np.round(loop / scale, SNAP_DIGITS) for loop in section.loops])
    points = np.array(out["vertices"], dtype=float)
    marks = np.asarray(out.get("vertex_markers", np.zeros((len(points), 1)))).ravel() - 2
    seg = np.asarray(_pslg(section, scale)["segments"])
    on = np.flatnonzero((marks >= 0) & (marks < len(seg)))
    a, b = seg[marks[on], 0], seg[marks[on], 1]
    d = snapped[b] - snapped[a]
    t = np.sum((points[on] - snapped[a]) * d, axis=1) / np.sum(d * d, axis=1)
    points *= scale
    points[on] = exact[a] + t[:, None] * (exact[b] - exact[a])
    points[: len(exact)] = exact
    return points


def _ccw(points: np.ndarray, tris: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    tris = np.asarray(tris, dtype=np.int64)
    p = points[tris]
    det = (p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1]) - (
        p[:, 2, 0] - p[:, 0, 0]) * (p[:, 1, 1] - p[:, 0, 1])
    flip = det < 0
    tris[flip] = tris[flip][:, [0, 2, 1]]
    return np.asarray(points, dtype=float), tris


def graded_mesh(
    section: Section,
    h0: float,
    grading_radius: float | None = None,
    degree: int = 2,
    min_angle: float = 30.0,
    grade: bool = True,
    max_passes: int = 40,
) -> tuple[np.ndarray, np.ndarray]:
    """Quality mesh of size ``h0`` graded toward re-entrant corners.

    Parameters
    ----------
    section : Section
    h0 : float
        Target edge length away from corners [m].
    grading_radius : float, optional
        ρ, the radius inside which the size shrinks; default 2A/P.
    degree : int
        Polynomial degree p of the elements the grading is designed for.
    min_angle : float
        Minimum angle [deg].
    grade : bool
        False gives a uniform mesh (for convergence studies).

    Returns
    -------
    points, triangles : as :func:`triangulate_section`.
    """
    if not (math.isfinite(h0) and h0 > 0):
        raise RingsuiteError(f"mesh size must be a positive number, got {h0}")
    scale = _snap(math.sqrt(abs(section.to_shapely().area)))
    _check_count(scale * scale, _EQUILATERAL * h0 * h0)
    h0 = _snap(h0 / scale)
    a0 = _snap(_EQUILATERAL * h0 * h0)
    out = tr.triangulate(_pslg(section, scale), f"pq{min_angle:g}{_area_switch(a0)}")
    corners, lam, strength = singular_corners(section, degree)
    corners = np.round(corners / scale, SNAP_DIGITS)
    if grade and len(corners):
        rho = grading_radius if grading_radius is not None else thickness_scale(section)
        beta = _snap_array(1.0 - lam / (degree + 1.0))
        rho = _snap_array(_snap(rho / scale) * strength ** (1.0 / (degree + 1.0 - lam)))
        for _ in range(max_passes):
            v, t = out["vertices"], out["triangles"]
            p = v[t]
            cen = p.mean(axis=1)
            r = np.linalg.norm(cen[:, None, :] - corners[None, :, :], axis=2)
            ratio = np.minimum(r / rho[None, :], 1.0)
            h = h0 * np.min(ratio ** beta[None, :], axis=1)
            target = _EQUILATERAL * h * h
            d1, d2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
            tri_area = 0.5 * np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])
            if np.all(tri_area <= 1.05 * target):
                break
            limit = np.where(tri_area > target, target, -1.0)  # -1: no constraint
            out = tr.triangulate(
                {
                    "vertices": v,
                    "triangles": t,
                    "segments": out["segments"],
                    "segment_markers": out["segment_markers"],
                    "vertex_markers": out["vertex_markers"],
                    "triangle_max_area": limit,
                },
                f"rpq{min_angle:g}a",
            )
    return _ccw(_unsnap(section, out, scale), out["triangles"])


def quadratic_mesh(points: np.ndarray, tris: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Six-node triangles from a linear mesh.

    Returns
    -------
    nodes : (n + e, 2) float
        The vertices followed by the edge midpoints.
    elements : (m, 6) int
        Vertices 0, 1, 2 then midpoints of edges 0-1, 1-2, 2-0.
    """
    edges = tris[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
    edges_sorted = np.sort(edges, axis=1)
    uniq, inverse = np.unique(edges_sorted, axis=0, return_inverse=True)
    mid = 0.5 * (points[uniq[:, 0]] + points[uniq[:, 1]])
    nodes = np.vstack([points, mid])
    elements = np.hstack([tris, len(points) + inverse.reshape(-1, 3)])
    return nodes, elements
