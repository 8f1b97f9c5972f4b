"""Cost and accuracy of the solid's two eigensolvers on one mesh (issue 24).

One fresh process per run (its CPU time and VmHWM are the run's)::

    OMP_NUM_THREADS=1 python tools/solid_block_eigen.py l_headland 4,6,4 direct
    OMP_NUM_THREADS=1 python tools/solid_block_eigen.py l_headland 4,6,4 two-level
    OMP_NUM_THREADS=1 python tools/solid_block_eigen.py l_headland 4,6,4 direct --exact-rq

``SECTION`` is ``rect`` (the paper's 3.244 x 1.067 mm rectangle) or a shipped section,
at the paper geometry (R 42.878 mm, gap 11.92 mm), free-free, six elastic modes (what the
ladder solves for ``--modes 4``), mesh ``q,p,n_arc``. Prints one JSON line: DOF, CPU time
of the process and of ``solid_modes`` (mesh, assembly, solve, post-processing), VmHWM,
the frequencies and the eigensolver's report. ``--exact-rq`` (the direct solve) adds the
long-double Rayleigh quotients of its own eigenvectors on the same K and M
(``modal.block.exact_lower_product``): the eigenvalues of the pencil to ≈ 1e-12, against
which both solvers' frequencies are checked (docs/solid_fea.md). The prototype's variants
(SciPy's ``lobpcg``, point-Jacobi smoothing, coarse section order 3, additive cycles) were
measured with this script's first version, commit 582c3ce.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
import scipy.sparse as sp

from ringsuite.modal.block import exact_lower_product
from ringsuite.modal.storage import KroneckerMass
from ringsuite.ring import Ring
from ringsuite.section import library_section
from ringsuite.section.shape import Section
from ringsuite.solid.mesh import MeshSpec, build_mesh
from ringsuite.solid.model import assemble_upper
from ringsuite.solid.modes import EIGENSOLVERS, solid_modes

R, GAP = 42.878e-3, 11.92e-3


def _hwm_mb() -> float:
    with open("/proc/self/status") as f:
        return next(int(x.split()[1]) for x in f if x.startswith("VmHWM")) / 1024


def _ring(name: str) -> Ring:
    sec = Section.rectangle(3.244e-3, 1.067e-3) if name == "rect" else library_section(name)
    return Ring.from_section(sec, R, GAP)


def _spec(text: str) -> MeshSpec:
    q, p, n = (int(v) for v in text.split(","))
    return MeshSpec(section_order=q, arc_order=p, n_arc=n)


def exact_frequencies(ring: Ring, spec: MeshSpec, shapes: np.ndarray) -> list[float]:
    """√(φᵀKφ / φᵀMφ) / 2π of each shape (k, n_nodes, 3), φᵀKφ in long double [Hz]."""
    m = build_mesh(ring, spec)
    K, Ms = assemble_upper(m, ring.material)
    X = shapes.reshape(len(shapes), -1).T
    KX = exact_lower_product(sp.csc_matrix(K.T))(X)
    lam = np.einsum("ij,ij->j", X, KX) / np.einsum("ij,ij->j", X, KroneckerMass(Ms, 3) @ X)
    return (np.sqrt(lam) / (2 * np.pi)).tolist()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("section")
    ap.add_argument("mesh", help="q,p,n_arc")
    ap.add_argument("eigensolver", choices=EIGENSOLVERS)
    ap.add_argument("--exact-rq", action="store_true")
    args = ap.parse_args()
    ring, spec = _ring(args.section), _spec(args.mesh)
    c0 = time.process_time()
    res = solid_modes(ring, "free-free", 6, mesh=spec, eigensolver=args.eigensolver)
    c1 = time.process_time()
    out = {"section": args.section, "mesh": args.mesh, "eigensolver": args.eigensolver,
           "n_dof": res.n_dof, "cpu_s": c1, "solid_modes_cpu_s": c1 - c0,
           "peak_mb": _hwm_mb(), "f": res.frequencies_hz.tolist(),
           "solver": res.extras.solver}
    if args.exact_rq:
        out["f_exact_rq"] = exact_frequencies(ring, spec, res.shapes)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
