"""The material options: ``--material NAME`` and the ``--E --G --rho --nu`` overrides.

Their definition (:func:`add_material_options`), the material they describe
(:func:`material_from_options`, refusing by name an override the command's models do not
read) and their echo in the JSON ``inputs`` (:func:`material_inputs`).
"""

from __future__ import annotations

import argparse

from ringsuite.cli.values import naming, option_quantity
from ringsuite.errors import RingsuiteError
from ringsuite.materials import Material, material_from

#: Why ``--G`` is refused where the models are isotropic 3D elasticity.
ISOTROPIC_G = ("the 3D solid is isotropic: its shear modulus is G = E/2(1+nu), set by --E "
               "and --nu (an independent G would be silently ignored)")


def add_material_options(p: argparse.ArgumentParser, *, isotropic: bool = False,
                         unused: dict[str, str] | None = None) -> None:
    """``--material NAME`` and the ``--E --G --rho --nu`` overrides (with units).

    ``isotropic``: the command's models use G = E/2(1+ν) (the 3D solid; ``compare`` gives
    the beam the solid's G): ``--G`` is kept, so that it is refused by name
    (:func:`material_from_options`) rather than ignored. ``unused``: the overrides the
    command's model does not read (``{"rho": why}``), refused the same way."""
    g = p.add_argument_group("material (default: the paper's steel; 'ringsuite materials' "
                             "lists the library)")
    g.add_argument("--material", metavar="NAME", default=None,
                   help="a shipped material, e.g. grey_cast_iron")
    g.add_argument("--E", default=None, metavar="E", help="Young's modulus, e.g. 180GPa")
    g.add_argument("--G", default=None, metavar="G",
                   help="refused here: " + ISOTROPIC_G if isotropic else
                   "shear modulus, e.g. 69.8GPa (default: the material's, else E/2(1+nu))")
    p.set_defaults(isotropic_material=isotropic, unused_material=dict(unused or {}))
    g.add_argument("--rho", default=None, metavar="RHO", help="density, e.g. 7850kg/m3")
    g.add_argument("--nu", default=None, metavar="NU", help="Poisson's ratio, e.g. 0.3")


def material_from_options(args: argparse.Namespace, base: Material | None = None) -> Material:
    """The material the options describe: ``--material`` (else ``base``, else the paper's
    steel) with the ``--E --G --rho --nu`` overrides."""
    if getattr(args, "isotropic_material", False) and getattr(args, "G", None) is not None:
        raise RingsuiteError(f"--G {args.G}: {ISOTROPIC_G}")
    for name, why in getattr(args, "unused_material", {}).items():
        if getattr(args, name, None) is not None:
            raise RingsuiteError(f"--{name} {getattr(args, name)}: {why}")
    if getattr(args, "material", None) is not None:
        with naming("--material", args.material):
            base = material_from(args.material)
    base = base if base is not None else material_from(None)
    over = {k: None if getattr(args, k, None) is None
            else option_quantity(f"--{k}", getattr(args, k), dim)
            for k, dim in (("E", "pressure"), ("G", "pressure"), ("rho", "density"),
                           ("nu", "dimensionless"))}
    try:
        return base.with_overrides(**over)
    except RingsuiteError as exc:
        given = ", ".join(f"--{k} {getattr(args, k)}" for k, v in over.items() if v is not None)
        raise RingsuiteError(f"{exc}" + (f" (given {given})" if given else "")) from None


def material_inputs(args: argparse.Namespace) -> dict:
    """``material`` (a library name or None) and the overrides given (``E_Pa``, ``G_Pa``,
    ``rho_kg_m3``, ``nu``), SI: the material part of the JSON ``inputs``."""
    out: dict = {"material": getattr(args, "material", None)}
    for key, dim, unit in (("E", "pressure", "Pa"), ("G", "pressure", "Pa"),
                           ("rho", "density", "kg_m3"), ("nu", "dimensionless", None)):
        text = getattr(args, key, None)
        if text is not None:
            out[f"{key}_{unit}" if unit else key] = option_quantity(f"--{key}", text, dim)
    return out
