"""The installed twist to second order (docs/bore.md, "The second-order twist").

A closed ring with a uniform eigen-curvature κ* (a uniform moment, no load) stays a circle
and, through I_yz, everts uniformly: u = U, φ = Φ. Its second-order twist is the linear one
over 1 − μ, μ the pre-stress's share of the eversion stiffness; in the beam's own terms
(the n = 0 Fourier form of tests/bore/fourier.py: the beam's strain measures and C on the
uniform ansatz, the pre-stress energy written from the docs' formulas,
½ ∫ [M_ip k Φ² + N k² (U − z_α Φ)² + N k y_α Φ²] ds) against the finite elements to 1e-6,
and against the thin ring's 1/(1 − M R/(E I_yy)) as the section shrinks. Then the split
ring: a load past the eversion load is refused.
"""

import math

import numpy as np
import pytest
import scipy.sparse as sp

from ringsuite.beam.strain_operators import STRAINS, beam_coefficients, strain_measures
from ringsuite.bore.bore import Bore
from ringsuite.bore.install import Installation
from ringsuite.bore.prestress import state_stiffness
from ringsuite.bore.reference import element_quadrature, reference
from ringsuite.bore.second_order import constrained_solve
from ringsuite.errors import RingsuiteError
from ringsuite.free_shape.design import DesignSection, design_free_shape
from ringsuite.free_shape.pattern import UNIFORM
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section import Section, library_section
from tests.bore import fourier

D, MAT = 89e-3, Material()
#: The pre-stress's share of the thin ring's eversion stiffness, M R / (E I_yy).
SHARE = 0.5


def _closed(scale: float) -> Ring:
    sec = library_section("internal_bevel")
    sec = Section.from_points(sec.outer * scale, name=f"bevel x{scale:g}")
    return Ring.from_section(sec, 42.9e-3, 0.0, material=MAT)


def _strain_rows(eps: dict, n: int, like) -> list:
    zero = like * 0.0
    return [eps.get(name, zero) for name in STRAINS] + [zero] * (n - len(STRAINS))


def _fe(ring: Ring, kappa: float):
    """The finite elements' (linear, second-order) mean twist and the pre-stress moment."""
    ref = reference(ring, 2 * (ring.radius + 2e-3), elements=16, shear=False)
    model, R, ya = ref.model, ref.radius, ring.section.y_alpha
    coef = beam_coefficients(model.ring, "curved", warping=model.warping, shear=False)
    s, w = element_quadrature(model, 7)
    d = {(f, o): model.disc.evaluate(s, f, o) for f in ref.fields for o in (0, 1, 2)}
    E = sp.vstack(_strain_rows(strain_measures(1.0 / R, d, R / (R + ya)), coef.C.shape[0],
                               d["u", 0])).tocsr()
    e_star = np.zeros(coef.C.shape[0])
    e_star[1], e_star[0] = kappa, -ya * kappa
    stress = coef.C @ e_star
    n = s.size
    f = sum(E[a * n:(a + 1) * n].T @ (w * stress[a]) for a in range(coef.C.shape[0]))
    R6 = np.column_stack(list(ref.rigid.values()))
    rows = sp.csr_matrix((model.M @ R6).T)
    x0, _ = constrained_solve(model.K, rows, None, f, np.zeros(6))
    forces = coef.C @ ((E @ x0).reshape(-1, n) - e_star[:, None])
    Ks = state_stiffness(ref, s, w, forces, np.zeros_like(forces))
    x2, _ = constrained_solve((model.K + Ks).tocsr(), rows, None, f, np.zeros(6))
    phi = d["phi", 0]
    return float(np.mean(phi @ x0)), float(np.mean(phi @ x2)), forces[:, 0]


def _fourier(ring: Ring, kappa: float) -> tuple[float, float]:
    """The n = 0 Fourier form's (linear, second-order) Φ of the same beam."""
    coef = beam_coefficients(ring_at(ring), "curved", warping=False, shear=False)
    fields = ("u", "v", "w", "phi")
    K0, _, d, w = fourier.ring_matrices(coef, 0, fields)
    R, k = 1.0 / coef.curvature, coef.curvature
    eps = strain_measures(k, d, coef.lam)
    B = np.stack(_strain_rows(eps, coef.C.shape[0], d["u", 0]), axis=1)   # (grid, 8, 5)
    e_star = np.zeros(coef.C.shape[0])
    e_star[1], e_star[0] = kappa, -coef.y_alpha * kappa
    f = np.einsum("q,qai,a->i", w, B, coef.C @ e_star)
    used = [0, 3]                                      # U, Φ (W: the axial translation)
    A = K0[np.ix_(used, used)]
    x0 = np.linalg.solve(A, f[used])
    e0 = B[0][:, used] @ x0 - e_star
    N, M_ip = (coef.C @ e0)[:2]
    ya, za, L = coef.y_alpha, coef.z_alpha, 2 * math.pi * R
    # ½ xᵀ K_σ x = ½ L [M_ip k Φ² + N k² (U − z_α Φ)² + N k y_α Φ²]
    Ks = L * (np.array([[N * k * k, -N * k * k * za],
                        [-N * k * k * za, M_ip * k + N * k * k * za * za + N * k * ya]]))
    x2 = np.linalg.solve(A + Ks, f[used])
    return float(x0[1]), float(x2[1])


def ring_at(ring: Ring) -> Ring:
    return ring


@pytest.mark.parametrize("scale", [1.0, 0.25])
def test_closed_ring_under_a_uniform_moment_against_the_beams_closed_form(scale):
    ring = _closed(scale)
    sec = ring.section
    kappa = SHARE * sec.Iyy / (sec.Izz * ring.radius)      # M R / (E I_yy) ≈ SHARE
    lin, second, forces = _fe(ring, kappa)
    f_lin, f_second = _fourier(ring, kappa)
    assert lin == pytest.approx(f_lin, rel=1e-6)
    assert second == pytest.approx(f_second, rel=1e-6)
    assert math.degrees(abs(lin)) * 60 > 5.0                  # a twist to amplify
    thin = 1.0 / (1.0 + forces[1] * ring.radius / (MAT.E * sec.Iyy))
    ratio = second / lin
    assert ratio == pytest.approx(thin, rel=0.05 * scale)     # measured: see docs/bore.md
    assert 1.8 < ratio < 2.2


def test_a_split_ring_past_its_eversion_load_is_refused():
    """The designed bevel's pre-stress is proportional to its Ft (the same pattern, the same
    contact), so its first eversion load Λ Ft is one number: the refusals past it, even at
    twice it (40 N, where the KKT matrix's parity missed it: docs/bore.md), name the
    ratio Ft / (Λ Ft) of the accepted 12 N."""
    import re

    sec = library_section("internal_bevel")
    critical = None
    for ft, ok in ((12.0, True), (20.0, False), (30.0, False), (40.0, False)):
        des = design_free_shape(D, 0.3e-3, UNIFORM, DesignSection.from_section(sec), MAT.E,
                                ft=ft)
        ring = Ring.from_section(sec, None, None, free_shape=des.free_shape, material=MAT)
        inst = Installation(ring, D, shear=False, elements=48, intervals=60)
        if ok:
            r = inst.solve(Bore(D))
            assert r.twist_order == "second order"
            back = np.argmin(np.abs(r.angle - math.pi))
            assert 2.0 < r.twist[back] / r.linear_twist[back] < 4.0
            assert 1.2 < r.eversion_load_factor < 2.0
            critical = r.eversion_load_factor * ft
        else:
            with pytest.raises(RingsuiteError, match="unstable in the bore") as err:
                inst.solve(Bore(D))
            said = float(re.search(r"is ([0-9.]+) times", str(err.value)).group(1))
            assert said == pytest.approx(ft / critical, abs=6e-3)      # printed to 3 digits
            assert inst.solve(Bore(D), second_order=False).twist_order == "linear"


def test_the_eversion_load_factor_counts_the_elastic_liner_on_both_sides():
    """K = I, K_σ = −diag(c), a liner spring s on DOF 0 (B = e₀ᵀ, compliance 1/s): K + S + Λ K_σ
    is singular first at Λ = min((1 + s)/c₀, 1/cᵢ) = (1 + s)/c₀ = 20/9 here. The quotient
    without the spring on both sides gave 1/(1 − (1 − c₀)) = 1.11: a stable ring's load
    factor read as nearly critical."""
    from ringsuite.bore.second_order import eversion_load_factor

    n, s = 12, 1.0
    c = np.full(n, 0.2)
    c[0] = 0.9
    K = sp.identity(n, format="csr")
    K2 = (K - sp.diags(c)).tocsr()
    B = sp.csr_matrix(([1.0], ([0], [0])), shape=(1, n))
    C = np.array([[1.0 / s]])
    lam = eversion_load_factor(K, K2 - K, B, sp.csr_matrix(C), np.linspace(1.0, 2.0, n),
                               liner=(B, C))
    assert lam == pytest.approx((1.0 + s) / c[0], rel=1e-8)


def _dense_load_factor(sy) -> float:
    """The independent reference: Λ of K + S + Λ K_σ on the constraints' null space Z
    (dense, Jacobi-scaled), S = Bᵀ C⁺ B and the part of B x outside C's range held, from the
    symmetric-definite (K + S) x = ν (K2 + S) x (its Cholesky fails when K2 + S is not
    positive definite on Z: unstable), Λ = ν_max / (ν_max − 1)."""
    import scipy.linalg as la

    K, K2, rows = sy.K.toarray(), sy.K2.toarray(), sy.rows.toarray()
    S, held = np.zeros_like(K), rows
    if sy.liner is not None:
        B, C = sy.liner[0].toarray(), np.asarray(sy.liner[1])
        c, V = la.eigh(C)
        rng = c > 1e-12 * np.abs(c).max()
        S = B.T @ ((V[:, rng] / c[rng]) @ V[:, rng].T) @ B
        held = np.vstack([V[:, ~rng].T @ B, rows[B.shape[0]:]])
    d = np.sqrt(np.diag(K))
    Z = la.null_space(held / d)
    A, A2 = (Z.T @ ((X + S) / np.outer(d, d)) @ Z for X in (K, K2))
    nu = la.eigh(0.5 * (A + A.T), 0.5 * (A2 + A2.T), eigvals_only=True)[-1]
    return nu / (nu - 1.0) if nu > 1.0 else math.inf


@pytest.fixture(scope="module")
def bevel_circle() -> Installation:
    """The circular bevel ring of the bore command's help (lifts off between its tips and
    the back), on a coarser beam for the dense reference: 525 DOF (the former driver read
    Λ = 6.2e4 and 2.3e5 here on a 1e10 and a 1e8 N/m² liner with the groove, for 8.43)."""
    ring = Ring.from_section(library_section("internal_bevel"), 45.1e-3, 12e-3,
                             radius_is="outer", material=MAT)
    return Installation(ring, D, elements=24, intervals=48)


def _system(inst: Installation, stiffness: float | None, groove: float,
            liner: str = "patch"):
    """The second-order system of one installed state as the production solve ends on it
    (on the contact line it rests on, the patch judged on its own second-order twist) and
    its installed state (the linear one kept in it)."""
    import ringsuite.bore.second_order as so

    r = inst.solve(Bore(D, contact_stiffness=stiffness), warm=False, groove_stiffness=groove,
                   liner=liner)
    C = inst.liner_compliance(stiffness)
    twist = None
    if liner == "patch":
        fg = inst.gas_load(0.0)
        x2, _ = so.second_order_displacement(
            inst, r, inst._active, inst.ref.eigen_load + fg,
            inst.mult.weighted(inst.initial_gap(Bore(D))), C, groove, liner)
        twist = so._face_twist(inst, x2)
    return so.second_order_system(inst, r, inst._active, C, groove, liner, twist), r


@pytest.mark.parametrize(("stiffness", "groove", "liner"), [
    *((k, g, "patch") for k in (None, 1e10, 1e8) for g in (0.0, 1e9)),
    (None, 0.0, "central"), (1e8, 1e9, "central"), (None, 0.0, "point"), (1e8, 1e9, "point")])
def test_the_eversion_load_factor_is_the_dense_references(bevel_circle, stiffness, groove,
                                                          liner):
    """Against the dense reference (1e-6), for each liner load, and the same from another
    start: the former non-symmetric driver on the unscaled saddle solve read 2.96 (one BLAS
    thread) and 2.77 (two) for the rigid liner of this ring where the reference reads 2.60
    (at 96 elements, ``central``; docs/bore.md, "Stability")."""
    from ringsuite.bore.second_order import eversion_load_factor

    inst = bevel_circle
    sy, _ = _system(inst, stiffness, groove, liner)
    lam = inst.solve(Bore(D, contact_stiffness=stiffness), warm=False,
                     groove_stiffness=groove, liner=liner).eversion_load_factor
    ref = _dense_load_factor(sy)
    assert 1.5 < ref < 20.0                   # stable, finite: a load factor to compare
    assert lam == pytest.approx(ref, rel=1e-6)
    noise = np.random.default_rng(7).standard_normal(sy.K.shape[0])
    other = eversion_load_factor(sy.K, sy.Ks, sy.rows, sy.block, noise, liner=sy.liner)
    assert other == pytest.approx(lam, rel=1e-9)


def test_the_eversion_load_factor_rises_with_the_liners_springs(bevel_circle):
    """At one installed state (one contact, one pre-stress): the springs α S add stiffness,
    so Λ(α) = 1 / max μ of −K_σ x = μ (K + α S) x cannot fall as α grows, and the rigid
    constraint (B_A x = 0, α → ∞) bounds it from above. (Across liners the installed state
    changes too — 1e8 N/m² reads a higher Λ than 1e10 here — so no ordering holds there.)
    The soft liner's flush face (contact line at its middle): on the pressed edge, where
    the stiffer liners put this ring, the springs move Λ by 2e-8 only."""
    from ringsuite.bore.second_order import eversion_load_factor

    sy, r = _system(bevel_circle, 1e8, 0.0, "patch")
    assert not np.any(bevel_circle.contact_edge)
    B, CA = sy.liner
    na = sy.active.size
    lams = []
    for alpha in (0.1, 1.0, 10.0, 100.0):
        block = sy.block.tolil()
        block[:na, :na] = CA / alpha
        lams.append(eversion_load_factor(sy.K, sy.Ks, sy.rows, block.tocsr(),
                                         r.displacement, liner=(B, CA / alpha)))
    rigid = eversion_load_factor(sy.K, sy.Ks, sy.rows, None, r.displacement)
    assert np.all(np.diff(lams) >= -1e-9 * rigid)
    assert lams[-1] <= rigid * (1 + 1e-9)
    assert lams[-1] - lams[0] > 1e-6 * rigid                # the springs do matter here


@pytest.mark.slow
def test_the_eversion_load_factor_does_not_depend_on_the_blas_threads():
    """The command of docs/bore.md's "Stability" with one and two BLAS threads: the same Λ
    (it read 2.964 and 2.774 on a rigid liner before the saddle solve was scaled)."""
    import json
    import os
    import subprocess
    import sys

    cmd = [sys.executable, "-m", "ringsuite", "bore", "--section", "internal_bevel",
           "--radius", "45.1mm", "--radius-is", "outer", "--gap", "12mm", "--bore", "89mm",
           "--json"]
    for k in ([], ["--contact-stiffness", "1e10"]):
        lam = []
        for threads in ("1", "2"):
            env = {**os.environ, "OPENBLAS_NUM_THREADS": threads, "OMP_NUM_THREADS": threads}
            out = subprocess.run(cmd + k, env=env, capture_output=True, text=True, check=True)
            lam.append(json.loads(out.stdout)["results"]["eversion_load_factor"])
        assert lam[1] == pytest.approx(lam[0], rel=1e-8), k


def _crowned_bevel() -> Section:
    """paper_table3 (its barrel face, ρ = 28.716 mm) with a 0.6 × 0.4 mm bevel cut at the
    inner top corner: a crowned section with I_yz ≠ 0, so the installed ring twists."""
    o = np.asarray(library_section("paper_table3").outer, dtype=float)
    top = o[:, 1].max()
    pts = np.array([p for p in o if not (p[0] < 0.6e-3 and p[1] > top - 0.4e-3)])
    at = int(np.argmin(np.hypot(pts[:, 0] - 0.6e-3, pts[:, 1] - top)))   # the top's end
    cut = np.array([[0.6e-3, top], [0.0, top - 0.4e-3]])
    return Section.from_points(np.insert(pts, at + 1 if pts[at, 0] > 0.6e-3 else at, cut,
                                         axis=0), name="crowned bevel")


@pytest.mark.parametrize(("section", "stiffness"), [
    ("crowned", None), ("crowned", 1e10), ("internal_bevel", 3e8), ("internal_bevel", None)])
def test_the_liners_patch_in_the_closed_rings_second_order_twist(section, stiffness):
    """A closed ring pressed 1 µm into the bore: uniform q, a uniform twist Φ (n = 0), whose
    second-order equation is one row once the rest is eliminated: 1/Φ = (S + ΔK)/r, ΔK the
    liner load's own twist stiffness per ring, the only term that differs between the liner
    loads (the contact and the other pre-stress terms are the same state's). So
    (1/Φ_patch − 1/Φ_central) / (1/Φ_point − 1/Φ_central) = ΔK_patch/ΔK_point =
    (K_t f² − q η_c)/(−q η_c), f the face's rotation per unit Φ (the patch resists the face's
    rotation φ + c κ_op, the section's anticlastic turn, and a uniform twist of a ring has
    κ_op = −Φ/R: f = 1 − c/R, c = ``poisson_face_rotation``'s κ_op coefficient): on a crown
    1 − f² ρ/η_c (K_t = q ρ, any liner, a rigid one too), on a flat face pressed all over
    1 − f² k h_f²/(12 q η_c) (the face keeps its patch while |Φ| h_f/2 ≤ q/k, checked), and
    on a rigid liner a flat face's twist puts it on an edge: the knife edge, ``patch`` =
    ``point``. ρ from the polygon's barrel (its ends and crown), η_c the face's outermost
    point from the shear centre."""
    from ringsuite.section.geometry import geometric_properties

    sec = _crowned_bevel() if section == "crowned" else library_section(section)
    yc = geometric_properties(sec).centroid[0]
    outer = float(np.max(sec.outer[:, 0])) - yc                    # centroid to the face
    ring = Ring.from_section(sec, D / 2 - outer + 1e-6, 0.0, material=MAT)
    inst = Installation(ring, D, shear=False, elements=16, intervals=32)
    bore = Bore(D, contact_stiffness=stiffness)
    phi = {}
    for liner in ("central", "point", "patch"):
        r = inst.solve(bore, liner=liner)
        assert np.ptp(r.twist) < 1e-6 * np.abs(r.twist).max()     # uniform
        phi[liner] = float(np.mean(r.twist))
    q = float(np.mean(r.line_load))
    assert np.ptp(r.line_load) < 1e-6 * q
    from ringsuite.beam.strain_operators import poisson_face_rotation
    from ringsuite.bore.reference import Geometry

    eta_c = outer - ring.section.y_alpha
    c = poisson_face_rotation(ring.section, MAT.nu, eta_c,
                              Geometry.of(ring).z_contact - ring.section.z_alpha)[2]
    f2 = (1 - c / ring.radius) ** 2
    ratio = ((1 / phi["patch"] - 1 / phi["central"])
             / (1 / phi["point"] - 1 / phi["central"]))
    h = 1.0717e-3 if section == "crowned" else 1.067e-3
    if section == "crowned":
        s = float(np.max(sec.outer[:, 0]) - sec.outer[np.argmax(sec.outer[:, 1]), 0])
        rho = ((h / 2) ** 2 + s**2) / (2 * s)                          # the barrel's circle
        assert ratio == pytest.approx(1 - f2 * rho / eta_c, rel=1e-6)
        assert abs(phi["patch"]) * rho < h / 2                       # still on the crown
    elif stiffness is not None:
        assert abs(phi["patch"]) * h / 2 <= q / stiffness            # pressed all over
        assert ratio == pytest.approx(1 - f2 * stiffness * h**2 / (12 * q * eta_c), rel=1e-6)
    else:
        assert phi["patch"] == pytest.approx(phi["point"], rel=1e-12)
    assert abs(phi["point"] / phi["central"] - 1) > 1e-4             # a term to measure
