"""Bore room: the ring closed into its bore, in contact with the liner (docs/bore.md).

* :mod:`~ringsuite.bore.bore` -- :class:`Bore`: diameter, Fourier distortion, liner
  contact stiffness, gas pressure behind the ring;
* :mod:`~ringsuite.bore.profile` -- a measured bore profile file (radius or deviation
  against angle) fitted to its Fourier orders 0..12;
* :mod:`~ringsuite.bore.reference` -- the installed reference circle, the free shape as an
  eigen-curvature load, the rigid motions, the inertia-relief flexibility;
* :mod:`~ringsuite.bore.mortar` -- the contact line load as a B-spline with non-negative
  coefficients and its weighted gaps;
* :mod:`~ringsuite.bore.contact` -- the complementarity problem (block principal pivoting);
* :mod:`~ringsuite.bore.install` -- :class:`Installation`, :func:`install` and
  :func:`conformability`;
* :mod:`~ringsuite.bore.conformability` -- the largest distortion per order a split or
  closed ring follows without light away from its tips, against Dunaevsky's closed ring;
* :mod:`~ringsuite.bore.result` -- :class:`InstalledRing` (line load, gaps, light arcs,
  closed gap, Ft, p0, moment, stress, twist), recovered from the contact solution;
* :mod:`~ringsuite.bore.prestress` -- the installed pre-stress's geometric stiffness and the
  loads' stiffness (liner, gas, groove);
* :mod:`~ringsuite.bore.modes` -- the in-bore modes, linearised about the installed state;
* :mod:`~ringsuite.bore.solid_check` -- the beam's installed load on the 3D solid of the
  same free ring (linear about the installed circle with the free shape's eigenstrain):
  its running face against the bore, its twist against the beam's, a gas pressure on both
  (the solid's inner face) and the contact line load it adds;
* :mod:`~ringsuite.bore.solid_modes` -- the 3D solid's in-bore modes: the solid linearised
  about the beam's installed load on it (K_σ, the liner over the running face or on the
  contact line, the contact load's stiffness, the gas on the inner face as a follower
  pressure, the pressing tips, the groove);
* :mod:`~ringsuite.bore.plot` -- polar figures of the line load and the gap.

Rank: after ``beam``, ``solid`` and ``modal`` (it builds the beam's K; its solid check
meshes the solid), before ``dynamics``.
"""

from ringsuite._exports import lazy_exports

#: Public names, re-exported flat (``from ringsuite.bore import Installation``), loaded on
#: first use. Not the function ``install``: ``from ringsuite.bore import install`` stays the
#: module (``rs.install`` is the front door's call).
EXPORTS = {
    "Bore": "bore",
    "parse_distortion": "bore",
    "BoreProfile": "profile",
    "read_bore_profile": "profile",
    "Installation": "install",
    "InstalledRing": "result",
    "in_bore_modes": "modes",
    "liner_stiffness": "modes",
    "Conformability": "conformability",
    "ConformabilityLimits": "conformability",
    "conformability_limit": "conformability",
    "conformability_limits": "conformability",
    "dunaevsky": "conformability",
}

__getattr__, __dir__, __all__ = lazy_exports(__name__, EXPORTS)
