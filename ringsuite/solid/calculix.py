"""CalculiX export of the swept ring: an input deck of quadratic serendipity solids and a runner.

:func:`write_ccx_deck` writes the ring of a :class:`~ringsuite.solid.mesh.SolidMesh` with
quadratic arc elements (``arc_order = 2``) as a CalculiX (``ccx``) input deck:

* ``hex27`` (Q2 section cell x 3-node line) becomes the 20-node serendipity brick
  ``C3D20R`` (reduced 2x2x2 integration, the default) or ``C3D20`` (3x3x3), on the
  same corner and mid-edge nodes: the section cell's centre node, the face centres of
  the mid layer and the body centre are dropped;
* ``wedge18`` (P2 triangle x 3-node line) becomes the 15-node wedge ``C3D15``;
* the material is the same isotropic E, ν and density;
* clamped-free fixes the three displacements of every node of the face θ = 0 (and,
  with ``clamp_arc``, of every node with arc coordinate s ≤ clamp_arc), as
  :func:`ringsuite.solid.modes.solid_modes` does;
* one ``*FREQUENCY`` step asks for the elastic modes plus the six rigid-body modes
  free-free (CalculiX's Lanczos solve of a free structure returns them first).

Node and element numbers start at 1. Lengths are written in metres, E in Pa,
density in kg/m³ (a consistent SI set), so the frequencies come out in Hz. Numbers
are written with 13 significant digits: ccx reads at most 20 characters per field and
silently truncates longer ones (a coordinate -1.49360273111247e-20 became -0.0149).

:func:`run_ccx` runs ``ccx`` on a deck in a scratch directory with one thread and
returns the frequencies of its ``.dat`` file with the wall time and peak memory of
the process (Linux: VmHWM sampled while it runs).
"""

from __future__ import annotations

import os
import re
import resource
import shutil
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ringsuite.errors import RingsuiteError
from ringsuite.materials import Material
from ringsuite.resources.files import written_whole
from ringsuite.ring import Ring
from ringsuite.solid.mesh import SolidMesh

#: Section-cell node positions (local section node numbers) of the serendipity solids:
#: (corners, mid-edges) in CalculiX/Abaqus order (edge i joins corner i and i + 1).
_QUAD9_CORNERS = np.array([0, 2, 8, 6])
_QUAD9_MIDS = np.array([1, 5, 7, 3])
_TRI6_CORNERS = np.array([0, 1, 2])
_TRI6_MIDS = np.array([3, 4, 5])


def ccx_connectivity(mesh: SolidMesh) -> tuple[str, np.ndarray]:
    """CalculiX element type and node lists (0-based) of the mesh's serendipity solids.

    The (y, z, θ) map is left-handed, so the face of the higher arc layer is written
    first ("bottom" face 1–4 of a brick, 1–3 of a wedge) to give positive volumes.

    Returns
    -------
    kind : str
        ``"C3D20"`` (bricks) or ``"C3D15"`` (wedges).
    nodes : ndarray (n_elements, 20 | 15)
        Node indices into ``mesh.nodes`` in CalculiX order.
    """
    if getattr(mesh, "arc_order", 2) != 2:
        raise RingsuiteError("the CalculiX deck needs quadratic arc elements (arc_order = 2)")
    nsec = mesh.section_cells.shape[1]
    if nsec == 9:
        corners, mids, kind = _QUAD9_CORNERS, _QUAD9_MIDS, "C3D20"
    elif nsec == 6:
        corners, mids, kind = _TRI6_CORNERS, _TRI6_MIDS, "C3D15"
    else:
        raise RingsuiteError(f"no CalculiX element for {nsec}-node section cells")
    el = mesh.elements.reshape(len(mesh.elements), 3, nsec)
    bottom, mid, top = el[:, 2], el[:, 1], el[:, 0]
    conn = np.concatenate(
        [bottom[:, corners], top[:, corners], bottom[:, mids], top[:, mids], mid[:, corners]],
        axis=1,
    )
    return kind, conn


def deck_data(mesh: SolidMesh, bc: str, clamp_arc: float | None = None
              ) -> tuple[str, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """What every engine deck of ``mesh`` writes (CalculiX and NASTRAN alike), checked.

    Returns
    -------
    kind : str
        ``"C3D20"`` or ``"C3D15"`` (:func:`ccx_connectivity`).
    conn : ndarray (n_elements, 20 | 15)
        0-based node indices, CalculiX order.
    used : ndarray
        The mesh nodes the elements use, ascending (the deck's nodes, in order).
    number : ndarray (n_nodes,)
        The deck's 1-based node number of each mesh node (0: not written).
    fixed : ndarray
        The used nodes whose three displacements clamped-free fixes (the face θ = 0 and,
        with ``clamp_arc``, every node of arc s ≤ clamp_arc), ascending; empty otherwise.
    """
    if bc not in ("free-free", "clamped-free", "closed"):
        raise RingsuiteError(f"bc must be 'free-free', 'clamped-free' or 'closed', got {bc!r}")
    if (bc == "closed") != mesh.closed:
        raise RingsuiteError("bc 'closed' is the closed ring's (gap = 0) and only its: got "
                             f"bc {bc!r} on a mesh of gap {mesh.gap:g} m")
    if clamp_arc is not None and bc != "clamped-free":
        raise RingsuiteError("clamp_arc only applies to bc='clamped-free'")
    kind, conn = ccx_connectivity(mesh)
    used = np.unique(conn)
    number = np.zeros(mesh.n_nodes, dtype=np.int64)
    number[used] = np.arange(1, len(used) + 1)
    mask = np.zeros(mesh.n_nodes, dtype=bool)
    if bc == "clamped-free":
        mask[mesh.end_faces[0]] = True
        if clamp_arc is not None:
            mask |= mesh.arc <= clamp_arc * (1 + 1e-12) + 1e-15
    return kind, conn, used, number, np.flatnonzero(mask & (number > 0))


def deck_mode_count(bc: str, n_modes: int) -> int:
    """Modes a deck asks for: the elastic ones plus the six rigid-body modes of a free ring
    (free-free, closed), which an engine's Lanczos solve returns first."""
    return n_modes + (0 if bc == "clamped-free" else 6)


def _lines(values: np.ndarray, per_line: int) -> list[str]:
    """Comma-separated integer lines (CalculiX continues a data line after a trailing comma)."""
    out = []
    for row in values:
        parts = [str(int(v)) for v in row]
        chunks = [parts[i : i + per_line] for i in range(0, len(parts), per_line)]
        out.append(",\n".join(", ".join(c) for c in chunks))
    return out


def ccx_mesh(ring: Ring, like: SolidMesh, bc: str) -> SolidMesh:
    """The mesh of ``like`` as CalculiX can take it (C3D20R / C3D15: quadratic only).

    ``like`` itself when it is already quadratic along the arc with Q2 or P2 section
    cells; otherwise the preset's geometric section mesh with Q2 cells (P2 triangles)
    and an arc with the same nodal spacing as ``like`` (p · n_arc / 2 quadratic elements,
    graded toward the clamp when clamped-free): CalculiX has no higher-order elements.
    """
    from ringsuite.solid.mesh import graded_arc_edges, sweep_mesh
    from ringsuite.solid.section_mesh import graded_section_mesh

    if like.arc_order == 2 and like.section_cells.shape[1] in (6, 9):
        return like
    tri = like.section_cell_type == "tri6"
    sec = graded_section_mesh(ring.shape, n_thick=1 if not tri else 2, order=2,
                              cell="tri" if tri else "auto")
    n = max(4, (like.arc_order * like.n_arc) // 2)
    edges = None
    if bc == "clamped-free" and not like.closed:
        depth = float(np.ptp(ring.shape.outer, axis=0).max())
        edges = graded_arc_edges(like.arc_angle, like.radius, n, clamp_size=0.5 * depth)
    return sweep_mesh(ring, n_arc=n, arc_order=2, arc_edges=edges, section_mesh=sec)


def write_ccx_deck(
    path: str | Path,
    mesh: SolidMesh,
    material: Material | None = None,
    bc: str = "free-free",
    n_modes: int = 6,
    clamp_arc: float | None = None,
    reduced: bool = True,
) -> Path:
    """Write the ring as a CalculiX input deck with a ``*FREQUENCY`` step.

    Parameters
    ----------
    path : path
        Output ``.inp`` file.
    mesh : SolidMesh
        Swept mesh with quadratic arc elements (hex27 or wedge18).
    material : Material, optional
        E [Pa], ν, ρ [kg/m³]; default the paper's Table 3.
    bc : {"free-free", "clamped-free", "closed"}
        Clamped-free fixes the face θ = 0 (and the arc s ≤ ``clamp_arc`` [m]); closed:
        the closed ring's mesh (seam nodes shared), free.
    n_modes : int
        Elastic modes wanted (six rigid-body modes are added free-free and closed).
    clamp_arc : float, optional
        Clamped arc length from θ = 0 [m].
    reduced : bool
        Bricks as ``C3D20R`` (reduced integration, default) or ``C3D20``.

    Returns
    -------
    Path
    """
    material = material or Material()
    kind, conn, used, number, fixed = deck_data(mesh, bc, clamp_arc)
    if kind == "C3D20" and reduced:
        kind = "C3D20R"
    out = ["** ringsuite: swept ring, " + f"{len(conn)} {kind}, {len(used)} nodes, {bc}",
           "*HEADING", f"ringsuite ring R = {mesh.radius:.9g} m, gap = {mesh.gap:.9g} m, {bc}",
           "*NODE, NSET=NALL"]
    xyz = mesh.nodes[used]
    # ccx reads at most 20 characters per field ("-1.49360273111247e-20" would be read as
    # -0.0149): 13 significant digits keep every number within 19
    out += [f"{i}, {x:.13g}, {y:.13g}, {z:.13g}"
            for i, (x, y, z) in zip(number[used], xyz, strict=True)]
    out.append(f"*ELEMENT, TYPE={kind}, ELSET=EALL")
    rows = np.column_stack([np.arange(1, len(conn) + 1), number[conn]])
    out += _lines(rows, 16)
    if bc == "clamped-free":
        ids = number[fixed]
        out.append("*NSET, NSET=NCLAMP")
        out += [", ".join(str(int(v)) for v in ids[i : i + 16]) + ","
                for i in range(0, len(ids), 16)]
    out += [
        "*MATERIAL, NAME=RING",
        "*ELASTIC",
        f"{material.E:.13g}, {material.nu:.13g}",
        "*DENSITY",
        f"{material.rho:.13g}",
        "*SOLID SECTION, ELSET=EALL, MATERIAL=RING",
        "*STEP",
        "*FREQUENCY, SOLVER=SPOOLES",
        f"{deck_mode_count(bc, n_modes)}",
    ]
    if bc == "clamped-free":
        out += ["*BOUNDARY", "NCLAMP, 1, 3"]
    out += ["*END STEP", ""]
    path = Path(path)
    with written_whole(path) as tmp:
        tmp.write_text("\n".join(out))
    return path


_EIG_HEADER = re.compile(r"E I G E N V A L U E\s+O U T P U T")


def read_ccx_frequencies(dat: str | Path) -> np.ndarray:
    """Frequencies [Hz] (cycles/time) of the first eigenvalue table of a CalculiX ``.dat``."""
    text = Path(dat).read_text()
    m = _EIG_HEADER.search(text)
    if m is None:
        raise RingsuiteError(f"{dat}: no eigenvalue output")
    freqs = []
    for line in text[m.end():].splitlines():
        parts = line.split()
        # MODE NO, EIGENVALUE, OMEGA real, FREQUENCY real [cycles/time], OMEGA imaginary
        if len(parts) == 5 and parts[0].isdigit():
            freqs.append(float(parts[3]))
        elif freqs:
            break
    return np.array(freqs)


@dataclass(frozen=True)
class CcxRun:
    """One CalculiX run.

    Attributes
    ----------
    frequencies_hz : ndarray
        All frequencies of the ``*FREQUENCY`` step [Hz] (rigid-body modes included).
    seconds : float
        Wall time of the ``ccx`` process [s].
    peak_rss_mb : float
        Peak resident memory of the ``ccx`` process [MB]: its VmHWM, sampled every 10 ms
        while it runs (Linux).
    n_dof : int
        3 x the number of nodes of the deck, less the clamped ones.
    cpu_seconds : float
        User + system CPU time of the ``ccx`` process [s] (what a loaded machine changes
        least; NaN when unknown).
    """

    frequencies_hz: np.ndarray
    seconds: float
    peak_rss_mb: float
    n_dof: int
    cpu_seconds: float = float("nan")


def ccx_executable() -> str | None:
    """Path of the ``ccx`` program, or None."""
    return shutil.which("ccx")


def _deck_dof(deck: Path) -> int:
    text = deck.read_text()
    block = text.split("*NODE", 1)[1].split("*ELEMENT", 1)[0]
    nodes = len(re.findall(r"^\d+, ", block, flags=re.M))
    clamp = text.split("*NSET, NSET=NCLAMP", 1)
    fixed = 0
    if len(clamp) == 2:
        block = clamp[1].split("*", 1)[0]
        fixed = len(re.findall(r"\d+", block))
    return 3 * (nodes - fixed)


def run_ccx(deck: str | Path, threads: int = 1, keep: str | Path | None = None) -> CcxRun:
    """Run ``ccx`` on ``deck`` (a ``.inp`` file) and read its frequencies.

    Parameters
    ----------
    deck : path
        Input deck (see :func:`write_ccx_deck`).
    threads : int
        ``OMP_NUM_THREADS`` and ``CCX_NPROC_EQUATION_SOLVER`` of the run.
    keep : path, optional
        Directory to run in (kept); default a temporary directory, removed.

    Returns
    -------
    CcxRun
    """
    exe = ccx_executable()
    if exe is None:
        raise RingsuiteError("ccx (CalculiX) is not installed")
    deck = Path(deck)
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), CCX_NPROC_EQUATION_SOLVER=str(threads),
               CCX_NPROC_STIFFNESS=str(threads))
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(keep) if keep is not None else Path(tmp)
        work.mkdir(parents=True, exist_ok=True)
        shutil.copy(deck, work / "ring.inp")
        t0 = time.perf_counter()
        cpu0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        peak_kb = 0
        with open(work / "ccx.log", "w") as log:
            proc = subprocess.Popen([exe, "ring"], cwd=work, env=env, stdout=log,
                                    stderr=subprocess.STDOUT)
            # the child's own high-water mark: ru_maxrss would include the RSS of the
            # forked copy of this (possibly large) process before the exec
            while proc.poll() is None:
                peak_kb = max(peak_kb, _vm_hwm_kb(proc.pid))
                time.sleep(0.01)
        seconds = time.perf_counter() - t0
        cpu1 = resource.getrusage(resource.RUSAGE_CHILDREN)  # waited children: ccx (this run)
        cpu = (cpu1.ru_utime + cpu1.ru_stime) - (cpu0.ru_utime + cpu0.ru_stime)
        if proc.returncode != 0 or not (work / "ring.dat").exists():
            tail = (work / "ccx.log").read_text()[-2000:]
            raise RingsuiteError(f"ccx failed on {deck} (exit {proc.returncode}):\n{tail}")
        freqs = read_ccx_frequencies(work / "ring.dat")
    return CcxRun(freqs, seconds, peak_kb / 1024.0, _deck_dof(deck), cpu)


def _vm_hwm_kb(pid: int) -> int:
    """VmHWM [kB] of a running process (0 once it has exited)."""
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmHWM"):
                    return int(line.split()[1])
    except OSError:
        pass
    return 0
