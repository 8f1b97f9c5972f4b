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
  :class:`FreeShapeDesign`) and free shape → installed pattern
  (:func:`installed_pattern`);
* :mod:`~ringsuite.free_shape.contour` -- a measured running-face contour file → FreeShape;
* :mod:`~ringsuite.free_shape.plot` -- the free shape beside the circle, the pattern.

Rank: after ``section`` (it reads a section's extents), before ``ring`` (a
:class:`~ringsuite.ring.Ring` may carry a FreeShape).
"""

from ringsuite.free_shape.shape import FreeShape

__all__ = ["FreeShape"]
