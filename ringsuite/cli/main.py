"""The ``ringsuite`` command line: a thin shell over the library API.

Each sub-command lives in ``ringsuite/cli/<name>.py`` and exposes
``add_parser(subparsers)``, which registers the sub-command and sets
``func(args) -> int`` as its handler. A :class:`~ringsuite.errors.RingsuiteError`
raised by a handler is printed as ``error: ...`` with exit status 2.
"""

from __future__ import annotations

import importlib
import os
import sys

from ringsuite import __version__
from ringsuite.cli.parser import Parser
from ringsuite.errors import RingsuiteError

# One BLAS thread per process, unless the user says otherwise: studies run their cases
# in a process pool on every core, and OpenBLAS threads on top of that oversubscribe the
# CPUs (studies/convergence.toml on the shared 2-core machine: 130 s with the default
# threads, 17 s with one). Must run before numpy is first imported (the
# imports above do not import it; the command modules do).
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")


def _one_malloc_arena() -> None:
    """Every thread of the process allocates from the C library's main arena
    (glibc's ``mallopt(M_ARENA_MAX, 1)``), unless ``MALLOC_ARENA_MAX`` is set.

    The CLI computes in a worker thread (:mod:`ringsuite.cli.interrupt`), and rslab
    factorises in threads of its own; glibc gives each such thread an arena of its own,
    whose freed blocks stay mapped from one solve to the next, so a rung of ``fea
    --tol`` peaked on top of the rungs below's leftovers (the rectangle's peak 264 ->
    238 MB, the L's 1 755 -> 1 718 MB; docs/solid_fea.md, "The process around the
    solve"). A no-op where the C library has no ``mallopt``.
    """
    if "MALLOC_ARENA_MAX" in os.environ:
        return
    import ctypes

    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):
        return
    mallopt(-8, 1)  # M_ARENA_MAX (glibc's malloc.h)


_one_malloc_arena()  # before any thread is started (an arena is bound at a thread's first
#                      allocation)

#: Sub-command modules, in the order ``ringsuite --help`` lists them.
COMMAND_MODULES: list[str] = [
    "section", "free_shape", "modes", "fea", "compare", "sweep", "bore", "analyse", "study",
    "reproduce", "report", "kinds", "materials",
]


def _command(module: str) -> str:
    """The command's name of a command module (``free_shape`` → ``free-shape``)."""
    return module.replace("_", "-")


def _summary(name: str) -> str:
    """The first line of a command module's docstring, read without importing it (the
    command modules import numpy, scipy and the models; ``--help`` and ``--version``
    must not wait for them)."""
    import ast
    import importlib.util

    spec = importlib.util.find_spec(f"ringsuite.cli.{name}")
    with open(spec.origin, encoding="utf-8") as f:
        doc = ast.get_docstring(ast.parse(f.read())) or ""
    line = doc.strip().splitlines()[0] if doc.strip() else ""
    return line.split(":", 1)[1].strip().rstrip(".") if line.startswith("``") else line


def build_parser(argv: list[str] | None = None) -> Parser:
    """Return the top-level argument parser.

    Only the command named in ``argv`` (if any) is imported and registers its options;
    the others are listed by their summaries, so ``--help`` and ``--version`` start fast.
    The summaries (each read by parsing its module's source) are read only when the
    top-level help can be printed: no command named, or ``-h``/``--help`` before it.
    ``argv`` None registers every command in full.
    """
    parser = Parser(   # negative numbers are values; usage errors are one error line
        prog="ringsuite",
        description="Elastodynamics of piston compression rings (SI units throughout).",
    )
    parser.add_argument("--version", action="version", version=f"ringsuite {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    names = {_command(n) for n in COMMAND_MODULES}
    wanted = names if argv is None else set(argv) & names
    chosen = next((a for a in (argv or []) if not a.startswith("-")), None)
    listing = chosen is None or bool({"-h", "--help"} & set(argv[:argv.index(chosen)]))
    for name in COMMAND_MODULES:
        cmd = _command(name)
        if argv is None or cmd == chosen or (chosen is None and cmd in wanted):
            importlib.import_module(f"ringsuite.cli.{name}").add_parser(sub)
        elif listing:
            sub.add_parser(cmd, help=_summary(name), add_help=False)
        else:
            sub.add_parser(cmd, add_help=False)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; return the process exit status."""
    values = sys.modules.get("ringsuite.cli.values")
    if values is not None:        # a new run warns anew (tests call main in one process)
        values.WARNED.clear()
    try:
        if argv is None:   # run as a program: it owns the process, and computes in children
            from ringsuite.cli.interrupt import run_in_child_processes

            run_in_child_processes()   # (Ctrl-C within 2 s, whatever holds the GIL there)
        argv = sys.argv[1:] if argv is None else list(argv)
        parser = build_parser(argv)
        args = parser.parse_args(argv)
        if not getattr(args, "func", None):
            parser.print_help()
            return 1
        status = int(args.func(args) or 0)
        sys.stdout.flush()      # a closed pipe shows here, not at interpreter exit
        return status
    except RingsuiteError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # the reader went away (`ringsuite modes ... | head -1`): stop quietly, as a
        # SIGPIPE'd Unix tool does; stdout goes to /dev/null so the exit flush is silent
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 128 + 13
    except KeyboardInterrupt:
        print("error: interrupted (Ctrl-C)", file=sys.stderr)
        from ringsuite.cli.interrupt import ABANDONED

        if any(t.is_alive() for t in ABANDONED):   # a solve still in its C call: do not
            sys.stderr.flush()                     # wait for it at interpreter exit
            sys.stdout.flush()
            os._exit(130)
        return 130
    except MemoryError as exc:
        # an allocation the estimates missed (or a limit below them, ulimit -v): one line,
        # never NumPy's traceback; nothing was written (outputs are written after the work)
        detail = f" ({exc})" if str(exc) else ""
        print(f"error: out of memory{detail}: this run needs more than the machine or the "
              "process limit gives; ask for less (fewer --nodes or --modes, a coarser --mesh, "
              "a shorter --duration or lower --rate)", file=sys.stderr)
        return 2
    except FileNotFoundError as exc:
        print(f"error: {exc.filename}: {exc.strerror or 'file not found'}", file=sys.stderr)
        return 2
    except (IsADirectoryError, NotADirectoryError, PermissionError) as exc:
        print(f"error: {exc.filename}: {exc.strerror}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
