"""Peak memory estimates of the steps a user sizes: beam nodes and modes, the installed
ring, sweep samples, section meshes, model orders, record lengths.

Peak resident sizes measured on this machine (Linux, NumPy/SciPy with SuperLU;
docs/resources.md gives the commands), fitted as ``base + slope x size`` and rounded up:
right within a factor of about 2, which is what a refusal needs. The command line
(:mod:`ringsuite.cli.budget`, ``--max-memory``) and the front door (:mod:`ringsuite.api`,
``memory=``) check them against one :class:`~ringsuite.resources.memory.MemoryBudget`
before the work. The 3D solid plans its own peak from its mesh
(:mod:`ringsuite.solid.memory`).
"""

from __future__ import annotations

import math

#: Python, NumPy, SciPy and the models' code: resident before any user-sized array [B].
BASE_BYTES = 200e6

#: Beam models: peak bytes per element/grid point (``--nodes``), quintic Hermite
#: elements, measured 1000 -> 16000 nodes (the densest discretisation; the others take
#: less).
BEAM_BYTES_PER_NODE = 120e3

#: The installed beam (``modes --in-bore``): peak bytes per element (``--nodes``) of the
#: installation, its second-order statics and the in-bore modes, which keep dense
#: DOF x multiplier arrays (21 DOF per element, 124 B-spline multipliers: the compliances
#: G = K_c⁻¹ Bᵀ of the free and the pinned beam, the second-order solve's right-hand
#: sides, ~48 such arrays in all); measured 250 -> 2000 elements on paper_table3 in its
#: 89 mm bore: 0.98-1.0 MB per element above ~150 MB (docs/resources.md).
IN_BORE_BYTES_PER_ELEMENT = 1.1e6
#: In-bore modes that hold the ring's mean plane (the pre-stress without the groove's
#: stiffness: :func:`ringsuite.bore.modes.holds_mean_plane`) eliminate three constraint
#: rows dense in the beam's DOF (Rᵀ M x = 0), so the reduced K is dense, held in sparse
#: form (81.8M entries at 500 elements: an ArrayMemoryError traceback): peak RSS of ``modes
#: --free-shape uniform --in-bore 89mm --nodes N`` 0.62, 1.63, 3.23 GB at N = 100, 200,
#: 300, the law above plus 30.6, 30.3, 29.9 kB per element²; the circle (45.1 mm outer,
#: 12 mm gap) the same, 0.53, 0.99, 2.30 GB at N = 96, 150, 250, and 0.47 GB at 250 with
#: the groove's stiffness (no plane held: linear). Once attributed to the free shape, which
#: let ``--nodes 2000`` on the circle past the check to the kernel's OOM kill at 21.7 GB.
IN_BORE_HELD_PLANE_BYTES_PER_ELEMENT2 = 33e3

#: The 3D solid's estimates are the library's own, from its mesh and its factor's symbolic
#: analysis (:mod:`ringsuite.solid.memory`), checked against :func:`memory_budget`.

#: Beam DOF per element, at most (quintic Hermite with warping: 3,000 elements give 63,021
#: DOF); the eigen solve's vectors are this long.
BEAM_DOF_PER_NODE = 21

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


def in_bore_bytes(elements: int, modes: int = 0, dense: bool = False) -> float:
    """Peak bytes of ``modes --in-bore`` on ``elements`` beam elements: the installed
    state (:data:`IN_BORE_BYTES_PER_ELEMENT`) and the eigen solve of ``modes`` modes as in
    :func:`beam_bytes` (the free ring's solve beside it is smaller); ``dense``: the mean
    plane held (:func:`ringsuite.bore.modes.holds_mean_plane`), its reduced stiffness
    dense, :data:`IN_BORE_HELD_PLANE_BYTES_PER_ELEMENT2`."""
    return (beam_bytes(elements, modes) - BEAM_BYTES_PER_NODE * elements
            + IN_BORE_BYTES_PER_ELEMENT * elements
            + (IN_BORE_HELD_PLANE_BYTES_PER_ELEMENT2 * float(elements) ** 2 if dense else 0.0))


def sweep_bytes(duration: float, rate: float, cutoff_hz: float) -> float:
    """Peak bytes of a sweep of ``duration`` [s] sampled at ``rate`` [Hz] with the modes
    below ``cutoff_hz`` [Hz] (their number grows as the square root of the cut-off for a
    bending-dominated ring: 13 below 2 kHz for the paper's ring)."""
    modes = 13.0 * math.sqrt(max(cutoff_hz, 1.0) / 2000.0)
    samples = duration * rate
    return BASE_BYTES + samples * (SWEEP_BYTES_PER_SAMPLE + SWEEP_BYTES_PER_SAMPLE_MODE * modes)


def truncation_bytes(forcing_floats: float, n_dof: int) -> float:
    """Bytes the truncation check adds to a sweep: its stage forcing (``forcing_floats``,
    :func:`ringsuite.study.kinds.sweep.truncation_check_size`, 8 B each) and the full
    model's dense eigen solve (``n_dof``² for the shapes, twice that for K, M and the
    LAPACK workspace). Measured at the paper's settings (8 kHz, 686 DOF, the top mode at
    2.55 MHz: 1024 sub-steps): 330 kB per window sample, against 338 kB counted
    (docs/resources.md)."""
    return 8.0 * forcing_floats + 3 * 8.0 * n_dof**2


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
