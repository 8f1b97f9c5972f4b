"""Reference elements: interpolation, partition of unity, exact quadrature."""

import numpy as np
import pytest

from ringsuite.solid.elements import quad_q2, section_cell, solid_element, tri_p2

TRI6_NODES = np.array([[0, 0], [1, 0], [0, 1], [0.5, 0], [0.5, 0.5], [0, 0.5]])
QUAD9_NODES = np.array([[-1 + i, -1 + j] for j in range(3) for i in range(3)], dtype=float)


@pytest.mark.parametrize(("fn", "nodes"), [(tri_p2, TRI6_NODES), (quad_q2, QUAD9_NODES)])
def test_section_basis_is_nodal_and_complete(fn, nodes):
    n, d = fn(nodes[:, 0], nodes[:, 1])
    np.testing.assert_allclose(n, np.eye(len(nodes)), atol=1e-14)
    rng = np.random.default_rng(0)
    p = rng.uniform(0.0, 0.5, size=(20, 2))
    n, d = fn(p[:, 0], p[:, 1])
    np.testing.assert_allclose(n.sum(axis=1), 1.0, atol=1e-13)
    np.testing.assert_allclose(d.sum(axis=1), 0.0, atol=1e-12)
    # quadratic completeness: the basis reproduces x*y and x^2 exactly
    for f in (lambda x, y: x * y, lambda x, y: x**2 - 3 * y**2):
        np.testing.assert_allclose(n @ f(nodes[:, 0], nodes[:, 1]), f(p[:, 0], p[:, 1]), atol=1e-13)


def test_triangle_rule_integrates_degree_four():
    cell = section_cell("tri6")
    x, y = cell.points[:, 0], cell.points[:, 1]
    # ∫ x^a y^b over the unit triangle = a! b! / (a + b + 2)!
    assert np.isclose(np.sum(cell.weights * x**4), 24 / 720)
    assert np.isclose(np.sum(cell.weights * x**2 * y**2), 4 / 720)
    assert np.isclose(np.sum(cell.weights * x * y**3), 6 / 720)


@pytest.mark.parametrize(("name", "volume"), [("wedge18", 0.5 * 2), ("hex27", 4 * 2)])
def test_solid_element_weights_and_mass(name, volume):
    el = solid_element(name)
    assert np.isclose(el.weights.sum(), volume)
    np.testing.assert_allclose(el.N.sum(axis=1), 1.0, atol=1e-13)
    np.testing.assert_allclose(el.dN.sum(axis=1), 0.0, atol=1e-12)
    # reference mass matrix sums to the reference volume
    mref = np.einsum("q,qa,qb->ab", el.weights, el.N, el.N)
    assert np.isclose(mref.sum(), volume)
    assert np.all(np.linalg.eigvalsh(mref) > 0)


@pytest.mark.parametrize("p", [1, 2, 3, 4, 6, 8])
def test_gll_points_integrate_degree_2p_minus_1(p):
    from ringsuite.solid.elements import gll_points, lagrange_line

    x = gll_points(p)
    assert x[0] == -1 and x[-1] == 1 and np.all(np.diff(x) > 0)
    np.testing.assert_allclose(x, -x[::-1], atol=1e-14)  # symmetric
    # the integrals of the Lagrange basis on the GLL points are the GLL weights,
    # exact for polynomials of degree 2p - 1
    g, gw = np.polynomial.legendre.leggauss(p + 1)
    w = gw @ lagrange_line(g, x)[0]
    for k in range(2 * p):
        exact = (1 - (-1) ** (k + 1)) / (k + 1)
        assert np.sum(w * x**k) == pytest.approx(exact, abs=1e-13)


@pytest.mark.parametrize("q", [2, 3, 4, 6])
def test_quad_lagrange_is_nodal_and_complete_to_order_q(q):
    from ringsuite.solid.elements import gll_points, quad_lagrange

    g = gll_points(q)
    nodes = np.array([[g[i], g[j]] for j in range(q + 1) for i in range(q + 1)])
    n, _ = quad_lagrange(nodes[:, 0], nodes[:, 1], q)
    np.testing.assert_allclose(n, np.eye(len(nodes)), atol=1e-12)
    p = np.random.default_rng(1).uniform(-1, 1, size=(30, 2))
    n, d = quad_lagrange(p[:, 0], p[:, 1], q)
    f = nodes[:, 0] ** q * nodes[:, 1] ** (q - 1)
    np.testing.assert_allclose(n @ f, p[:, 0] ** q * p[:, 1] ** (q - 1), atol=1e-11)
    np.testing.assert_allclose(d[:, :, 0] @ f, q * p[:, 0] ** (q - 1) * p[:, 1] ** (q - 1),
                               atol=1e-10)


@pytest.mark.parametrize(("section", "p", "volume"),
                         [("tri6", 4, 0.5 * 2), ("quad16", 3, 4 * 2), ("quad25", 6, 4 * 2)])
def test_swept_element_of_any_arc_order(section, p, volume):
    from ringsuite.solid.elements import swept_element

    el = swept_element(section, p)
    assert el.n_nodes == el.section.n_nodes * (p + 1) and el.arc_order == p
    assert np.isclose(el.weights.sum(), volume)
    np.testing.assert_allclose(el.N.sum(axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(el.dN.sum(axis=1), 0.0, atol=1e-11)
    mref = np.einsum("q,qa,qb->ab", el.weights, el.N, el.N)
    assert np.all(np.linalg.eigvalsh(mref) > 0)
