"""The incomplete ring: beam section properties, material, radius and gap.

A :class:`Ring` is everything a beam model needs, in SI units:

* :class:`BeamSection` -- the section's stiffness and inertia properties
  (area, second moments about the centroid, torsion constant, shear-centre
  offsets), read from a section analysis or from a properties JSON file
  (the output of ``ringsuite section --json`` is accepted as it is);
* :class:`~ringsuite.materials.Material`;
* the centroid radius ``R`` and the free gap ``g`` (arc length removed,
  measured on the centroid circle);
* the section polygon, when the ring was built from a drawing (the 3D solid
  meshes it);
* optionally its free shape (:class:`~ringsuite.free_shape.shape.FreeShape`, the real
  ring's free centroid line, docs/free_shape.md); None, the default, is the circle with
  a gap. With a free shape, ``radius`` and ``gap`` are its equivalent circle's (the same
  developed length and total turning); no model reads the free shape yet.

:meth:`Ring.from_section` is the one hand-off from the section room to the
models: every command, study kind and the solid build their ring through it,
so the radius reading (centroid or outer), the geometry checks and the
section analysis are written once.

The developed length of the incomplete ring is ``L = 2 pi R - g``.
"""

from __future__ import annotations

import difflib
import json
import math
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ringsuite.errors import RingsuiteError, checked_call, read_text
from ringsuite.materials import Material, material_from

if TYPE_CHECKING:
    from ringsuite.free_shape.shape import FreeShape
    from ringsuite.section.properties import SectionProperties
    from ringsuite.section.shape import Section

#: The shortest ring, in section depths, the models accept (a shorter one is a block,
#: not a curved beam: see docs/beam_models.md, "Proportions the models accept").
MIN_LENGTH_DEPTHS = 5

#: What a ring radius may measure.
RADIUS_READINGS = ("centroid", "outer")


def _positive(name: str, value: Any) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise RingsuiteError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(x) or x <= 0.0:
        raise RingsuiteError(f"{name} must be a positive finite number, got {value!r}")
    return x


def _finite(name: str, value: Any) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise RingsuiteError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(x):
        raise RingsuiteError(f"{name} must be finite, got {value!r}")
    return x


@dataclass(frozen=True)
class BeamSection:
    """Section properties a beam model uses (SI).

    Attributes
    ----------
    area : float
        Cross-sectional area A [m²].
    Iyy : float
        ∫ z² dA about the centroid [m⁴] (resists axial, out-of-plane bending).
    Izz : float
        ∫ y² dA about the centroid [m⁴] (resists radial, in-plane bending).
    J : float
        Saint-Venant torsion constant [m⁴].
    Iyz : float
        Product of inertia ∫ y z dA about the centroid [m⁴]; 0 for sections
        symmetric about either axis.
    y_alpha, z_alpha : float
        Shear centre minus centroid, radial and axial [m].
    Is : float
        Polar second moment about the shear centre,
        ``Iyy + Izz + A (y_alpha² + z_alpha²)`` unless given [m⁴].
    Gamma : float
        Warping constant about the shear centre [m⁶]; 0 (the default) leaves
        out the Vlasov warping stiffness E Γ.
    shear_area_y, shear_area_z : float
        Shear areas for radial and axial shear [m²]; ``inf`` (the default)
        is a shear-rigid section (Euler-Bernoulli bending).
    shear_coupling : float
        Correlation of the two shear-stress fields [-], in (−1, 1); 0 for
        sections symmetric about y or z.
    Iyyy, Iyyz, Iyzz, Izzz : float
        Third moments ∫y³, ∫y²z, ∫yz², ∫z³ dA about the centroid [m⁵]; 0 by
        default (a section symmetric about both axes).
    dJ_dk : float
        First-order change of J with the ring curvature [m⁵]: the curved beam's
        torsion constant is J + dJ_dk / R; 0 by default (the straight bar's J;
        the term vanishes for a section whose mirror image in y is itself).
    """

    area: float
    Iyy: float
    Izz: float
    J: float
    Iyz: float = 0.0
    y_alpha: float = 0.0
    z_alpha: float = 0.0
    Is: float = field(default=float("nan"))
    Gamma: float = 0.0
    shear_area_y: float = math.inf
    shear_area_z: float = math.inf
    shear_coupling: float = 0.0
    Iyyy: float = 0.0
    Iyyz: float = 0.0
    Iyzz: float = 0.0
    Izzz: float = 0.0
    dJ_dk: float = 0.0

    def __post_init__(self) -> None:
        for name in ("area", "Iyy", "Izz", "J"):
            object.__setattr__(self, name, _positive(f"section {name}", getattr(self, name)))
        for name in ("Iyz", "y_alpha", "z_alpha", "Iyyy", "Iyyz", "Iyzz", "Izzz", "dJ_dk"):
            object.__setattr__(self, name, _finite(f"section {name}", getattr(self, name)))
        if self.Iyz**2 >= self.Iyy * self.Izz:
            raise RingsuiteError(
                f"section Iyz = {self.Iyz:g} m^4 violates Iyz^2 < Iyy*Izz "
                "(second-moment tensor not positive definite)"
            )
        gamma = float(self.Gamma)
        if not (math.isfinite(gamma) and gamma >= 0.0):
            raise RingsuiteError(f"section Gamma must be >= 0 and finite, got {self.Gamma!r}")
        object.__setattr__(self, "Gamma", gamma)
        for name in ("shear_area_y", "shear_area_z"):
            a = float(getattr(self, name))
            if math.isnan(a) or a <= 0.0:
                raise RingsuiteError(f"section {name} must be positive (inf: shear-rigid), "
                                     f"got {getattr(self, name)!r}")
            object.__setattr__(self, name, a)
        c = _finite("section shear_coupling", self.shear_coupling)
        if abs(c) >= 1.0:
            raise RingsuiteError(f"section shear_coupling must lie in (-1, 1), got {c!r}")
        object.__setattr__(self, "shear_coupling", c)
        if isinstance(self.Is, float) and math.isnan(self.Is):
            object.__setattr__(self, "Is", self.polar_centroid + self.area * self.offset_sq)
        else:
            object.__setattr__(self, "Is", _positive("section Is", self.Is))

    @property
    def polar_centroid(self) -> float:
        """Polar second moment about the centroid, Iyy + Izz [m⁴]."""
        return self.Iyy + self.Izz

    @property
    def offset_sq(self) -> float:
        """Squared shear-centre offset y_alpha² + z_alpha² [m²]."""
        return self.y_alpha**2 + self.z_alpha**2

    @classmethod
    def from_mapping(cls, data: dict[str, Any], source: str = "properties") -> BeamSection:
        """Build from a properties mapping (``ringsuite section --json`` keys).

        Required keys ``area``, ``Iyy``, ``Izz``, ``J``; optional ``Iyz``,
        ``y_alpha``, ``z_alpha``, ``Is``, ``Gamma``, ``shear_area_y``,
        ``shear_area_z``, ``shear_coupling``, ``Iyyy``, ``Iyyz``, ``Iyzz``, ``Izzz``,
        ``dJ_dk`` (missing or non-finite ones keep their defaults). Other keys are
        ignored.
        """
        missing = [k for k in ("area", "Iyy", "Izz", "J") if k not in data]
        if missing:
            raise RingsuiteError(f"{source}: missing required key(s) {', '.join(missing)}")
        kwargs = {k: data[k] for k in ("area", "Iyy", "Izz", "J", "Iyz", "y_alpha", "z_alpha")
                  if k in data and data[k] is not None}
        if data.get("Is") is not None:
            kwargs["Is"] = data["Is"]
        for k in ("Gamma", "shear_area_y", "shear_area_z", "shear_coupling", "Iyyy", "Iyyz",
                  "Iyzz", "Izzz", "dJ_dk"):
            v = data.get(k)
            if isinstance(v, (int, float)) and math.isfinite(v):
                kwargs[k] = v
        return cls(**kwargs)

    @classmethod
    def from_properties(cls, props: Any) -> BeamSection:
        """Build from a section-analysis result object (anything with ``to_dict()``)."""
        return cls.from_mapping(props.to_dict(), source="section properties")


def load_ring_properties(path: str | Path) -> tuple[BeamSection, Material]:
    """Read a properties JSON file into a beam section and a material.

    The file is one JSON object: the keys of ``ringsuite section --json`` (required
    ``area``, ``Iyy``, ``Izz``, ``J``; ``Iyz``, ``y_alpha``, ``z_alpha`` default to 0, i.e.
    a doubly symmetric section whose shear centre is its centroid), plus optionally
    ``material`` (a library name, default the paper's steel) and ``E``, ``G``, ``rho``,
    ``nu`` overriding it (SI; see :meth:`ringsuite.materials.Material.with_overrides`).
    An unknown key is an error naming the closest known one.
    """
    p = Path(path)
    try:
        data = json.loads(read_text(p, "properties file"))
    except FileNotFoundError:
        raise RingsuiteError(f"properties file not found: {p}") from None
    except json.JSONDecodeError as exc:
        raise RingsuiteError(f"{p}: not valid JSON ({exc.msg} at line {exc.lineno})") from None
    if not isinstance(data, dict):
        raise RingsuiteError(f"{p}: expected one JSON object of section properties")
    from ringsuite.section.properties import SectionProperties

    known = {f.name for f in fields(SectionProperties)} | set(_MATERIAL_KEYS) | {"material"}
    unknown = sorted(set(data) - known)
    if unknown:
        hints = [f"{k!r}" + (f" (did you mean {close[0]!r}?)"
                             if (close := difflib.get_close_matches(k, known, n=1)) else "")
                 for k in unknown]
        drawing = {"outer", "holes", "points", "units"} & set(data)
        if drawing:   # a section drawing (JSON outline), not its properties
            raise RingsuiteError(f"{p}: a section drawing (keys {', '.join(sorted(drawing))}), "
                                 "not a properties file: give it as --section (or run "
                                 "'ringsuite section FILE --json' for its properties)")
        raise RingsuiteError(f"{p}: unknown key(s) {', '.join(hints)}")
    try:
        section = BeamSection.from_mapping(data, source=str(p))
    except RingsuiteError as exc:     # named once: from_mapping names its source
        raise RingsuiteError(exc if str(exc).startswith(f"{p}:") else f"{p}: {exc}") from None
    over = {}
    for k in _MATERIAL_KEYS:
        if data.get(k) is not None:
            try:
                over[k] = float(data[k])
            except (TypeError, ValueError):
                raise RingsuiteError(f"{p}: {k} must be a number in SI units, "
                                     f"got {data[k]!r}") from None
    try:
        return section, material_from(data.get("material")).with_overrides(**over)
    except RingsuiteError as exc:
        raise RingsuiteError(f"{p}: {exc}") from None


_MATERIAL_KEYS = ("E", "G", "rho", "nu")


@dataclass(frozen=True)
class Ring:
    """An incomplete (or closed) ring of uniform section.

    Attributes
    ----------
    section : BeamSection
        Section properties [SI].
    material : Material
        Material [SI].
    radius : float
        Centroid radius R [m].
    gap : float
        Free gap g [m], arc length removed on the centroid circle; 0 for a
        closed ring.
    shape : Section or None
        The section polygon [m] the properties came from, if known (the 3D
        solid needs it; beam models do not). Not part of equality.
    free_shape : FreeShape or None
        The free centroid line when the ring is not a circle with a gap; ``radius``
        and ``gap`` must then be its equivalent circle's (relative 1e-9). None (the
        default): the circle of ``radius`` with ``gap``.
    """

    section: BeamSection
    material: Material = field(default_factory=Material)
    radius: float | None = None
    gap: float = 0.0
    shape: Section | None = field(default=None, compare=False, repr=False)
    free_shape: FreeShape | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        if self.radius is None:  # no default: the paper's 44.5 mm is an outer radius
            raise RingsuiteError("a ring needs its centroid radius [m]: Ring(section, material, "
                                 "radius, gap), or Ring.from_section(section, radius, gap, "
                                 "radius_is='outer') for the outer radius")
        if not isinstance(self.material, Material):
            raise RingsuiteError(f"a ring's material is a Material or a library name "
                                 f"(ringsuite materials), got {self.material!r}")
        object.__setattr__(self, "radius", _positive("ring radius", self.radius))
        g = _finite("ring gap", self.gap)
        if g < 0.0:
            raise RingsuiteError(f"ring gap must be >= 0, got {g:g} m")
        circumference = 2.0 * math.pi * self.radius
        if not math.isfinite(circumference):
            raise RingsuiteError(f"ring radius {self.radius:g} m: its circumference 2*pi*R "
                                 "overflows double precision (are the units right?)")
        if g >= circumference:
            raise RingsuiteError(
                f"gap {g:g} m is not smaller than the ring's circumference "
                f"2*pi*R = {circumference:g} m"
            )
        object.__setattr__(self, "gap", g)
        if self.free_shape is not None:
            self._check_free_shape()
        if self.shape is not None:
            inner = float(self.shape.outer[:, 0].min())
            from ringsuite.section.geometry import geometric_properties

            r_in = self.radius - (geometric_properties(self.shape).centroid[0] - inner)
            if r_in <= 0.0:
                raise RingsuiteError(
                    f"ring radius {self.radius:g} m (centroid) is smaller than the section's "
                    f"radial extent inside the centroid: the ring would cross its axis "
                    f"(inner radius {r_in:g} m)")
        self._check_proportions()

    def _check_free_shape(self) -> None:
        from ringsuite.free_shape.shape import FreeShape

        fs = self.free_shape
        if not isinstance(fs, FreeShape):
            raise RingsuiteError(f"a ring's free shape is a FreeShape, got {type(fs).__name__}")
        R, g = fs.equivalent_radius, fs.equivalent_gap
        if abs(self.radius - R) > 1e-9 * R or abs(self.gap - g) > 1e-9 * R:
            raise RingsuiteError(
                f"ring radius {self.radius:.9g} m and gap {self.gap:.9g} m are not the free "
                f"shape's equivalent circle (R = {R:.9g} m, gap = {g:.9g} m): build the ring "
                "with Ring.from_section(..., free_shape=...)")

    def section_depths(self) -> tuple[float, float]:
        """Radial and axial depth of the section [m]: the polygon's extents when known,
        else those of the rectangle with the same A, Izz and Iyy (``sqrt(12 I / A)``)."""
        if self.shape is not None:
            ext = self.shape.outer.max(axis=0) - self.shape.outer.min(axis=0)
            return float(ext[0]), float(ext[1])
        s = self.section
        return math.sqrt(12.0 * s.Izz / s.area), math.sqrt(12.0 * s.Iyy / s.area)

    def _check_proportions(self) -> None:
        """Refuse what no model here can treat as a ring: a section wider than the radius,
        or a developed length of a few section depths (a gap close to 2 pi R)."""
        radial, axial = self.section_depths()
        if radial >= self.radius:
            raise RingsuiteError(
                f"the section is {radial * 1e3:.4g} mm wide radially, not narrower than the "
                f"ring radius {self.radius * 1e3:.4g} mm: neither the beam nor the solid "
                "models such a ring (check the radius and the drawing's units)")
        depth = max(radial, axial)
        length = self.length
        if self.gap > 0.0 and length < MIN_LENGTH_DEPTHS * depth:
            raise RingsuiteError(
                f"gap {self.gap * 1e3:.4g} mm leaves a ring of developed length "
                f"L = 2*pi*R - gap = {length * 1e3:.4g} mm, less than {MIN_LENGTH_DEPTHS} "
                f"section depths ({depth * 1e3:.4g} mm): the gap is within a few section "
                f"widths of the circumference 2*pi*R = {2e3 * math.pi * self.radius:.4g} mm "
                "(check the gap, the radius and their units)")

    def with_free_shape(self, pattern: str, closed_gap: float | None = None,
                        bore: float | None = None) -> Ring:
        """This ring made with the free shape that presses on a round bore with ``pattern``.

        ``pattern``: ``uniform``, ``fourier:c2=-0.336`` or a table file
        (:func:`ringsuite.free_shape.pattern.parse_pattern`). The level is this ring's free
        gap, measured as the free shape's is, tip to tip on the running face (the chord
        2 (R + e) sin(g / 2R) of this circle, e the centroid-to-running-face distance);
        ``closed_gap`` [m] is the gap closed in the bore (default
        :data:`~ringsuite.free_shape.design.DEFAULT_CLOSED_GAP`). The bore [m] defaults to the one a
        ring of this developed length closes into, so that the two rings differ only in
        their shape (``docs/free_shape.md``); a bore whose design differs from this ring's
        length by more than its free gap is refused (``--bore 200mm`` made a 44.5 mm ring
        617.8 mm long). Needs the section polygon (``shape``).
        """
        from ringsuite.free_shape.design import (
            DEFAULT_CLOSED_GAP,
            DesignSection,
            bore_for_length,
            design_free_shape,
        )
        from ringsuite.free_shape.pattern import parse_pattern

        if self.shape is None:
            raise RingsuiteError("a free shape is designed from the section drawing; this "
                                 "ring has only properties")
        if self.free_shape is not None:
            raise RingsuiteError("this ring has a free shape already")
        closed_gap = DEFAULT_CLOSED_GAP if closed_gap is None else closed_gap
        ds = DesignSection.from_section(self.shape)
        free_gap = 2.0 * (self.radius + ds.outer) * math.sin(0.5 * self.gap / self.radius)
        own = bore_for_length(self.length, closed_gap, ds)
        D = own if bore is None else float(bore)
        design = design_free_shape(D, closed_gap, parse_pattern(pattern), ds, self.material.E,
                                   free_gap=free_gap)
        if abs(design.free_shape.length - self.length) > free_gap:
            raise RingsuiteError(
                f"bore {D * 1e3:.5g} mm: the free shape designed for it is "
                f"{design.free_shape.length * 1e3:.5g} mm long, the circle of radius "
                f"{self.radius * 1e3:.5g} mm and gap {self.gap * 1e3:.5g} mm "
                f"{self.length * 1e3:.5g} mm: they differ by more than the free gap "
                f"({free_gap * 1e3:.4g} mm), not one ring in two shapes; give the bore this "
                f"ring closes into (about {own * 1e3:.4g} mm, the default), or the radius "
                "and gap of the ring meant")
        return Ring.from_section(self.shape, None, None, material=self.material,
                                 free_shape=design.free_shape)

    @classmethod
    @checked_call
    def from_section(
        cls,
        section: Section | SectionProperties | BeamSection,
        radius: float | str | None,
        gap: float | str | None,
        *,
        radius_is: str = "centroid",
        material: Material | str | None = None,
        properties: SectionProperties | None = None,
        outer_to_centroid: float | None = None,
        free_shape: FreeShape | None = None,
    ) -> Ring:
        """The ring of a section: the one hand-off from a section to the models.

        Parameters
        ----------
        section : Section, SectionProperties or BeamSection
            A section polygon (its properties are computed, unless ``properties``
            gives them, and it is kept as :attr:`shape` for the 3D solid), or the
            properties alone (beam models only).
        radius : float or str
            Ring radius [m], or a length with units as on the command line (``"44.5mm"``):
            the centroid radius, or the radius of the outer (running) face when
            ``radius_is = "outer"``.
        gap : float or str
            Free gap, arc length at the centroid radius [m] (or ``"12mm"``).
        radius_is : {"centroid", "outer"}
            What ``radius`` measures. ``outer`` subtracts the radial distance from
            the section's outermost point to its centroid (exact polygon centroid),
            which needs the polygon or ``outer_to_centroid``.
        material : Material or str, optional
            A material or a library name (``"grey_cast_iron"``, ``ringsuite materials``).
            Default: the paper's Table 3 material.
        properties : SectionProperties, optional
            Precomputed properties of the polygon ``section`` (skips the analysis).
        outer_to_centroid : float, optional
            Outer face to centroid distance [m] for ``radius_is = "outer"`` when only
            properties are given.
        free_shape : FreeShape, optional
            The ring's free centroid line (a design or a measured contour,
            :mod:`ringsuite.free_shape`); ``radius`` and ``gap`` must then be None: the
            ring's are the free shape's equivalent circle.

        Raises
        ------
        RingsuiteError
            For an unknown radius reading, an outer radius without the section's
            radial extent, or a geometry the models refuse (see the attributes).
        """
        from ringsuite.section.properties import SectionProperties, section_properties
        from ringsuite.section.shape import Section

        if radius_is not in RADIUS_READINGS:
            raise RingsuiteError(f"radius_is must be one of {', '.join(RADIUS_READINGS)}, "
                                 f"got {radius_is!r}")
        shape = None
        if isinstance(section, Section):
            shape = section
            props = properties if properties is not None else section_properties(section)
            beam = BeamSection.from_properties(props)
            if outer_to_centroid is None:
                from ringsuite.section.geometry import outer_to_centroid as extent

                outer_to_centroid = extent(section)
        elif isinstance(section, SectionProperties):
            beam = BeamSection.from_properties(section)
        elif isinstance(section, BeamSection):
            beam = section
        else:
            raise RingsuiteError("a ring is built from a Section, SectionProperties or "
                                 f"BeamSection, got {type(section).__name__}")
        if isinstance(material, str):
            material = material_from(material)
        if free_shape is not None or radius is None or gap is None:
            if free_shape is None or radius is not None or gap is not None:
                raise RingsuiteError("give a ring either a radius and a gap or a free shape "
                                     "(whose equivalent circle gives them), not both")
            return cls(beam, material if material is not None else Material(),
                       free_shape.equivalent_radius, free_shape.equivalent_gap, shape,
                       free_shape)
        R = _positive("ring radius", _length(radius, "radius"))
        gap = _length(gap, "gap")
        if radius_is == "outer":
            if outer_to_centroid is None:
                raise RingsuiteError("an outer radius needs the section's radial extent: give "
                                     "the section polygon (a drawing or a shipped name)")
            R = _centroid_radius_from_outer(R, _positive("outer-to-centroid distance",
                                                          outer_to_centroid))
        return cls(beam, material if material is not None else Material(), R, gap, shape)

    def with_material(self, material: Material) -> Ring:
        """The same ring in another material."""
        return Ring(self.section, material, self.radius, self.gap, self.shape, self.free_shape)

    def __repr__(self) -> str:
        shape = "" if self.shape is None else f", polygon {self.shape.name or 'unnamed'}"
        free = "" if self.free_shape is None else f", free shape {self.free_shape.source}"
        return (f"Ring(R {self.radius * 1e3:.6g} mm (centroid), gap {self.gap * 1e3:.6g} mm, "
                f"L {self.length * 1e3:.6g} mm, A {self.section.area * 1e6:.5g} mm^2, Izz "
                f"{self.section.Izz * 1e12:.5g} mm^4, {self.material.name or 'material'} E "
                f"{self.material.E / 1e9:.4g} GPa{shape}{free})")

    @property
    def length(self) -> float:
        """Developed length L = 2 pi R - g [m]."""
        return 2.0 * math.pi * self.radius - self.gap

    @property
    def opening_angle(self) -> float:
        """Angle subtended by the ring's material, L / R [rad]."""
        return self.length / self.radius


def _length(value: float | str, what: str) -> float:
    """A length in metres: a number as it is, a string with units (``"44.5mm"``) parsed."""
    if isinstance(value, str):
        from ringsuite.units import parse_length

        try:
            return parse_length(value)
        except RingsuiteError as exc:
            raise RingsuiteError(f"ring {what}: {exc}") from None
    return value


def _centroid_radius_from_outer(outer_radius: float, outer_to_centroid: float) -> float:
    """Centroid radius [m] of a ring whose outer face is at ``outer_radius`` [m]."""
    r = outer_radius - outer_to_centroid
    if r <= 0.0:
        raise RingsuiteError(f"outer radius {outer_radius:g} m is smaller than the section's "
                             f"outer-face-to-centroid distance {outer_to_centroid:g} m")
    return r
