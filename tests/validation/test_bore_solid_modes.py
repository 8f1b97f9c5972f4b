"""The 3D solid in the bore against the beam in the bore, on finer meshes (slow): the closed
ring on a uniform foundation converging toward the beam's Fourier form within the beam's
model error, and the paper's ring in its 89 mm bore (docs/bore.md, "The 3D solid in the
bore")."""

import math

import numpy as np
import pytest

from ringsuite.analysis.beam_vs_solid import pair_modes
from ringsuite.beam.modes import beam_centroid_line
from ringsuite.bore.bore import Bore
from ringsuite.bore.install import Installation
from ringsuite.bore.modes import in_bore_modes, liner_stiffness
from ringsuite.bore.solid_modes import solid_in_bore_modes
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section.library import library_section
from ringsuite.section.shape import Section
from ringsuite.solid.mesh import mesh_level
from ringsuite.solid.modes import solid_modes
from tests.bore.test_modes import fourier_in_plane

pytestmark = pytest.mark.slow

D, MAT = 89e-3, Material()
ISO = Material(E=MAT.E, G=MAT.G_isotropic, rho=MAT.rho, nu=MAT.nu)


def _in_plane(res):
    return np.unique(np.round(res.frequencies_hz[np.array(res.kinds) == "in-plane"], 2))


def test_closed_ring_on_a_foundation_converges_toward_the_beam():
    """Rungs 1-3, orders 2-3: the solid with the liner falls toward the beam's Fourier form
    and ends within the free ring's own solid-beam difference (the beam's thick-ring and
    shear error); the foundation's share of ω² within 1e-4 at rungs 2 and 3 (measured
    −3.8e-5, +7.4e-6 and −3.7e-5, +3.1e-5; the rigid section's liner, without the face's
    Poisson contraction, −8.0e-4 and −2.3e-3)."""
    a, h, k = 3.244e-3, 1.067e-3, 1e7
    ring = Ring.from_section(Section.rectangle(a, h), D / 2 - a / 2 + 1e-6, 0.0, material=MAT)
    inst = Installation(ring, D, shear=False, elements=96, intervals=96)
    state = inst.solve(Bore(D, contact_stiffness=k))
    last = {}
    for lvl in (1, 2, 3):
        fk = _in_plane(solid_in_bore_modes(inst, state, 16, spec=mesh_level(lvl),
                                           prestress=False))
        f0 = _in_plane(solid_modes(ring, "closed", 16, mesh=mesh_level(lvl)))
        for n, share_tol in ((2, 1e-4), (3, 1e-4)):
            bk, b0 = (fourier_in_plane(ring, n, kk)[0] / (2 * math.pi) for kk in (k, 0.0))
            sk, s0 = fk[n - 1], f0[n - 2]
            if n in last:
                assert sk < last[n]                          # nested orders: falls
            last[n] = sk
            if lvl >= 2:
                assert (sk**2 - s0**2) / (bk**2 - b0**2) == pytest.approx(1, abs=share_tol)
            if lvl == 3:
                assert abs(sk / bk - 1) <= abs(s0 / b0 - 1)


@pytest.fixture(scope="module")
def paper_ring():
    ring = Ring.from_section(library_section("paper_table3"), 45.1e-3, 12e-3,
                             radius_is="outer", material=ISO
                             ).with_free_shape("uniform", 0.3e-3, D)
    inst = Installation(ring, D)
    return inst, inst.solve(Bore(D, contact_stiffness=liner_stiffness(D)))


def _paired(inst, state, lvl, n=8, liner="central", contact="line", **kw):
    beam = in_bore_modes(inst, state, n, liner=liner, **kw)
    solid = solid_in_bore_modes(inst, state, n + 4, spec=mesh_level(lvl), contact=contact,
                                **kw)
    sl = solid.centroid_line
    on = beam_centroid_line(beam.extras.model, beam.shapes, sl.s, sl.weights)
    _, best, mac = pair_modes(on, sl, solid.frequencies_hz)
    return beam, solid.frequencies_hz[best] / beam.frequencies_hz - 1, mac


def test_paper_ring_with_the_groove_on_its_crown_line_is_the_beams(paper_ring):
    """paper_table3 on its crown line, groove 1e10 N/m², pre-stressed, rung 2: eight modes
    MAC > 0.999, out of plane within 1 %, in plane (the extensional modes) within 0.4 %
    (measured +0.1…+0.6 % and −0.19, −0.20 %; +0.94, +0.96 % with the rigid section's liner,
    docs/bore.md)."""
    inst, state = paper_ring
    beam, diff, mac = _paired(inst, state, 2, groove_stiffness=1e10)
    assert np.all(mac > 0.999)
    op = np.array(beam.kinds) == "out-of-plane"
    assert np.all(np.abs(diff[op]) < 1e-2) and np.all(np.abs(diff[~op]) < 4e-3), diff


def test_paper_ring_cold_with_its_mean_plane_held(paper_ring):
    """The default in-bore case (no groove: the mean plane held), rung 2: without the
    pre-stress six modes within 0.5 % (measured 0.1-0.4 %); with it modes 3-6 within 1 %
    (measured −0.22…+0.35 %), the first two −1.27 %, −0.76 %: the solid's contact load at a
    material point (a knife edge), whose twist term the beam with ``liner="point"`` has:
    against it all six within 0.5 % (measured +0.05, +0.01 … +0.42 %, docs/bore.md)."""
    inst, state = paper_ring
    _, diff, mac = _paired(inst, state, 2, n=6, prestress=False)
    assert np.all(mac > 0.99) and np.all(np.abs(diff) < 5e-3), diff
    _, diff, mac = _paired(inst, state, 2, n=6)
    assert np.all(mac[2:] > 0.99) and np.all(np.abs(diff[2:]) < 1e-2), diff
    assert np.all(diff[:2] < -5e-3), diff
    _, diff, mac = _paired(inst, state, 2, n=6, liner="point")
    assert np.all(mac > 0.99) and np.all(np.abs(diff) < 5e-3), diff


def test_crowned_solid_on_its_pressed_patch_is_the_beams_patch(paper_ring):
    """The default in-bore case (no groove: the mean plane held, pre-stressed) of the crowned
    paper_table3, the solid's liner on the crown's pressed patch (``contact="patch"``: the
    springs over |z − z_c| < b(θ) = √(3 q ρ / k), the pressing tips' force rolling) against
    the beam's default ``liner="patch"`` (K_t = q ρ on the face's rotation, P ρ at the tips),
    rung 2 (14 551 DOF): MAC > 0.999, modes 1-3 within 0.1 % and 4-6 within 0.6 %. Measured
    +0.01, 0.00, +0.03, +0.07, +0.19, +0.44 %; rung 3 (36 037 DOF) −0.01, −0.02, 0.00, 0.00,
    +0.01, +0.02 %, so rung 2's own error is ≤ 0.04 % on modes 1-3 and 0.07, 0.18, 0.42 % on
    4-6, what the tolerances leave room for. What fails it: the beam without the patch
    (``central``: the first mode 19 % low, asserted), the solid without the tips' rolling
    (mode 1 −0.55 %), the beam's patch on the section's twist instead of the face's rotation
    (+0.16 %, +0.10 %, +0.11 %), the springs over the whole face (its k h_f²/12, 150× q ρ).
    docs/bore.md, "The crowned face rolls"; 3.9 s CPU, 0.72 GB peak resident."""
    inst, state = paper_ring
    beam, diff, mac = _paired(inst, state, 2, n=6, liner="patch", contact="patch")
    assert list(beam.kinds) == ["out-of-plane"] * 6
    assert np.all(mac > 0.999), mac
    assert np.all(np.abs(diff[:3]) < 1e-3) and np.all(np.abs(diff[3:]) < 6e-3), diff
    central = in_bore_modes(inst, state, 2, liner="central").frequencies_hz
    assert np.all((1 + diff[:2]) * beam.frequencies_hz[:2] / central - 1 > 0.08)


@pytest.mark.parametrize("frac", [0.3, -0.6])
def test_uniform_moment_on_the_solid_is_the_beams_fourier_form(frac):
    """A closed ring with a uniform eigen-curvature (a self-equilibrated uniform moment
    M_ip = frac · EI_op/R, the beam's sign; −: the installed ring's): the solid's K_σ against
    the beam's K_M in its Fourier closed form, out of plane n = 2, 3, within 3e-3 (measured
    1.3e-3 and 8e-4 at +0.3, 2e-4 and 1e-4 at −0.6; rung 2)."""
    import scipy.sparse as sp

    from ringsuite.beam.strain_operators import beam_coefficients
    from ringsuite.bore.reference import reference
    from ringsuite.bore.solid_check import fibre_eigenstrain
    from ringsuite.modal.solve import solve_eigenproblem
    from ringsuite.solid.loads import eigenstrain_load
    from ringsuite.solid.mesh import build_mesh
    from ringsuite.solid.model import assemble_upper
    from ringsuite.solid.modes import centroid_line, shift_scale
    from ringsuite.solid.prestress import initial_stress_stiffness
    from ringsuite.solid.statics import solve_static
    from tests.bore import fourier
    from tests.bore.test_prestress import closed_ring

    ring = closed_ring()
    ref = reference(ring, D, elements=48, shear=False)
    coef = beam_coefficients(ring, "curved", warping=ref.model.warping, shear=False)
    R, mat = ref.radius, ring.material
    M0 = frac * coef.C[2, 2] / R
    beam = []
    for n in (2, 3):
        K0, Mm, d, wq = fourier.ring_matrices(coef, n, ref.fields)
        used = [i for i in fourier.OUT_OF_PLANE if Mm[i, i] > 0]
        op = np.ix_(used, used)
        beam.append(fourier.frequencies((K0 + fourier.moment_terms(coef, d, wq, M0))[op],
                                        Mm[op])[0])
    mesh = build_mesh(ring, mesh_level(2), "closed")
    U, Mn = assemble_upper(mesh, mat)
    strain = fibre_eigenstrain(lambda s: 1 / R + M0 / coef.C[1, 1] + 0 * s, R)  # κ* = −M/EI
    u0 = solve_static(mesh, U, Mn, eigenstrain_load(mesh, mat, strain)[0]).displacement
    Ks, _ = initial_stress_stiffness(mesh, mat, u0, strain)
    eig = solve_eigenproblem((U + sp.triu(U, 1).T + Ks).tocsr(),
                             sp.kron(Mn, sp.identity(3), format="csr"), n_modes=10,
                             rigid_modes=6, shift_scale=shift_scale(mesh, mat))
    fr = centroid_line(mesh, eig.shapes.reshape(-1, mesh.n_nodes, 3)).fractions()
    op = np.unique(np.round([f for f, r in zip(eig.frequencies_hz, fr, strict=True)
                             if r[2] + r[3] > r[0] + r[1]], 3))
    np.testing.assert_allclose(op[:2], beam, rtol=3e-3)
