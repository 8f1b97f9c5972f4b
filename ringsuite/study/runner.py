"""Run a study: hash every case, reuse what is stored, compute the rest in parallel.

Flow of :func:`run_study`:

1. parse the study file (:mod:`ringsuite.study.file`) into cases and take the
   output folder's lock (:class:`ringsuite.study.lock.FolderLock`): a second
   run on the same folder stops with an error naming the holder;
2. hash each case: SHA-256 of (kind, the kind's ``version``, normalised inputs
   as canonical JSON, the code version of the kind's module and everything it
   imports from ringsuite — :func:`ringsuite.study.code_version.code_version`);
3. reuse every case whose hash is found, complete, in ``<out>/<name>.h5``, in
   the checkpoint parts ``<out>/<name>.partial/part-*.h5`` or in another
   study's store in ``<out>`` (unless ``force``; only the stores' attributes
   are scanned and only matching cases read); cases of one run with identical
   hashes are computed once;
4. compute the others through an executor, showing progress on stderr; every
   ``checkpoint_seconds`` (and on failure or Ctrl-C) the cases finished since
   the last checkpoint are written as a new part (each part an atomic store of
   its own, so a checkpoint costs what it adds, and a run killed with SIGKILL
   keeps every part written before), so a re-run resumes; the previous
   ``<name>.h5`` stays untouched until the study is complete;
5. write ``<name>.h5`` atomically (:func:`ringsuite.study.store.write_store`) and
   remove the checkpoint. With nothing to compute and nothing changed, the
   store is left as it is.

Only this process writes HDF5: workers return their :class:`CaseResult` to it
(see ``docs/studies.md``, "One writer").

Executors
---------
``executor`` may be any :class:`concurrent.futures.Executor`
(``ThreadPoolExecutor``, ``ProcessPoolExecutor``, ...) or any object with a
compatible ``submit(fn, *args) -> future`` whose futures have ``done()``,
``result()`` and ``cancel()``: ``client.get_executor()`` of a
``dask.distributed.Client`` qualifies, and :func:`ringsuite.study.executors.open_executor`
makes one. Case functions are submitted by reference (module-level
functions), so they must be importable on the workers. The runner never shuts
down an executor it was given, but cancels its outstanding futures when the
run stops early (Ctrl-C, an exception). By default it creates a
``ProcessPoolExecutor`` with ``min(jobs or os.cpu_count(), n_cases)`` workers,
or runs serially in-process when that is 1.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import hashlib
import json
import os
import shutil
import sys
import time
from collections.abc import Iterator, Mapping
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from ringsuite.errors import RingsuiteError, checked_call
from ringsuite.reproducibility import perturb
from ringsuite.study.case_result import CaseResult, Table
from ringsuite.study.code_version import code_version
from ringsuite.study.file import REPORT_EVERY, CaseSpec, StudySpec, load_study, resolve_case
from ringsuite.study.lock import FolderLock
from ringsuite.study.pools import owned_pool, process_pool
from ringsuite.study.progress import QUIET_ENV, Progress, phase_bars
from ringsuite.study.registry import Param, get_case_kind, register_case_kind
from ringsuite.study.store import (
    StoredCase,
    StoreIndex,
    StudyHeader,
    not_a_store,
    read_cases,
    read_index,
    write_store,
)

__all__ = ["CaseResult", "Param", "RunSummary", "Table", "case_hash", "checkpoint_dir",
           "checkpoint_parts", "owned_pool", "process_pool", "register_case_kind", "run_study",
           "store_path"]


@dataclass(frozen=True)
class RunSummary:
    """What :func:`run_study` did.

    Attributes
    ----------
    study : str
        Study name.
    store : Path
        The store file.
    computed : tuple of str
        Ids of the cases computed in this run.
    reused : tuple of str
        Ids of the cases taken from a previous store or checkpoint.
    resumed : tuple of str
        Those of ``reused`` that came from the checkpoint of an unfinished run.
    written : bool
        False when nothing changed and the store was left as it was.
    elapsed_s : float
        Wall time of the run [s].
    """

    study: str
    store: Path
    computed: tuple[str, ...]
    reused: tuple[str, ...]
    written: bool
    elapsed_s: float
    resumed: tuple[str, ...] = ()


#: A Ctrl-C with at least this many finished cases not yet checkpointed says, before it
#: writes them, that it keeps them (measured 22 ms a case, docs/resources.md: from 100 on,
#: seconds); fewer are written at once and the command's one note says where.
KEEP_LINE_CASES = 100

#: Values :func:`_canonical` returns as they are (checked first: the common case).
_PLAIN = (float, int, str, bool, type(None))


def _canonical(value: Any) -> Any:
    if type(value) in _PLAIN:
        return value
    if isinstance(value, Mapping):
        return {str(k): _canonical(value[k]) for k in sorted(value)}
    if isinstance(value, (list, tuple)):
        return [_canonical(v) for v in value]
    if hasattr(value, "item"):
        return value.item()
    return value


def case_hash(kind: str, params: Mapping[str, Any], code: str | None = None,
              kind_version: str = "") -> str:
    """Content hash (SHA-256 hex) deciding whether a stored case can be reused.

    Parameters
    ----------
    kind : str
        Case kind.
    params : Mapping
        Normalised inputs (floats are hashed by their exact ``repr``).
    code : str, optional
        Code version; default :func:`ringsuite.study.code_version.code_version`.
    kind_version : str
        The kind's own version string.
    """
    payload = {"kind": kind, "kind_version": kind_version, "inputs": _canonical(params),
               "code": code_version() if code is None else code}
    text = json.dumps(payload, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def store_path(out_dir: str | Path, study_name: str) -> Path:
    """``<out_dir>/<study_name>.h5``."""
    return Path(out_dir) / f"{study_name}.h5"


def checkpoint_dir(out_dir: str | Path, study_name: str) -> Path:
    """``<out_dir>/<study_name>.partial/``: the checkpoint parts of an unfinished run."""
    return Path(out_dir) / f"{study_name}.partial"


def checkpoint_parts(out_dir: str | Path, study_name: str) -> list[Path]:
    """The checkpoint part files (``part-0001.h5``, ...) of a study, in order."""
    return sorted(checkpoint_dir(out_dir, study_name).glob("part-*.h5"))


def _execute(func: Any, params: dict) -> tuple[CaseResult, float]:
    t0 = time.perf_counter()
    result = func(perturb.perturb_params(params))  # the identity unless RINGSUITE_PERTURB
    if not isinstance(result, CaseResult):
        raise RingsuiteError(f"case function {getattr(func, '__name__', func)!r} returned "
                             f"{type(result).__name__}, not a CaseResult")
    return result, time.perf_counter() - t0


def _find_reusable(paths: list[Path], wanted: set[str], log: Any
                   ) -> tuple[dict[str, StoredCase], list[StoreIndex | None],
                              dict[str, Path]]:
    """Stored cases whose input hash is in ``wanted``, looked up in ``paths`` in order.

    Only the indexes (attributes) of the stores are scanned; only matching
    cases are read. Returns the matches, each path's index (None when the
    file is missing or invalid; invalid files get a warning on ``log``) and
    the file each match came from.
    """
    found: dict[str, StoredCase] = {}
    source: dict[str, Path] = {}
    indexes: list[StoreIndex | None] = []
    for p in paths:
        if not p.exists():
            indexes.append(None)
            continue
        try:
            index = read_index(p)
        except RingsuiteError as exc:
            print(f"warning: ignoring unreadable store {p}: {str(exc)[:200]}", file=log)
            indexes.append(None)
            continue
        indexes.append(index)
        ids = {}
        for cid, h in index.cases:
            if h in wanted and h not in found and h not in ids.values():
                ids[cid] = h
        for cid, case in read_cases(p, ids).items():
            found[ids[cid]] = case
            source[ids[cid]] = p
    return found, indexes, source


def _resolve_refs(case: CaseSpec, path: str, out_dir: Path) -> CaseSpec:
    """Read the referenced values of ``case`` from the stores in ``out_dir``."""
    values = {}
    for key, ref in case.refs.items():
        where = f"{path}:{ref.line}: parameter {key!r} refers to {ref.study}/{ref.case}/" \
                f"{ref.output}"
        store = store_path(out_dir, ref.study)
        if not store.exists():
            raise RingsuiteError(f"{where}, but {store} does not exist: run study "
                                 f"{ref.study!r} first")
        index = read_index(store)
        if ref.case not in dict(index.cases):
            raise RingsuiteError(f"{where}, but {store} has no case {ref.case!r} (cases: "
                                 f"{', '.join(c for c, _ in index.cases)})")
        stored = read_cases(store, [ref.case])[ref.case]
        if ref.output in stored.result.attrs:
            value, unit = stored.result.attrs[ref.output]
        elif ref.output in stored.inputs:
            value, unit = stored.inputs[ref.output], stored.input_units[ref.output]
        else:
            raise RingsuiteError(f"{where}, but that case has no scalar output or input "
                                 f"{ref.output!r} (outputs: "
                                 f"{', '.join(stored.result.attrs) or 'none'})")
        if unit != case.units[key]:
            raise RingsuiteError(f"{where}, whose unit {unit!r} is not the parameter's "
                                 f"unit {case.units[key]!r}")
        values[key] = value
    return resolve_case(case, values, path)


def _header(spec: StudySpec) -> StudyHeader:
    return StudyHeader(name=spec.name, kinds=spec.kinds, description=spec.description,
                       outputs=spec.outputs, renderer=spec.renderer, order=spec.order,
                       study_file=spec.path, study_text=spec.text, study_sha256=spec.sha256)


def _unchanged(old: StoreIndex | None, header: StudyHeader, cases: list[StoredCase]) -> bool:
    if old is None:
        return False
    return old.header == header and list(old.cases) == [(c.case_id, c.input_hash)
                                                        for c in cases]


@checked_call
def run_study(study: StudySpec | str | Path, out_dir: str | Path = "results", *,
              executor: Any = None, jobs: int | None = None, force: bool = False,
              progress: bool = True, checkpoint_seconds: float = 5.0,
              share: bool = True, stream: Any = None) -> RunSummary:
    """Run (or resume) a study and write its store ``<out_dir>/<name>.h5``.

    Parameters
    ----------
    study : StudySpec or path
        A parsed study or the path of its TOML file.
    out_dir : str or Path
        Directory of the stores; locked for the run (:class:`FolderLock`).
    executor : concurrent.futures.Executor or duck-typed equivalent, optional
        Runs the cases (see the module docstring); not shut down by the runner
        (its outstanding futures are cancelled on an exception or Ctrl-C).
    jobs : int, optional
        Worker processes of the default executor (default ``os.cpu_count()``);
        1 runs serially in-process. Ignored when ``executor`` is given.
    force : bool
        Recompute every case even if a stored result matches.
    progress : bool
        Show a progress bar on stderr.
    checkpoint_seconds : float
        Minimum interval between checkpoint writes while cases finish [s].
    share : bool
        Also reuse identical cases (same input hash) found in the other
        stores of ``out_dir``, e.g. a case two studies have in common.
    stream : callable, optional
        Where the serial loop (one job, no executor) computes its cases:
        ``stream(gen, todo)`` returns the items of the generator ``gen(todo)``, computed
        elsewhere, as they are made (:func:`ringsuite.cli.interrupt.interruptible_stream`,
        the command line's: a child process a Ctrl-C stops at once, also inside a C call;
        the finished cases are still checkpointed here). Default: this thread.

    Returns
    -------
    RunSummary

    Raises
    ------
    RingsuiteError
        For a bad study file, when another run holds ``out_dir``, or when
        cases failed (the finished ones are checkpointed; the message names
        the failed cases). An unexpected exception inside a case function is
        re-raised as it is; so is KeyboardInterrupt, after the outstanding
        cases are cancelled and the finished ones checkpointed.
    """
    t_start = time.perf_counter()
    if jobs is not None and (isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1):
        raise RingsuiteError(f"jobs must be a positive integer, got {jobs!r}")
    label = study.name if isinstance(study, StudySpec) else Path(study).stem
    # the phases before the first case (a grid of 90,000 cases: 1.8 s CPU expanding, 0.8 s
    # hashing, the kinds' imports) each get a line with an ETA on stderr
    with phase_bars(label, quiet=not progress) as phases:
        if not isinstance(study, StudySpec):
            phases("reading the study file (importing the case kinds)", 0.0)
        spec = study if isinstance(study, StudySpec) else load_study(study, phases)
        return _locked_run(spec, out_dir, executor, jobs, force, progress,
                           checkpoint_seconds, share, t_start, phases, stream)


def _locked_run(spec: StudySpec, out_dir: str | Path, executor: Any, jobs: int | None,
                force: bool, progress: bool, checkpoint_seconds: float, share: bool,
                t_start: float, phases: Any, stream: Any) -> RunSummary:
    """:func:`run_study` after the study is read: the folder locked, quiet set for the
    cases' own bars."""
    quiet_before = os.environ.get(QUIET_ENV)
    os.environ[QUIET_ENV] = "0" if progress else "1"   # long cases' own bars (workers too)
    try:
        with FolderLock(out_dir):
            return _run(spec, Path(out_dir), executor, jobs, force, progress,
                        checkpoint_seconds, share, t_start, phases, stream)
    finally:
        if quiet_before is None:
            os.environ.pop(QUIET_ENV, None)
        else:
            os.environ[QUIET_ENV] = quiet_before


def _case_hashes(spec: StudySpec, progress: Any = None
                 ) -> tuple[dict[str, str], dict[str, str]]:
    """Each case's cache key and the code version of its kind's module, by case id;
    ``progress(fraction)`` told the share hashed."""
    hashes: dict[str, str] = {}
    codes: dict[str, str] = {}
    eps = perturb.amplitude()  # a perturbed run never reuses an unperturbed case, nor back
    for n, c in enumerate(spec.cases):
        if progress is not None and n % REPORT_EVERY == 0:
            progress(n / len(spec.cases))
        kind = get_case_kind(c.kind)
        codes[c.case_id] = code_version(getattr(kind.func, "__module__", None) or "")
        hashes[c.case_id] = case_hash(c.kind, c.params, codes[c.case_id],
                                      kind.version + (f"+perturbed {eps!r}" if eps else ""))
    return hashes, codes


def _memory_error(exc: BaseException) -> BaseException:
    """A case that asked for more memory than there is, or whose worker the system killed:
    the project's error, naming the allocation (a case's sizes are its own parameters, not
    estimated here)."""
    if isinstance(exc, MemoryError):
        return RingsuiteError(f"out of memory ({exc}): lower the case's size parameters "
                              "(grid points n, modes, record length, mesh)")
    if isinstance(exc, BrokenProcessPool):   # a worker killed (the OOM killer)
        return RingsuiteError("its worker process died while computing it (killed by the "
                              "system, most often for lack of memory: `dmesg` says); run "
                              "again with --jobs 1 or lower the case's size parameters")
    return exc


def _raise_failures(name: str, failures: list[tuple[str, BaseException]],
                    partial: Path) -> None:
    """Re-raise a case's unexpected exception as it is; the project's errors as one line
    naming every failed case (and where the finished ones are kept)."""
    failures = [(cid, _memory_error(exc)) for cid, exc in failures]
    for _, exc in failures:
        if not isinstance(exc, RingsuiteError):
            raise exc
    names = "; ".join(f"{cid}: {exc}" for cid, exc in failures)
    kept = (f"; finished cases are checkpointed in {partial}" if Path(partial).exists()
            else "")
    raise RingsuiteError(f"study {name!r}: {len(failures)} case(s) failed ({names}){kept}")


def _reuse(spec: StudySpec, hashes: dict[str, str], stores: list[Path], force: bool,
           phases: Any, log) -> tuple[dict[str, StoredCase], list[CaseSpec], Any, dict]:
    """The cases whose results ``stores`` (the study's own store first, then its checkpoint
    parts and, shared, the folder's other stores) already hold by cache key, as this
    study's cases, and the cases left to compute; the own store's index (None with
    ``force``: nothing is reused) and where each reused key was found."""
    old_index = None
    reusable: dict[str, StoredCase] = {}
    source: dict[str, Path] = {}
    if not force:
        phases(f"looking up {len(stores)} store(s) for results to reuse", 0.0)
        reusable, indexes, source = _find_reusable(stores, set(hashes.values()), log)
        old_index = indexes[0]
    done: dict[str, StoredCase] = {}
    todo: list[CaseSpec] = []
    for c in spec.cases:
        old = reusable.get(hashes[c.case_id])
        if old is None:
            todo.append(c)
        else:
            done[c.case_id] = StoredCase(c.case_id, c.kind, old.input_hash, old.code_version,
                                         dict(c.params), dict(c.units), old.result,
                                         old.elapsed_s)
    return done, todo, old_index, source


def _run(spec: StudySpec, out_dir: Path, executor: Any, jobs: int | None, force: bool,
         progress: bool, checkpoint_seconds: float, share: bool, t_start: float,
         phases: Any, stream: Any) -> RunSummary:
    path = store_path(out_dir, spec.name)
    foreign = not_a_store(path) if path.exists() else None
    if foreign is not None:      # (it warned, then wrote the store over the user's file)
        raise RingsuiteError(f"{path}: the existing file is {foreign}: the study's store "
                             "would be written over it; move it or give another --out")
    partial = checkpoint_dir(out_dir, spec.name)
    parts = checkpoint_parts(out_dir, spec.name)
    header = _header(spec)
    log = sys.stderr

    if any(c.refs for c in spec.cases):
        spec = replace(spec, cases=tuple(_resolve_refs(c, spec.path, out_dir)
                                         if c.refs else c for c in spec.cases))
    hashes, codes = _case_hashes(spec, phases.part(f"hashing {len(spec.cases):,} cache keys"))
    stores = [path, *parts]
    if share:
        stores += [p for p in sorted(out_dir.glob("*.h5")) if p != path]
    done, todo, old_index, source = _reuse(spec, hashes, stores, force, phases, log)
    reused = tuple(done)
    resumed = tuple(cid for cid in reused if source[hashes[cid]] in parts)
    if todo:   # the case bar draws its first line when a case ends: say that they run
        phases(f"computing {len(todo)} of {len(spec.cases)} case(s) (a line as each ends)",
               0.0)
    phases.close()   # the case bar follows
    bar = Progress(len(spec.cases), label=spec.name, stream=log, enabled=progress)
    if reused:
        bar.update(len(reused), note=f"({len(reused)} reused)")

    def ordered() -> list[StoredCase]:
        return [done[c.case_id] for c in spec.cases if c.case_id in done]

    computed: list[str] = []
    unsaved: list[StoredCase] = []     # computed, not yet in a checkpoint part
    failures: list[tuple[str, BaseException]] = []
    last_checkpoint = time.perf_counter()
    next_part = 1 + max((int(p.stem.split("-")[1]) for p in parts), default=0)

    def checkpoint() -> None:
        nonlocal last_checkpoint, next_part
        if unsaved:
            write_store(partial / f"part-{next_part:04d}.h5", header, unsaved)
            next_part += 1
            unsaved.clear()
        last_checkpoint = time.perf_counter()

    groups: dict[str, list[CaseSpec]] = {}        # identical cases are computed once
    for c in todo:
        groups.setdefault(hashes[c.case_id], []).append(c)
    todo = [g[0] for g in groups.values()]

    def record(c: CaseSpec, result: CaseResult, elapsed: float) -> None:
        for d in groups[hashes[c.case_id]]:
            if d.case_id in done:
                continue
            done[d.case_id] = StoredCase(d.case_id, d.kind, hashes[d.case_id],
                                         codes[d.case_id], dict(d.params), dict(d.units),
                                         result, elapsed)
            unsaved.append(done[d.case_id])
            computed.append(d.case_id)
            bar.update(1, note=d.case_id)
        if time.perf_counter() - last_checkpoint >= checkpoint_seconds and len(done) < len(
                spec.cases):
            checkpoint()

    pool: Any = contextlib.nullcontext(executor)
    if todo and executor is None:
        n_workers = min(jobs or os.cpu_count() or 1, len(todo))
        if n_workers > 1:
            pool = owned_pool(n_workers)
    try:
        with pool as executor, bar.keep_alive():   # (a line while long cases run)
            if todo and executor is None:
                _run_serial(todo, stream, record, failures)
            elif todo:
                _run_futures(executor, todo, record, failures)
    except BaseException as exc:
        if isinstance(exc, KeyboardInterrupt) and len(unsaved) >= KEEP_LINE_CASES:
            # writing thousands of small cases takes a while: say so (docs/resources.md)
            bar.close()
            print(f"{spec.name}: interrupted: keeping the {len(unsaved)} case(s) finished "
                  f"since the last checkpoint in {partial} (Ctrl-C again drops them) ...",
                  file=log, flush=True)
        checkpoint()
        raise
    finally:
        bar.close()

    if failures:
        checkpoint()
        _raise_failures(spec.name, failures, partial)

    cases = ordered()
    written = True
    if not computed and _unchanged(old_index, header, cases):
        written = False
    else:
        write_store(path, header, cases)
    if partial.exists():
        shutil.rmtree(partial, ignore_errors=True)
    computed_ids = tuple(c.case_id for c in spec.cases if c.case_id in set(computed))
    return RunSummary(spec.name, path, computed_ids, reused, written,
                      time.perf_counter() - t_start, resumed)


def _serial(todo: list[CaseSpec]) -> Iterator[tuple[str, Any]]:
    """Each case of ``todo`` computed in turn: ``(case id, (result, elapsed))``, or
    ``(case id, exception)`` for a case that failed."""
    for c in todo:
        try:
            yield c.case_id, _execute(get_case_kind(c.kind).func, dict(c.params))
        except Exception as exc:
            yield c.case_id, exc


def _run_serial(todo: list[CaseSpec], stream: Any, record: Any, failures: list) -> None:
    """The serial loop: the cases of :func:`_serial`, computed in this thread or where
    ``stream(_serial, todo)`` computes them, recorded as each arrives."""
    by_id = {c.case_id: c for c in todo}
    items = _serial(todo) if stream is None else stream(_serial, todo)
    try:
        for cid, outcome in items:
            if isinstance(outcome, BaseException):
                failures.append((cid, outcome))
            else:
                record(by_id[cid], *outcome)
    finally:
        items.close()   # (stopped early: the stream's computation ends)


def _run_futures(executor: Any, todo: list[CaseSpec], record: Any, failures: list) -> None:
    """Every case of ``todo`` submitted to ``executor``, recorded as each ends; on an
    exception or Ctrl-C the outstanding ones are cancelled."""
    futures: dict[Any, CaseSpec] = {}
    try:
        for c in todo:
            futures[executor.submit(_execute, get_case_kind(c.kind).func, dict(c.params))] = c
        _collect(futures, record, failures)
    except BaseException:
        _cancel(futures, record)
        raise


def _cancel(futures: dict, record: Any) -> None:
    """Cancel the outstanding futures; record those that finished meanwhile (best effort)."""
    for f in futures:
        if not f.done() and hasattr(f, "cancel"):
            f.cancel()
    for f, c in futures.items():
        if f.done() and not f.cancelled():
            try:
                result, elapsed = f.result()
            except BaseException:           # failed or interrupted: nothing to keep
                continue
            record(c, result, elapsed)


def _collect(futures: dict, record: Any, failures: list) -> None:
    """Wait for the futures (concurrent.futures or duck-typed), recording each as it ends."""
    pending = set(futures)
    native = all(isinstance(f, cf.Future) for f in pending)
    while pending:
        if native:
            finished, pending = cf.wait(pending, return_when=cf.FIRST_COMPLETED)
        else:
            finished = {f for f in pending if f.done()}
            pending -= finished
            if not finished:
                time.sleep(0.02)
                continue
        for f in sorted(finished, key=lambda f: futures[f].case_id):
            c = futures[f]
            try:
                result, elapsed = f.result()
            except Exception as exc:
                failures.append((c.case_id, exc))
                continue
            record(c, result, elapsed)
