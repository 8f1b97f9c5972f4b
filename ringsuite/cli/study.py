"""``ringsuite study FILE.toml``: run (or resume) one study into its HDF5 store."""

from __future__ import annotations

import json
import os
import sys

from ringsuite.cli.interrupt import interruptible_stream
from ringsuite.cli.outputs import output_folder
from ringsuite.cli.parser import non_negative_float, positive_int
from ringsuite.errors import RingsuiteError
from ringsuite.study.executors import EXECUTORS, open_executor
from ringsuite.study.file import tomllib
from ringsuite.study.runner import checkpoint_dir, checkpoint_parts, run_study

#: Where ``ringsuite study`` writes by default: a folder of its own in the current folder,
#: not the tracked ``results/`` (only ``ringsuite reproduce`` writes there).
DEFAULT_OUT = "study-results"


def add_parser(subparsers) -> None:
    """Register ``study``."""
    p = subparsers.add_parser(
        "study", help=f"run one study file into {DEFAULT_OUT}/<name>.h5",
        description="Run a declarative study (TOML); cases whose inputs and code are "
                    "unchanged are reused from the store, the rest run in parallel. The "
                    "tracked results/ holds only what `ringsuite reproduce` writes.")
    p.add_argument("file", help="study file, e.g. studies/euler_check.toml")
    add_run_options(p, DEFAULT_OUT)
    p.set_defaults(func=run)


def add_run_options(p, out: str) -> None:
    """Options shared by ``study`` and ``reproduce`` (``out``: the default ``--out``)."""
    p.add_argument("--out", default=out, help=f"directory of the stores (default {out}/)")
    p.add_argument("--jobs", type=positive_int, default=None,
                   help="worker processes (default: all cores; 1 = serial)")
    p.add_argument("--force", action="store_true", help="recompute every case")
    p.add_argument("--quiet", action="store_true", help="no progress bar on stderr")
    p.add_argument("--json", action="store_true", help="print a JSON summary on stdout")
    p.add_argument("--checkpoint-seconds", type=non_negative_float, default=5.0, metavar="S",
                   help="write finished cases to the checkpoint at most every S seconds "
                        "(default 5)")
    p.add_argument("--executor", choices=EXECUTORS, default="process",
                   help="where cases run: a local process pool (default) or dask")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="dask scheduler of an existing cluster (default with --executor dask: "
                        "a LocalCluster of --jobs workers on this machine)")


def summary_dict(s) -> dict:
    """A :class:`ringsuite.study.runner.RunSummary` as a JSON-ready dict."""
    return {"study": s.study, "store": str(s.store), "computed": list(s.computed),
            "reused": list(s.reused), "resumed": list(s.resumed), "written": s.written,
            "elapsed_s": s.elapsed_s}


def summary_line(s) -> str:
    """One human line about a run."""
    state = "wrote" if s.written else "unchanged"
    resumed = f", {len(s.resumed)} of them from an unfinished run's checkpoint" \
        if s.resumed else ""
    return (f"{state} {s.store}: {len(s.computed) + len(s.reused)} cases "
            f"({len(s.computed)} computed, {len(s.reused)} reused{resumed}) "
            f"in {s.elapsed_s:.1f} s")


def interrupted_note(out: str, study_file: str) -> str:
    """What a Ctrl-C kept, and how to resume (the study's name read from its ``[study]``
    table alone: expanding a large grid again would delay the exit by seconds)."""
    try:
        with open(study_file, "rb") as f:
            name = str(tomllib.load(f)["study"]["name"])
    except Exception:   # the note must not fail
        return (f"interrupted: finished cases are kept in {out}/<study>.partial; run the "
                "same command again to compute only the rest")
    if not checkpoint_parts(out, name):
        return "interrupted: no finished case was kept; run the same command again"
    return (f"interrupted: the finished cases are kept in {checkpoint_dir(out, name)}; run "
            "the same command again to compute only the rest")


def check_jobs(args) -> None:
    """``--jobs N`` workers, each a process of about ``BASE_BYTES`` (the interpreter,
    NumPy, SciPy, the library), checked against the memory budget before any starts (a
    dask LocalCluster of 1000 workers started with no estimate)."""
    from ringsuite.cli import budget

    if args.jobs is not None and args.jobs > 1:   # (the default budget: no --max-memory
        budget.check(args, f"{args.jobs} worker processes",   # here, the cases size their
                     args.jobs * budget.BASE_BYTES, "fewer --jobs")  # own steps)


def run(args) -> int:
    """Handler of ``ringsuite study``."""
    output_folder(args.out)   # checked before any computing
    check_jobs(args)
    fresh = not os.path.exists(args.out)
    try:
        with open_executor(args.executor, jobs=args.jobs, scheduler=args.scheduler) as ex:
            s = run_study(args.file, args.out, executor=ex, jobs=args.jobs, force=args.force,
                          progress=not args.quiet, checkpoint_seconds=args.checkpoint_seconds,
                          stream=interruptible_stream)
    except KeyboardInterrupt:
        print(interrupted_note(args.out, args.file), file=sys.stderr)
        return 130
    except RingsuiteError:
        # every case failed: the folder this run made holds nothing (it was left empty)
        if fresh and os.path.isdir(args.out) and not os.listdir(args.out):
            os.rmdir(args.out)
        raise
    print(json.dumps(summary_dict(s)) if args.json else summary_line(s))
    return 0
