"""Memory estimated before it is spent: every allocation a command-line user controls.

Each command that allocates in proportion to an option (sweep samples, beam nodes, solid
DOF, section mesh, model order, record length) estimates the bytes first and refuses
above a budget, naming the estimate and the option that sets it. The budget is
``--max-memory`` (e.g. ``4GB``; default :data:`DEFAULT_FRACTION` of the memory the
machine has available now, ``MemAvailable`` of ``/proc/meminfo``).

The estimates are peak resident sizes measured on this machine (Linux, NumPy/SciPy with
SuperLU, docs/resources.md gives the commands) and fitted as ``base + slope x size``,
rounded up: they are meant to be right within a factor of about 2, which is what a
refusal needs (an allocation 30x the memory is refused at once; one near the budget is
the user's call with ``--max-memory``). Only the CLI calls them; the library takes what
it is given.
"""

from __future__ import annotations

import argparse
import math
import os
import re

from ringsuite.errors import RingsuiteError

#: Share of the available memory a command may plan to use unless --max-memory says.
DEFAULT_FRACTION = 0.5

#: Python, NumPy, SciPy and the models' code: resident before any user-sized array [B].
BASE_BYTES = 200e6

#: Beam models: peak bytes per element/grid point (``--nodes``), quintic Hermite
#: elements, measured 1000 -> 16000 nodes (the densest discretisation; the others take
#: less).
BEAM_BYTES_PER_NODE = 120e3

#: Beam DOF per element, at most (quintic Hermite with warping: 3,000 elements give 63,021
#: DOF); the eigen solve's vectors are this long.
BEAM_DOF_PER_NODE = 21

#: 3D solid: peak bytes per DOF (assembly, factorisation, Lanczos), measured on 21,588 ->
#: 86,100 DOF (10.1 kB/DOF), with a margin for sections whose factors fill more.
SOLID_BYTES_PER_DOF = 15e3

#: Sweep: bytes per sample and kept mode (modal coordinates, velocities, stage forcing)
#: and per sample for the rest (the responses, the scalograms of 300 frequencies stored
#: decimated, H1, and the second reading of the response frequencies on 600 frequencies
#: that bounds their grid error), measured at 8 kHz over 10 s and 40 s, cut-offs 2 kHz
#: and 8 kHz (docs/resources.md).
SWEEP_BYTES_PER_SAMPLE = 800.0
SWEEP_BYTES_PER_SAMPLE_MODE = 80.0

#: Section: peak bytes per P2 node of the finest J mesh (measured 8,401 -> 246,475 nodes,
#: 3.6 kB/node) and the node count of a unit area-over-thickness² at h = t (fitted on
#: paper_table3: n ≈ 19 A / h²).
SECTION_BYTES_PER_NODE = 4.0e3
SECTION_NODES_PER_AREA = 19.0

#: Section: J-mesh nodes per polygon vertex, the grading down to short boundary edges
#: (keystone.dxf at --chord-tol 1e-12 -> 1e-13 m: 4,470 -> 14,147 vertices, 77,639 ->
#: 214,701 nodes, 14.2 per vertex; docs/resources.md).
SECTION_NODES_PER_VERTEX = 15.0

#: Wavelet analysis of a record: bytes per sample and response (a complex scalogram of
#: 300 frequencies, its FFT workspace).
SCALOGRAM_BYTES_PER_SAMPLE = 2 * 300 * 16.0

_BYTES = {"b": 1, "kb": 1e3, "mb": 1e6, "gb": 1e9, "tb": 1e12, "kib": 2**10, "mib": 2**20,
          "gib": 2**30, "tib": 2**40}
_SIZE = re.compile(r"^\s*(\d+\.?\d*|\.\d+)(?:[eE]([-+]?\d+))?\s*([a-zA-Z]*)\s*$")


def parse_bytes(text: str) -> float:
    """``"1GB"``, ``"512MiB"``, ``"2e9"`` (bytes) → bytes; the error names ``--max-memory``."""
    m = _SIZE.match(str(text))
    unit = (m.group(3) or "b").lower() if m else ""
    if not m or unit not in _BYTES:
        raise RingsuiteError(f"--max-memory: cannot read {text!r} as a size, e.g. 4GB, 512MB")
    value = float(m.group(1)) * 10 ** int(m.group(2) or 0) * _BYTES[unit]
    if not (math.isfinite(value) and value > 0):
        raise RingsuiteError(f"--max-memory must be a positive size, got {text!r}")
    return value


def available_memory() -> float:
    """Memory available to a new allocation now [B]: ``MemAvailable`` (Linux), else the
    physical memory, else 4 GB; never more than the process's own address-space limit
    (``ulimit -v``, ``prlimit --as``) leaves above what it has mapped already."""
    return min(_machine_memory(), _address_space_left())


def _machine_memory() -> float:
    try:
        with open("/proc/meminfo", encoding="ascii") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return 4e9


def _address_space_left() -> float:
    """``RLIMIT_AS`` minus the mapped size (``VmSize``) [B]; infinite without a limit."""
    try:
        import resource

        limit = resource.getrlimit(resource.RLIMIT_AS)[0]
    except (ImportError, OSError, ValueError):
        return math.inf
    if limit == resource.RLIM_INFINITY:
        return math.inf
    mapped = 0.0
    try:
        with open("/proc/self/status", encoding="ascii") as f:
            for line in f:
                if line.startswith("VmSize:"):
                    mapped = float(line.split()[1]) * 1024
    except OSError:
        pass
    return max(float(limit) - mapped, 0.0)


def add_memory_option(p: argparse.ArgumentParser) -> None:
    """``--max-memory SIZE`` on a command that allocates by its options."""
    p.add_argument("--max-memory", default=None, metavar="SIZE",
                   help="refuse work estimated above SIZE, e.g. 4GB (default: "
                        f"{100 * DEFAULT_FRACTION:.0f}%% of the memory available now)")


def budget(args: argparse.Namespace) -> float:
    """The memory budget of a run [B]."""
    text = getattr(args, "max_memory", None)
    if text is not None:
        return parse_bytes(text)
    return DEFAULT_FRACTION * available_memory()


def format_bytes(n: float) -> str:
    """``1.5 GB`` (decimal units)."""
    for unit, size in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if n >= size:
            return f"{n / size:.3g} {unit}"
    return f"{n:.0f} B"


def check(args: argparse.Namespace, what: str, nbytes: float, change: str) -> None:
    """Refuse ``what`` when its estimate ``nbytes`` exceeds the budget; ``change`` says
    which option sets its size."""
    limit = budget(args)
    if nbytes > limit:
        source = "--max-memory" if getattr(args, "max_memory", None) is not None else \
            f"{DEFAULT_FRACTION:.0%} of the available memory; --max-memory changes it"
        raise RingsuiteError(f"{what} would need about {format_bytes(nbytes)}, above the memory "
                             f"budget of {format_bytes(limit)} ({source}): {change}")


def beam_bytes(nodes: int, modes: int = 0) -> float:
    """Peak bytes of a beam model of ``nodes`` elements or grid points and the eigen solve
    of its lowest ``modes`` elastic modes (with the 6 rigid ones): ARPACK's Lanczos basis
    of ncv = max(2k + 1, 20) vectors of the model's DOF (``modes --nodes 3000 --modes
    5000`` asked NumPy for 63,021 x 10,013 doubles, 4.70 GiB) plus its ncv (ncv + 8) work
    array and the k eigenvectors; every mode is the dense solve (n² for K, M and the
    vectors)."""
    n = BEAM_DOF_PER_NODE * nodes
    k = min(modes + 6, n) if modes else 0
    if k and k >= n - 1:
        eig = 3 * 8.0 * n * n
    else:
        ncv = min(max(2 * k + 1, 20), n) if k else 0
        eig = 8.0 * (n * ncv + ncv * (ncv + 8) + n * k)
    return BASE_BYTES + BEAM_BYTES_PER_NODE * nodes + eig


def solid_bytes(n_dof: float) -> float:
    """Peak bytes of a 3D solid eigen solve of ``n_dof`` DOF."""
    return BASE_BYTES + SOLID_BYTES_PER_DOF * n_dof


def affordable_solid_dof(args: argparse.Namespace) -> int:
    """The largest solid (DOF) the budget affords."""
    return max(0, int((budget(args) - BASE_BYTES) / SOLID_BYTES_PER_DOF))


def sweep_bytes(duration: float, rate: float, cutoff_hz: float) -> float:
    """Peak bytes of a sweep of ``duration`` [s] sampled at ``rate`` [Hz] with the modes
    below ``cutoff_hz`` [Hz] (their number grows as the square root of the cut-off for a
    bending-dominated ring: 13 below 2 kHz for the paper's ring)."""
    modes = 13.0 * math.sqrt(max(cutoff_hz, 1.0) / 2000.0)
    samples = duration * rate
    return BASE_BYTES + samples * (SWEEP_BYTES_PER_SAMPLE + SWEEP_BYTES_PER_SAMPLE_MODE * modes)


def section_bytes(area: float, thickness: float, rtol: float, vertices: int = 0) -> float:
    """Peak bytes of the J meshes of a section of ``area`` [m²] and wall ``thickness`` [m]
    (:func:`ringsuite.section.mesh.thickness_scale`) at relative tolerance ``rtol``: the
    element size is t (rtol/50)^(1/4) (:mod:`ringsuite.section.properties`); a polygon of
    many ``vertices`` (a drawing's arcs at a fine ``--chord-tol``) adds the elements graded
    down to its short edges (:data:`SECTION_NODES_PER_VERTEX` each)."""
    h2 = thickness**2 * math.sqrt(0.5 * rtol / 0.01)
    nodes = SECTION_NODES_PER_AREA * area / h2 + SECTION_NODES_PER_VERTEX * vertices
    return BASE_BYTES + SECTION_BYTES_PER_NODE * nodes


def lscf_bytes(max_order: int, n_outputs: int) -> float:
    """Bytes of the LSCF normal matrices to ``max_order`` (two blocks of order + 1 columns
    with an excitation, one per output and one for the denominator)."""
    n = max_order + 1
    return BASE_BYTES + 8.0 * n * n * (4 + 2 * n_outputs + 1)


def scalogram_bytes(n_samples: int, n_signals: int) -> float:
    """Bytes of the wavelet analysis of ``n_signals`` records of ``n_samples``."""
    return BASE_BYTES + SCALOGRAM_BYTES_PER_SAMPLE * n_samples * n_signals


def solid_dof_estimate(ring, bc: str, mesh: str, *, n_arc: int | None = None,
                       size: float | None = None, estimate: bool = True) -> int:
    """DOF of the finest solid mesh a ``fea``/``compare`` run solves first, estimated
    without building it: the preset's mesh at its own arc count scaled by ``n_arc``
    (the arc layers are proportional to it), or, with ``size``, a uniform P2 sweep
    (≈ 4 A/h² section nodes, 2 n_arc + 1 arc layers, 3 DOF per node); ``estimate``:
    the lowest preset also solves the rung above it."""
    import math

    from ringsuite.section.geometry import geometric_properties
    from ringsuite.solid.mesh import ARC_ASPECT, MESH_PRESETS, build_mesh

    if size is not None:
        area = geometric_properties(ring.shape).area
        arc = n_arc or max(8, math.ceil(ring.radius * ring.opening_angle / (ARC_ASPECT * size)))
        return int(3 * 4 * area / size**2 * (2 * arc + 1))
    spec = MESH_PRESETS[mesh]
    if estimate and spec.coarsened() == spec:
        spec = spec.refined()
    m = build_mesh(ring, spec, bc=bc)
    return int(m.n_dof * (n_arc / m.n_arc if n_arc else 1.0))
