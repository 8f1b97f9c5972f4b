"""The clamp of a clamped-free ring: ``--clamp-springs``, ``--clamp-arc``, ``--foundation-Q``.

Their definition (:func:`add_clamp_arc_options`; the springs are a beam option,
:mod:`ringsuite.cli.beam_options`), their values as study parameters and ``build_model``
keywords, their JSON echo, and :func:`check_clamp_options`, which refuses them by name
where the boundary condition has no clamp.
"""

from __future__ import annotations

import argparse

from ringsuite.cli.values import naming, option_quantity, parse_key_values
from ringsuite.errors import RingsuiteError

# The beam's clamp names are imported where an option needs them: a command imports only
# the models it runs (`fea`, which has a clamp arc, no beam; tests/cli/test_main.py).


def add_clamp_arc_options(p: argparse.ArgumentParser, *, foundation: bool = True) -> None:
    """``--clamp-arc LENGTH`` and (``foundation``) the ``--foundation-Q K`` stiffnesses; the
    study parameters ``clamp_arc`` and ``foundation_Q`` have the same names."""
    from ringsuite.beam.clamp import FOUNDATION_QUANTITIES, FOUNDATION_UNITS

    g = p.add_argument_group("clamp over an arc (clamped-free; docs/clamp.md)")
    g.add_argument("--clamp-arc", default=None, metavar="LENGTH",
                   help="clamped arc length from s = 0, e.g. 5mm (bare numbers are metres): "
                        "rigid" + (" unless a --foundation-* stiffness is given" if foundation
                                   else ""))
    if foundation:
        for q in FOUNDATION_QUANTITIES:
            unit = FOUNDATION_UNITS[q]
            g.add_argument(f"--foundation-{q}", default=None, metavar="K",
                           help=f"elastic foundation over the clamped arc, {q} [{unit}]"
                                + (", e.g. 1e11 or 100GPa" if unit == "N/m^2" else ""))


def clamp_params_from_options(args: argparse.Namespace) -> dict[str, float]:
    """The ``clamp_arc`` [m] and ``foundation_Q`` (SI) the options give, as study parameters
    (only those given)."""
    out: dict[str, float] = {}
    if getattr(args, "clamp_arc", None) is not None:
        out["clamp_arc"] = option_quantity("--clamp-arc", args.clamp_arc, "length")
        if out["clamp_arc"] < 0:
            raise RingsuiteError(f"--clamp-arc must be >= 0, got {args.clamp_arc!r}")
    given = _foundations_given(args)
    if given:       # the beam's clamp only when a foundation is given (fea imports no beam)
        from ringsuite.beam.clamp import FOUNDATION_UNITS, parse_foundation

        for q, v in given.items():
            dim = "pressure" if FOUNDATION_UNITS[q] == "N/m^2" else "dimensionless"
            out[f"foundation_{q}"] = option_quantity(f"--foundation-{q}", v, dim)
            with naming(f"--foundation-{q}", v):
                parse_foundation({q: out[f"foundation_{q}"]})
    return out


def _foundations_given(args: argparse.Namespace) -> dict[str, str]:
    """The ``--foundation-Q`` values given, by quantity Q, in the parser's order."""
    return {k[len("foundation_"):]: v for k, v in vars(args).items()
            if k.startswith("foundation_") and v is not None}


def clamp_inputs(args: argparse.Namespace) -> dict:
    """The clamp-arc options for the JSON ``inputs``: ``clamp_arc_m`` [m] (None: none) and
    ``foundation`` ({quantity: stiffness}, SI; N/m^2 for u v w, N*m/m/rad for phi)."""
    params = clamp_params_from_options(args)
    return {"clamp_arc_m": params.get("clamp_arc"),
            "foundation": {k.removeprefix("foundation_"): v for k, v in params.items()
                           if k.startswith("foundation_")}}


def clamp_from_options(args: argparse.Namespace) -> dict:
    """``build_model`` keywords (``clamp_arc``, ``foundation``) of the clamp-arc options."""
    from ringsuite.beam.clamp import clamp_model_kwargs

    return clamp_model_kwargs(clamp_params_from_options(args))


def check_clamp_options(args: argparse.Namespace) -> None:
    """Refuse, naming the options, the clamp options a boundary condition cannot use: the
    clamp springs, clamp arc and foundations belong to ``--bc clamped-free`` (``sweep`` is
    clamped-free), a foundation needs a ``--clamp-arc``, ``--shear`` the Hermite elements."""
    clamp_springs_from_options(args)      # each value read (and its error) first
    clamp_params_from_options(args)
    bc = getattr(args, "bc", "clamped-free")
    given = [o for o in ("--clamp-springs", "--clamp-arc")
             if getattr(args, o[2:].replace("-", "_"), None) is not None]
    given += [f"--foundation-{q}" for q in _foundations_given(args)]
    if given and bc != "clamped-free":
        raise RingsuiteError(f"{', '.join(given)}: the clamp belongs to --bc clamped-free, "
                             f"not --bc {bc}")
    found = [o for o in given if o.startswith("--foundation")]
    if found and getattr(args, "clamp_arc", None) is None:
        raise RingsuiteError(f"{', '.join(found)}: a foundation acts over a clamped arc: give "
                             "--clamp-arc too")
    if getattr(args, "shear", None) and getattr(args, "discretisation", None) == "fd":
        raise RingsuiteError("--shear needs the Hermite elements (--discretisation hermite3 "
                             "or hermite5): the finite differences carry no shear")


def clamp_springs_from_options(args: argparse.Namespace) -> dict[str, float] | None:
    """The ``--clamp-springs`` mapping, or None."""
    if not getattr(args, "clamp_springs", None):
        return None
    from ringsuite.beam.clamp import parse_springs

    springs = parse_key_values(args.clamp_springs, "--clamp-springs")
    with naming("--clamp-springs", args.clamp_springs):
        parse_springs(springs)
    return springs
