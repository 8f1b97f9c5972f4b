"""Isotropic linear-elastic material of the ring, and the shipped material library.

The library (``materials.json`` beside this module, one entry per material with its
source) holds the paper's steel and the usual piston-ring materials: grey and ductile
cast iron and a nitrided chromium steel. :func:`material_from` builds a
:class:`Material` from a library name with any of E, G, ρ, ν overridden.

The shear modulus: the paper quotes G = 69.8 GPa independently of E and ν, so an entry
may give G; otherwise G = E/2(1+ν). Overriding E or ν of an entry that gives G drops
that G (it no longer belongs to the new E, ν) unless G is overridden too.
"""

from __future__ import annotations

import difflib
import functools
import json
import math
from dataclasses import dataclass, field
from importlib import resources

from ringsuite.errors import RingsuiteError, checked_call
from ringsuite.reproducibility.perturb import perturb_value


def _number(name: str, value: object) -> float:
    """An override [SI] as a float; a string with units is the border's to read
    (:func:`ringsuite.units.parse_quantity`, the CLI's ``--E 180GPa``, ``rs.material``)."""
    try:
        return float(value)
    except (TypeError, ValueError):
        raise RingsuiteError(f"material {name} must be a number in SI, got {value!r}") from None

@dataclass(frozen=True)
class Material:
    """Isotropic linear-elastic material.

    Attributes
    ----------
    E : float
        Young's modulus [Pa].
    G : float
        Shear modulus [Pa]. The paper quotes G = 69.8 GPa independently of
        E and ν (E / 2(1+ν) would be 69.2 GPa); beam models use this value,
        3D elasticity uses E and ν.
    rho : float
        Density [kg/m³].
    nu : float
        Poisson's ratio [-].
    name : str
        Library name, or "" for a material given by its numbers (not part of equality).
    """

    E: float = 180e9
    G: float = 69.8e9
    rho: float = 7850.0
    nu: float = 0.3
    name: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        for name in ("E", "G", "rho"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise RingsuiteError(
                    f"material {name} must be a positive finite number, got {value!r}"
                )
        if not (math.isfinite(self.nu) and -1.0 < self.nu < 0.5):
            raise RingsuiteError(f"Poisson's ratio must lie in (-1, 0.5), got {self.nu!r}")

    def __repr__(self) -> str:
        return (f"Material({self.name or 'unnamed'}: E {self.E / 1e9:.6g} GPa, G "
                f"{self.G / 1e9:.6g} GPa, rho {self.rho:.6g} kg/m^3, nu {self.nu:.6g})")

    @property
    def G_isotropic(self) -> float:
        """E / 2(1 + ν) [Pa], the shear modulus 3D elasticity implies."""
        return self.E / (2.0 * (1.0 + self.nu))


    def with_overrides(self, *, E: float | None = None, G: float | None = None,
                       rho: float | None = None, nu: float | None = None) -> Material:
        """This material with some of E, G, ρ, ν replaced [SI].

        G: an explicit ``G`` wins; else this G if neither E nor ν changes value; else
        E/2(1+ν) of the new values (the old G no longer belongs to them).
        """
        if all(v is None for v in (E, G, rho, nu)):
            return self
        E, G, rho, nu = (None if v is None else _number(k, v)
                         for k, v in (("E", E), ("G", G), ("rho", rho), ("nu", nu)))
        e = self.E if E is None else E
        n = self.nu if nu is None else nu
        if G is not None:
            g = G
        elif e == self.E and n == self.nu:
            g = self.G
        else:
            g = e / (2.0 * (1.0 + n))
        changed = (e, g, self.rho if rho is None else rho, n) != (self.E, self.G, self.rho,
                                                                  self.nu)
        name = (f"{self.name} (modified)" if changed and self.name and "(modified)" not in self.name
                else self.name)
        return Material(E=e, G=g, rho=self.rho if rho is None else rho, nu=n, name=name)

    def to_dict(self) -> dict:
        """JSON-ready record (SI): name, E, G, rho, nu."""
        return {"name": self.name, "E": self.E, "G": self.G, "rho": self.rho, "nu": self.nu}

    @classmethod
    def from_dict(cls, record: dict) -> Material:
        """The material of a :meth:`to_dict` record (name, E, G, rho, nu; SI)."""
        try:
            return cls(E=float(record["E"]), G=float(record["G"]), rho=float(record["rho"]),
                       nu=float(record["nu"]), name=str(record.get("name", "")))
        except KeyError as exc:
            raise RingsuiteError(f"material record lacks {exc.args[0]!r}") from None


#: The paper's Table 3 material.
PAPER_MATERIAL = Material(name="paper_steel")


@functools.cache
def _library() -> dict[str, dict]:
    text = resources.files("ringsuite").joinpath("materials.json").read_text("utf-8")
    return json.loads(text)


def material_names() -> list[str]:
    """Names of the shipped materials."""
    return sorted(_library())


def canonical_material_name(name: str) -> str:
    """The library spelling of a material name: case, hyphens and spaces do not matter
    (``grey-cast-iron``, ``Grey cast iron`` and ``grey_cast_iron`` are one entry)."""
    return "_".join(str(name).strip().lower().replace("-", " ").split())


def material_entry(name: str) -> dict:
    """The library entry of ``name``: E, rho, nu (G if the source gives it), description,
    source.

    Raises
    ------
    RingsuiteError
        For an unknown name (with the closest known names).
    """
    lib = _library()
    name = canonical_material_name(name)
    if name not in lib:
        close = difflib.get_close_matches(str(name), list(lib), n=3)
        hint = f"; did you mean {', '.join(close)}?" if close else ""
        raise RingsuiteError(f"unknown material {name!r}{hint} (known: {', '.join(sorted(lib))})")
    return dict(lib[name])


@checked_call
def material_from(name: str | None = None, *, E: float | None = None, G: float | None = None,
                  rho: float | None = None, nu: float | None = None) -> Material:
    """A material from the library (default the paper's steel) with overrides [SI].

    G: an explicit ``G`` wins; else the entry's own G if it has one and neither E nor ν
    is overridden; else E/2(1+ν) (see :meth:`Material.with_overrides`).
    """
    key = canonical_material_name(name or "paper_steel")
    entry = material_entry(key)
    entry = {**entry, **{q: perturb_value(float(entry[q]), f"material:{key}.{q}")
                         for q in ("E", "rho", "nu", "G") if q in entry}}
    base = Material(E=float(entry["E"]), rho=float(entry["rho"]), nu=float(entry["nu"]),
                    G=float(entry.get("G", entry["E"] / (2.0 * (1.0 + entry["nu"])))), name=key)
    return base.with_overrides(E=E, G=G, rho=rho, nu=nu)
