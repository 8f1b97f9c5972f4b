"""Linear statics of the free solid and its loads, against closed forms (docs/bore.md).

Expected values: Lamé's thick ring under outer pressure (plane stress is exact in 3D for
it: σ_rr + σ_θθ is uniform, so ε_zz is uniform and compatible); a uniform eigen-curvature
on a split ring is stress-free (a re-curved circle) and changes the tip chord by the
derivative of 2ρ sin(L/2ρ) at fixed length; the saddle system with Lagrange multipliers on
the mass-weighted rigid content, solved directly (an independent method).
"""

import math

import numpy as np
import pytest
import scipy.sparse as sp

from ringsuite.errors import RingsuiteError
from ringsuite.materials import Material
from ringsuite.ring import Ring
from ringsuite.section import Section, library_section
from ringsuite.solid.loads import eigenstrain_load, running_face, running_face_load
from ringsuite.solid.mesh import build_mesh, mesh_level
from ringsuite.solid.model import assemble, assemble_upper
from ringsuite.solid.modes import centroid_line
from ringsuite.solid.statics import rigid_motions, solve_held, solve_static

MAT = Material()
A, H, R, GAP = 3.244e-3, 1.067e-3, 42.878e-3, 11.92e-3


def test_closed_ring_under_outer_pressure_is_lames():
    ring = Ring.from_section(Section.rectangle(A, H), R, 0.0, material=MAT)
    mesh = build_mesh(ring, mesh_level(3), "closed")
    K, Ms = assemble_upper(mesh, MAT)
    p = 1e6
    f = running_face_load(mesh, lambda s: np.full_like(s, p * H))   # q = p h per face length
    assert np.abs(rigid_motions(mesh).T @ f).max() < 1e-9 * p * H * R
    u = solve_static(mesh, K, Ms, f).displacement.reshape(-1, 3)
    X = mesh.nodes
    r = np.hypot(X[:, 0], X[:, 1])
    ur = (u[:, 0] * X[:, 0] + u[:, 1] * X[:, 1]) / r
    b, a = R + A / 2, R - A / 2
    lame = -p * b**2 / (MAT.E * (b**2 - a**2)) * ((1 - MAT.nu) * r + (1 + MAT.nu) * a**2 / r)
    assert np.abs(ur - lame).max() < 1e-6 * np.abs(lame).max()      # measured 1.1e-7


@pytest.mark.parametrize("section", ["rectangle", "internal_bevel"])
def test_uniform_eigen_curvature_re_curves_the_split_ring_stress_free(section):
    sec = Section.rectangle(A, H) if section == "rectangle" else library_section(section)
    ring = Ring.from_section(sec, R, GAP, material=MAT)
    mesh = build_mesh(ring, mesh_level(2), "free-free")
    K, Ms = assemble_upper(mesh, MAT)
    dk = 1e-3 / R                                      # the free circle 0.1 % opener
    f, held = eigenstrain_load(mesh, MAT, lambda s, eta, zeta: -eta * dk / (1 + eta / R))
    assert np.abs(rigid_motions(mesh).T @ f).max() < 1e-10 * np.abs(f).max() * R
    u = solve_static(mesh, K, Ms, f).displacement
    assert (held - 0.5 * u @ f) / held < 2e-4          # elastic energy left: measured 7e-5
    cl = centroid_line(mesh, u.reshape(1, -1, 3))
    th = mesh.arc_angle

    def moved(j):
        t = mesh.theta[j]
        return cl.u[0, j] * np.array([math.cos(t), math.sin(t)]) + cl.v[0, j] * np.array(
            [-math.sin(t), math.cos(t)])

    chord = np.array([math.cos(th) - 1.0, math.sin(th)])
    chord /= np.linalg.norm(chord)
    L = R * th
    exact = dk * (2 * R**2 * math.sin(th / 2) - L * R * math.cos(th / 2))
    assert (moved(-1) - moved(0)) @ chord == pytest.approx(exact, rel=3e-4)   # 1.0e-4


def test_static_solve_is_the_saddle_system_with_mass_orthogonal_rigid_motions():
    ring = Ring.from_section(Section.rectangle(A, H), R, GAP, material=MAT)
    mesh = build_mesh(ring, mesh_level(1), "free-free")
    K, M = assemble(mesh, MAT)
    U, Ms = assemble_upper(mesh, MAT)
    rng = np.random.default_rng(3)
    f = rng.standard_normal((mesh.n_dof, 2))        # not balanced: the relief takes it out
    sol = solve_static(mesh, U, Ms, f)
    MR = M @ rigid_motions(mesh)
    S = sp.bmat([[K, MR], [MR.T, None]]).toarray()
    ref = np.linalg.solve(S, np.vstack([f, np.zeros((6, 2))]))
    assert np.abs(sol.displacement - ref[:mesh.n_dof]).max() < 1e-8 * np.abs(ref).max()
    assert np.abs(sol.rigid_resultant - ref[mesh.n_dof:]).max() < 1e-6 * np.abs(
        ref[mesh.n_dof:]).max()
    assert np.abs(MR.T @ sol.displacement).max() < 1e-12 * np.abs(MR).max() * np.abs(
        sol.displacement).max()


def test_held_solve_is_the_saddle_system_for_a_stiffness_with_rigid_work():
    """K + S, S not annihilating the rigid motions (as K + K_σ under prescribed loads): the
    relief is no longer the saddle system's answer, :func:`solve_held` is (docs/bore.md,
    "The second-order twist")."""
    ring = Ring.from_section(Section.rectangle(A, H), R, GAP, material=MAT)
    mesh = build_mesh(ring, mesh_level(1), "free-free")
    K, M = assemble(mesh, MAT)
    U, Ms = assemble_upper(mesh, MAT)
    rng = np.random.default_rng(5)
    d = 1e-3 * np.abs(K.diagonal()) * rng.uniform(-1.0, 1.0, mesh.n_dof)
    S = sp.diags(d)                                  # does work in every rigid motion
    f = rng.standard_normal(mesh.n_dof)
    u = solve_held(mesh, sp.triu(U + S).tocsr(), Ms, f)
    MR = M @ rigid_motions(mesh)
    A_ = sp.bmat([[K + S, MR], [MR.T, None]]).toarray()
    ref = np.linalg.solve(A_, np.r_[f, np.zeros(6)])[:mesh.n_dof]
    assert np.abs(u - ref).max() < 1e-8 * np.abs(ref).max()
    relieved = solve_static(mesh, sp.triu(U + S).tocsr(), Ms, f).displacement
    assert np.abs(relieved - ref).max() > 1e-4 * np.abs(ref).max()   # the pins' answer is not


def test_running_face_load_carries_its_resultant_at_the_face():
    """A uniform q on a split ring's face and a tip force: total radial force and its
    height (the face's axial middle), against the arc integral."""
    ring = Ring.from_section(library_section("internal_step"), R, GAP, material=MAT)
    mesh = build_mesh(ring, mesh_level(1), "free-free")
    _, _, h = running_face(mesh)
    assert h == pytest.approx(H, rel=1e-12)
    f = running_face_load(mesh, lambda s: np.full_like(s, 100.0), (2.0, 0.0)).reshape(-1, 3)
    th = mesh.arc_angle
    b = R + mesh.section_points[:, 0].max()
    # ∫ −q e_r b dθ over [0, Θ], plus −2 N e_r(0)
    exact = -100.0 * b * np.array([math.sin(th), 1.0 - math.cos(th)]) - [2.0, 0.0]
    # the cubic 45° arc elements' |dA| (measured 1e-7 of the total q b Θ)
    np.testing.assert_allclose(f[:, :2].sum(axis=0), exact, rtol=0, atol=1e-6 * 100.0 * b * th)
    assert np.abs(f[:, 2]).max() == 0.0
    z = mesh.nodes[:, 2]
    fr = np.hypot(f[:, 0], f[:, 1])
    zs = mesh.section_points[:, 1]
    assert (fr @ z) / fr.sum() == pytest.approx(0.5 * (zs.max() + zs.min()), abs=1e-12)


def test_bad_loads_and_faceless_sections_are_one_error():
    ring = Ring.from_section(Section.rectangle(A, H), R, GAP, material=MAT)
    mesh = build_mesh(ring, mesh_level(1), "free-free")
    K, Ms = assemble_upper(mesh, MAT)
    with pytest.raises(RingsuiteError, match="loads must be finite"):
        solve_static(mesh, K, Ms, np.zeros(5))
    barrel = Section.from_points([[0, 0], [3e-3, 0], [3.2e-3, 0.5e-3], [3e-3, 1e-3], [0, 1e-3]],
                                 name="pointed")
    pointed = build_mesh(Ring.from_section(barrel, R, GAP, material=MAT), mesh_level(1))
    with pytest.raises(RingsuiteError, match="no cylindrical running face"):
        running_face(pointed)
