"""The pre-stressed ring: a closed ring under uniform radial pressure of three load types
against the Fourier closed form of the same beam (tests/bore/fourier.py), the thin-ring
buckling pressures, the groove's axial support out of plane, and the invariance of the
installed state's pre-stress under the rigid rotation about the bore axis."""

import math

import numpy as np
import pytest
import scipy.linalg as la
import scipy.sparse as sp

from ringsuite.beam.strain_operators import beam_coefficients
from ringsuite.bore.bore import Bore
from ringsuite.bore.install import Installation
from ringsuite.bore.modes import in_bore_modes, liner_stiffness, prestress_stiffness
from ringsuite.bore.prestress import (
    assemble,
    axial_support_stiffness,
    central_load_stiffness,
    follower_load_stiffness,
    geometric_stiffness,
    moment_stiffness,
)
from ringsuite.bore.reference import element_quadrature, reference
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section import library_section
from ringsuite.section.shape import Section
from tests.bore import fourier

D, MAT = 89e-3, Material()
A_RAD, H_AX = 3.244e-3, 1.067e-3


def closed_ring(scale: float = 1.0) -> Ring:
    a, h = A_RAD * scale, H_AX * scale
    return Ring.from_section(Section.rectangle(a, h), D / 2 - a / 2, 0.0, material=MAT)


def fe_pressure(ref, p: float, load: str):
    """K + K_G + K_L, M of the finite elements for the inward pressure p at the centroid."""
    s, w = element_quadrature(ref.model, 7)
    R = ref.radius
    K = ref.model.K + geometric_stiffness(ref, s, w, np.full(s.size, -p * R))
    if load == "central":
        K = K + central_load_stiffness(ref, s, w, np.full(s.size, p), 0.0, 0.0, R)
    elif load == "follower":
        K = K + follower_load_stiffness(ref, s, w, -p, 0.0, 0.0)
    return K, ref.model.M, s, w


def fe_frequencies(K, M) -> np.ndarray:
    lam = la.eigh(K.toarray(), M.toarray(), eigvals_only=True, subset_by_index=[0, 39])
    return np.sign(lam) * np.sqrt(np.abs(lam)) / (2 * math.pi)


def nearest(f: np.ndarray, target: float) -> float:
    return float(f[np.argmin(np.abs(f - target))])


@pytest.fixture(scope="module")
def ring_ref():
    ring = closed_ring()
    ref = reference(ring, D, elements=48, shear=False)
    coef = beam_coefficients(ring, "curved", warping=ref.model.warping, shear=False)
    # centroid = shear centre, to the section mesh's input grid (Triangle's inputs are
    # snapped to 1e-8 of the section's size: docs/reproducibility.md)
    assert max(abs(coef.y_alpha), abs(coef.z_alpha)) < 1e-8 * A_RAD
    return ring, ref, coef


def test_assemble_is_the_sum_of_the_weighted_grams():
    """The element-by-element sum (dense on each row's columns, rows of equal columns
    grouped) equals Σ sym(Aᵀ diag(w) B) formed term by term, on operators with ragged
    rows (different supports per operator, rows sharing columns in runs, a row count of
    the tips' two points beside the quadrature's) and a scalar weight."""
    rng = np.random.default_rng(7)
    n_dof, n_q = 30, 25

    def op(rows, runs):
        A = np.zeros((rows, n_dof))
        for q in range(rows):
            base = 3 * (q // runs)                  # the rows of a run share an element
            cols = base + rng.choice(8, size=rng.integers(2, 8), replace=False)
            A[q, cols % n_dof] = rng.normal(size=cols.size)
        return sp.csr_matrix(A)

    ops = [op(n_q, 4) for _ in range(4)]
    tips = [op(2, 1), op(2, 1)]
    terms = [(ops[0], rng.normal(size=n_q), ops[1]), (ops[2], rng.normal(size=n_q), ops[2]),
             (ops[3], 0.7, ops[0]), (tips[0], rng.normal(size=2), tips[1])]
    expected = np.zeros((n_dof, n_dof))
    for A, w, B in terms:
        G = A.T.toarray() @ np.diag(np.broadcast_to(w, A.shape[0])) @ B.toarray()
        expected += 0.5 * (G + G.T)
    got = assemble(terms).toarray()
    assert np.abs(got - expected).max() <= 1e-13 * np.abs(expected).max()
    assert np.abs(assemble(terms).toarray() - got).max() == 0.0     # memoised layout


@pytest.mark.parametrize("load", ["follower", "central", "dead"])
def test_pressure_lowers_the_in_plane_modes_as_the_closed_form(ring_ref, load):
    _ring, ref, coef = ring_ref
    p = 0.5 * fourier.buckling_pressure(coef, 2, ref.fields, load)
    K, M, _, _ = fe_pressure(ref, p, load)
    f = fe_frequencies(K, M)
    ip = np.ix_(fourier.IN_PLANE, fourier.IN_PLANE)
    for n in (2, 3, 4):
        K0, M0, d, w = fourier.ring_matrices(coef, n, ref.fields)
        Kp = K0 + fourier.pressure_terms(coef, d, w, p, load)
        free = fourier.frequencies(K0[ip], M0[ip])[0]      # the order's in-plane flexure
        exact = fourier.frequencies(Kp[ip], M0[ip])[0]
        assert 0.0 < exact < free
        assert nearest(f, exact) == pytest.approx(exact, rel=1e-6), (load, n)


def test_in_plane_frequency_vanishes_at_the_buckling_pressure(ring_ref):
    _ring, ref, coef = ring_ref
    pcr = fourier.buckling_pressure(coef, 2, ref.fields, "follower")
    K0, M0, _d, _w = fourier.ring_matrices(coef, 2, ref.fields)
    f0 = fourier.frequencies(K0[:2, :2], M0[:2, :2]).min()     # the in-plane flexural n = 2
    K, M, _, _ = fe_pressure(ref, 0.999 * pcr, "follower")
    f = fe_frequencies(K, M)
    # ω² falls linearly: at 0.999 p_cr it is 0.001 of the free ring's
    low = f[(f > 0.01 * f0) & (f < 0.1 * f0)]
    assert low.size == 2 and low == pytest.approx(f0 * math.sqrt(1e-3), rel=2e-3)


@pytest.mark.parametrize("load, thin", [
    ("follower", lambda n: n * n - 1.0),
    ("central", lambda n: (n * n - 1.0) ** 2 / (n * n - 2.0)),
    ("dead", lambda n: n * n),
])
def test_buckling_pressures_reach_the_thin_ring_formulas(load, thin):
    """p_cr R³/EI of the same beam against the inextensible thin ring's: the difference
    falls as (a/R)² (extensibility and the section over R)."""
    errs = []
    for scale in (1.0, 0.25, 1 / 16):
        ring = closed_ring(scale)
        coef = beam_coefficients(ring, "curved", shear=False)
        EI, R = MAT.E * A_RAD**3 * H_AX * scale**4 / 12, ring.radius
        fields = ("u", "v", "w", "phi") + (("psi",) if coef.warping else ())
        errs.append([fourier.buckling_pressure(coef, n, fields, load) * R**3 / EI / thin(n) - 1
                     for n in (2, 3, 4)])
    errs = np.abs(np.array(errs))
    assert np.all(errs[2] < 1e-4), errs
    assert np.all(errs[1] / errs[2] > 10.0), errs     # ~16 per halving of a/R twice over


def test_out_of_plane_modes_on_the_groove_under_pressure(ring_ref):
    _ring, ref, coef = ring_ref
    p = 0.5 * fourier.buckling_pressure(coef, 2, ref.fields, "follower", fourier.OUT_OF_PLANE)
    ka, yg = 1e8, 0.5e-3                     # N/m², the support line 0.5 mm outward
    K, M, s, w = fe_pressure(ref, p, "follower")
    K = K + axial_support_stiffness(ref, s, w, ka, yg)
    f = fe_frequencies(K, M)
    R = ref.radius
    for n in (0, 1, 2, 3):
        K0, M0, d, wq = fourier.ring_matrices(coef, n, ref.fields)
        wg = d["w", 0] - yg * d["phi", 0]
        Kp = K0 + fourier.pressure_terms(coef, d, wq, p, "follower") \
            + ka * (1 + yg / R) * fourier.gram(wq, wg)
        oop = np.zeros(5, bool)
        oop[2:] = True
        used = np.flatnonzero(oop & (np.diag(M0) > 0))
        exact = fourier.frequencies(Kp[np.ix_(used, used)], M0[np.ix_(used, used)])
        without = fourier.frequencies((K0 + fourier.pressure_terms(coef, d, wq, p, "follower")
                                       )[np.ix_(used, used)], M0[np.ix_(used, used)])
        lowest = exact[0]
        assert lowest > max(without[0], 0.0)          # the groove stiffens
        assert nearest(f, lowest) == pytest.approx(lowest, rel=1e-6), n


def test_installed_prestress_leaves_the_rotation_about_the_bore_axis_free():
    """The liner's load points at the axis and the gas follows the face: both turn with a
    rigid rotation about the axis, so K_G + K_L must not resist it (an equilibrium check of
    the hoop force, the load-height and the lever terms together)."""
    ring = Ring.from_section(library_section("paper_table3"), 45.1e-3, 12e-3,
                             radius_is="outer")
    inst = Installation(ring, D)
    st = inst.solve(Bore(D, contact_stiffness=liner_stiffness(D), gas_pressure=5e5))
    K = prestress_stiffness(inst, st)
    r = inst.ref.rigid["rotation"]
    s, w = inst.mult.quad_s, inst.mult.quad_w
    # the scale: the central part alone, ∫ F r_p ds, per the same rotation
    sec, geo = ring.section, inst.ref.geometry
    Kc = central_load_stiffness(inst.ref, s, w, np.interp(inst.ref.angle(s), st.angle,
                                                           st.line_load),
                                geo.outer - sec.y_alpha, 0.0, inst.ref.radius + geo.outer)
    assert abs(r @ K @ r) < 1e-5 * (r @ Kc @ r)
    res = in_bore_modes(inst, st, 4)
    assert abs(res.rigid_frequencies_hz[0]) < 0.01 * res.frequencies_hz[0]


def test_a_uniform_moment_shifts_the_out_of_plane_modes_as_the_closed_form(ring_ref):
    """A closed ring with a uniform eigen-curvature carries a uniform moment and no hoop
    force (self-equilibrated): K_M against the Fourier form, and every rigid motion of the
    ring a null vector of K_M (the naive straight-beam M φ w'' would couple the tilts)."""
    _ring, ref, coef = ring_ref
    s, w = element_quadrature(ref.model, 7)
    M0 = 0.1 * coef.C[2, 2] / ref.radius      # a tenth of the out-of-plane EI/R
    one = np.ones(s.size)
    KM = moment_stiffness(ref, s, w, M0 * one, 0 * one, 0 * one)
    for name, r in ref.rigid.items():
        assert np.linalg.norm(KM @ r) <= 1e-8 * np.linalg.norm(abs(KM) @ abs(r)), name
    f = fe_frequencies(ref.model.K + KM, ref.model.M)
    op = np.ix_(fourier.OUT_OF_PLANE, fourier.OUT_OF_PLANE)
    for n in (2, 3, 4):
        K0, Mm, d, wq = fourier.ring_matrices(coef, n, ref.fields)
        used = [i for i in fourier.OUT_OF_PLANE if Mm[i, i] > 0]
        op = np.ix_(used, used)
        free = fourier.frequencies(K0[op], Mm[op])[0]
        exact = fourier.frequencies((K0 + fourier.moment_terms(coef, d, wq, M0))[op], Mm[op])[0]
        assert abs(exact / free - 1) > 1e-3                   # the moment moves them
        assert nearest(f, exact) == pytest.approx(exact, rel=1e-6), n
