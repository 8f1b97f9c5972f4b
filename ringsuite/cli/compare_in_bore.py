"""``ringsuite compare --in-bore D``: the installed beam beside the installed 3D solid.

The ring is closed into the bore by the beam's contact solve (the bore options of
``modes --in-bore``, one definition: :func:`ringsuite.cli.in_bore.add_in_bore_options`);
the beam's in-bore modes and the solid's (the solid linearised about the beam's installed
load on it) are paired by MAC as ``compare`` pairs the free modes:
:func:`ringsuite.analysis.beam_vs_solid.compare_in_bore`, which the ``beam_vs_solid``
study kind's ``in_bore`` cases call too. Not a command module: the in-bore branch of
``compare``.
"""

from __future__ import annotations

import argparse
import json
import time

from ringsuite.cli.options import json_document, ring_inputs
from ringsuite.errors import RingsuiteError

#: What the in-bore branch cannot take from ``compare``'s options: (dest, default, why).
_REFUSED = (
    ("estimate", False, "the in-bore solid has no error ladder"),
    ("tol", None, "the in-bore solid has no error ladder"),
    ("max_dof", None, "the in-bore solid has no error ladder"),
    ("clamp_arc", None, "a ring in its bore has no clamp"),
)


def add_solid_contact_option(p: argparse.ArgumentParser) -> None:
    """``--solid-contact face|line|patch``: where the in-bore solid meets the liner."""
    from ringsuite.bore.solid_liner import SOLID_CONTACTS

    p.add_argument("--solid-contact", choices=SOLID_CONTACTS, default=None,
                   help="with --in-bore: the liner's stiffness on the solid over the running "
                        "face's height as k/h (face, the default; a cylindrical face), on "
                        "the beam's contact line (line: the beam's knife edge), or on a "
                        "crowned face's pressed patch under the installed load (patch: the "
                        "beam's default liner load), each in the beam's contact state (a "
                        "lifted flat face on its pressed edge's line); or the solid's own "
                        "unilateral contact over the face (unilateral: the reference)")


def check_in_bore_options(args: argparse.Namespace) -> None:
    """The options ``compare --in-bore`` refuses, by name; ``--solid-contact`` without it."""
    if args.in_bore is None:
        if args.solid_contact is not None:
            raise RingsuiteError("--solid-contact belongs to the installed ring: give "
                                 "--in-bore D or leave it out")
        return
    for dest, default, why in _REFUSED:
        if getattr(args, dest, default) != default:
            raise RingsuiteError(f"--in-bore with --{dest.replace('_', '-')}: {why}")


def run_compare_in_bore(args: argparse.Namespace) -> int:
    """Install the ring, solve and pair the beam's and the solid's in-bore modes, print or
    --json them."""
    import numpy as np

    from ringsuite.analysis.beam_vs_solid import beam_liner_load, compare_in_bore
    from ringsuite.cli import budget
    from ringsuite.cli.in_bore import bore_setup_from_options
    from ringsuite.solid.mesh import MESH_PRESETS

    t0 = time.perf_counter()
    check_in_bore_options(args)
    contact = args.solid_contact or "face"
    liner = beam_liner_load(contact, getattr(args, "liner_load", None))
    ring, bore, groove = bore_setup_from_options(args)
    cmp = compare_in_bore(ring, bore, args.modes, spec=MESH_PRESETS[args.mesh],
                          groove_stiffness=groove, prestress=args.prestress, contact=contact,
                          shear=args.shear, liner=liner,
                          memory=budget.memory_budget(args, "a coarser --mesh or a larger "
                                                      "--max-memory"))
    pairs, inst, state, solid = cmp.pairs, cmp.installation, cmp.installed, cmp.pairs.solid
    ring = inst.ring
    differs = cmp.not_like_for_like
    settings = {"liner_stiffness_N_per_m2": bore.contact_stiffness,
                "groove_stiffness_N_per_m2": groove, "prestress": args.prestress,
                "solid_contact": contact, "liner_load": liner}
    if args.json:
        inputs = {**ring_inputs(args), **{f"bore_{k}": v for k, v in bore.to_dict().items()},
                  **settings, "modes": args.modes, "mesh": args.mesh,
                  "shear": inst.ref.model.shear}
        results = {
            "bc": solid.bc, "solid_n_dof": int(solid.n_dof),
            "solid_rigid_frequencies_hz": np.asarray(solid.rigid_frequencies_hz).tolist(),
            "pairs": pairs.pair_records(),
            "installed": {k: v for k, v in state.to_dict().items() if k != "curves"},
            "not_like_for_like": list(differs)}
        material = {**ring.material.to_dict(), "G": ring.material.G_isotropic}
        print(json.dumps(json_document("compare", inputs, results,
                                       {"total": time.perf_counter() - t0}, ring=ring,
                                       material=material)))
        return 0
    print(f"{ring.shape.name or args.section} in a {bore.diameter * 1e3:.5g} mm bore "
          f"(centroid R = {inst.ref.radius * 1e3:.4f} mm), liner {bore.contact_stiffness:.3g} "
          f"N/m^2 on the solid's {contact}, groove {groove:.3g} N/m^2, gas "
          f"{bore.gas_pressure / 1e5:.4g} bar, pre-stress {'on' if args.prestress else 'off'}, "
          f"beam's liner load {liner}; "
          f"solid {solid.n_dof} DOF; beam G = E/2(1+nu)")
    from ringsuite.cli.compare import pairs_table  # (compare imports this module)

    for line in differs:
        print(f"not like for like: {line}")
    print(pairs_table(pairs))
    return 0

