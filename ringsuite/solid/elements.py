"""Reference elements of the 3D solid ring: a section cell x a Lagrange line along the arc.

Every solid element is the tensor product of a *section* cell in the (y, z)
plane and a Lagrange line of order p (``p + 1`` nodes) along the arc:

* ``tri6``   6-node P2 triangle (any triangulated section),
* ``quad9``  9-node Q2 quadrilateral, ``quad16`` Q3, … ``quad81`` Q8 (tensor
  Lagrange cells with GLL nodes, on structured grids of rectilinear sections),
* the arc line has its nodes at the Gauss-Lobatto-Legendre points of [-1, 1]
  (for p = 2 the points -1, 0, 1).

``wedge18`` (tri6 x 3-node line) and ``hex27`` (quad9 x 3-node line) are the
p = 2 elements; other combinations are named by their node count (``hex45`` =
quad9 x 5-node line). Local node ``k * n_sec + a`` is section node ``a`` on arc
layer ``k`` (``k = 0 … p`` at the GLL points ζ_k). The elements are complete to
the lower of the two orders, conforming and isoparametric.

The ring is smooth along the arc and its low modes vary slowly there, so a high
arc order p on few long elements converges much faster per unknown than
quadratic elements (docs/solid_fea.md measures it).

Quadrature (exact for the consistent mass of straight-sided cells): triangle
6-point degree-4 rule (Dunavant), (q+1) x (q+1) Gauss on a Q_q quadrilateral,
and p + 1 Gauss points along the arc.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np


def gll_points(p: int) -> np.ndarray:
    """The p + 1 Gauss-Lobatto-Legendre points of [-1, 1], ascending (p ≥ 1)."""
    if p < 1:
        raise ValueError(f"order must be at least 1, got {p}")
    if p == 1:
        return np.array([-1.0, 1.0])
    # interior points: roots of P_p'
    inner = np.polynomial.legendre.Legendre.basis(p).deriv().roots()
    return np.concatenate([[-1.0], np.sort(inner.real), [1.0]])


def lagrange_line(x: np.ndarray, nodes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Lagrange basis on ``nodes`` and its derivative at ``x``; shapes (len(x), len(nodes)).

    Formed from the barycentric products directly (no division by x - x_j), so it is
    exact at the nodes.
    """
    x = np.atleast_1d(np.asarray(x, dtype=float))
    nodes = np.asarray(nodes, dtype=float)
    n = len(nodes)
    diff = x[:, None] - nodes[None, :]  # (nx, n)
    denom = np.array([np.prod(np.delete(nodes[i] - nodes, i)) for i in range(n)])
    val = np.empty((len(x), n))
    der = np.zeros((len(x), n))
    for i in range(n):
        others = np.delete(np.arange(n), i)
        val[:, i] = np.prod(diff[:, others], axis=1) / denom[i]
        for j in others:
            rest = others[others != j]
            der[:, i] += np.prod(diff[:, rest], axis=1) / denom[i]
    return val, der


def tri_p2(xi: np.ndarray, eta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """P2 triangle basis on the unit triangle (0,0), (1,0), (0,1).

    Node order: vertices 0, 1, 2, then midsides of edges 01, 12, 20.
    Returns values (nq, 6) and gradients (nq, 6, 2) with respect to (ξ, η).
    """
    xi = np.asarray(xi, dtype=float)
    eta = np.asarray(eta, dtype=float)
    l1, l2, l3 = 1.0 - xi - eta, xi, eta
    n = np.stack(
        [
            l1 * (2 * l1 - 1), l2 * (2 * l2 - 1), l3 * (2 * l3 - 1),
            4 * l1 * l2, 4 * l2 * l3, 4 * l3 * l1,
        ],
        axis=-1,
    )
    # dL/dξ = (-1, 1, 0), dL/dη = (-1, 0, 1)
    dxi = np.stack(
        [-(4 * l1 - 1), 4 * l2 - 1, 0 * xi, 4 * (l1 - l2), 4 * l3, -4 * l3], axis=-1
    )
    deta = np.stack(
        [-(4 * l1 - 1), 0 * xi, 4 * l3 - 1, -4 * l2, 4 * l2, 4 * (l1 - l3)], axis=-1
    )
    return n, np.stack([dxi, deta], axis=-1)


def quad_lagrange(xi: np.ndarray, eta: np.ndarray, q: int = 2) -> tuple[np.ndarray, np.ndarray]:
    """Q_q tensor Lagrange quadrilateral basis on [-1, 1]² (GLL nodes in each direction).

    Node ``i + (q + 1) j`` sits at (ξ_i, η_j), the GLL points. Returns values
    (nq, (q+1)²) and gradients (nq, (q+1)², 2).
    """
    nodes = gll_points(q)
    lx, dx = lagrange_line(xi, nodes)
    ly, dy = lagrange_line(eta, nodes)
    nn = (q + 1) ** 2
    n = np.einsum("qj,qi->qji", ly, lx).reshape(len(lx), nn)
    gx = np.einsum("qj,qi->qji", ly, dx).reshape(len(lx), nn)
    gy = np.einsum("qj,qi->qji", dy, lx).reshape(len(lx), nn)
    return n, np.stack([gx, gy], axis=-1)


def quad_q2(xi: np.ndarray, eta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Q2 (9-node Lagrange) quadrilateral basis on [-1, 1]².

    Node ``i + 3 j`` sits at (ξ, η) = (-1 + i, -1 + j). Returns values (nq, 9)
    and gradients (nq, 9, 2).
    """
    return quad_lagrange(xi, eta, 2)


def _tri_rule() -> tuple[np.ndarray, np.ndarray]:
    """Dunavant degree-4, 6-point rule on the unit triangle (weights sum to 1/2)."""
    a, wa = 0.445948490915965, 0.223381589678011
    b, wb = 0.091576213509771, 0.109951743655322
    pts = np.array(
        [[a, a], [1 - 2 * a, a], [a, 1 - 2 * a], [b, b], [1 - 2 * b, b], [b, 1 - 2 * b]]
    )
    w = 0.5 * np.array([wa, wa, wa, wb, wb, wb])
    return pts, w


def _quad_rule(q: int = 2) -> tuple[np.ndarray, np.ndarray]:
    """(q+1) x (q+1) Gauss rule on [-1, 1]² (weights sum to 4)."""
    g, gw = np.polynomial.legendre.leggauss(q + 1)
    x, y = np.meshgrid(g, g, indexing="xy")
    wx, wy = np.meshgrid(gw, gw, indexing="xy")
    return np.column_stack([x.ravel(), y.ravel()]), (wx * wy).ravel()


#: Quadrilateral section cells by name: their order q (quad9 … quad81, q = 2 … 8).
QUAD_ORDER = {f"quad{(q + 1) ** 2}": q for q in range(2, 9)}


@dataclass(frozen=True)
class SectionCell:
    """A quadratic section cell with its quadrature rule.

    Attributes
    ----------
    name : str
        ``"tri6"`` or ``"quad9"``.
    points : ndarray (nq, 2)
        Quadrature points in reference coordinates.
    weights : ndarray (nq,)
        Quadrature weights (reference measure).
    N : ndarray (nq, n_nodes)
        Basis values at the quadrature points.
    dN : ndarray (nq, n_nodes, 2)
        Reference gradients at the quadrature points.
    """

    name: str
    points: np.ndarray
    weights: np.ndarray
    N: np.ndarray
    dN: np.ndarray

    @property
    def n_nodes(self) -> int:
        return self.N.shape[1]


def _frozen(*arrays: np.ndarray) -> None:
    """Make the arrays of a cached reference element read-only (every caller shares them)."""
    for a in arrays:
        a.flags.writeable = False


@functools.cache
def section_cell(name: str) -> SectionCell:
    """Return the ``"tri6"`` or a ``"quad<(q+1)²>"`` (q = 2 … 8) section cell.

    Made once per process (its arrays read-only): a ladder of the solid asks for it at
    every mesh, assembly and post-processing step.
    """
    if name == "tri6":
        pts, w = _tri_rule()
        n, d = tri_p2(pts[:, 0], pts[:, 1])
    elif name in QUAD_ORDER:
        q = QUAD_ORDER[name]
        pts, w = _quad_rule(q)
        n, d = quad_lagrange(pts[:, 0], pts[:, 1], q)
    else:  # pragma: no cover - internal
        raise ValueError(f"unknown section cell {name!r}")
    _frozen(pts, w, n, d)
    return SectionCell(name, pts, w, n, d)


def section_cell_name(n_nodes: int) -> str:
    """Section cell of ``n_nodes`` nodes: 6 -> tri6, (q + 1)² -> Q_q quad (quad9 … quad81)."""
    names = {6: "tri6", **{(q + 1) ** 2: name for name, q in QUAD_ORDER.items()}}
    if n_nodes not in names:
        raise ValueError(f"no section cell with {n_nodes} nodes")
    return names[n_nodes]


@dataclass(frozen=True)
class SolidElement:
    """A swept solid element with its quadrature rule.

    Attributes
    ----------
    name : str
        ``"wedge18"``, ``"hex27"``, … (``hex``/``wedge`` and the node count).
    section : SectionCell
        The section cell it is swept from.
    arc_order : int
        Order p of the Lagrange line along the arc (p + 1 arc layers).
    arc_nodes : ndarray (p + 1,)
        Reference positions ζ_k of the arc layers (GLL points).
    weights : ndarray (nq,)
        Quadrature weights (reference measure).
    N : ndarray (nq, n_nodes)
        Basis values at the quadrature points; local node ``k * n_sec + a``.
    dN : ndarray (nq, n_nodes, 3)
        Reference gradients (∂/∂ξ, ∂/∂η, ∂/∂ζ).
    """

    name: str
    section: SectionCell
    arc_order: int
    arc_nodes: np.ndarray
    weights: np.ndarray
    N: np.ndarray
    dN: np.ndarray

    @property
    def n_nodes(self) -> int:
        return self.N.shape[1]


SOLID_OF_SECTION = {"tri6": "wedge18", "quad9": "hex27"}
SECTION_OF_SOLID = {v: k for k, v in SOLID_OF_SECTION.items()}


def element_name(section: str, arc_order: int) -> str:
    """Name of the solid element swept from ``section`` with an order-``arc_order`` line."""
    n = section_cell(section).n_nodes * (arc_order + 1)
    return ("wedge" if section == "tri6" else "hex") + str(n)


def swept_element(section: str, arc_order: int = 2) -> SolidElement:
    """The reference element ``section`` cell x Lagrange line of order ``arc_order``
    (made once per process, its arrays read-only)."""
    if not (isinstance(arc_order, (int, np.integer)) and arc_order >= 1):
        raise ValueError(f"arc order must be a positive integer, got {arc_order!r}")
    return _swept_element(section, int(arc_order))


@functools.cache
def _swept_element(section: str, arc_order: int) -> SolidElement:
    sec = section_cell(section)
    znodes = gll_points(int(arc_order))
    gz, gzw = np.polynomial.legendre.leggauss(int(arc_order) + 1)
    lz, dz = lagrange_line(gz, znodes)
    # quadrature point (qz, qs) -> index qz * nqs + qs; node (k, a) -> k * nsec + a
    n = np.einsum("zk,sa->zska", lz, sec.N)
    d_sec = np.einsum("zk,sad->zskad", lz, sec.dN)
    d_z = np.einsum("zk,sa->zska", dz, sec.N)[..., None]
    nq = len(gz) * len(sec.weights)
    nen = len(znodes) * sec.n_nodes
    dN = np.concatenate([d_sec, d_z], axis=-1).reshape(nq, nen, 3)
    w = np.einsum("z,s->zs", gzw, sec.weights).ravel()
    n = n.reshape(nq, nen)
    _frozen(znodes, w, n, dN)
    return SolidElement(element_name(section, arc_order), sec, arc_order, znodes, w, n, dN)


def solid_element(name: str) -> SolidElement:
    """Return the ``"wedge18"`` or ``"hex27"`` reference element (p = 2 along the arc)."""
    return swept_element(SECTION_OF_SOLID[name], 2)
