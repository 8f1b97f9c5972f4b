"""Cost and accuracy of the solid's two eigensolvers on one mesh (issue 24).

One fresh process per run (its CPU time and VmHWM are the run's)::

    OMP_NUM_THREADS=1 python tools/solid_block_eigen.py l_headland 4,6,4 direct
    OMP_NUM_THREADS=1 python tools/solid_block_eigen.py l_headland 4,6,4 two-level
    OMP_NUM_THREADS=1 python tools/solid_block_eigen.py l_headland 4,6,4 direct --exact-rq
    OMP_NUM_THREADS=1 python tools/solid_block_eigen.py l_headland 4,6,4 two-level --assembled

``SECTION`` is ``rect`` (the paper's 3.244 x 1.067 mm rectangle) or a shipped section,
at the paper geometry (R 42.878 mm, gap 11.92 mm), free-free, six elastic modes (what the
ladder solves for ``--modes 4``), mesh ``q,p,n_arc``. Prints one JSON line: DOF, CPU time
of the process and of ``solid_modes`` (mesh, assembly, solve, post-processing), VmHWM,
the frequencies and the eigensolver's report. The two-level solve applies the swept K
(``solid.swept_stiffness``), with ``--assembled`` the assembled one. ``--exact-rq`` adds
the long-double Rayleigh quotients of the solve's eigenvectors on the assembled K, on
the swept K and (``--ulp-seed S``) on the assembled K moved by ±1 ulp: the eigenvalues
of each pencil to ≈ 1e-12, against which the solvers' frequencies are checked
(docs/solid_fea.md). The prototype's variants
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
from ringsuite.solid import modes
from ringsuite.solid.mesh import MeshSpec, build_mesh
from ringsuite.solid.model import assemble_upper, swept_stiffness_and_mass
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


def exact_frequencies(ring: Ring, spec: MeshSpec, shapes: np.ndarray,
                      ulp_seed: int | None = None) -> dict[str, list[float]]:
    """√(φᵀKφ / φᵀMφ) / 2π of each shape (k, n_nodes, 3), φᵀKφ in long double [Hz], on
    the assembled K, on the swept K (one matrix per arc element) and, with ``ulp_seed``,
    on the assembled K with every entry moved by ±1 ulp at random."""
    m = build_mesh(ring, spec)
    K, Ms = assemble_upper(m, ring.material)
    X = shapes.reshape(len(shapes), -1).T
    mx = np.einsum("ij,ij->j", X, KroneckerMass(Ms, 3) @ X)

    def hz(KX):
        return (np.sqrt(np.einsum("ij,ij->j", X, KX) / mx) / (2 * np.pi)).tolist()

    L = sp.csc_matrix(K.T)
    out = {"assembled": hz(exact_lower_product(L)(X))}
    if ulp_seed is not None:
        sign = np.random.default_rng(ulp_seed).choice([-1.0, 1.0], L.nnz)
        L.data += sign * np.spacing(np.abs(L.data))
        out["assembled_1ulp"] = hz(exact_lower_product(L)(X))
    del K, L
    out["swept"] = hz(swept_stiffness_and_mass(m, ring.material)[0].exact_product(X))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("section")
    ap.add_argument("mesh", help="q,p,n_arc")
    ap.add_argument("eigensolver", choices=EIGENSOLVERS)
    ap.add_argument("--exact-rq", action="store_true")
    ap.add_argument("--ulp-seed", type=int, default=None,
                    help="with --exact-rq: also on K's entries moved by ±1 ulp at random")
    ap.add_argument("--assembled", action="store_true",
                    help="two-level: on the assembled K, not the swept one")
    args = ap.parse_args()
    ring, spec = _ring(args.section), _spec(args.mesh)
    modes.SWEPT_STIFFNESS = not args.assembled
    c0 = time.process_time()
    res = solid_modes(ring, "free-free", 6, mesh=spec, eigensolver=args.eigensolver)
    c1 = time.process_time()
    out = {"section": args.section, "mesh": args.mesh, "eigensolver": args.eigensolver,
           "n_dof": res.n_dof, "cpu_s": c1, "solid_modes_cpu_s": c1 - c0,
           "peak_mb": _hwm_mb(), "f": res.frequencies_hz.tolist(),
           "solver": res.extras.solver}
    if args.exact_rq:
        out["f_exact_rq"] = exact_frequencies(ring, spec, res.shapes, args.ulp_seed)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
