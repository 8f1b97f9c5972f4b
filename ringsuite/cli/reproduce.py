"""``ringsuite reproduce``: run the paper set of studies, then write REPORT.md."""

from __future__ import annotations

import contextlib
import json
import os
import sys
from pathlib import Path

from ringsuite.cli.interrupt import interruptible_stream
from ringsuite.cli.outputs import output_folder
from ringsuite.cli.study import (
    add_run_options,
    check_jobs,
    interrupted_note,
    summary_dict,
    summary_line,
)
from ringsuite.errors import RingsuiteError, read_text
from ringsuite.report.writer import provenance_lines, write_report
from ringsuite.study.executors import open_executor
from ringsuite.study.file import tomllib
from ringsuite.study.lock import FolderLock
from ringsuite.study.runner import owned_pool, run_study

#: Where the paper set is listed.
PAPER_SET = Path("studies") / "paper.toml"


def paper_studies(path: str | Path = PAPER_SET) -> list[Path]:
    """The study files listed in ``[reproduce] studies`` of ``path`` (relative to it)."""
    path = Path(path)
    if not path.exists() and path == PAPER_SET:
        raise RingsuiteError(f"{path}: no such file here ({Path.cwd()}): 'ringsuite "
                             "reproduce' runs the paper set of a ringsuite checkout; run it in "
                             "the checkout's root folder, or give --paper FILE")
    try:
        data = tomllib.loads(read_text(path, "study list"))
    except tomllib.TOMLDecodeError as exc:
        raise RingsuiteError(f"{path}: TOML syntax error: {exc}") from None
    studies = data.get("reproduce", {}).get("studies")
    if not (isinstance(studies, list) and studies and all(isinstance(s, str) for s in studies)):
        raise RingsuiteError(f"{path}: needs [reproduce] studies = [\"file.toml\", ...]")
    files = [path.parent / s for s in studies]
    missing = [str(f) for f in files if not f.is_file()]
    if missing:         # before the first study runs, not after the others
        raise RingsuiteError(f"{path}: [reproduce] studies names {', '.join(missing)}: no "
                             "such file (the names are relative to the list's folder)")
    return files


def add_parser(subparsers) -> None:
    """Register ``reproduce``."""
    p = subparsers.add_parser(
        "reproduce", help="run the paper's studies and write results/REPORT.md",
        description="Run every study listed in studies/paper.toml (reusing unchanged "
                    "cases), then render REPORT.md and figures.")
    add_run_options(p, "results")
    p.add_argument("--paper", default=str(PAPER_SET),
                   help="list of studies (default studies/paper.toml)")
    p.set_defaults(func=run)


def run(args) -> int:
    """Handler of ``ringsuite reproduce``."""
    files = paper_studies(args.paper)
    output_folder(args.out)   # checked before any computing
    check_jobs(args)
    jobs = args.jobs or os.cpu_count() or 1
    summaries = []
    current = files[0]
    try:
        with contextlib.ExitStack() as stack:
            stack.enter_context(FolderLock(args.out))   # one run on the folder for the set
            executor = stack.enter_context(open_executor(args.executor, jobs=jobs,
                                                         scheduler=args.scheduler))
            if executor is None and jobs > 1:   # (a Ctrl-C kills its workers: owned_pool)
                executor = stack.enter_context(owned_pool(jobs))
            for current in files:
                s = run_study(current, args.out, executor=executor, jobs=jobs,
                              force=args.force, progress=not args.quiet,
                              checkpoint_seconds=args.checkpoint_seconds,
                              stream=interruptible_stream)
                summaries.append(s)
                if not args.json:
                    print(summary_line(s))
    except KeyboardInterrupt:   # the studies before are written, this one's cases kept
        print(interrupted_note(args.out, str(current)), file=sys.stderr)
        return 130
    report = write_report(args.out)
    for line in provenance_lines(args.out):
        print(line, file=sys.stderr)
    if args.json:
        print(json.dumps({"studies": [summary_dict(s) for s in summaries],
                          "report": str(report)}))
    else:
        print(f"wrote {report}")
    return 0
