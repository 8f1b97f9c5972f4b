"""Memory budgets: what a computation may plan to hold, checked before it allocates.

A :class:`MemoryBudget` is a limit on the peak resident size of this process [B], with
the words that say where the limit came from and what the user changes to fit under it.
The library's large allocations (the 3D solid's matrices and sparse factor:
:mod:`ringsuite.solid.memory`, :mod:`ringsuite.modal.factor`) estimate their peak first
and call :meth:`MemoryBudget.check`, which raises :class:`MemoryBudgetError` (a
:class:`~ringsuite.errors.RingsuiteError`: one ``error:`` line on the command line) above
the limit. Without a budget the library takes :func:`default_budget`,
:data:`DEFAULT_FRACTION` of :func:`available_memory`; the command line builds its own
from ``--max-memory`` (:mod:`ringsuite.cli.budget`) with its options' names as advice.

An estimate is of the whole process's peak: its resident size now
(:func:`resident_bytes`) plus what the step will add, so that what is already held (the
interpreter, earlier results, the matrices alive) counts once and only once. Under an
address-space limit (``ulimit -v``) a step is refused too when what it adds, and what it
maps without making it resident (a native library's reservations), would pass the limit,
whatever the budget (:func:`check_address_space`): there an allocation fails, and in
native code it aborts the process.
docs/resources.md measures the estimates against the peaks.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

from ringsuite.errors import RingsuiteError

#: Share of the available memory a computation may plan to use unless told otherwise.
DEFAULT_FRACTION = 0.5


def available_memory() -> float:
    """Memory available to a new allocation now [B]: ``MemAvailable`` (Linux), else the
    physical memory, else 4 GB; never more than the process's own address-space limit
    (``ulimit -v``, ``prlimit --as``) leaves above what it has mapped already."""
    return min(_machine_memory(), _address_space_left())


def total_memory() -> float:
    """The machine's memory [B]: ``MemTotal`` plus ``SwapTotal`` (Linux), else the physical
    pages, else inf (unknown: nothing is refused on its account)."""
    try:
        with open("/proc/meminfo", encoding="ascii") as f:
            sizes = {line.split(":")[0]: float(line.split()[1]) * 1024 for line in f
                     if line.startswith(("MemTotal:", "SwapTotal:"))}
        if "MemTotal" in sizes:
            return sizes["MemTotal"] + sizes.get("SwapTotal", 0.0)
    except (OSError, ValueError, IndexError):
        pass
    try:
        return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return math.inf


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


def _status_bytes(key: str) -> float | None:
    """A size field of ``/proc/self/status`` (``VmRSS``, ``VmHWM``, ``VmSize``) [B]."""
    try:
        with open("/proc/self/status", encoding="ascii") as f:
            for line in f:
                if line.startswith(key + ":"):
                    return float(line.split()[1]) * 1024
    except OSError:
        pass
    return None


def _address_space_left() -> float:
    """``RLIMIT_AS`` minus the mapped size (``VmSize``) [B]; infinite without a limit."""
    limit = address_space_limit()
    if not math.isfinite(limit):
        return math.inf
    return max(limit - (_status_bytes("VmSize") or 0.0), 0.0)


def address_space_limit() -> float:
    """The process's address-space limit (``RLIMIT_AS``: ``ulimit -v``) [B]; infinite
    without one."""
    try:
        import resource

        limit = resource.getrlimit(resource.RLIMIT_AS)[0]
    except (ImportError, OSError, ValueError):
        return math.inf
    return math.inf if limit == resource.RLIM_INFINITY else float(limit)


def check_address_space(what: str, nbytes: float, mapped: float = 0.0,
                        advice: str = "") -> None:
    """Refuse ``what`` (estimated peak ``nbytes`` resident [B]) when what it adds to the
    resident size, plus ``mapped`` [B] of address space it maps without making it
    resident, would pass the process's address-space limit: there an allocation fails
    whatever the memory budget says, in NumPy as a traceback and in a native library
    as an abort of the process (docs/resources.md, "Under an address-space limit")."""
    limit = address_space_limit()
    if not math.isfinite(limit):
        return
    now = _status_bytes("VmSize") or 0.0
    need = now + max(nbytes - resident_bytes(), 0.0) + mapped
    if need > limit:
        raise MemoryBudgetError(
            f"{what} would map about {format_bytes(need)} of address space, above this "
            f"process's limit of {format_bytes(limit)} (ulimit -v; {format_bytes(now)} "
            "mapped already; no memory budget lifts it): raise ulimit -v"
            + (f", or {advice}" if advice else ""), need, limit)


def resident_bytes() -> float:
    """This process's resident size now (``VmRSS``) [B]; the peak so far where the
    system does not say (``ru_maxrss``), 0 where neither is known."""
    rss = _status_bytes("VmRSS")
    if rss is not None:
        return rss
    try:
        import resource

        return float(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss) * 1024
    except (ImportError, OSError, ValueError):
        return 0.0


def peak_resident_bytes() -> float:
    """This process's peak resident size so far (``VmHWM``) [B] (0 where not known)."""
    return _status_bytes("VmHWM") or 0.0


def format_bytes(n: float) -> str:
    """``1.5 GB`` (decimal units)."""
    for unit, size in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if n >= size:
            return f"{n / size:.3g} {unit}"
    return f"{n:.0f} B"


class MemoryBudgetError(RingsuiteError):
    """An estimate above the memory budget: refused before the allocation.

    Attributes
    ----------
    estimate_bytes : float
        The estimated peak [B].
    limit_bytes : float
        The budget [B].
    """

    def __init__(self, message: str, estimate_bytes: float, limit_bytes: float) -> None:
        super().__init__(message)
        self.estimate_bytes = float(estimate_bytes)
        self.limit_bytes = float(limit_bytes)

    def __reduce__(self):
        # rebuilt whole in another process (a study's pool worker refusing a case: the
        # default pickling lost the two fields and broke the pool on unpickling)
        return type(self), (str(self), self.estimate_bytes, self.limit_bytes)


@dataclass(frozen=True)
class MemoryBudget:
    """A limit on the estimated peak resident size of this process.

    Attributes
    ----------
    limit_bytes : float
        The largest estimated peak a step may start with [B].
    source : str
        Where the limit came from, for the message (e.g. ``"--max-memory"``).
    advice : str or None
        What the user changes to make a refused step fit (the command line's options);
        None: the library's own words for the step.
    address_space : bool
        Refuse too what would pass the process's address-space limit (``ulimit -v``),
        whatever ``limit_bytes``; False for a plan that refuses nothing.
    """

    limit_bytes: float
    source: str = "the memory argument"
    advice: str | None = None
    address_space: bool = True

    def check(self, what: str, nbytes: float, change: str = "", mapped: float = 0.0) -> None:
        """Raise :class:`MemoryBudgetError` when ``what``'s estimated peak ``nbytes`` [B]
        exceeds the limit, or when what it adds and ``mapped`` [B] (address space mapped
        beyond the resident bytes, :func:`check_address_space`) pass the process's
        address-space limit, whatever the budget; ``change`` is the library's advice
        (``advice`` replaces it)."""
        advice = self.advice if self.advice is not None else change
        if nbytes > self.limit_bytes:
            raise MemoryBudgetError(
                f"{what} would need about {format_bytes(nbytes)}, above the memory budget of "
                f"{format_bytes(self.limit_bytes)} ({self.source})" + (f": {advice}" if advice
                                                                       else ""),
                nbytes, self.limit_bytes)
        if self.address_space:
            check_address_space(what, nbytes, mapped, advice)


def default_budget() -> MemoryBudget:
    """:data:`DEFAULT_FRACTION` of the memory available now."""
    return MemoryBudget(DEFAULT_FRACTION * available_memory(),
                        f"{DEFAULT_FRACTION:.0%} of the available memory; pass "
                        "memory=MemoryBudget(limit_bytes) to change it")


def budget_or_default(memory: MemoryBudget | None) -> MemoryBudget:
    """``memory``, or :func:`default_budget` when None."""
    if memory is None:
        return default_budget()
    if not isinstance(memory, MemoryBudget):
        raise RingsuiteError(f"memory must be a ringsuite.resources.memory.MemoryBudget, got "
                             f"{type(memory).__name__}")
    return memory
