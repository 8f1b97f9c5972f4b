"""The :class:`Section` polygon: validated, SI, orientation-normalised.

A section is one outer boundary and zero or more holes, each a closed polygon
in the ring frame's (y, z) plane: y radial outward, z axial, metres.
Construction checks the input once and raises
:class:`~ringsuite.errors.RingsuiteError` naming the problem:

* fewer than three distinct points, non-finite coordinates;
* a self-intersecting (non-simple) outline or hole;
* zero area (all points collinear); coordinates beyond 1 km, outlines below 1 nm (wrong
  units);
* a hole that is not strictly inside the outer boundary, or holes that
  overlap or touch each other.

Orientation is normalised silently: the outer boundary counter-clockwise,
holes clockwise, a repeated closing point dropped.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely.geometry import LinearRing, Polygon

from ringsuite.errors import RingsuiteError
from ringsuite.reproducibility.perturb import perturb_array
from ringsuite.units import length_scale

__all__ = ["Section", "signed_area"]


def signed_area(loop: np.ndarray) -> float:
    """Signed area of a closed polygon (positive when counter-clockwise)."""
    y, z = loop[:, 0], loop[:, 1]
    return 0.5 * float(np.sum(y * np.roll(z, -1) - np.roll(y, -1) * z))


#: Largest coordinate magnitude of a section [m]: beyond it second and fourth moments lose
#: every digit to the offset (and overflow long before 1e77 m).
MAX_COORDINATE = 1e3
#: Smallest extent of an outline [m] (a nanometre: below it the units are wrong).
MIN_SPAN = 1e-9


def _clean_loop(points: object, what: str, scale: float) -> np.ndarray:
    """Return an (n, 2) float array of a loop, closing point and duplicates removed."""
    try:
        arr = np.asarray(points, dtype=float)
    except (TypeError, ValueError) as exc:
        msg = f"{what}: points must be a sequence of (y, z) numbers ({exc})"
        raise RingsuiteError(msg) from exc
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise RingsuiteError(
            f"{what}: expected a sequence of (y, z) pairs, got an array of shape {arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        bad = int(np.argwhere(~np.isfinite(arr))[0, 0])
        raise RingsuiteError(f"{what}: non-finite coordinate at point {bad}: {arr[bad].tolist()}")
    arr = arr * scale
    # drop consecutive duplicates and a repeated closing point
    if len(arr) > 1:
        keep = np.ones(len(arr), dtype=bool)
        keep[1:] = np.any(arr[1:] != arr[:-1], axis=1)
        arr = arr[keep]
    if len(arr) > 1 and np.all(arr[0] == arr[-1]):
        arr = arr[:-1]
    if len(arr) < 3:
        raise RingsuiteError(f"{what}: a polygon needs at least 3 distinct points, got {len(arr)}")
    extent = float(np.max(np.abs(arr)))
    if not (math.isfinite(extent) and extent <= MAX_COORDINATE):
        raise RingsuiteError(f"{what}: coordinates up to {extent:.3g} m: a section lies within "
                             f"{MAX_COORDINATE:g} m of its origin (are the units right?)")
    span = float(np.ptp(arr, axis=0).max())
    if span < MIN_SPAN:
        raise RingsuiteError(f"{what}: the outline spans only {span:.3g} m, below {MIN_SPAN:g} m "
                             "(are the units right?)")
    return arr


def _check_simple(loop: np.ndarray, what: str) -> None:
    size = float(np.ptp(loop, axis=0).max())
    centred = loop - loop.mean(axis=0)
    flat = np.linalg.svd(centred, compute_uv=False)[-1] <= 1e-12 * size * np.sqrt(len(loop))
    if flat:
        raise RingsuiteError(f"{what}: zero area (the points are collinear)")
    if not LinearRing(loop).is_simple:
        raise RingsuiteError(
            f"{what} is self-intersecting: its edges cross or touch each other"
        )
    if abs(signed_area(loop)) <= 1e-12 * size * size:
        raise RingsuiteError(f"{what}: zero area (degenerate polygon)")


@dataclass(frozen=True, eq=False)
class Section:
    """A validated cross-section polygon in the ring frame, SI units.

    Attributes
    ----------
    outer : numpy.ndarray
        (n, 2) vertices (y, z) of the outer boundary [m], counter-clockwise,
        not repeating the first point.
    holes : tuple of numpy.ndarray
        Each an (m, 2) hole boundary [m], clockwise.
    name : str
        Optional label (file stem or library name).
    description : str
        Optional free text carried from the source file.
    """

    outer: np.ndarray
    holes: tuple[np.ndarray, ...] = ()
    name: str = ""
    description: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        # the reproducibility hook (docs/reproducibility.md): the identity unless
        # RINGSUITE_PERTURB is set
        object.__setattr__(self, "outer", perturb_array(self.outer, "section.outer"))
        object.__setattr__(self, "holes", tuple(perturb_array(h, f"section.hole{k}")
                                                for k, h in enumerate(self.holes)))
        outer = _clean_loop(self.outer, "outer boundary", 1.0)
        _check_simple(outer, "outer boundary")
        if signed_area(outer) < 0:
            outer = outer[::-1].copy()
        holes = []
        outer_poly = Polygon(outer)
        for k, hole in enumerate(self.holes):
            what = f"hole {k}"
            h = _clean_loop(hole, what, 1.0)
            _check_simple(h, what)
            if signed_area(h) > 0:
                h = h[::-1].copy()
            hp = Polygon(h)
            if not outer_poly.contains(hp) or hp.boundary.intersects(outer_poly.boundary):
                raise RingsuiteError(f"{what} is not strictly inside the outer boundary")
            for j, other in enumerate(holes):
                if hp.intersects(Polygon(other)):
                    raise RingsuiteError(f"holes {j} and {k} overlap or touch")
            holes.append(h)
        outer.setflags(write=False)
        for h in holes:
            h.setflags(write=False)
        object.__setattr__(self, "outer", outer)
        object.__setattr__(self, "holes", tuple(holes))

    # ------------------------------------------------------------------ constructors
    @classmethod
    def from_points(
        cls,
        outer: Sequence[Sequence[float]] | np.ndarray,
        holes: Sequence[Sequence[Sequence[float]] | np.ndarray] = (),
        units: str = "m",
        name: str = "",
        description: str = "",
    ) -> Section:
        """Build a section from (y, z) point lists.

        Parameters
        ----------
        outer : sequence of (y, z)
            Outer boundary, either orientation, closing point optional.
        holes : sequence of point sequences
            Hole boundaries, either orientation.
        units : str
            Length units of the coordinates (``m``, ``mm``, ...); converted to metres.
        name, description : str
            Labels carried on the section.

        Raises
        ------
        RingsuiteError
            For unknown units or any invalid polygon (see module docstring).
        """
        scale = length_scale(units)
        o = _clean_loop(outer, "outer boundary", scale)
        hs = tuple(_clean_loop(h, f"hole {k}", scale) for k, h in enumerate(holes))
        return cls(o, hs, name=name, description=description)

    @classmethod
    def rectangle(cls, width_radial: float, height_axial: float,
                  name: str = "rectangle") -> Section:
        """An axis-aligned rectangle centred on the origin.

        Parameters
        ----------
        width_radial, height_axial : float
            Radial width a and axial height h [m].
        name : str
            Label of the section.

        Raises
        ------
        RingsuiteError
            For a side that is not a positive finite length.
        """
        b, h = width_radial, height_axial
        if not all(isinstance(x, (int, float, np.floating)) and math.isfinite(x) and x > 0
                   for x in (b, h)):
            raise RingsuiteError(f"rectangle sides must be positive lengths, got {b!r} x {h!r}")
        b, h = float(b), float(h)
        return cls(np.array([[-b / 2, -h / 2], [b / 2, -h / 2], [b / 2, h / 2], [-b / 2, h / 2]]),
                   name=name)

    @classmethod
    def from_shapely(cls, polygon: Polygon, units: str = "m", name: str = "") -> Section:
        """Build a section from a shapely ``Polygon`` (exterior and interiors)."""
        if isinstance(polygon, shapely.MultiPolygon):
            if len(polygon.geoms) != 1:
                raise RingsuiteError(
                    f"a section must be one connected polygon, got {len(polygon.geoms)} parts"
                )
            polygon = polygon.geoms[0]
        if not isinstance(polygon, Polygon):
            raise RingsuiteError(f"expected a shapely Polygon, got {type(polygon).__name__}")
        if polygon.is_empty:
            raise RingsuiteError("the shapely polygon is empty")
        outer = np.asarray(polygon.exterior.coords)
        holes = [np.asarray(r.coords) for r in polygon.interiors]
        return cls.from_points(outer, holes, units=units, name=name)

    # ------------------------------------------------------------------ helpers
    def to_shapely(self) -> Polygon:
        """The section as a shapely ``Polygon`` [m]."""
        return Polygon(self.outer, [h for h in self.holes])

    @property
    def loops(self) -> tuple[np.ndarray, ...]:
        """Outer boundary followed by the holes."""
        return (self.outer, *self.holes)

    def transformed(self, matrix: np.ndarray | None = None, offset=(0.0, 0.0)) -> Section:
        """Return ``matrix @ p + offset`` applied to every vertex (a new Section)."""
        m = np.eye(2) if matrix is None else np.asarray(matrix, dtype=float)
        off = np.asarray(offset, dtype=float)
        return Section(
            self.outer @ m.T + off,
            tuple(h @ m.T + off for h in self.holes),
            name=self.name,
            description=self.description,
        )

    def to_dict(self, units: str = "m") -> dict:
        """JSON-ready dict (the section-file format) with coordinates in ``units``."""
        s = length_scale(units)
        return {
            "name": self.name,
            "description": self.description,
            "units": units,
            "outer": (self.outer / s).tolist(),
            "holes": [(h / s).tolist() for h in self.holes],
        }
