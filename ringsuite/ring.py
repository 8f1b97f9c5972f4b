"""The incomplete ring: beam section properties, material, radius and gap.

A :class:`Ring` is everything a beam model needs, in SI units:

* :class:`BeamSection` -- the section's stiffness and inertia properties
  (area, second moments about the centroid, torsion constant, shear-centre
  offsets), read from a section analysis or from a properties JSON file
  (the output of ``ringsuite section --json`` is accepted as it is);
* :class:`~ringsuite.materials.Material`;
* the centroid radius ``R`` and the free gap ``g`` (arc length removed,
  measured on the centroid circle).

The developed length of the incomplete ring is ``L = 2 pi R - g``.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ringsuite.errors import RingsuiteError
from ringsuite.materials import Material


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
    Iyyy, Iyyz, Iyzz : float
        Third moments ∫y³, ∫y²z, ∫yz² dA about the centroid [m⁵]; 0 by
        default (a section symmetric about both axes).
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

    def __post_init__(self) -> None:
        for name in ("area", "Iyy", "Izz", "J"):
            object.__setattr__(self, name, _positive(f"section {name}", getattr(self, name)))
        for name in ("Iyz", "y_alpha", "z_alpha", "Iyyy", "Iyyz", "Iyzz"):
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
        ``shear_area_z``, ``shear_coupling``, ``Iyyy``, ``Iyyz``, ``Iyzz``
        (missing or non-finite ones keep their defaults). Other keys are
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
                  "Iyzz"):
            v = data.get(k)
            if isinstance(v, (int, float)) and math.isfinite(v):
                kwargs[k] = v
        return cls(**kwargs)

    @classmethod
    def from_properties(cls, props: Any) -> BeamSection:
        """Build from a section-analysis result object (anything with ``to_dict()``)."""
        return cls.from_mapping(props.to_dict(), source="section properties")


def load_properties(path: str | Path) -> tuple[BeamSection, Material]:
    """Read a properties JSON file into a section and a material.

    The file is one JSON object; ``E``, ``G``, ``rho`` and ``nu`` are optional
    and default to the paper's Table 3 values.
    """
    p = Path(path)
    try:
        data = json.loads(p.read_text())
    except FileNotFoundError:
        raise RingsuiteError(f"properties file not found: {p}") from None
    except json.JSONDecodeError as exc:
        raise RingsuiteError(f"{p}: not valid JSON ({exc.msg} at line {exc.lineno})") from None
    if not isinstance(data, dict):
        raise RingsuiteError(f"{p}: expected one JSON object of section properties")
    section = BeamSection.from_mapping(data, source=str(p))
    mat_kw = {k: float(data[k]) for k in ("E", "G", "rho", "nu") if data.get(k) is not None}
    return section, Material(**mat_kw)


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
    """

    section: BeamSection
    material: Material = field(default_factory=Material)
    radius: float = 44.5e-3
    gap: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "radius", _positive("ring radius", self.radius))
        g = _finite("ring gap", self.gap)
        if g < 0.0:
            raise RingsuiteError(f"ring gap must be >= 0, got {g:g} m")
        circumference = 2.0 * math.pi * self.radius
        if g >= circumference:
            raise RingsuiteError(
                f"gap {g:g} m is not smaller than the ring's circumference "
                f"2*pi*R = {circumference:g} m"
            )
        object.__setattr__(self, "gap", g)

    @property
    def length(self) -> float:
        """Developed length L = 2 pi R - g [m]."""
        return 2.0 * math.pi * self.radius - self.gap

    @property
    def opening_angle(self) -> float:
        """Angle subtended by the ring's material, L / R [rad]."""
        return self.length / self.radius


def centroid_radius_from_outer(outer_radius: float, outer_to_centroid: float) -> float:
    """Centroid radius for a ring whose OUTER radius is given.

    Parameters
    ----------
    outer_radius : float
        Radius of the ring's outer (running) face [m].
    outer_to_centroid : float
        Radial distance from the section's outermost point to its centroid
        [m] (``y_max - y_centroid`` of the section polygon).
    """
    r = _positive("outer radius", outer_radius) - _positive("outer-to-centroid distance",
                                                             outer_to_centroid)
    if r <= 0.0:
        raise RingsuiteError("outer radius is smaller than the section's radial extent")
    return r
