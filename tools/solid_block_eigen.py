"""Prototype (issue 24): the solid's lowest modes without a factor of the answer's mesh.

LOBPCG on K φ = ω² M φ of a fine mesh, the six rigid motions deflated exactly (closed
form: translations and rotations of the node positions, M-orthonormalised), started
from the modes of a coarser mesh of the same ring (section order q_c < q on the same
geometric cells and the same arc) interpolated onto the fine mesh, and preconditioned
by a two-level method: the factor of the coarse mesh's K_c − σM_c (rslab's LDLᵀ, the
one ``modal.factor`` takes) through the exact interpolation P (Q_qc ⊂ Q_q on each
straight-sided section cell), plus a damped Jacobi (3×3 node-block) smoother on the fine
level. One JSON line per run; one method per fresh process::

    OMP_NUM_THREADS=1 python tools/solid_block_eigen.py direct 4,6,4
    OMP_NUM_THREADS=1 python tools/solid_block_eigen.py lobpcg 4,6,4 --coarse 3,6,4

``direct`` is the solid's own solve of the same matrices (``solve_eigenproblem``, shift-
invert Lanczos on the factor of the fine K − σM). ``lobpcg`` reports its iterations, the
frequencies at each iteration (``--history``), CPU time of the eigen solve (the coarse
mesh's assembly and factor included) and of the whole process, and VmHWM.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ringsuite.modal.solve import solve_eigenproblem
from ringsuite.modal.storage import KroneckerMass, shifted_lower
from ringsuite.ring import Ring
from ringsuite.section import library_section
from ringsuite.section.shape import Section
from ringsuite.solid.elements import gll_points, lagrange_line
from ringsuite.solid.mesh import MeshSpec, build_mesh
from ringsuite.solid.model import assemble_upper
from ringsuite.solid.modes import shift_scale

R, GAP = 42.878e-3, 11.92e-3
N_ELASTIC = 6  # what the ladder solves for --modes 4 (4 + 2)


def _hwm() -> float:
    with open("/proc/self/status") as f:
        return next(int(x.split()[1]) for x in f if x.startswith("VmHWM")) / 1024


def _ring(name: str) -> Ring:
    sec = Section.rectangle(3.244e-3, 1.067e-3) if name == "rect" else library_section(name)
    return Ring.from_section(sec, R, GAP)


def _spec(text: str) -> MeshSpec:
    q, p, n = (int(v) for v in text.split(","))
    return MeshSpec(section_order=q, arc_order=p, n_arc=n)


def section_prolongation(fine, coarse) -> sp.csr_matrix:
    """Interpolation of the coarse mesh's section field (Q_qc cells) at the fine
    section nodes (Q_q on the same cells, same order of cells): exact on each cell."""
    qf = int(round(np.sqrt(fine.section_cells.shape[1]))) - 1
    qc = int(round(np.sqrt(coarse.section_cells.shape[1]))) - 1
    L, _ = lagrange_line(gll_points(qf), gll_points(qc))  # (qf+1, qc+1)
    local = np.einsum("jl,ik->jilk", L, L).reshape((qf + 1) ** 2, (qc + 1) ** 2)
    nc = len(fine.section_cells)
    rows = np.repeat(fine.section_cells, (qc + 1) ** 2, axis=1).ravel()
    cols = np.tile(coarse.section_cells, (1, (qf + 1) ** 2)).ravel()
    vals = np.tile(local.ravel(), nc)
    keep = np.abs(vals) > 1e-14
    P = sp.coo_matrix((vals[keep], (rows[keep], cols[keep])),
                      shape=(len(fine.section_points), len(coarse.section_points))).tocsr()
    P.sum_duplicates()
    # a node shared by cells got each cell's (equal) row: divide by the multiplicity
    mult = np.bincount(fine.section_cells.ravel(), minlength=P.shape[0]).astype(float)
    P = sp.diags(1.0 / mult) @ P
    return P.tocsr()


def prolongation(fine, coarse) -> sp.csr_matrix:
    """P (n_f, n_c) on all DOFs: stations alike (same arc), 3 components."""
    if fine.arc_order != coarse.arc_order or fine.n_arc != coarse.n_arc:
        raise SystemExit("error: the prototype interpolates the section only (same arc)")
    Ps = section_prolongation(fine, coarse)
    err = np.abs(Ps @ coarse.section_points - fine.section_points).max()
    assert err < 1e-12 * np.abs(fine.section_points).max(), err
    n_st = len(fine.theta)
    return sp.kron(sp.kron(sp.identity(n_st), Ps), sp.identity(3), format="csr")


def rigid_motions(mesh) -> np.ndarray:
    """The six rigid motions (n_dof, 6): translations X, Y, Z and rotations about them."""
    x = mesh.nodes
    n = len(x)
    Rm = np.zeros((n, 3, 6))
    for i in range(3):
        Rm[:, i, i] = 1.0
    Rm[:, 1, 3], Rm[:, 2, 3] = -x[:, 2], x[:, 1]   # about X
    Rm[:, 0, 4], Rm[:, 2, 4] = x[:, 2], -x[:, 0]   # about Y
    Rm[:, 0, 5], Rm[:, 1, 5] = -x[:, 1], x[:, 0]   # about Z
    return Rm.reshape(3 * n, 6)


def upper_product(K: sp.csr_matrix):
    """X -> K X for the symmetric K held by its upper triangle (no second copy)."""
    d = K.diagonal()
    KT = K.T  # CSC view of the lower triangle

    def apply(X):
        return K @ X + KT @ X - d[:, None] * X if X.ndim == 2 else K @ X + KT @ X - d * X
    return apply


def block_jacobi(K: sp.csr_matrix, Ms, sigma: float) -> np.ndarray:
    """Inverses (n_nodes, 3, 3) of the node diagonal blocks of K − σM (K upper CSR)."""
    n = K.shape[0] // 3
    Kc = K.tocoo()
    r, c = Kc.row, Kc.col
    on = (r // 3) == (c // 3)
    B = np.zeros((n, 3, 3))
    np.add.at(B, (r[on] // 3, r[on] % 3, c[on] % 3), Kc.data[on])
    off = on & (r != c)
    np.add.at(B, (c[off] // 3, c[off] % 3, r[off] % 3), Kc.data[off])
    B -= sigma * Ms.diagonal()[:, None, None] * np.eye(3)[None]
    return np.linalg.inv(B)


def _ldlt(A_lower: sp.csc_matrix):
    """rslab's LDLᵀ (METIS) of a lower triangle: its handle (``solve_many`` for blocks)."""
    import rslab

    A_lower.sort_indices()
    return rslab.analyze(A_lower, path="ldlt", ordering="metis", threads=1).factor(
        A_lower.data)


def station_blocks(K: sp.csr_matrix, Ms, sigma: float, mesh) -> list:
    """Factors of the diagonal blocks of K − σM, one per node station (the section's
    3 m DOFs at one arc point: node j m + i, DOF 3 (j m + i) + c, contiguous)."""
    m3 = 3 * len(mesh.section_points)
    out = []
    for j in range(len(mesh.theta)):
        a, b = j * m3, (j + 1) * m3
        Ku = K[a:b, a:b]
        Mj = sp.kron(Ms[a // 3:b // 3, a // 3:b // 3], sp.identity(3))
        A = (Ku.T - sigma * sp.tril(Mj)).tocsc()
        out.append(_ldlt(A))
    return out


def _m_orthonormal(V: np.ndarray, MV: np.ndarray, drop: float = 1e-12):
    """V S with S from the eigenvectors of the Gram VᵀMV: M-orthonormal columns,
    directions of the Gram's eigenvalues below ``drop`` of its largest dropped."""
    d = 1.0 / np.sqrt(np.einsum("ij,ij->j", V, MV))  # columns to unit M-norm first
    G = d[:, None] * (V.T @ MV) * d[None, :]
    s, U = np.linalg.eigh(0.5 * (G + G.T))
    keep = s > drop * s[-1]
    S = d[:, None] * U[:, keep] / np.sqrt(s[keep])
    return V @ S, MV @ S


def exact_upper_product(K: sp.csr_matrix, chunk: int = 2**20):
    """X -> K X in extended precision (x87 long double, 64-bit mantissa), rounded to
    double at the end: the products of a low mode lose ε·|K||x| to cancellation (its
    strains are tiny next to its near-rigid local motion), ≈ 1e-6 of λ₁ in double. K's
    rows are converted a chunk at a time (no long-double copy of K)."""
    n = K.shape[0]
    d = K.diagonal().astype(np.longdouble)

    def apply(X):
        Xl = X.astype(np.longdouble)
        Y = -d[:, None] * Xl
        r0 = 0
        while r0 < n:
            r1 = int(np.searchsorted(K.indptr, K.indptr[r0] + chunk, side="right"))
            r1 = min(max(r1 - 1, r0 + 1), n)
            B = K[r0:r1].astype(np.longdouble)
            Y[r0:r1] += B @ Xl
            Y += B.T @ Xl[r0:r1]
            r0 = r1
        return Y.astype(float)
    return apply


def block_ritz(Kx, M, prec, X0, Rg, n_want, maxiter, tol, history, Kexact=None,
               Kfinal=None):
    """LOBPCG with explicit products: each step the basis [X, T R, P] is M-orthonormalised
    (Gram eigen-decomposition, no loss of M-orthogonality) and K is applied to all of it,
    so the Ritz values are those of the pencil on that basis (upper bounds). The rigid
    motions Rg (M-orthonormal) are projected out of every new direction. Stops when the
    wanted Ritz values' largest relative change per step is below ``tol``."""
    def deflate(V):
        return V - Rg @ (Rg.T @ (M @ V))

    X = deflate(X0)
    X, MX = _m_orthonormal(X, M @ X)
    KX = Kx(X)
    lam, Y = np.linalg.eigh(0.5 * (X.T @ KX + KX.T @ X))
    X, MX, KX = X @ Y, MX @ Y, KX @ Y
    history.append(lam[:n_want].tolist())
    cpu = [time.process_time()]
    P = None
    b = X.shape[1]
    it = 0
    for it in range(1, maxiter + 1):
        Rr = KX - MX * lam[None, :]
        W = deflate(prec(Rr))
        V = np.column_stack([X, W] if P is None else [X, W, P])
        V, MV = _m_orthonormal(V, M @ V)
        V = deflate(V)  # (round-off of the rigid part, before K sees it)
        KV = Kx(V)
        H = V.T @ KV if Kexact is None else V.T @ Kexact(V)
        mu, Z = np.linalg.eigh(0.5 * (H + H.T))
        Z = Z[:, :b]
        Xn = V @ Z
        P = Xn - X @ (X.T @ (M @ Xn))  # the new directions beyond the old X
        X, MX, KX = Xn, MV @ Z, KV @ Z
        change = np.max(np.abs(mu[:n_want] / lam[:n_want] - 1))
        lam = mu[:b]
        history.append(lam[:n_want].tolist())
        cpu.append(time.process_time())
        if change < tol:
            break
    if Kfinal is not None:  # one last step with the residual and K's products exact
        X = X[:, :n_want]
        KXe = Kfinal(X)
        Rr = KXe - (M @ X) * lam[None, :n_want]
        W = deflate(prec(Rr))
        W = W - X @ (X.T @ (M @ W))
        W, _ = _m_orthonormal(W, M @ W)
        W = deflate(W)
        V = np.column_stack([X, W])
        KV = np.column_stack([KXe, Kfinal(W)])
        H = V.T @ KV
        mu, Z = np.linalg.eigh(0.5 * (H + H.T))
        lam, X = mu[:n_want], V @ Z[:, :n_want]
        history.append(lam.tolist())
        cpu.append(time.process_time())
    return lam, X, it, np.diff(cpu).tolist()


def run_direct(ring, spec) -> dict:
    m = build_mesh(ring, spec)
    K, Ms = assemble_upper(m, ring.material)
    c0 = time.process_time()
    eig = solve_eigenproblem(K, KroneckerMass(Ms, 3), n_modes=N_ELASTIC, rigid_modes=6,
                             shift_scale=shift_scale(m, ring.material), k_triangle="upper",
                             overwrite_k=True)
    return {"n_dof": m.n_dof, "eigen_cpu_s": time.process_time() - c0,
            "f": eig.frequencies_hz.tolist(), "solver": eig.solver}


def run_lobpcg(ring, spec, coarse_spec, args) -> dict:
    mat = ring.material
    c0 = time.process_time()
    mc = build_mesh(ring, coarse_spec)
    Kc, Msc = assemble_upper(mc, mat)
    sigma = -shift_scale(mc, mat)
    # the coarse mesh's own modes (what the ladder has): its factor, Lanczos
    Acl = shifted_lower(Kc.T, KroneckerMass(Msc, 3), sigma,
                        True, True)
    del Kc
    Fc = _ldlt(Acl)
    solve_c, entries = Fc.solve, int(Fc.factor_nnz)
    del Acl
    n_c = 3 * len(mc.nodes)
    Mc = KroneckerMass(Msc, 3)
    opinv = spla.LinearOperator((n_c, n_c), matvec=solve_c, dtype=float)
    lam_c, Xc = spla.eigsh(spla.LinearOperator((n_c, n_c), matvec=lambda x: x, dtype=float),
                           k=N_ELASTIC + 6, M=spla.LinearOperator((n_c, n_c),
                                                                  matvec=Mc.__matmul__),
                           sigma=sigma, OPinv=opinv,
                           v0=np.random.default_rng(0).standard_normal(n_c))
    order = np.argsort(lam_c)
    lam_c, Xc = lam_c[order], Xc[:, order]
    c_coarse = time.process_time() - c0
    hwm_coarse = _hwm()

    m = build_mesh(ring, spec)
    K, Ms = assemble_upper(m, mat)
    M = KroneckerMass(Ms, 3)
    c_asm = time.process_time() - c0 - c_coarse
    c1 = time.process_time()
    P = prolongation(m, mc)
    PT = P.T.tocsr()
    Kx = upper_product(K)
    Rg = rigid_motions(m)
    MR = M @ Rg
    G = np.linalg.cholesky(Rg.T @ MR)
    Rg = np.linalg.solve(G, Rg.T).T  # M-orthonormal
    rigid_residual = float(np.linalg.norm(Kx(Rg)) / np.linalg.norm(Kx(np.asarray(
        np.random.default_rng(1).standard_normal((K.shape[0], 1))))))
    Binv = block_jacobi(K, Ms, sigma) if args.smoother == "jacobi" else None
    nb = K.shape[0] // 3
    omega = args.omega
    dK = K.diagonal()

    hwm = {"after_coarse": hwm_coarse, "before_smoother": _hwm()}
    if args.smoother == "station":
        blocks = station_blocks(K, Ms, sigma, m)
        m3 = 3 * len(m.section_points)

        def jac(Rr):
            out = np.empty_like(Rr)
            for j, F in enumerate(blocks):
                out[j * m3:(j + 1) * m3] = F.solve_many(np.ascontiguousarray(
                    Rr[j * m3:(j + 1) * m3]))
            return out
    else:
        def jac(Rr):
            return (Binv @ Rr.reshape(nb, 3, -1)).reshape(Rr.shape)
    hwm["after_smoother"] = _hwm()

    def A_f(X):
        return Kx(X) - sigma * (M @ X)

    def coarse(Rr):
        Y = PT @ Rr
        return P @ Fc.solve_many(np.ascontiguousarray(Y))

    count = {"prec": 0, "Kx": 0}

    def prec(Rr):
        Rr = Rr.reshape(Rr.shape[0], -1)
        count["prec"] += Rr.shape[1]
        if args.cycle == "additive":
            return omega * jac(Rr) + coarse(Rr)
        # symmetric multiplicative two-grid: smooth, coarse correct, smooth
        X = omega * jac(Rr)
        for _ in range(args.nu - 1):
            X += omega * jac(Rr - A_f(X))
        X += coarse(Rr - A_f(X))
        for _ in range(args.nu):
            X += omega * jac(Rr - A_f(X))
        return X

    def Kop(X):
        X = X.reshape(X.shape[0], -1)
        count["Kx"] += X.shape[1]
        return Kx(X)

    n = K.shape[0]
    opK = spla.LinearOperator((n, n), matvec=Kop, matmat=Kop, dtype=float)
    opM = spla.LinearOperator((n, n), matvec=M.__matmul__, matmat=M.__matmul__, dtype=float)
    opT = spla.LinearOperator((n, n), matvec=prec, matmat=prec, dtype=float)
    nblock = N_ELASTIC + args.guard
    X0 = P @ Xc[:, 6:6 + min(nblock, Xc.shape[1] - 6)]
    if X0.shape[1] < nblock:
        X0 = np.column_stack([X0, np.random.default_rng(2).standard_normal(
            (n, nblock - X0.shape[1]))])
    del dK
    if args.solver == "scipy":
        lam, X, lh, rh = spla.lobpcg(opK, X0, B=opM, M=opT, Y=Rg, tol=args.tol,
                                     maxiter=args.maxiter, largest=False, verbosityLevel=0,
                                     retLambdaHistory=True, retResidualNormsHistory=True)
    else:
        lh = []
        lam, X, _, it_cpu = block_ritz(Kop, M, prec, X0, Rg, N_ELASTIC, args.maxiter, args.tol, lh,
                               exact_upper_product(K) if args.exact == "all" else None,
                               exact_upper_product(K) if args.exact == "final" else None)
        rh = [np.zeros(1)]
        hwm["iteration_cpu_s"] = it_cpu
    c_eig = time.process_time() - c1
    order = np.argsort(lam)
    f = np.sqrt(np.abs(lam[order])) / (2 * np.pi)
    hist = [(np.sqrt(np.abs(np.sort(h))) / (2 * np.pi))[:N_ELASTIC].tolist() for h in lh]
    return {"n_dof": n, "coarse_dof": n_c, "coarse_cpu_s": c_coarse, "fine_assembly_cpu_s":
            c_asm, "lobpcg_cpu_s": c_eig, "eigen_cpu_s": c_coarse + c_eig,
            "iterations": len(lh) - 1, "prec_columns": count["prec"], "Kx_columns":
            count["Kx"], "f": f[:N_ELASTIC].tolist(), "f_coarse": (np.sqrt(np.abs(
                lam_c[6:6 + N_ELASTIC])) / (2 * np.pi)).tolist(), "history": hist,
            "residuals_last": np.asarray(rh[-1]).tolist(), "rigid_residual": rigid_residual,
            "factor_entries": entries, "cycle": args.cycle, "omega": omega, "nu": args.nu,
            "guard": args.guard, "smoother": args.smoother, "hwm": hwm}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("method", choices=["direct", "lobpcg"])
    ap.add_argument("fine", help="q,p,n_arc of the answer's mesh")
    ap.add_argument("--coarse", default="3,6,4")
    ap.add_argument("--section", default="l_headland")
    ap.add_argument("--cycle", choices=["additive", "vcycle"], default="vcycle")
    ap.add_argument("--omega", type=float, default=0.5)
    ap.add_argument("--nu", type=int, default=1)
    ap.add_argument("--smoother", choices=["jacobi", "station"], default="station")
    ap.add_argument("--guard", type=int, default=2)
    ap.add_argument("--tol", type=float, default=1e-8)
    ap.add_argument("--maxiter", type=int, default=40)
    ap.add_argument("--history", action="store_true")
    ap.add_argument("--solver", choices=["scipy", "own"], default="own")
    ap.add_argument("--exact", choices=["none", "all", "final"], default="none")
    args = ap.parse_args()
    ring = _ring(args.section)
    if args.method == "direct":
        out = run_direct(ring, _spec(args.fine))
    else:
        out = run_lobpcg(ring, _spec(args.fine), _spec(args.coarse), args)
        if not args.history:
            out.pop("history")
    out.update(method=args.method, fine=args.fine, cpu_s=time.process_time(),
               peak_mb=_hwm())
    print(json.dumps(out))


if __name__ == "__main__":
    main()
