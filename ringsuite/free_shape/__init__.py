"""Free-shape room: the real ring's free (unloaded) centroid line and its design.

A compression ring is not made as a circle with a gap: its free shape is designed so
that, closed into the bore, it presses on the liner with a prescribed pattern
(docs/free_shape.md derives the statics and states the sources).

* :mod:`~ringsuite.free_shape.series` -- Chebyshev series on an interval (the one smooth
  representation here);
* :mod:`~ringsuite.free_shape.shape` -- :class:`FreeShape`, the free centroid line
  (length, curvature κ(s), contour, gap);
* :mod:`~ringsuite.free_shape.pattern` -- :class:`PressurePattern` (uniform, Fourier,
  a table of line load against angle);
* :mod:`~ringsuite.free_shape.design` -- pattern → free shape (:func:`design_free_shape`,
  :class:`FreeShapeDesign`);
* :mod:`~ringsuite.free_shape.installed` -- free shape → installed pattern
  (:func:`installed_pattern`, :class:`InstalledPattern`);
* :mod:`~ringsuite.free_shape.contour` -- a measured running-face contour file → FreeShape;
* :mod:`~ringsuite.free_shape.plot` -- the free shape beside the circle, the pattern.

Rank: after ``section`` (it reads a section's extents), before ``ring`` (a
:class:`~ringsuite.ring.Ring` may carry a FreeShape).
"""

from ringsuite._exports import lazy_exports
from ringsuite.free_shape.shape import FreeShape  # noqa: F401 (eager: a ring may carry one)

#: Public names, re-exported flat (``from ringsuite.free_shape import design_free_shape``),
#: loaded on first use (:class:`FreeShape` at once: a ring may carry one).
EXPORTS = {
    "FreeShape": "shape",
    "PressurePattern": "pattern",
    "UNIFORM": "pattern",
    "fourier_pattern": "pattern",
    "parse_pattern": "pattern",
    "DesignSection": "design",
    "FreeShapeDesign": "design",
    "design_free_shape": "design",
    "InstalledPattern": "installed",
    "installed_pattern": "installed",
    "ContourFit": "contour",
    "read_contour": "contour",
    "contour_free_shape": "contour",
}

__getattr__, __dir__, __all__ = lazy_exports(__name__, EXPORTS)
