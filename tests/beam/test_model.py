"""Verification of the ring beam models against closed forms and invariants."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from ringsuite import Material, RingsuiteError
from ringsuite.beam.model import build_model
from ringsuite.beam.modes import sample_shapes, solve_modes
from ringsuite.beam.strain_operators import strain_measures
from ringsuite.modal.mac import mac
from ringsuite.ring import BeamSection, Ring

B_RAD, H_AX = 3.244e-3, 1.067e-3  # the paper's equivalent rectangle
MAT = Material()


def _se(result, key):
    """A strain-energy fraction column of a beam result."""
    return result.extras.strain_energy_fraction(key)


def rect_section(b=B_RAD, h=H_AX, alpha=0.0, **kw):
    """Rectangle b (radial) x h (axial) rotated by alpha in the (y, z) plane."""
    Q = np.array([[math.cos(alpha), -math.sin(alpha)], [math.sin(alpha), math.cos(alpha)]])
    I = Q @ np.diag([h * b**3 / 12, b * h**3 / 12]) @ Q.T  # [[∫y², ∫yz], [∫yz, ∫z²]]
    a, c = max(b, h) / 2, min(b, h) / 2
    J = 16 / 3 * a * c**3 * (1 - 0.63 * c / a)  # any positive J will do in these tests
    return BeamSection(area=b * h, Izz=I[0, 0], Iyy=I[1, 1], Iyz=I[0, 1], J=J, **kw)


def beta_roots(kind, count):
    """Roots of cos(x)cosh(x) = 1 (free-free) or -1 (clamped-free), found numerically."""
    sign = 1.0 if kind == "free-free" else -1.0
    f = lambda x: math.cos(x) * math.cosh(x) - sign  # noqa: E731
    grid = np.linspace(0.5, 4 * (count + 1), 4000)
    vals = [f(x) for x in grid]
    roots = [brentq(f, grid[i], grid[i + 1]) for i in range(len(grid) - 1)
             if vals[i] * vals[i + 1] < 0]
    return np.array(roots[:count])


def eb_frequencies(kind, I, L, sec, count=2):
    return beta_roots(kind, count) ** 2 / (2 * math.pi * L**2) * math.sqrt(
        MAT.E * I / (MAT.rho * sec.area))


def straight_ring(sec, L=0.3, R=5000.0):
    """A nearly straight arc. Straightness needs the sagitta L²/8R << the section's radius
    of gyration (not only R >> L): a free-free arc's bending modes must stay mass-orthogonal
    to the rigid rotation about its chord, which couples them to uniform twist."""
    return Ring(sec, MAT, radius=R, gap=2 * math.pi * R - L)


# ---------------------------------------------------------------- straight-beam limit
@pytest.mark.parametrize("bc", ["free-free", "clamped-free"])
@pytest.mark.parametrize("disc,n,tol", [("hermite5", 16, 1e-5), ("hermite3", 60, 1e-4),
                                         ("fd", 401, 2e-4)])
def test_straight_limit_euler_bernoulli(bc, disc, n, tol):
    sec = rect_section()
    ring = straight_ring(sec)
    # Euler-Bernoulli closed forms: no rotary inertia of bending
    res = solve_modes(build_model(ring, bc, "curved", disc, n, rotary_inertia=False), 6)
    op = res.frequencies_hz[np.array(res.kinds) == "out-of-plane"]
    ip = res.frequencies_hz[np.array(res.kinds) == "in-plane"]
    np.testing.assert_allclose(op[:2], eb_frequencies(bc, sec.Iyy, ring.length, sec), rtol=tol)
    np.testing.assert_allclose(ip[:2], eb_frequencies(bc, sec.Izz, ring.length, sec), rtol=tol)


def test_beta_roots_are_the_textbook_values():
    np.testing.assert_allclose(beta_roots("free-free", 2), [4.7300, 7.8532], atol=1e-4)
    np.testing.assert_allclose(beta_roots("clamped-free", 2), [1.8751, 4.6941], atol=1e-4)


# ---------------------------------------------------------------- closed ring
def closed_in_plane(sec, R, n, rotary=True):
    """Extensible ring, u = U cos nθ, v = V sin nθ: exact 2x2 eigenproblem of the continuum
    energy of docs/beam_models.md for a doubly symmetric section (shear centre = centroid):
    U' = ½[EA ε² + 2 ((1+ν) E Izz/R) ε κ + E Izz κ²] (the Winkler R/r ≈ 1 − y/R coupling, E Izz/R,
    and the hoop strain −ν ε y/R of the section's Poisson contraction, ν E Izz/R),
    T' = ½ρ[A(u̇² + v̇²) + 2 (Izz/R) v̇ β̇ + Izz β̇²] with β = v/R − u'."""
    EA, EI, rho = MAT.E * sec.area, MAT.E * sec.Izz, MAT.rho
    a = np.array([1.0, n]) / R          # ε = a·(U, V) cos nθ
    b = -np.array([n**2, n]) / R**2     # κ_ip = b·(U, V) cos nθ
    K = (EA * np.outer(a, a) + EI * np.outer(b, b)
         + (1 + MAT.nu) * EI / R * (np.outer(a, b) + np.outer(b, a)))
    M = rho * sec.area * np.eye(2)
    if rotary:
        c = np.array([n, 1.0]) / R      # β = c·(U, V) sin nθ
        ev = np.array([0.0, 1.0])
        M = M + rho * sec.Izz * (np.outer(c, c) + (np.outer(ev, c) + np.outer(c, ev)) / R)
    return np.sqrt(np.sort(la_eigh(K, M))) / (2 * math.pi)


def la_eigh(K, M):
    import scipy.linalg

    return scipy.linalg.eigh(K, M, eigvals_only=True)


def closed_out_of_plane(sec, R, n, Is=None, rotary=True, winkler=True):
    """w = W cos nθ, φ = Φ cos nθ: κ_op = -(n²W/R² + Φ/R), τ ∝ -(n/R)(W/R + Φ); with rotary
    inertia ρ Iyy β_r², β_r = w', and the Winkler mass coupling −ρ (Izz/R) ẇ φ̇."""
    Is = sec.Is if Is is None else Is
    a = np.array([-(n**2) / R**2, -1 / R])
    b = np.array([-n / R**2, -n / R])
    K = MAT.E * sec.Iyy * np.outer(a, a) + MAT.G * sec.J * np.outer(b, b)
    m1 = MAT.rho * sec.area + (MAT.rho * sec.Iyy * n**2 / R**2 if rotary else 0.0)
    m12 = -MAT.rho * sec.Izz / R if winkler else 0.0
    M = np.array([[m1, m12], [m12, MAT.rho * Is]])
    # det(K - λ M) = 0, roots by the cancellation-free quadratic formula
    qa = np.linalg.det(M)
    qb = K[0, 0] * M[1, 1] + K[1, 1] * M[0, 0] - 2 * K[0, 1] * M[0, 1]
    qc = np.linalg.det(K)
    root = math.sqrt(qb**2 - 4 * qa * qc)
    lam = np.array([2 * qc / (qb + root), (qb + root) / (2 * qa)])
    return np.sqrt(lam) / (2 * math.pi)


def hoppe(sec, R, n):
    return math.sqrt(MAT.E * sec.Izz / (MAT.rho * sec.area * R**4) * n**2 * (n**2 - 1) ** 2
                     / (n**2 + 1)) / (2 * math.pi)


def out_of_plane_no_rotary(sec, R, n):
    """The closed-ring out-of-plane closed form, rotary inertia neglected (Ojalvo-type)."""
    EIy, GJ = MAT.E * sec.Iyy, MAT.G * sec.J
    return math.sqrt(EIy / (MAT.rho * sec.area * R**4) * n**2 * (n**2 - 1) ** 2
                     / (n**2 + EIy / GJ)) / (2 * math.pi)


def test_closed_form_oracles_agree():
    """The 2x2 continuum reduces to the rotary-inertia-free formula as rotary inertia vanishes."""
    sec = rect_section()
    for n in (2, 3, 4):
        f = closed_out_of_plane(sec, 44.5e-3, n, Is=1e-9 * sec.Is, rotary=False,
                                winkler=False)[0]
        assert f == pytest.approx(out_of_plane_no_rotary(sec, 44.5e-3, n), rel=1e-8)
        # rotary inertia lowers the frequency, by well under 1 % for this slender ring
        ratio = closed_out_of_plane(sec, 44.5e-3, n, rotary=False, winkler=False)[0] / f
        assert 0.99 < ratio < 1.0


@pytest.mark.parametrize("disc,n,tol,count", [("hermite5", 24, 1e-7, 6), ("fd", 400, 1e-3, 4)])
def test_closed_ring_matches_continuum(disc, n, tol, count):
    R = 44.5e-3
    sec = rect_section()
    res = solve_modes(build_model(Ring(sec, MAT, R, 0.0), "closed", "curved", disc, n), 16)
    kinds = np.array(res.kinds)
    ip = res.frequencies_hz[kinds == "in-plane"][:count]
    op = res.frequencies_hz[kinds == "out-of-plane"][:count]
    ns = [2, 2, 3, 3, 4, 4][:count]  # each n is a double mode (cos and sin)
    np.testing.assert_allclose(ip, [closed_in_plane(sec, R, k)[0] for k in ns], rtol=tol)
    np.testing.assert_allclose(op, [closed_out_of_plane(sec, R, k)[0] for k in ns], rtol=tol)


def test_hoppe_is_the_slender_limit():
    """Extensibility lowers Hoppe's inextensional value by O((r/R)^2)."""
    sec = rect_section()
    errs = []
    for R in (0.02, 0.2):
        res = solve_modes(build_model(Ring(sec, MAT, R, 0.0), "closed", "curved", "hermite5",
                                      24), 12)
        f2 = res.frequencies_hz[np.array(res.kinds) == "in-plane"][0]
        errs.append(abs(f2 / hoppe(sec, R, 2) - 1))
    assert errs[1] < 1e-4 < errs[0]
    assert errs[0] / errs[1] == pytest.approx(100.0, rel=0.05)  # (R ratio)^2


# ---------------------------------------------------------------- rigid-body motions
R0 = 44.5e-3


def rigid_fields(R):
    """The six rigid-body motions of a ring as (field -> f(s, order)) dictionaries."""
    def trig(fun, scale=1.0, phase=0.0):
        def f(s, order):
            # derivative of scale*fun(s/R + phase), fun in {sin, cos}
            x = s / R + phase
            vals = [np.sin(x), np.cos(x), -np.sin(x), -np.cos(x)]
            start = 0 if fun == "sin" else 1
            return scale * vals[(start + order) % 4] / R**order
        return f

    const = lambda c: (lambda s, order: np.full_like(s, c if order == 0 else 0.0))  # noqa: E731
    return [
        {"v": const(1.0)},                                           # rotation about z
        {"w": const(1.0)},                                           # translation along z
        {"u": trig("cos"), "v": trig("sin", -1.0)},                  # translation along X
        {"u": trig("sin"), "v": trig("cos")},                        # translation along Y
        {"w": trig("sin", R), "phi": trig("sin", -1.0)},             # rotation about X
        {"w": trig("cos", R), "phi": trig("cos", -1.0)},             # rotation about Y
    ]


def test_continuous_strain_measures_annihilate_rigid_motions():
    s = np.linspace(0, 0.25, 50)
    for motion in rigid_fields(R0):
        d = {(f, o): motion[f](s, o) if f in motion else np.zeros_like(s)
             for f in ("u", "v", "w", "phi") for o in (0, 1, 2)}
        for name, e in strain_measures(1 / R0, d).items():
            assert np.max(np.abs(e)) < 1e-12, name


@pytest.mark.parametrize("disc,ns,order", [("fd", (40, 80), 4), ("hermite3", (10, 20), 4)])
def test_discrete_operators_annihilate_rigid_motions_to_order(disc, ns, order):
    """Rayleigh quotient of each rigid motion -> 0 at the discretisation's order (squared).

    FD strains are O(h²) → energy O(h⁴). Cubic Hermite: w'' of the interpolated
    R sin θ is O(h²) accurate → O(h⁴) (translations do better: ε is O(h³) → O(h⁶)).
    """
    ring = Ring(rect_section(), MAT, R0, 10e-3)
    rq = []
    for n in ns:
        m = build_model(ring, "free-free", "curved", disc, n)
        q = np.array([m.disc.interpolate(f) for f in rigid_fields(R0)]).T
        rq.append(np.einsum("ik,ik->k", q, m.disc.K @ q) / np.einsum("ik,ik->k", q, m.disc.M @ q))
    rq = np.array(rq)
    first_elastic = (2 * math.pi * 80.0) ** 2
    assert np.all(np.abs(rq[:, :2]) < 1e-9 * first_elastic)  # v = c, w = c are exact
    assert np.all(rq[1, 2:] < 1e-2 * first_elastic)
    hs = [1 / (n - 1) if disc == "fd" else 1 / n for n in ns]
    slope = np.log(rq[0, 2:] / rq[1, 2:]) / np.log(hs[0] / hs[1])
    assert np.all(slope > order - 0.5), slope


@pytest.mark.parametrize("disc,n", [("fd", 60), ("hermite3", 40), ("hermite5", 8)])
def test_matrices_symmetric_definite(disc, n):
    m = build_model(Ring(rect_section(alpha=0.3, y_alpha=2e-4, z_alpha=-1e-4), MAT, R0, 10e-3),
                    "free-free", "curved", disc, n)
    K, M = m.K.toarray(), m.M.toarray()
    assert np.allclose(K, K.T, rtol=0, atol=1e-12 * abs(K).max())
    assert np.allclose(M, M.T, rtol=0, atol=1e-12 * abs(M).max())
    # Hermite derivative DOFs scale as powers of h: judge definiteness after diagonal scaling
    dm, dk = 1 / np.sqrt(np.diag(M)), 1 / np.sqrt(np.diag(K))
    assert np.linalg.eigvalsh(dm[:, None] * M * dm[None, :]).min() > 1e-12
    lam = np.linalg.eigvalsh(dk[:, None] * K * dk[None, :])
    assert lam.min() > -1e-9 * lam.max()
    res = solve_modes(m, 3)
    assert res.rigid_body_modes == 6
    assert np.all(np.abs(res.rigid_frequencies_hz) < 1e-2 * res.frequencies_hz[0])


# ---------------------------------------------------------------- paper formulation
def test_paper_formulation_reproduces_table4():
    """Table 4 'Euler ring model': 77.2 and 212.8 Hz. One length L fits both.

    The two values are the first two free-free out-of-plane (E Jyy) bending
    modes of the straight beam; fitting L to 77.2 Hz must then give 212.8 Hz.
    """
    sec = BeamSection(area=3.461e-6, Iyy=3.356e-13, Izz=3.097e-12, J=1.051e-12)

    def first_two(L):
        ring = Ring(sec, MAT, 44.5e-3, 2 * math.pi * 44.5e-3 - L)
        return solve_modes(build_model(ring, "free-free", "paper", "hermite5", 16), 3
                           ).frequencies_hz[:2]

    L = brentq(lambda L: first_two(L)[0] - 77.2, 0.2, 0.27, xtol=1e-7)
    assert L == pytest.approx(0.2622, abs=5e-4)  # the developed length the paper implies
    assert first_two(L)[1] == pytest.approx(212.8, abs=0.1)


# ---------------------------------------------------------------- convergence orders
@pytest.mark.parametrize("disc,ns,expected", [("fd", (41, 81, 161), 2.0),
                                               ("hermite3", (16, 32), 4.0),
                                               ("hermite5", (2, 3, 4), 8.0)])
def test_observed_convergence_order(disc, ns, expected):
    ring = Ring(rect_section(), MAT, R0, 10e-3)
    ref = solve_modes(build_model(ring, "clamped-free", "curved", "hermite5", 40), 4
                      ).frequencies_hz
    errs, hs = [], []
    for n in ns:
        f = solve_modes(build_model(ring, "clamped-free", "curved", disc, n), 4).frequencies_hz
        errs.append(np.abs(f / ref - 1).max())
        hs.append(ring.length / (n - 1 if disc == "fd" else n))
    slope = np.polyfit(np.log(hs), np.log(errs), 1)[0]
    # errors must stay above the eigen-solver's round-off floor (~1e-7 relative) to count
    assert min(errs) > 1e-6
    assert slope == pytest.approx(expected, abs={2.0: 0.3, 4.0: 1.0, 8.0: 1.5}[expected])


# ---------------------------------------------------------------- coupling
def test_symmetric_rectangle_planes_exactly_uncoupled():
    res = solve_modes(build_model(Ring(rect_section(), MAT, R0, 10e-3), "free-free"), 8)
    ip = _se(res, "extension") + _se(res, "bending_in_plane")
    assert np.all((ip < 1e-10) | (ip > 1 - 1e-10))


def test_rotated_rectangle_bends_about_principal_axes():
    alpha = 0.35
    sec = rect_section(alpha=alpha)
    ring = straight_ring(sec)
    res = solve_modes(build_model(ring, "free-free", "curved", "hermite5", 16,
                                  rotary_inertia=False), 4)
    I11 = B_RAD * H_AX**3 / 12  # smaller principal moment
    I22 = H_AX * B_RAD**3 / 12
    np.testing.assert_allclose(res.frequencies_hz[[0, 1]],
                               eb_frequencies("free-free", I11, ring.length, sec), rtol=1e-5)
    assert eb_frequencies("free-free", I22, ring.length, sec, 1)[0] == pytest.approx(
        res.frequencies_hz[2], rel=1e-5)
    # the lowest mode deflects along the rotated thin direction (-sin a, cos a) in (y, z)
    shape = sample_shapes(res, np.array([ring.length]))[0, :, 0]
    assert shape[0] / shape[2] == pytest.approx(-math.tan(alpha), rel=1e-6)


def test_product_of_inertia_repels_in_and_out_of_plane_modes():
    """In a curved ring, Iyz couples the planes: coupled modes repel (interlacing)."""
    def freqs(alpha):
        sec = rect_section(alpha=alpha)
        # keep the in-plane / out-of-plane moments, only add the product term
        sym = BeamSection(area=sec.area, Iyy=rect_section().Iyy, Izz=rect_section().Izz,
                          Iyz=sec.Iyz, J=sec.J)
        return solve_modes(build_model(Ring(sym, MAT, R0, 10e-3), "free-free"), 4)

    base, coupled = freqs(0.0), freqs(0.15)
    assert coupled.frequencies_hz[0] < base.frequencies_hz[0]
    mixed = _se(coupled, "bending_in_plane")[0]
    assert 1e-4 < mixed < 0.5


def test_shear_centre_offset_couples_bending_and_twist():
    """Inertial coupling through y_alpha: in a straight beam (stiffness uncoupled) it
    lowers the bending mode and raises the torsion mode (2-DOF interlacing); in the
    curved ring, where curvature already couples w and φ, its sign matters."""
    Is = rect_section(y_alpha=4e-4).Is  # same rotary inertia in both: only coupling differs
    straight0 = straight_ring(rect_section(Is=Is))
    straight1 = straight_ring(rect_section(y_alpha=4e-4, Is=Is))
    for bc in ("free-free", "clamped-free"):
        a = solve_modes(build_model(straight0, bc, "curved"), 30)
        b = solve_modes(build_model(straight1, bc, "curved"), 30)
        tw_a = a.frequencies_hz[_se(a, "twist") > 0.5][0]
        tw_b = b.frequencies_hz[_se(b, "twist") > 0.5][0]
        assert b.frequencies_hz[0] < a.frequencies_hz[0]
        assert tw_b > tw_a
        assert _se(b, "twist")[0] > 1e-6 > _se(a, "twist")[0]
    ring0 = Ring(rect_section(), MAT, R0, 10e-3)
    ring1 = Ring(rect_section(y_alpha=4e-4), MAT, R0, 10e-3)
    ring_neg = Ring(rect_section(y_alpha=-4e-4), MAT, R0, 10e-3)
    f0 = solve_modes(build_model(ring0, "clamped-free"), 6)
    f1 = solve_modes(build_model(ring1, "clamped-free"), 6)
    fn = solve_modes(build_model(ring_neg, "clamped-free"), 6)
    assert not np.allclose(f1.frequencies_hz, fn.frequencies_hz, rtol=1e-6)
    # the in-plane modes of a symmetric section do not see y_alpha (it couples w and phi)
    ip0 = f0.frequencies_hz[np.array(f0.kinds) == "in-plane"]
    ip1 = f1.frequencies_hz[np.array(f1.kinds) == "in-plane"]
    np.testing.assert_allclose(ip1[:2], ip0[:2], rtol=1e-7)
    # z_alpha couples u and phi: now the in-plane modes move too
    ring2 = Ring(rect_section(z_alpha=2e-4), MAT, R0, 10e-3)
    f2 = solve_modes(build_model(ring2, "clamped-free"), 6)
    assert not np.allclose(f2.frequencies_hz, f0.frequencies_hz, rtol=1e-6)


# ---------------------------------------------------------------- clamp springs
def test_clamp_springs_interpolate_between_rigid_and_free():
    ring = Ring(rect_section(), MAT, R0, 10e-3)
    rigid = solve_modes(build_model(ring, "clamped-free"), 4).frequencies_hz
    free = solve_modes(build_model(ring, "free-free"), 4).frequencies_hz
    names = ("u", "v", "w", "rot_z", "rot_r", "phi")
    # stiffer springs than this lose digits to round-off in double precision: use inf
    stiff = {k: 1e8 if k in "uvw" else 1e4 for k in names}
    f_stiff = solve_modes(build_model(ring, "clamped-free", clamp_springs=stiff), 4)
    np.testing.assert_allclose(f_stiff.frequencies_hz, rigid, rtol=1e-3)
    soft = {k: 1e-6 for k in names}
    f_soft = solve_modes(build_model(ring, "clamped-free", clamp_springs=soft), 10)
    assert np.all(f_soft.frequencies_hz[:6] < 0.01 * free[0])  # the former rigid modes
    np.testing.assert_allclose(f_soft.frequencies_hz[6:10], free, rtol=1e-6)
    # monotone in between
    f_mid = solve_modes(build_model(ring, "clamped-free", clamp_springs={"w": 1e3}), 2)
    assert f_mid.frequencies_hz[0] < rigid[0]


def test_base_lift_is_rigid_motion():
    ring = Ring(rect_section(), MAT, R0, 10e-3)
    m = build_model(ring, "clamped-free", "curved", "hermite5", 16)
    s = np.linspace(0, ring.length, 30)
    _, p = m.base_forcing("axial")
    np.testing.assert_allclose(m.disc.evaluate(s, "w", 0) @ p, 1.0, atol=1e-9)
    _, p = m.base_forcing("radial")
    np.testing.assert_allclose(m.disc.evaluate(s, "u", 0) @ p, np.cos(s / R0), atol=1e-7)
    np.testing.assert_allclose(m.disc.evaluate(s, "v", 0) @ p, -np.sin(s / R0), atol=1e-7)
    # the lift is K-orthogonal to every admissible relative motion
    assert np.abs(m.T.T @ (m.disc.K @ p)).max() < 1e-8 * abs(m.disc.K).max()


# ---------------------------------------------------------------- MAC
def test_mac_pairs_fd_and_hermite_modes():
    ring = Ring(rect_section(), MAT, R0, 10e-3)
    s = np.linspace(0, ring.length, 60)
    a = solve_modes(build_model(ring, "clamped-free", "curved", "fd", 301), 6)
    b = solve_modes(build_model(ring, "clamped-free", "curved", "hermite5", 16), 6)
    scale = np.array([1, 1, 1, R0])[None, :, None]
    M = mac(sample_shapes(a, s) * scale, sample_shapes(b, s) * scale)
    assert np.all(np.diag(M) > 0.999)
    np.testing.assert_array_equal(M.argmax(axis=1), np.arange(6))  # pairs mode i with mode i


# ---------------------------------------------------------------- bad input
def test_bad_input_is_named():
    sec = rect_section()
    with pytest.raises(RingsuiteError, match=r"gap .* circumference"):
        Ring(sec, MAT, 0.01, 0.07)
    with pytest.raises(RingsuiteError, match="ring radius"):
        Ring(sec, MAT, -0.01, 0.0)
    with pytest.raises(RingsuiteError, match="section area"):
        BeamSection(area=0.0, Iyy=1.0, Izz=1.0, J=1.0)
    with pytest.raises(RingsuiteError, match="section J"):
        BeamSection(area=1.0, Iyy=1.0, Izz=1.0, J=-1.0)
    ring = Ring(sec, MAT, R0, 1e-3)
    with pytest.raises(RingsuiteError, match="at least 5 grid points"):
        build_model(ring, "free-free", "curved", "fd", 4)
    with pytest.raises(RingsuiteError, match="at least 2 elements"):
        build_model(ring, "free-free", "curved", "hermite5", 1)
    with pytest.raises(RingsuiteError, match="unknown boundary condition"):
        build_model(ring, "pinned")
    with pytest.raises(RingsuiteError, match="closed ring has no gap"):
        build_model(ring, "closed")
    with pytest.raises(RingsuiteError, match="unknown clamp spring"):
        build_model(ring, "clamped-free", clamp_springs={"x": 1.0})
    with pytest.raises(RingsuiteError, match="clamp spring w must be >= 0"):
        build_model(ring, "clamped-free", clamp_springs={"w": -1.0})
    with pytest.raises(RingsuiteError, match="positive definite"):
        BeamSection(area=1e-6, Iyy=1e-13, Izz=1e-13, Iyz=2e-13, J=1e-13)
    with pytest.raises(RingsuiteError, match="outer radius"):
        Ring.from_section(rect_section(), 1e-3, 0.0, radius_is="outer", outer_to_centroid=2e-3)


def test_reduced_lift_reproduces_the_lift_away_from_the_clamp():
    ring = Ring(rect_section(), MAT, R0, 10e-3)
    for disc, n in (("hermite5", 12), ("fd", 101)):
        m = build_model(ring, "clamped-free", "curved", disc, n)
        for d in ("axial", "radial"):
            _, p = m.base_forcing(d)
            s = np.linspace(0.2 * ring.length, ring.length, 20)  # beyond the first element
            for f in ("u", "v", "w", "phi"):
                np.testing.assert_allclose(m.field_operator(s, f) @ m.reduced(p),
                                           m.disc.evaluate(s, f, 0) @ p, atol=1e-12)


@pytest.mark.parametrize("bc", ["free-free", "clamped-free"])
@pytest.mark.parametrize("name", ["paper_rectangle", "napier", "l_headland"])
def test_default_grid_reaches_0p1_percent_with_warping(name, bc):
    """The default grid resolves the first eight modes to 0.1 % against a grid four times
    finer, clamped too: there the stopped warping has a boundary layer of a fraction of a
    millimetre (12 quintic elements were 0.13 % off on the Napier ring's clamped modes)."""
    from ringsuite.section import library_section

    ring = Ring.from_section(library_section(name), 42.878e-3, 11.92e-3)
    model = build_model(ring, bc)
    assert ring.section.Gamma > 0
    f = solve_modes(model, 8).frequencies_hz
    ref = solve_modes(build_model(ring, bc, n=4 * model.size), 8).frequencies_hz
    assert np.max(np.abs(f / ref - 1)) < 1e-3
