"""The one error type of bad input, and what every message of it shares: the "did you mean"
hint, values described and shortened, control characters escaped.

A :class:`ModelError` is one line whatever the file holds: every part of it (the message, the
model's name, the field, the path) passes through :func:`thesis1.printable.printable`, so a key
``"k\\nthesis1: forged line"`` is shown as ``k\\nthesis1: forged line`` and cannot forge a
second line of stderr; a value the file wrote is shown by :func:`describe`, cut to
:data:`SHORTEN_AT` characters by :func:`shorten`.
"""

from __future__ import annotations

import difflib
from typing import Any, Sequence

from ..printable import printable

__all__ = ["ModelError", "did_you_mean", "nearest", "describe", "shorten", "SHORTEN_AT",
           "SHORTEN_KEEP"]

#: Values longer than this many characters are shortened in messages ...
SHORTEN_AT = 80
#: ... to their first this many characters and "…".
SHORTEN_KEEP = 60


class ModelError(ValueError):
    """Bad input: one line naming where it is (file, model, field) and what is wrong.

    ``message`` is kept with its control characters escaped; ``path``, ``model`` and ``field``
    as given (a program may look them up) and escaped, the model's name shortened, when the
    error is shown (``str``).  A field made of a key the file wrote is shortened where it is
    made (a path in ``--out DIR`` is not).
    """

    def __init__(self, message: str, *, path: str | None = None, model: str | None = None,
                 field: str | None = None, line: int | None = None):
        self.message = printable(message)
        self.path = path
        self.model = model
        self.field = field
        self.line = line
        super().__init__(str(self))

    def located(self, path: str | None) -> "ModelError":
        """The same error, with the file filled in."""
        return ModelError(self.message, path=path, model=self.model, field=self.field,
                          line=self.line)

    def __str__(self) -> str:
        parts = []
        if self.path:
            path = printable(self.path)
            parts.append(path if self.line is None else f"{path}:{self.line}")
        elif self.line is not None:
            parts.append(f"line {self.line}")
        if self.model is not None:
            parts.append(f"model {shorten(repr(self.model))}" if not self.model.startswith("#")
                         else f"model {printable(self.model)}")
        if self.field:
            parts.append(printable(self.field))
        parts.append(self.message)
        return ": ".join(parts)


def shorten(text: str, limit: int = SHORTEN_AT, keep: int = SHORTEN_KEEP) -> str:
    """``text`` when it has at most ``limit`` characters, else its first ``keep`` and "…".

    >>> shorten("x" * 81)[-3:], len(shorten("x" * 81))
    ('xx…', 61)
    """
    return text if len(text) <= limit else text[:keep] + "…"


def describe(value: Any) -> str:
    """A value from a file as a message shows it: ``the string 'abc'``, ``true (a boolean)``,
    ``a list``, ``a table``, ``an integer of 400 digits``, else its ``repr`` — shortened
    (:func:`shorten`) and escaped."""
    if isinstance(value, str):
        return f"the string {shorten(repr(value))}"
    if isinstance(value, bool):
        return f"{str(value).lower()} (a boolean)"
    if isinstance(value, (list, tuple)):
        return "a list" if value else "an empty list"
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, int) and abs(value) > 10 ** 20:
        return f"an integer of {_digits(value)} digits"
    return shorten(printable(repr(value)))


def _digits(value: int) -> int:
    """The number of decimal digits of ``value`` (no str(): CPython refuses beyond 4300)."""
    v = abs(value)
    d = max(1, int(v.bit_length() * 0.30102999566398120))     # log10(2): d or d + 1
    return d + 1 if v >= 10 ** d else d


def nearest(name: str, choices: Sequence[str], cutoff: float = 0.6) -> str | None:
    """The one of ``choices`` that ``name`` most likely meant, or None when none is near.

    A choice equal to ``name`` but for case (``ROBUST`` → ``robust``) or for ``-``/``_``
    wins; else the closest by :func:`difflib.get_close_matches` (ratio ≥ ``cutoff``), compared
    in lower case.
    """
    choices = [str(c) for c in choices]
    key = str(name).casefold().replace("-", "_")
    for c in choices:
        if c.casefold().replace("-", "_") == key:
            return c
    folded = {c.casefold(): c for c in reversed(choices)}
    close = difflib.get_close_matches(key, list(folded), n=1, cutoff=cutoff)
    return folded[close[0]] if close else None


def did_you_mean(name: str, choices: Sequence[str], cutoff: float = 0.6) -> str:
    """" (did you mean 'x'?)" for the :func:`nearest` of ``choices``, or "" when none is near.

    >>> did_you_mean("nmae", ["name", "description"]), did_you_mean("ROBUST", ["robust"])
    (" (did you mean 'name'?)", " (did you mean 'robust'?)")
    """
    close = nearest(name, choices, cutoff)
    return f" (did you mean {close!r}?)" if close is not None and close != name else ""
