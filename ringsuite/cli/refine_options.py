"""The solid refined to a tolerance: ``--tol`` and ``--max-dof`` (``fea``, ``compare``).

Their definition and reading (:func:`add_solid_refinement_options`,
:func:`refinement_from_options`), the check that the starting mesh fits under
``--max-dof`` before any solve, and the exit status of a tolerance not met
(:func:`tolerance_status`).
"""

from __future__ import annotations

import argparse

from ringsuite.cli.parser import fraction, positive_int
from ringsuite.errors import RingsuiteError
from ringsuite.ring import Ring

# The solid's names (MAX_DOF, its presets) are imported where an option needs them: a
# command imports only the models it runs (`modes` no solid).


def add_solid_refinement_options(p: argparse.ArgumentParser, tol_note: str = "") -> None:
    """``--tol`` and ``--max-dof``: climb the solid's preset ladder to a tolerance (``fea``,
    ``compare``; :func:`ringsuite.solid.refine.converged_modes`)."""
    from ringsuite.solid.refine import MAX_DOF, TOL_FLOOR

    p.add_argument("--tol", type=fraction, default=None,
                   help="refine the solid (climb the preset ladder) until every frequency's "
                        f"relative error estimate is below TOL, in [{TOL_FLOOR:g}, 1) (below, "
                        f"the frequencies' round-off), e.g. 5e-4{tol_note}")
    p.add_argument("--max-dof", type=positive_int, default=None,
                   help=f"largest solid mesh --tol may solve (free DOF, default {MAX_DOF}; "
                        "needs --tol)")


def refinement_from_options(args: argparse.Namespace) -> tuple[float | None, int]:
    """``(tol, max_dof)`` of :func:`add_solid_refinement_options`: ``--max-dof`` without
    ``--tol`` is refused (it bounds the climb only)."""
    from ringsuite.solid.refine import MAX_DOF, check_tolerance

    if args.max_dof is not None and args.tol is None:
        raise RingsuiteError(f"--max-dof {args.max_dof} bounds the refinement --tol climbs; "
                             "give --tol too, or drop --max-dof")
    if args.tol is not None:
        check_tolerance(args.tol, "--tol")  # (below the floor: before any mesh or solve)
    return args.tol, MAX_DOF if args.max_dof is None else args.max_dof


def check_start_within_max_dof(ring: Ring, bc: str, mesh: str, max_dof: int,
                               n_arc: int | None = None) -> None:
    """Refuse a ``--max-dof`` below the DOF of the ``--mesh`` preset: ``--tol`` solves that
    rung (and the two below it) before it climbs, whatever the bound."""
    from ringsuite.solid.memory import mesh_dof
    from ringsuite.solid.mesh import MESH_PRESETS

    spec = MESH_PRESETS[mesh]
    if spec.coarsened() == spec:   # the lowest rung: the estimate solves the one above too
        spec = spec.refined()
    n_dof = mesh_dof(ring, spec, bc, n_arc=n_arc)  # (counted, not swept)
    if n_dof > max_dof:
        raise RingsuiteError(
            f"--max-dof {max_dof} is below the {n_dof} DOF of the starting mesh (--mesh "
            f"{mesh}), which --tol solves first: raise --max-dof or start from a coarser "
            "--mesh")


def tolerance_status(estimate: dict, status: int = 0) -> int:
    """The exit status after the results were printed: ``status``, or 1 with one
    ``error:`` line when ``--tol`` was given and not met (``estimate``: the
    ``error_estimate`` dict of :meth:`ringsuite.solid.refine.ConvergedModes.estimate_dict`)."""
    import sys

    if estimate.get("tol") is None or estimate.get("converged", True):
        return status
    worst = max(estimate["relative_error_estimate"], default=float("nan"))
    reason = estimate["stop_reason"] + (f": {estimate['stop_detail']}"
                                        if estimate.get("stop_detail") else "")
    print(f"error: --tol {estimate['tol']:g} not met ({reason}): the largest "
          f"relative error estimate is {worst:.1e}; the frequencies printed are those of the "
          "finest mesh solved", file=sys.stderr)
    return max(status, 1)
