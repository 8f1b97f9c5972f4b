"""The curved beam of a section with an offset shear centre, warping and curvature terms:
invariants, rigid motions, closed forms and independent discretisations."""

import math

import numpy as np
import pytest
import scipy.linalg

from ringsuite import Material, RingsuiteError
from ringsuite.beam.model import build_model
from ringsuite.beam.modes import solve_modes
from ringsuite.beam.strain_operators import beam_coefficients, strain_measures
from ringsuite.ring import BeamSection, Ring

MAT = Material()
R0, GAP = 42.878e-3, 11.92e-3
B, H = 3.244e-3, 1.067e-3


def section(**kw):
    base = dict(area=B * H, Izz=H * B**3 / 12, Iyy=B * H**3 / 12, J=1.0413e-12)
    base.update(kw)
    return BeamSection(**base)


def rigid_fields(R, Rs):
    """The six rigid motions of a ring whose DOF line has radius Rs, as functions of the
    centroid arc s = R θ (w of a rotation about a diameter is Rs sin θ)."""
    def trig(fun, scale=1.0):
        def f(s, order):
            x = s / R
            vals = [np.sin(x), np.cos(x), -np.sin(x), -np.cos(x)]
            start = 0 if fun == "sin" else 1
            return scale * vals[(start + order) % 4] / R**order
        return f

    const = lambda c: (lambda s, order: np.full_like(s, c if order == 0 else 0.0))  # noqa: E731
    return [{"v": const(1.0)}, {"w": const(1.0)},
            {"u": trig("cos"), "v": trig("sin", -1.0)}, {"u": trig("sin"), "v": trig("cos")},
            {"w": trig("sin", Rs), "phi": trig("sin", -1.0)},
            {"w": trig("cos", Rs), "phi": trig("cos", -1.0)}]


def test_continuous_measures_annihilate_rigid_motions_of_the_shear_centre_line():
    ya = 0.4e-3
    Rs = R0 + ya
    s = np.linspace(0, 0.2, 40)
    for motion in rigid_fields(R0, Rs):
        d = {(f, o): motion[f](s, o) if f in motion else np.zeros_like(s)
             for f in ("u", "v", "w", "phi", "psi") for o in (0, 1, 2)}
        for name, e in strain_measures(1 / R0, d, R0 / Rs).items():
            assert np.max(np.abs(e)) < 1e-12, name
    # with R in place of Rs the rotations about a diameter do strain the line
    d = {(f, o): rigid_fields(R0, R0)[4].get(f, lambda s, o: 0 * s)(s, o)
         for f in ("u", "v", "w", "phi") for o in (0, 1, 2)}
    assert np.max(np.abs(strain_measures(1 / R0, d, R0 / Rs)["twist"])) > 1e-3


@pytest.mark.parametrize("disc,ns,order", [("hermite5", (4, 8), 8.0), ("fd", (80, 160), 4.0)])
def test_discrete_operators_annihilate_rigid_motions_with_offsets_and_warping(disc, ns, order):
    """Rayleigh quotients of the six rigid motions of the shear-centre line: v = c, w = c
    exactly, the others → 0 at the discretisation's order (energy: twice the strain order)."""
    sec = section(y_alpha=0.4e-3, z_alpha=0.15e-3, Iyz=-4e-14, Gamma=3e-19, Iyyy=-5e-16,
                  Iyyz=-2e-16, Iyzz=3e-16)
    ring = Ring(sec, MAT, R0, GAP)
    first = (2 * math.pi * 80.0) ** 2
    rq = []
    for n in ns:
        m = build_model(ring, "free-free", "curved", disc, n)
        q = np.array([m.disc.interpolate(f) for f in rigid_fields(R0, R0 + sec.y_alpha)]).T
        rq.append(np.einsum("ik,ik->k", q, m.disc.K @ q)
                  / np.einsum("ik,ik->k", q, m.disc.M @ q) / first)
    rq = np.abs(np.array(rq))
    # exact up to round-off (FD: the one-sided w'' end stencil, times EA z_α, reaches 1e-9)
    assert np.all(rq[:, :2] < (1e-9 if disc == "hermite5" else 1e-8))
    assert np.all(rq[1, 2:] < 1e-3)
    hs = [1 / (n - 1) if disc == "fd" else 1 / n for n in ns]
    slope = np.log(rq[0, 2:] / rq[1, 2:]) / np.log(hs[0] / hs[1])
    assert np.all(slope > order - 0.5), slope
    assert solve_modes(build_model(ring, "free-free", "curved", disc, ns[1]), 3
                       ).rigid_body_modes == 6


def test_in_plane_modes_do_not_see_the_shear_centre():
    """A section symmetric about y (z_α = 0, Iyz = 0): in-plane bending involves no twist,
    so the in-plane frequencies cannot depend on where the shear centre is."""
    ref = solve_modes(build_model(Ring(section(), MAT, R0, GAP), "free-free"), 8)
    ip_ref = ref.frequencies_hz[np.array(ref.kinds) == "in-plane"][:3]
    for ya in (-0.5e-3, 0.5e-3):
        res = solve_modes(build_model(Ring(section(y_alpha=ya), MAT, R0, GAP), "free-free"), 8)
        ip = res.frequencies_hz[np.array(res.kinds) == "in-plane"][:3]
        np.testing.assert_allclose(ip, ip_ref, rtol=1e-6)  # discretisation level; 1 % before
        # the out-of-plane modes do move (that is where the shear centre acts)
        op = res.frequencies_hz[np.array(res.kinds) == "out-of-plane"][:2]
        op_ref = ref.frequencies_hz[np.array(ref.kinds) == "out-of-plane"][:2]
        assert np.max(np.abs(op / op_ref - 1)) > 1e-3


def closed_out_of_plane_warping(sec, R, n):
    """Closed ring, w = W cos nθ, φ = Φ cos nθ, ψ = Ψ sin nθ, doubly symmetric section:
    U' = ½[E Iyy κ² + G J τ² + E Γ ψ'² + G (Is − J)(ψ − τ)²], κ = w'' − φ/R,
    τ = φ' + w'/R, with the rotary inertia ρ Iyy w'², ρ Γ ψ̇² and the Winkler mass
    coupling −ρ (Izz/R) ẇ φ̇ (docs/beam_models.md)."""
    E, G, rho = MAT.E, MAT.G, MAT.rho
    kap = np.array([-(n**2) / R**2, -1 / R, 0.0])     # cos
    tau = np.array([-n / R**2, -n / R, 0.0])          # sin
    dpsi = np.array([0.0, 0.0, n / R])                # cos
    shear = np.array([0.0, 0.0, 1.0]) - tau           # sin
    K = (E * sec.Iyy * np.outer(kap, kap) + G * sec.J * np.outer(tau, tau)
         + E * sec.Gamma * np.outer(dpsi, dpsi) + G * (sec.Is - sec.J) * np.outer(shear, shear))
    M = np.diag([rho * sec.area + rho * sec.Iyy * n**2 / R**2, rho * sec.Is, rho * sec.Gamma])
    M[0, 1] = M[1, 0] = -rho * sec.Izz / R
    return np.sqrt(scipy.linalg.eigh(K, M, eigvals_only=True)) / (2 * math.pi)


@pytest.mark.parametrize("disc,n,tol", [("hermite5", 24, 1e-7), ("fd", 400, 2e-3)])
def test_closed_ring_with_warping_matches_continuum(disc, n, tol):
    sec = section(Gamma=2e-17)  # a large Γ, so that warping moves the frequencies visibly
    res = solve_modes(build_model(Ring(sec, MAT, R0, 0.0), "closed", "curved", disc, n), 16)
    op = res.frequencies_hz[np.array(res.kinds) == "out-of-plane"][:4]
    expect = [closed_out_of_plane_warping(sec, R0, k)[0] for k in (2, 2, 3, 3)]
    np.testing.assert_allclose(op, expect, rtol=tol)
    plain = solve_modes(build_model(Ring(sec, MAT, R0, 0.0), "closed", "curved", disc, n,
                                    warping=False), 16)
    op_plain = plain.frequencies_hz[np.array(plain.kinds) == "out-of-plane"][:4]
    assert np.all(op > op_plain * (1 + 1e-4))  # warping stiffens


def test_warping_restraint_at_the_clamp_two_discretisations_agree():
    """ψ(0) = 0 is a rigid constraint in both discretisations (a Hermite DOF; an FD node
    value): they converge to the same clamped frequencies, above the unrestrained ones."""
    sec = section(Gamma=2e-17)
    ring = Ring(sec, MAT, R0, GAP)
    h5 = solve_modes(build_model(ring, "clamped-free", "curved", "hermite5", 24), 6)
    fds = [solve_modes(build_model(ring, "clamped-free", "curved", "fd", n), 6).frequencies_hz
           for n in (201, 401)]
    err = [np.abs(f / h5.frequencies_hz - 1).max() for f in fds]
    assert err[1] < 2e-3 and 3.0 < err[0] / err[1] < 5.0  # FD converges to it at h²
    free_warp = solve_modes(build_model(ring, "clamped-free", "curved", "hermite5", 24,
                                        warping=False), 6)
    assert h5.frequencies_hz[0] > free_warp.frequencies_hz[0] * (1 + 1e-4)


def test_paper_formulation_ignores_the_new_terms():
    sec = section(y_alpha=3e-4, Iyz=-4e-14, Gamma=3e-19, Iyyy=-5e-16)
    plain = section(y_alpha=3e-4)
    ring, ring0 = Ring(sec, MAT, R0, GAP), Ring(plain, MAT, R0, GAP)
    for bc in ("free-free", "clamped-free"):
        a = solve_modes(build_model(ring, bc, "paper"), 6).frequencies_hz
        b = solve_modes(build_model(ring0, bc, "paper"), 6).frequencies_hz
        np.testing.assert_allclose(a, b, rtol=1e-12)
    c = beam_coefficients(ring, "paper")
    assert c.lam == 1.0 and not c.warping and c.curvature == 0.0


def test_beam_section_validates_the_new_fields():
    with pytest.raises(RingsuiteError, match="Gamma"):
        section(Gamma=-1.0)
    with pytest.raises(RingsuiteError, match="shear_area_y"):
        section(shear_area_y=0.0)
    with pytest.raises(RingsuiteError, match="shear_coupling"):
        section(shear_coupling=1.0)
    s = BeamSection.from_mapping({"area": 1e-6, "Iyy": 1e-13, "Izz": 2e-13, "J": 1e-13,
                                  "Gamma": 1e-19, "shear_area_y": float("nan")})
    assert s.Gamma == 1e-19 and math.isinf(s.shear_area_y)


def closed_in_plane_shear(sec, R, n):
    """Closed ring, u = U cos nθ, v = V sin nθ, γ_y = Γ sin nθ (doubly symmetric section):
    ε = v' + u/R, κ = u'' − v'/R + γ', β = v/R − u' − γ; energies of docs/beam_models.md
    with G A_sy γ² (Winkler ε-κ and v-β couplings included, the ε-κ one with the
    Poisson hoop term: (1+ν) E Izz / R)."""
    E, G, rho, A, I = MAT.E, MAT.G, MAT.rho, sec.area, sec.Izz
    eps = np.array([1 / R, n / R, 0.0])                  # cos
    kap = np.array([-(n**2) / R**2, -n / R**2, n / R])   # cos
    gam = np.array([0.0, 0.0, 1.0])                      # sin
    beta = np.array([n / R, 1 / R, -1.0])                # sin
    K = (E * A * np.outer(eps, eps) + E * I * np.outer(kap, kap)
         + (1 + MAT.nu) * E * I / R * (np.outer(eps, kap) + np.outer(kap, eps))
         + G * sec.shear_area_y * np.outer(gam, gam))
    ev = np.array([0.0, 1.0, 0.0])
    M = (rho * A * np.diag([1.0, 1.0, 0.0]) + rho * I * np.outer(beta, beta)
         + rho * I / R * (np.outer(ev, beta) + np.outer(beta, ev)))
    return np.sqrt(scipy.linalg.eigh(K, M, eigvals_only=True)) / (2 * math.pi)


def _spectrum(model, count):
    """Lowest frequencies by a dense solve scaled with diag(K) + ω₀² diag(M) (the shear
    strains carry little mass: scaling by the mass alone loses digits on their DOFs)."""
    K, M = model.K.toarray(), model.M.toarray()
    d = 1 / np.sqrt(np.diag(K) + (2 * math.pi * 1e3) ** 2 * np.diag(M))
    lam = scipy.linalg.eigh(d[:, None] * K * d[None, :], d[:, None] * M * d[None, :],
                            eigvals_only=True, subset_by_index=[0, count - 1])
    return np.sqrt(np.abs(lam)) / (2 * math.pi)


def test_timoshenko_closed_ring_matches_continuum_and_shear_rigid_limit():
    R = 20e-3  # a thick ring: depth / R = 16 %
    sec = section(shear_area_y=5 / 6 * B * H, shear_area_z=5 / 6 * B * H)
    f = _spectrum(build_model(Ring(sec, MAT, R, 0.0), "closed", "curved", "hermite5", 24,
                              shear=True), 22)
    for n in (2, 3):
        expect = closed_in_plane_shear(sec, R, n)[0]
        near = np.sort(np.abs(f / expect - 1))[:2]  # the cos and the sin mode
        assert np.all(near < 1e-7), (n, near)
        eb = closed_in_plane(sec, R, n)
        assert expect < eb  # shear deformation softens
    # shear-rigid limit: the softening is proportional to the shear flexibility 1/A_s
    eb = _spectrum(build_model(Ring(sec, MAT, R, 0.0), "closed", "curved", "hermite5", 24,
                               shear=False), 22)[6:14]
    soft = []
    for fac in (100.0, 1000.0):
        stiff = section(shear_area_y=fac * B * H, shear_area_z=fac * B * H)
        soft.append(_spectrum(build_model(Ring(stiff, MAT, R, 0.0), "closed", "curved",
                                          "hermite5", 24, shear=True), 22)[6:14] / eb - 1)
    assert np.all(soft[0] < 0) and np.all(soft[1] < 0)
    np.testing.assert_allclose(soft[0] / soft[1], 10.0, rtol=0.15)


def closed_in_plane(sec, R, n):
    """The same continuum without shear deformation (γ = 0)."""
    E, rho, A, I = MAT.E, MAT.rho, sec.area, sec.Izz
    eps, kap = np.array([1 / R, n / R]), np.array([-(n**2) / R**2, -n / R**2])
    beta, ev = np.array([n / R, 1 / R]), np.array([0.0, 1.0])
    K = (E * A * np.outer(eps, eps) + E * I * np.outer(kap, kap)
         + (1 + MAT.nu) * E * I / R * (np.outer(eps, kap) + np.outer(kap, eps)))
    M = rho * A * np.eye(2) + rho * I * (np.outer(beta, beta)
                                         + (np.outer(ev, beta) + np.outer(beta, ev)) / R)
    return np.sqrt(scipy.linalg.eigh(K, M, eigvals_only=True))[0] / (2 * math.pi)


def test_timoshenko_needs_shear_areas_and_hermite():
    ring = Ring(section(), MAT, R0, GAP)
    with pytest.raises(RingsuiteError, match="shear areas"):
        build_model(ring, "free-free", shear=True)
    ring_s = Ring(section(shear_area_y=3e-6, shear_area_z=2e-6), MAT, R0, GAP)
    with pytest.raises(RingsuiteError, match="Hermite"):
        build_model(ring_s, "free-free", "curved", "fd", 101, shear=True)
    # clamped, the shear model holds the section rotations: six rigid motions gone
    res = solve_modes(build_model(ring_s, "clamped-free", shear=True), 4)
    assert res.rigid_body_modes == 0


def test_curved_torsion_constant_is_J_plus_dJ_dk_over_R_in_the_curved_beam_only():
    """dJ_dk enters the curved beam as the torsion constant J + dJ_dk/R (the same beam as
    one given that J), the paper's straight beam not at all; a section too deep for its
    radius (J + dJ_dk/R <= 0) is refused by name."""
    base = section(y_alpha=0.3e-3, Gamma=3e-19)
    dj = -0.4 * base.J * R0    # J(R) = 0.6 J
    with_term = Ring(section(y_alpha=0.3e-3, Gamma=3e-19, dJ_dk=dj), MAT, R0, GAP)
    same_j = Ring(section(y_alpha=0.3e-3, Gamma=3e-19, J=base.J + dj / R0), MAT, R0, GAP)
    for bc in ("free-free", "clamped-free"):
        a = solve_modes(build_model(with_term, bc), 8).frequencies_hz
        b = solve_modes(build_model(same_j, bc), 8).frequencies_hz
        np.testing.assert_allclose(a, b, rtol=1e-9)
        plain = solve_modes(build_model(Ring(base, MAT, R0, GAP), bc), 8).frequencies_hz
        assert np.max(np.abs(a / plain - 1)) > 1e-2  # a 40 % softer twist shows
        pa = solve_modes(build_model(with_term, bc, "paper"), 8).frequencies_hz
        pb = solve_modes(build_model(Ring(base, MAT, R0, GAP), bc, "paper"), 8).frequencies_hz
        np.testing.assert_allclose(pa, pb, rtol=1e-12)
    too_deep = Ring(section(dJ_dk=-1.01 * base.J * R0), MAT, R0, GAP)
    with pytest.raises(RingsuiteError, match="curved-bar torsion constant"):
        build_model(too_deep, "free-free")
