"""Export of the 3D solid ring: mode shapes to VTU (ParaView), the surface to STL.

Each element is written as linear sub-cells over its own nodes (P2 triangle ->
4 triangles, Q_q quad -> q² quads, times the p arc layers), so the file needs no
higher-order cell node-order conventions and shows every node's displacement.
ParaView's "Warp By Vector" on ``mode_<k>`` animates a mode.

The frequencies go into the VTU file's ``<FieldData>`` block (array ``frequency_hz``,
one value per mode), which ParaView shows under "Field Data" and
``meshio.read`` returns as ``field_data``. meshio's VTU writer drops field data, so
:func:`write_vtu` adds the block to the file meshio writes.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ringsuite.resources.files import written_whole
from ringsuite.solid.mesh import SolidMesh

#: Linear sub-cells of the P2 triangle, in local section-node numbers.
_SUB_TRI6 = np.array([[0, 3, 5], [3, 1, 4], [5, 4, 2], [3, 4, 5]])


def _sub_quad(q: int) -> np.ndarray:
    """The q² linear sub-quads of a Q_q cell (node i + (q + 1) j), counter-clockwise."""
    i, j = np.meshgrid(np.arange(q), np.arange(q), indexing="xy")
    a = (i + (q + 1) * j).ravel()
    return np.stack([a, a + 1, a + q + 2, a + q + 1], axis=1)


def linear_cells(mesh: SolidMesh) -> tuple[str, np.ndarray]:
    """Linear sub-cells ("wedge" or "hexahedron", VTK order) covering the mesh."""
    nsec = mesh.section_cells.shape[1]
    sub = _SUB_TRI6 if nsec == 6 else _sub_quad(round(math.sqrt(nsec)) - 1)
    p = mesh.arc_order
    el = mesh.elements.reshape(len(mesh.elements), p + 1, nsec)  # (e, layer, section node)
    cells = []
    for k in range(p):
        # the (y, z, θ) map is left-handed: put the higher layer first for positive volume
        lo, hi = el[:, k + 1][:, sub], el[:, k][:, sub]
        cells.append(np.concatenate([lo, hi], axis=2).reshape(-1, 2 * sub.shape[1]))
    return ("wedge" if nsec == 6 else "hexahedron"), np.concatenate(cells)


def write_vtu(
    path: str | Path,
    mesh: SolidMesh,
    shapes: np.ndarray | None = None,
    frequencies_hz: np.ndarray | None = None,
    scale: float = 1.0,
) -> Path:
    """Write the mesh and mode shapes to a VTU file.

    Parameters
    ----------
    path : path
        Output ``.vtu`` file.
    mesh : SolidMesh
    shapes : ndarray (k, n_nodes, 3), optional
        Mode shapes, written as point vectors ``mode_1`` … ``mode_k``
        (each scaled to a maximum displacement of ``scale`` × 1 % of the radius).
    frequencies_hz : ndarray (k,), optional
        Stored as field data ``frequency_hz`` [Hz] (a ``<FieldData>`` array).
    scale : float
        Display scale factor of the normalised shapes.
    """
    import meshio

    kind, cells = linear_cells(mesh)
    point_data = {"arc_m": mesh.arc}
    if shapes is not None:
        for i, s in enumerate(np.asarray(shapes)):
            peak = float(np.abs(s).max()) or 1.0
            point_data[f"mode_{i + 1}"] = s * (scale * 0.01 * mesh.radius / peak)
    out = meshio.Mesh(mesh.nodes, [(kind, cells)], point_data=point_data)
    path = Path(path)
    with written_whole(path) as tmp:
        meshio.write(tmp, out, file_format="vtu")
        if frequencies_hz is not None:
            _add_field_data(tmp, "frequency_hz", np.asarray(frequencies_hz, dtype=float))
    return path


def _add_field_data(path: Path, name: str, values: np.ndarray) -> None:
    """Insert a ``<FieldData>`` array before the first ``<Piece>`` of a VTU file."""
    text = path.read_text()
    body = " ".join(repr(float(v)) for v in values.ravel())
    block = (f'<FieldData>\n<DataArray type="Float64" Name="{name}" '
             f'NumberOfTuples="{values.size}" format="ascii">\n{body}\n</DataArray>\n'
             "</FieldData>\n")
    at = text.find("<Piece")
    if at < 0:  # pragma: no cover - meshio always writes a piece
        raise ValueError(f"{path}: no <Piece> element")
    path.write_text(text[:at] + block + text[at:])


def _once(faces: np.ndarray) -> np.ndarray:
    """Faces whose corner set occurs exactly once (boundary faces)."""
    if len(faces) == 0:
        return faces
    _, inv, cnt = np.unique(np.sort(faces, axis=1), axis=0, return_inverse=True, return_counts=True)
    return faces[cnt[inv.ravel()] == 1]


def surface_faces(mesh: SolidMesh) -> np.ndarray:
    """Boundary triangles (node ids) of the ring: sub-cell faces used by one sub-cell only."""
    kind, c = linear_cells(mesh)
    if kind == "wedge":
        tris = np.concatenate([c[:, [0, 2, 1]], c[:, [3, 4, 5]]])
        quads = np.concatenate([c[:, [0, 1, 4, 3]], c[:, [1, 2, 5, 4]], c[:, [2, 0, 3, 5]]])
    else:
        tris = np.empty((0, 3), np.int64)
        quads = np.concatenate([
            c[:, [0, 3, 2, 1]], c[:, [4, 5, 6, 7]], c[:, [0, 1, 5, 4]],
            c[:, [1, 2, 6, 5]], c[:, [2, 3, 7, 6]], c[:, [3, 0, 4, 7]],
        ])
    q = _once(quads)
    return np.concatenate([_once(tris), q[:, [0, 1, 2]], q[:, [0, 2, 3]]])


def write_stl(path: str | Path, mesh: SolidMesh) -> Path:
    """Write the ring's outer surface as an STL file through trimesh."""
    import trimesh

    faces = surface_faces(mesh)
    used = np.unique(faces)
    remap = np.full(mesh.n_nodes, -1)
    remap[used] = np.arange(len(used))
    tm = trimesh.Trimesh(mesh.nodes[used], remap[faces], process=True)
    trimesh.repair.fix_normals(tm)
    path = Path(path)
    with written_whole(path) as tmp:
        tm.export(tmp, file_type="stl")
    return path
