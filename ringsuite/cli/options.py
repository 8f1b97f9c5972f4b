"""The options several commands share: a command's one import of them.

Each idea has its module, and this one re-exports their public names flat
(``from ringsuite.cli.options import ring_from_options``):

- :mod:`~ringsuite.cli.values`: an option's value read (units, ``key=value`` lists),
  the option and its value in front of every error (:func:`option_quantity`,
  :func:`naming`);
- :mod:`~ringsuite.cli.ring_options`: the ring the options describe (section, radius,
  gap, free shape, bore) and its JSON echo;
- :mod:`~ringsuite.cli.material_options`: ``--material`` and its overrides;
- :mod:`~ringsuite.cli.clamp_options`: the clamp of a clamped-free ring (springs, arc,
  foundation);
- :mod:`~ringsuite.cli.beam_options`: the beam model (boundary condition, formulation,
  grid, shear) and the check that its grid resolves the modes asked;
- :mod:`~ringsuite.cli.refine_options`: the solid refined to ``--tol``.

Held here: what every command has, ``--quiet`` and its progress lines, and the one
top-level layout of ``--json`` (:func:`json_document`, docs/cli_json.md).
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from ringsuite.cli.beam_options import (
    add_ring_options,
    add_shear_option,
    check_beam_resolves,
)
from ringsuite.cli.clamp_options import (
    add_clamp_arc_options,
    check_clamp_options,
    clamp_from_options,
    clamp_inputs,
    clamp_params_from_options,
    clamp_springs_from_options,
)
from ringsuite.cli.material_options import (
    ISOTROPIC_G,
    add_material_options,
    material_from_options,
    material_inputs,
)
from ringsuite.cli.refine_options import (
    add_solid_refinement_options,
    check_start_within_max_dof,
    refinement_from_options,
    tolerance_status,
)
from ringsuite.cli.ring_options import (
    DEFAULT_CLOSED_GAP,
    add_bore_option,
    add_free_shape_options,
    add_geometry_options,
    add_section_options,
    bore_diameter,
    check_gap_for_bc,
    drawing,
    free_shape_note,
    free_shape_ring,
    is_contour_file,
    ring_from_options,
    ring_inputs,
)
from ringsuite.cli.values import (
    WARNED,
    naming,
    option_quantity,
    parse_key_values,
    quantity_option,
)

if TYPE_CHECKING:
    from ringsuite.ring import Ring

__all__ = [
    "DEFAULT_CLOSED_GAP",
    "ISOTROPIC_G",
    "WARNED",
    "add_bore_option",
    "add_clamp_arc_options",
    "add_free_shape_options",
    "add_geometry_options",
    "add_material_options",
    "add_quiet_option",
    "add_ring_options",
    "add_section_options",
    "add_shear_option",
    "add_solid_refinement_options",
    "bore_diameter",
    "check_beam_resolves",
    "check_clamp_options",
    "check_gap_for_bc",
    "check_start_within_max_dof",
    "clamp_from_options",
    "clamp_inputs",
    "clamp_params_from_options",
    "clamp_springs_from_options",
    "drawing",
    "free_shape_note",
    "free_shape_ring",
    "is_contour_file",
    "json_document",
    "material_from_options",
    "material_inputs",
    "naming",
    "option_quantity",
    "parse_key_values",
    "progress_printer",
    "quantity_option",
    "refinement_from_options",
    "ring_from_options",
    "ring_inputs",
    "tolerance_status",
]


def add_quiet_option(p: argparse.ArgumentParser) -> None:
    """``--quiet``: no progress messages on stderr (warnings and errors still print)."""
    p.add_argument("--quiet", action="store_true",
                   help="no progress messages on stderr (warnings and errors still print)")


def progress_printer(args: argparse.Namespace, name: str):
    """``progress(msg)`` printing ``name: msg`` on stderr, silent with ``--quiet``."""
    import sys

    quiet = bool(getattr(args, "quiet", False))

    def progress(msg: str) -> None:
        if not quiet:
            print(f"{name}: {msg}", file=sys.stderr, flush=True)

    return progress


def json_document(command: str, inputs: dict, results: dict, timings_s: dict,
                  ring: Ring | None = None, material: dict | None = None) -> dict:
    """The one top-level layout of a command's ``--json`` (docs/cli_json.md): ``command``,
    ``inputs`` (echoed, SI, units in the key names), ``ring`` and ``material`` (as built,
    None for commands without a ring; ``material`` replaces the ring's when the models
    used another reading of it), ``results``, ``timings_s`` (wall times [s])."""
    ring_dict = None
    if ring is not None:
        name = ring.shape.name if ring.shape is not None else None
        ring_dict = {"radius_m": ring.radius, "radius_is": "centroid", "gap_m": ring.gap,
                     "length_m": ring.length, "section": name,
                     "free_shape": None if ring.free_shape is None
                     else ring.free_shape.to_dict()}
        material = ring.material.to_dict() if material is None else material
    return {"command": command, "inputs": inputs, "ring": ring_dict, "material": material,
            "results": results, "timings_s": timings_s}
