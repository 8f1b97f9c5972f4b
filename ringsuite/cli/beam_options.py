"""The beam model's options: boundary condition, formulation, grid, shear, clamp.

:func:`add_ring_options` (the ring's geometry and the beam model of ``modes``),
:func:`add_shear_option`, and :func:`check_beam_resolves`, which refuses ``--modes``
above what the beam grid resolves before any solve.
"""

from __future__ import annotations

import argparse

from ringsuite.cli.clamp_options import add_clamp_arc_options
from ringsuite.cli.parser import positive_int
from ringsuite.cli.ring_options import add_geometry_options
from ringsuite.errors import RingsuiteError
from ringsuite.ring import Ring

# The beam's names (its option choices) are imported where an option needs them: a
# command imports only the models it runs (`fea` no beam; tests/cli/test_main.py).


def add_shear_option(p: argparse.ArgumentParser) -> None:
    """``--shear`` / ``--no-shear``: the beam's transverse shear deformation (default: on
    wherever it can be built, :func:`ringsuite.beam.model.resolve_shear`)."""
    p.add_argument("--shear", action=argparse.BooleanOptionalAction, default=None,
                   help="transverse shear deformation (Timoshenko-type, the section's shear "
                        "areas); default on for the curved beam on Hermite elements with "
                        "shear areas, off for the paper formulation and fd; --no-shear: "
                        "Euler-Bernoulli bending")


def add_ring_options(p: argparse.ArgumentParser) -> None:
    """Geometry options (with the free shape) plus boundary condition, formulation and
    grid options."""
    from ringsuite.beam.discretisation import DISCRETISATIONS
    from ringsuite.beam.model import BOUNDARY_CONDITIONS, CLAMP_QUANTITIES, DEFAULT_DISCRETISATION
    from ringsuite.beam.strain_operators import FORMULATIONS

    add_geometry_options(p, free_shape=True)
    p.add_argument("--bc", choices=BOUNDARY_CONDITIONS, default="free-free",
                   help="boundary condition (default free-free)")
    p.add_argument("--formulation", choices=FORMULATIONS, default="curved",
                   help="curved beam (default) or the paper's straight-beam eqs. 1-4")
    p.add_argument("--discretisation", choices=DISCRETISATIONS, default=DEFAULT_DISCRETISATION,
                   help=f"default {DEFAULT_DISCRETISATION} (quintic Hermite elements)")
    p.add_argument("--nodes", type=positive_int, default=None,
                   help="grid points (fd) or elements (hermite); default converged to 0.1 %%")
    add_shear_option(p)
    p.add_argument("--clamp-springs", default=None, metavar="Q=K,...",
                   help="finite clamp stiffnesses, e.g. u=1e6,rot_r=5 "
                        f"({', '.join(CLAMP_QUANTITIES)}; N/m for u v w, N*m/rad for rotations)")
    add_clamp_arc_options(p)


def check_beam_resolves(n_modes: int, ring: Ring, bc: str, formulation: str,
                        discretisation: str, nodes: int | None, *, always: bool = False,
                        refine: str = ", or refine with --nodes", **model_options) -> None:
    """Refuse ``--modes`` above what the beam grid resolves to 0.1 % (against a grid twice
    as fine, :func:`ringsuite.beam.convergence.converged_mode_count`), before the solve
    the modes were asked of. The default grid is converged for the lowest 8 (tests/beam):
    the check runs above 8, or ``always``. ``refine`` ends the message (the option that
    refines the grid, where the command has one)."""
    if n_modes <= 8 and not always:
        return
    from ringsuite.beam.convergence import converged_mode_count

    ok = converged_mode_count(ring, bc, formulation, discretisation, nodes, n_modes,
                              **model_options)
    if ok < n_modes:
        grid = f"--nodes {nodes}" if nodes else "default"
        raise RingsuiteError(
            f"--modes {n_modes}: the {discretisation} beam grid ({grid}) resolves only the "
            f"lowest {ok} elastic modes to 0.1 % (against a grid twice as fine); ask for "
            f"--modes {ok} or less{refine}")
