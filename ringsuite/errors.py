"""The one exception type users see for bad input.

Every check of user input raises :class:`RingsuiteError` (a ``ValueError``) with a
message naming the problem, so the CLI can print it without a traceback.
"""


class RingsuiteError(ValueError):
    """Bad input or an impossible request, with a message naming the problem."""


def refuse_directory(path, what: str = "file") -> None:
    """Refuse ``path`` when it is a directory, naming it as the user wrote it (``.``
    too) and what was expected; before any reader looks at its extension (a folder
    ``adir`` or ``.`` was told "unknown section file type ''")."""
    import os

    name = os.fspath(path)
    if os.path.isdir(name):
        raise RingsuiteError(f"{name}: is a directory, expected a {what}")


def checked_call(fn):
    """``fn`` with each call checked against its signature first: a missing, extra or
    misspelt argument is a :class:`RingsuiteError` naming the function, the argument and
    the nearest known name (``did you mean 'radius_is'?``), as every other bad argument a
    user gives, not Python's ``TypeError``. For the functions a user calls from Python
    (the front door's, and the rooms' it re-exports; a class's ``__init__`` after the class,
    ``Bore.__init__ = checked_call(Bore.__init__)``)."""
    import difflib
    import functools
    import inspect

    sig = inspect.signature(fn)
    name = fn.__qualname__.removesuffix(".__init__")     # a class: its name

    @functools.wraps(fn)
    def call(*args, **kwargs):
        try:
            sig.bind(*args, **kwargs)
        except TypeError as exc:
            lower = {p.lower(): p for p in sig.parameters}
            near = [difflib.get_close_matches(k.lower(), list(lower), n=1) for k in kwargs
                    if k not in sig.parameters]
            hint = next((f"; did you mean {lower[m[0]]!r}?" for m in near if m), "")
            raise RingsuiteError(f"{name}: {exc}{hint}") from None
        return fn(*args, **kwargs)

    return call


def read_text(path, what: str = "file") -> str:
    """The text of a user's file, or a :class:`RingsuiteError` naming it.

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    what : str
        What the file is for the message (``"section file"``, ``"study file"``).

    Raises
    ------
    FileNotFoundError
        If ``path`` does not exist (the callers' documented contract).
    RingsuiteError
        If ``path`` is a directory, cannot be read, is not UTF-8 text (a binary file) or
        is empty (blank).
    """
    import os

    name = os.fspath(path)
    refuse_directory(name, what)
    try:
        with open(name, encoding="utf-8-sig") as f:
            text = f.read()
    except FileNotFoundError:
        raise
    except UnicodeDecodeError as exc:
        raise RingsuiteError(f"{name}: not a text {what} (byte 0x{exc.object[exc.start]:02x} at "
                             f"offset {exc.start} is not UTF-8; binary file?)") from None
    except OSError as exc:
        raise RingsuiteError(f"{name}: cannot read the {what} ({exc.strerror or exc})") from None
    if not text.strip():      # every reader would say something stranger ("no units")
        raise RingsuiteError(f"{name}: is empty, expected a {what}")
    return text
