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
    sec = library_section("internal_bevel")
    for ft, ok in ((12.0, True), (20.0, False), (30.0, False)):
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
        else:
            with pytest.raises(RingsuiteError, match="unstable in the bore"):
                inst.solve(Bore(D))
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
    lam = eversion_load_factor(K, K2, B, sp.csr_matrix(C), np.linspace(1.0, 2.0, n),
                               liner=(B, C))
    assert lam == pytest.approx((1.0 + s) / c[0], rel=1e-8)


def test_a_softer_liner_lowers_the_eversion_load_factor(capsys):
    """The liner's springs support the ring: Λ on an elastic liner lies below the rigid
    liner's and above 1 for a ring the rigid liner holds (the quotient without the springs
    on both sides read 1.9e5 on a 1e8 N/m² liner where the rigid one reads 3: the circular
    bevel ring of the bore command's help, lifting off between its tips and back)."""
    import json

    from ringsuite.cli.main import main

    lam = []
    for k in ([], ["--contact-stiffness", "1e10"], ["--contact-stiffness", "1e8"]):
        assert main(["bore", "--section", "internal_bevel", "--radius", "45.1mm", "--radius-is",
                     "outer", "--gap", "12mm", "--bore", "89mm", "--json", *k]) == 0
        lam.append(json.loads(capsys.readouterr().out)["results"]["eversion_load_factor"])
    assert 1.0 < lam[2] < lam[1] <= lam[0] * (1 + 1e-6)
