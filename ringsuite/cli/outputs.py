"""Every file a command writes, checked before computing and written after printing.

The one rule of every output option (``--out``, ``--vtu``, ``--stl``, ``--ccx``, the
study ``--out`` folder; ``--plot`` is :mod:`ringsuite.cli.plots`, which uses the same
folder check):

1. Before any computing, :func:`output_file` (or :func:`output_folder`) checks the
   path: not an existing folder, its folder exists and takes a file (a probe that
   really writes, right for root and read-only mounts alike), an existing file is
   writable, and its extension is one of the format's. A bad path is one
   :class:`~ringsuite.errors.RingsuiteError` naming the option and the path.
2. After computing, the command prints its table or JSON first, then writes through
   :meth:`Outputs.write`; a write that still fails (disk full, the folder removed
   meanwhile) is reported by :meth:`Outputs.finish` as one ``error:`` line naming the
   option and the user's path (never a temporary file), exit status 1: the numbers
   were printed, an output could not be written.
"""

from __future__ import annotations

import os
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path

from ringsuite.errors import RingsuiteError

#: Exit status of a command whose numbers were printed but an output failed.
OUTPUT_FAILED = 1

#: Extensions of files, which a new output folder's name does not end in (``study --out
#: res.h5`` made a folder res.h5 holding res.h5/<study>.h5).
FILE_EXTENSIONS = ("h5", "hdf5", "hdf", "csv", "json", "toml", "md", "txt", "png", "pdf",
                   "svg", "vtu", "stl", "inp", "bdf")


def write_refusal(folder: Path) -> str | None:
    """Why no file can be written in the existing folder ``folder`` (None: one can).

    A probe that really writes: a temporary file created in ``folder`` and removed at
    once. Permission bits (``os.access``) answer for the user, not for the filesystem:
    root passes them everywhere, and a folder of ``/proc`` or ``/sys`` or a read-only
    mount takes no file whatever its bits (``--out /proc/x.h5`` solved, then failed).
    """
    try:
        fd, name = tempfile.mkstemp(prefix=".ringsuite-write-check-", dir=folder)
    except OSError as exc:
        return exc.strerror or str(exc)
    os.close(fd)
    os.unlink(name)
    return None


def check_folder_writable(folder: Path, option: str, text: str) -> None:
    """Refuse a missing, non-folder or unwritable ``folder`` of ``option``'s ``text``
    (unwritable: :func:`write_refusal`, a real write)."""
    if not folder.exists():
        raise RingsuiteError(f"{option} {text}: folder {folder} does not exist (create it "
                             "first)")
    if not folder.is_dir():
        raise RingsuiteError(f"{option} {text}: {folder} is not a folder")
    reason = write_refusal(folder)
    if reason is not None:
        raise RingsuiteError(f"{option} {text}: folder {folder} is not writable ({reason}); "
                             "give a path in a folder you can write")


def output_file(text: str | None, option: str, extensions: tuple[str, ...],
                what: str, replaces: Callable[[Path], str | None] | None = None) -> Path | None:
    """The checked path of an output file option (None when not given).

    Parameters
    ----------
    text : str or None
        The option's value.
    option : str
        The option's name, for the message (``"--vtu"``).
    extensions : tuple of str
        Extensions of the format, lower case without the dot (``("h5", "hdf5")``).
    what : str
        The format, for the message (``"VTK unstructured grid"``).
    replaces : callable, optional
        For an existing file: why it must not be written over (None: it may), e.g. an
        HDF5 file that is not one of the command's stores (a measured record).
    """
    if text is None:
        return None
    path = Path(text)
    if not text or text.endswith(("/", "\\")) or path.is_dir():
        raise RingsuiteError(f"{option} {text}: is a folder, expected the {what} file to "
                             f"write (e.g. out.{extensions[0]})")
    ext = path.suffix.lstrip(".").lower()
    if ext not in extensions:
        raise RingsuiteError(f"{option} {text}: expected a file ending in "
                             + " or ".join(f".{e}" for e in extensions) + f" ({what})"
                             + (f", not .{ext}" if ext else ""))
    check_folder_writable(path.parent, option, text)
    if path.exists() and not os.access(path, os.W_OK):
        raise RingsuiteError(f"{option} {text}: the existing file is not writable")
    why = replaces(path) if replaces is not None and path.exists() else None
    if why is not None:
        raise RingsuiteError(f"{option} {text}: the existing file is {why}: it would be "
                             "written over; give another name (or remove it first)")
    return path


def output_folder(text: str, option: str = "--out") -> Path:
    """The checked output folder of ``option``: an existing writable folder, or a new one
    whose nearest existing parent folder is writable (it is created when written)."""
    path = Path(text)
    if path.exists():
        if not path.is_dir():
            raise RingsuiteError(f"{option} {text}: is an existing file, not a folder")
        check_folder_writable(path, option, text)
        return path
    if path.suffix.lstrip(".").lower() in FILE_EXTENSIONS:
        raise RingsuiteError(f"{option} {text}: names the folder the stores go into (as "
                             f"{text}/<study>.h5), not a file: give a folder name, e.g. "
                             f"{path.with_suffix('')}")
    parent = path.absolute().parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise RingsuiteError(f"{option} {text}: {parent} is a file, not a folder")
    reason = write_refusal(parent)
    if reason is not None:
        raise RingsuiteError(f"{option} {text}: cannot create it, folder {parent} is not "
                             f"writable ({reason}); give a folder you can write")
    return path


class Outputs:
    """The output files of one command run: written after the results were printed."""

    def __init__(self) -> None:
        self.written: list[str] = []
        self.failed: list[str] = []

    def write(self, option: str, path: Path | None, writer: Callable[[Path], object]) -> None:
        """Call ``writer(path)`` (nothing when ``path`` is None); a failure is recorded
        under the user's ``path``, not raised. A string ``writer`` returns is added to
        the ``wrote PATH`` line on stderr."""
        if path is None:
            return
        try:
            note = writer(path)
        except (OSError, RingsuiteError) as exc:
            reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else exc
            self.failed.append(f"{option} {path}: {reason}")
            return
        self.written.append(str(path))
        print(f"wrote {path}" + (f" {note}" if isinstance(note, str) else ""), file=sys.stderr)

    def finish(self, status: int = 0) -> int:
        """The exit status: ``status``, or :data:`OUTPUT_FAILED` with one ``error:`` line
        naming every output that could not be written."""
        if not self.failed:
            return status
        print("error: could not write " + "; ".join(self.failed), file=sys.stderr)
        return OUTPUT_FAILED
