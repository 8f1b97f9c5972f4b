"""The ``ringsuite`` argument parser and the checked number types of its options.

Light on purpose (argparse and the error type only): ``ringsuite --help`` imports it
before any model.

:class:`Parser` makes two choices once, for every command:

- A value that starts with a minus sign and a digit is a value, never an option:
  ``--gap -1mm`` and ``--radius -44.5mm`` reach the real check (``gap must be
  positive``) instead of argparse's "expected one argument" (no ringsuite option
  starts with a digit, so nothing is lost).
- An empty value (``--material=``, ``--out ""``) is refused: some options would
  otherwise fall back to their default silently.
- A usage error (an unknown option, a missing one, a value of the wrong type) is one
  :class:`~ringsuite.errors.RingsuiteError`, which the CLI prints as one ``error:`` line
  with exit status 2, as every other bad input.

The types (:func:`positive_int`, :func:`fraction`, ...) are passed as ``type=`` and
refuse a value by naming the option (argparse adds ``argument --tol:``).
"""

from __future__ import annotations

import argparse
import math
import re
from collections.abc import Callable

from ringsuite.errors import RingsuiteError

#: A command-line word that is a (negative) number, possibly with units: ``-1``, ``-1mm``,
#: ``-.5``, ``-1e3Hz``.
NEGATIVE_NUMBER = re.compile(r"^-\.?\d")


#: Actions that may be given more than once (each occurrence adds, or ends the parse).
_REPEATABLE = (argparse._AppendAction, argparse._AppendConstAction, argparse._CountAction,
               argparse._ExtendAction, argparse._HelpAction, argparse._VersionAction,
               argparse._SubParsersAction)

_ONCE_CLASSES: dict[type, type] = {}


def _once(cls: type) -> type:
    """The subclass of action class ``cls`` that refuses a second, different occurrence
    (``--units mm --units cm``, ``--shear --no-shear``): argparse keeps the last one and
    drops the first silently. The same words twice are harmless and accepted."""
    if cls not in _ONCE_CLASSES:
        def __call__(self, parser, namespace, values, option_string=None):
            given = (option_string, values)
            first = parser._given.setdefault(self.dest, given)
            if first != given:
                def words(g):
                    vals = g[1] if isinstance(g[1], list) else [] if g[1] is None else [g[1]]
                    return " ".join([g[0] or self.dest, *map(str, vals)])
                parser.error(f"argument {'/'.join(self.option_strings) or self.dest}: given "
                             f"twice ({words(first)}, then {words(given)}): give it once")
            cls.__call__(self, parser, namespace, values, option_string)

        _ONCE_CLASSES[cls] = type(f"Once{cls.__name__}", (cls,), {"__call__": __call__})
    return _ONCE_CLASSES[cls]


class Parser(argparse.ArgumentParser):
    """``argparse.ArgumentParser`` with negative numbers as values, an option given twice
    with different values refused, and usage errors as :class:`RingsuiteError`
    (sub-parsers inherit the class)."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_NUMBER
        self._given: dict[str, tuple] = {}

    def parse_known_args(self, args=None, namespace=None):
        """Parse, refusing an option given twice with different values (:func:`_once`),
        then refuse an empty value (``--material=``, ``--out ""``): no option of
        ringsuite means anything by an empty word, and some would fall back to their
        default silently."""
        for action in self._actions:
            if action.option_strings and not isinstance(action, _REPEATABLE) \
                    and type(action) not in _ONCE_CLASSES.values():
                action.__class__ = _once(type(action))
        self._given = {}
        try:
            namespace, extras = super().parse_known_args(args, namespace)
        except RingsuiteError as exc:
            self._refuse_unknown_first(args, str(exc))
            raise
        for action in self._actions:
            value = getattr(namespace, action.dest, None)
            words = value if isinstance(value, (list, tuple)) else [value]
            if action.default != "" and any(isinstance(w, str) and not w.strip()
                                            for w in words):
                name = "/".join(action.option_strings) or action.dest
                self.error(f"argument {name}: an empty value" + (
                    " (give one, or leave the option out)" if action.option_strings else ""))
        return namespace, extras

    def parse_args(self, args=None, namespace=None):
        """Parse; words no option takes are refused by the command they were given to
        (``'ringsuite compare --help' lists the options``), with the nearest option's name
        when one is close (``--radius-ise``: did you mean --radius-is?)."""
        namespace, extras = self.parse_known_args(args, namespace)
        if extras:
            parser = self._command_parser(namespace)
            parser.error(f"unrecognized arguments: {' '.join(extras)}"
                         + parser._nearest_options(extras))
        return namespace

    def _refuse_unknown_first(self, args, error: str) -> None:
        """An option this command does not have is said first, then the usage ``error``
        it caused: ``modes --rect 3mm 1mm ...`` was told only "one of the arguments
        --section --props is required" (``--rect`` is fea's). A word is unknown when it
        starts no option's name (a prefix is argparse's to judge); its values follow it."""
        if args is None or any(isinstance(a, argparse._SubParsersAction)
                               for a in self._actions):
            return
        known = [o for a in self._actions for o in a.option_strings]
        words = [str(w) for w in args]
        for i, word in enumerate(words):
            name = word.split("=", 1)[0]
            if word.startswith("--") and word != "--" and not any(
                    o.startswith(name) for o in known):
                values = []
                for w in words[i + 1:]:
                    if w.startswith("-") and not NEGATIVE_NUMBER.match(w):
                        break
                    values.append(w)
                extras = [word, *values]
                then = error.split(f" ('{self.prog} --help'", 1)[0]
                self.error(f"unrecognized arguments: {' '.join(extras)}"
                           + self._nearest_options(extras) + f"; and {then}")

    def _command_parser(self, namespace) -> Parser:
        """The (sub-)parser of the command ``namespace`` was parsed for (self at the
        top)."""
        for action in self._actions:
            if isinstance(action, argparse._SubParsersAction):
                chosen = action.choices.get(getattr(namespace, action.dest, None) or "")
                if isinstance(chosen, Parser):
                    return chosen._command_parser(namespace)
        return self

    def _nearest_options(self, extras: list[str]) -> str:
        """`` (did you mean --x?)`` for the first unknown ``--word`` close to an option of
        this parser (difflib ratio >= 0.88: ``--jsn`` -> ``--json``, not ``--nodes`` ->
        ``--modes``, a different option), else empty."""
        import difflib

        known = [o for a in self._actions for o in a.option_strings if o.startswith("--")]
        for word in extras:
            if word.startswith("--"):
                near = difflib.get_close_matches(word.split("=", 1)[0], known, n=1, cutoff=0.88)
                if near:
                    return f" (did you mean {near[0]}?)"
        return ""

    def error(self, message: str):
        """Raise the usage error as one :class:`RingsuiteError` naming the command."""
        raise RingsuiteError(f"{message} ('{self.prog} --help' lists the options)")


def _number(text: str, kind: type) -> float | int:
    if "_" in text or not text.isascii():   # Python reads 1_00 as 100 and "１２" as 12;
        what = "an integer" if kind is int else "a number"   # the units parser refuses them
        raise argparse.ArgumentTypeError(f"expected {what} in plain digits (no '_', no "
                                         f"non-ASCII digits), got {text!r}")
    try:
        value = kind(text)
    except ValueError:
        what = "an integer" if kind is int else "a number"
        raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return value


def int_at_least(low: int) -> Callable[[str], int]:
    """``type=`` of an integer option ≥ ``low``."""
    def read(text: str) -> int:
        value = _number(text, int)
        if value < low:
            want = "a positive integer" if low == 1 else f"an integer >= {low}"
            raise argparse.ArgumentTypeError(f"must be {want}, got {text!r}")
        return value
    read.__name__ = f"integer >= {low}"
    return read


#: ``type=`` of a positive integer option (counts: modes, nodes, jobs, DOF).
positive_int = int_at_least(1)


def fraction(text: str) -> float:
    """``type=`` of a relative tolerance: a number in (0, 1)."""
    value = _number(text, float)
    if not 0.0 < value < 1.0:
        raise argparse.ArgumentTypeError(
            f"a relative tolerance must lie in (0, 1), e.g. 1e-4, got {text!r}")
    return value


def positive_float(text: str) -> float:
    """``type=`` of a positive finite number."""
    value = _number(text, float)
    if not value > 0.0:
        raise argparse.ArgumentTypeError(f"must be positive, got {text!r}")
    return value


def non_negative_float(text: str) -> float:
    """``type=`` of a finite number ≥ 0."""
    value = _number(text, float)
    if value < 0.0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {text!r}")
    return value


def poisson_ratio(text: str) -> float:
    """``type=`` of Poisson's ratio of an isotropic solid, in (-1, 0.5)."""
    value = _number(text, float)
    if not -1.0 < value < 0.5:
        raise argparse.ArgumentTypeError(
            f"Poisson's ratio of an isotropic solid lies in (-1, 0.5), got {text!r}")
    return value
