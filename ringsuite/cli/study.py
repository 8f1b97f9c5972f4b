"""``ringsuite study FILE.toml``: run (or resume) one study into its HDF5 store."""

from __future__ import annotations

import json

from ringsuite.study.runner import run_study


def add_parser(subparsers) -> None:
    """Register ``study``."""
    p = subparsers.add_parser(
        "study", help="run one study file into results/<name>.h5",
        description="Run a declarative study (TOML); cases whose inputs and code are "
                    "unchanged are reused from the store, the rest run in parallel.")
    p.add_argument("file", help="study file, e.g. studies/euler_check.toml")
    add_run_options(p)
    p.set_defaults(func=run)


def add_run_options(p) -> None:
    """Options shared by ``study`` and ``reproduce``."""
    p.add_argument("--out", default="results", help="directory of the stores (default results/)")
    p.add_argument("--jobs", type=int, default=None,
                   help="worker processes (default: all cores; 1 = serial)")
    p.add_argument("--force", action="store_true", help="recompute every case")
    p.add_argument("--quiet", action="store_true", help="no progress bar on stderr")
    p.add_argument("--json", action="store_true", help="print a JSON summary on stdout")


def summary_dict(s) -> dict:
    """A :class:`ringsuite.study.runner.RunSummary` as a JSON-ready dict."""
    return {"study": s.study, "store": str(s.store), "computed": list(s.computed),
            "reused": list(s.reused), "written": s.written, "elapsed_s": s.elapsed_s}


def summary_line(s) -> str:
    """One human line about a run."""
    state = "wrote" if s.written else "unchanged"
    return (f"{state} {s.store}: {len(s.computed) + len(s.reused)} cases "
            f"({len(s.computed)} computed, {len(s.reused)} reused) in {s.elapsed_s:.1f} s")


def run(args) -> int:
    """Handler of ``ringsuite study``."""
    s = run_study(args.file, args.out, jobs=args.jobs, force=args.force,
                  progress=not args.quiet)
    print(json.dumps(summary_dict(s)) if args.json else summary_line(s))
    return 0
