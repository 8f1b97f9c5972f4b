"""The 3D solid's memory plan against the peak of one real solve (docs/resources.md).

One solve in this (fresh) process, one JSON line: the DOF, the factorisation, the plan
from the mesh (``memory_plan_bytes``, before the sweep), the estimate before the numeric
factorisation (``memory_estimate_bytes``), the resident and mapped sizes at the start
(VmRSS, VmSize; VmSize again after rslab's import; both when the plan is made) and at
the end the peaks (VmHWM, VmPeak), CPU time::

    OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python tools/solid_memory_plan.py rect 3
    python tools/solid_memory_plan.py l_headland 2 --eigensolver two-level
    python tools/solid_memory_plan.py l_headland q3,p5,n4     # a directions-ladder mesh
    python tools/solid_memory_plan.py rect 3 --bc clamped-free --modes 6

``rect`` is the paper's 3.244 x 1.067 mm rectangle, any other name a shipped section; the
mesh a rung of the preset ladder or ``qQ,pP[,nN]`` (section order, arc order, arc
elements: the meshes ``--ladder directions`` solves). No memory budget is set: run it
under ``ulimit -v``.
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import replace

from ringsuite.resources.memory import (
    MemoryBudget,
    _status_bytes,
    peak_resident_bytes,
    resident_bytes,
)
from ringsuite.ring import Ring
from ringsuite.section import library_section
from ringsuite.section.shape import Section
from ringsuite.solid.mesh import MeshSpec, mesh_level
from ringsuite.solid.modes import solid_modes

R, GAP = 42.878e-3, 11.92e-3


def _spec(text: str) -> MeshSpec:
    if text.isdigit():
        return mesh_level(int(text))
    parts = {p[0]: int(p[1:]) for p in text.split(",")}
    spec = replace(MeshSpec(), section_order=parts["q"], arc_order=parts["p"],
                   tri_n_thick=max(1, parts["q"] - 1))
    return replace(spec, n_arc=parts["n"]) if "n" in parts else spec


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("section")
    ap.add_argument("mesh")
    ap.add_argument("--eigensolver", default="direct", choices=["direct", "two-level"])
    ap.add_argument("--bc", default="free-free", choices=["free-free", "clamped-free"])
    ap.add_argument("--modes", type=int, default=10)
    args = ap.parse_args()
    section = (Section.rectangle(3.244e-3, 1.067e-3) if args.section == "rect"
               else library_section(args.section))
    ring = Ring.from_section(section, R, GAP)
    start, start_vm = resident_bytes(), _status_bytes("VmSize")
    import rslab  # noqa: F401 (its import maps ~1.2 GB of address space, little resident)

    rslab_vm = _status_bytes("VmSize")
    import ringsuite.resources.memory as budgets
    import ringsuite.solid.modes as modes

    # (the plan's address-space check off: this measures what it must plan for)
    budgets.check_address_space = lambda *a, **k: None

    at_check = {}
    plan_check = modes.check_solid

    def check_solid(*a, **k):  # the sizes when the plan from the mesh is made
        out = plan_check(*a, **k)
        at_check.update(check_rss=resident_bytes(), check_vm=_status_bytes("VmSize"))
        return out

    modes.check_solid = check_solid
    t0 = time.process_time()
    res = solid_modes(ring, args.bc, args.modes, mesh=_spec(args.mesh),
                      eigensolver=args.eigensolver,
                      memory=MemoryBudget(float("inf"), "no budget: ulimit -v bounds the run"))
    s = res.extras.solver
    print(json.dumps({
        "section": args.section, "mesh": args.mesh, "eigensolver": args.eigensolver,
        "bc": args.bc, "modes": args.modes, "dof": res.n_dof,
        "factorization": s.get("factorization"), "plan": s.get("memory_plan_bytes"),
        "estimate": s.get("memory_estimate_bytes"), "start": start, "start_vm": start_vm,
        "rslab_vm": rslab_vm,
        **at_check, "peak": peak_resident_bytes(), "peak_vm": _status_bytes("VmPeak"),
        "cpu_s": time.process_time() - t0}))


if __name__ == "__main__":
    main()
