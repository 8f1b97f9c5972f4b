"""Reference elements of the 3D solid ring model: quadratic section cell x quadratic arc line.

Every solid element is the tensor product of a quadratic *section* cell in
the (y, z) plane and a quadratic 3-node Lagrange line along the arc:

* ``wedge18`` = 6-node P2 triangle x 3-node line (for any triangulated section),
* ``hex27``   = 9-node Q2 quadrilateral x 3-node line (structured rectangles).

Local node ``k * n_sec + a`` is section node ``a`` on arc layer ``k``
(``k = 0, 1, 2`` at ζ = -1, 0, 1). Both elements are complete to second
order, so their frequencies converge from above at rate O(h⁴) with
consistent mass (energy error O(h²) squared).

Quadrature (exact for the consistent mass matrix of straight-sided cells):
triangle 6-point degree-4 rule (Dunavant), quadrilateral 3x3 Gauss, and
3-point Gauss along the arc.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: 3-point Gauss-Legendre rule on [-1, 1].
_GAUSS3_X = np.array([-np.sqrt(0.6), 0.0, np.sqrt(0.6)])
_GAUSS3_W = np.array([5.0, 8.0, 5.0]) / 9.0


def _line_p2(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Quadratic Lagrange basis on nodes -1, 0, 1 and its derivative; shapes (len(x), 3)."""
    x = np.asarray(x, dtype=float)
    n = np.stack([0.5 * x * (x - 1.0), 1.0 - x * x, 0.5 * x * (x + 1.0)], axis=-1)
    d = np.stack([x - 0.5, -2.0 * x, x + 0.5], axis=-1)
    return n, d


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


def quad_q2(xi: np.ndarray, eta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Q2 (9-node Lagrange) quadrilateral basis on [-1, 1]².

    Node ``i + 3 j`` sits at (ξ, η) = (-1 + i, -1 + j). Returns values (nq, 9)
    and gradients (nq, 9, 2).
    """
    lx, dx = _line_p2(xi)
    ly, dy = _line_p2(eta)
    n = np.einsum("qj,qi->qji", ly, lx).reshape(len(lx), 9)
    gx = np.einsum("qj,qi->qji", ly, dx).reshape(len(lx), 9)
    gy = np.einsum("qj,qi->qji", dy, lx).reshape(len(lx), 9)
    return n, np.stack([gx, gy], axis=-1)


def _tri_rule() -> tuple[np.ndarray, np.ndarray]:
    """Dunavant degree-4, 6-point rule on the unit triangle (weights sum to 1/2)."""
    a, wa = 0.445948490915965, 0.223381589678011
    b, wb = 0.091576213509771, 0.109951743655322
    pts = np.array(
        [[a, a], [1 - 2 * a, a], [a, 1 - 2 * a], [b, b], [1 - 2 * b, b], [b, 1 - 2 * b]]
    )
    w = 0.5 * np.array([wa, wa, wa, wb, wb, wb])
    return pts, w


def _quad_rule() -> tuple[np.ndarray, np.ndarray]:
    """3x3 Gauss rule on [-1, 1]² (weights sum to 4)."""
    x, y = np.meshgrid(_GAUSS3_X, _GAUSS3_X, indexing="xy")
    wx, wy = np.meshgrid(_GAUSS3_W, _GAUSS3_W, indexing="xy")
    return np.column_stack([x.ravel(), y.ravel()]), (wx * wy).ravel()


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


def section_cell(name: str) -> SectionCell:
    """Return the ``"tri6"`` or ``"quad9"`` section cell."""
    if name == "tri6":
        pts, w = _tri_rule()
        n, d = tri_p2(pts[:, 0], pts[:, 1])
    elif name == "quad9":
        pts, w = _quad_rule()
        n, d = quad_q2(pts[:, 0], pts[:, 1])
    else:  # pragma: no cover - internal
        raise ValueError(f"unknown section cell {name!r}")
    return SectionCell(name, pts, w, n, d)


@dataclass(frozen=True)
class SolidElement:
    """A swept quadratic solid element with its quadrature rule.

    Attributes
    ----------
    name : str
        ``"wedge18"`` or ``"hex27"``.
    section : SectionCell
        The section cell it is swept from.
    weights : ndarray (nq,)
        Quadrature weights (reference measure).
    N : ndarray (nq, n_nodes)
        Basis values at the quadrature points; local node ``k * n_sec + a``.
    dN : ndarray (nq, n_nodes, 3)
        Reference gradients (∂/∂ξ, ∂/∂η, ∂/∂ζ).
    """

    name: str
    section: SectionCell
    weights: np.ndarray
    N: np.ndarray
    dN: np.ndarray

    @property
    def n_nodes(self) -> int:
        return self.N.shape[1]


SOLID_OF_SECTION = {"tri6": "wedge18", "quad9": "hex27"}
SECTION_OF_SOLID = {v: k for k, v in SOLID_OF_SECTION.items()}


def solid_element(name: str) -> SolidElement:
    """Return the ``"wedge18"`` or ``"hex27"`` reference element."""
    sec = section_cell(SECTION_OF_SOLID[name])
    lz, dz = _line_p2(_GAUSS3_X)
    # quadrature point (qz, qs) -> index qz * nqs + qs; node (k, a) -> k * nsec + a
    n = np.einsum("zk,sa->zska", lz, sec.N)
    d_sec = np.einsum("zk,sad->zskad", lz, sec.dN)
    d_z = np.einsum("zk,sa->zska", dz, sec.N)[..., None]
    nq = len(_GAUSS3_X) * len(sec.weights)
    nen = 3 * sec.n_nodes
    dN = np.concatenate([d_sec, d_z], axis=-1).reshape(nq, nen, 3)
    w = np.einsum("z,s->zs", _GAUSS3_W, sec.weights).ravel()
    return SolidElement(name, sec, w, n.reshape(nq, nen), dN)
