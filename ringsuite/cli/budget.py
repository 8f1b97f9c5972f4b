"""Memory estimated before it is spent: every allocation a command-line user controls.

Each command that allocates in proportion to an option (sweep samples, beam nodes, section
mesh, model order, record length) estimates the bytes first and refuses
above a budget, naming the estimate and the option that sets it. The budget is
``--max-memory`` (e.g. ``4GB``; default :data:`DEFAULT_FRACTION` of the memory the
machine has available now, ``MemAvailable`` of ``/proc/meminfo``).

The estimates are peak resident sizes measured on this machine (Linux, NumPy/SciPy with
SuperLU, docs/resources.md gives the commands) and fitted as ``base + slope x size``,
rounded up: they are meant to be right within a factor of about 2, which is what a
refusal needs (an allocation 30x the memory is refused at once; one near the budget is
the user's call with ``--max-memory``). They live in
:mod:`ringsuite.resources.estimates`, which the front door (:mod:`ringsuite.api`) checks
against the same budget. The 3D solid is the
exception: its peak depends on its factor's fill, which the library plans from the mesh
and checks itself before each allocation (:mod:`ringsuite.solid.memory`,
:func:`ringsuite.modal.factor.factorize`), against the budget :func:`memory_budget` builds
here (one :class:`ringsuite.resources.memory.MemoryBudget`, ``--max-memory`` and the options to
change as its advice).
"""

from __future__ import annotations

import argparse
import math
import re

from ringsuite.errors import RingsuiteError
from ringsuite.resources.estimates import (  # noqa: F401 (read by the commands as budget.X)
    BASE_BYTES,
    BEAM_BYTES_PER_NODE,
    BEAM_DOF_PER_NODE,
    IN_BORE_BYTES_PER_ELEMENT,
    IN_BORE_HELD_PLANE_BYTES_PER_ELEMENT2,
    SCALOGRAM_BYTES_PER_SAMPLE,
    SECTION_BYTES_PER_NODE,
    SECTION_NODES_PER_AREA,
    SECTION_NODES_PER_VERTEX,
    SWEEP_BYTES_PER_SAMPLE,
    SWEEP_BYTES_PER_SAMPLE_MODE,
    beam_bytes,
    in_bore_bytes,
    lscf_bytes,
    scalogram_bytes,
    section_bytes,
    sweep_bytes,
    truncation_bytes,
)
from ringsuite.resources.memory import (  # noqa: F401 (the budget's parts, read here by the tests)
    DEFAULT_FRACTION,
    MemoryBudget,
    _address_space_left,
    available_memory,
    format_bytes,
    total_memory,
)

_BYTES = {"b": 1, "kb": 1e3, "mb": 1e6, "gb": 1e9, "tb": 1e12, "kib": 2**10, "mib": 2**20,
          "gib": 2**30, "tib": 2**40}
_SIZE = re.compile(r"^\s*(\d+\.?\d*|\.\d+)(?:[eE]([-+]?\d+))?\s*([a-zA-Z]*)\s*$")


def parse_bytes(text: str) -> float:
    """``"1GB"``, ``"512MiB"``, ``"2e9"`` (bytes) → bytes; the error names ``--max-memory``."""
    m = _SIZE.match(str(text))
    unit = (m.group(3) or "b").lower() if m else ""
    if not m or unit not in _BYTES:
        raise RingsuiteError(f"--max-memory: cannot read {text!r} as a size, e.g. 4GB, 512MB")
    try:
        value = float(m.group(1)) * 10.0 ** int(m.group(2) or 0) * _BYTES[unit]
    except OverflowError:               # 1e400: a traceback before
        value = math.inf
    if not (math.isfinite(value) and value > 0):
        raise RingsuiteError(f"--max-memory must be a positive finite size, got {text!r}")
    return value


def add_memory_option(p: argparse.ArgumentParser) -> None:
    """``--max-memory SIZE`` on a command that allocates by its options."""
    p.add_argument("--max-memory", default=None, metavar="SIZE",
                   help="refuse work estimated above SIZE, e.g. 4GB (default: "
                        f"{100 * DEFAULT_FRACTION:.0f}%% of the memory available now)")


def budget(args: argparse.Namespace) -> float:
    """The memory budget of a run [B]."""
    return memory_budget(args).limit_bytes


def memory_budget(args: argparse.Namespace, advice: str | None = None) -> MemoryBudget:
    """The run's :class:`~ringsuite.resources.memory.MemoryBudget`: ``--max-memory``, else
    :data:`DEFAULT_FRACTION` of the available memory; ``advice`` names the options that
    make a refused step fit (the library's words otherwise). The library checks its own
    large steps against it (the 3D solid's matrices and factor)."""
    text = getattr(args, "max_memory", None)
    if text is not None:
        limit, machine = parse_bytes(text), total_memory()
        if limit > machine:     # a step planned above it is killed, not run (1TB passed)
            raise RingsuiteError(f"--max-memory {text} is above this machine's memory "
                                 f"({machine / 1e9:.3g} GB with swap): a step planned above "
                                 f"it cannot run here; give at most {machine / 1e9:.3g}GB")
        return MemoryBudget(limit, "--max-memory", advice)
    change = "; --max-memory changes it" if hasattr(args, "max_memory") else ""
    return MemoryBudget(DEFAULT_FRACTION * available_memory(),
                        f"{DEFAULT_FRACTION:.0%} of the available memory{change}", advice)


def solid_advice(args: argparse.Namespace) -> str:
    """The options that make a refused solid fit (the memory budget's advice)."""
    if getattr(args, "tol", None) is not None:
        return "a coarser --mesh, a looser --tol, a lower --max-dof or a larger --max-memory"
    return ("a coarser --mesh, fewer --n-arc or a larger --size, or a larger --max-memory"
            if hasattr(args, "n_arc") else "a coarser --mesh or a larger --max-memory")


def check(args: argparse.Namespace, what: str, nbytes: float, change: str) -> None:
    """Refuse ``what`` when its estimate ``nbytes`` exceeds the budget; ``change`` says
    which option sets its size."""
    memory_budget(args, change).check(what, nbytes)
