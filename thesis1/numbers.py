"""Numbers as text, two ways: exact (reads back as the same double) and for display (rounded).

The bottom of thesis1's import graph, plain Python (no numpy), so the schema, the app's menu
and the command line can use it without loading anything numeric.

* Exact — what is written into a models file, put on an edit line or copied:
  :func:`exact_text` (a real number), :func:`exact_complex_text` (a pole, ``-1.1+0.5j``),
  :func:`exact_pole_text` (a pole list).  Each is the shortest text from which Python's
  ``float`` / ``complex`` (and so :func:`thesis1.model.parse_pole`) give back the same bits:
  the digits of ``repr``, which are the fewest that round-trip.
* Display — what a listing or a message shows: :func:`display_text`, :func:`complex_text`,
  :func:`pole_text`, ``digits`` significant digits (6 by default), not meant to read back.
"""

from __future__ import annotations

from typing import Iterable

__all__ = ["exact_text", "exact_complex_text", "exact_pole_text", "display_text",
           "complex_text", "pole_text", "measure_text"]


def exact_text(x: float, *, point: bool = False) -> str:
    """The shortest text that reads back as exactly ``x``: Python's ``repr`` of the double.

    Without ``point`` a whole number loses its ``.0`` (``5e5`` → ``500000``, a valid TOML or
    Python number either way); with it, ``500000.0`` stays a float literal for NumPy/MATLAB.
    Signed zero, infinities and NaN are written ``-0``, ``inf``, ``-inf``, ``nan``.

    >>> exact_text(0.1 + 0.2), exact_text(-2.5e-07), exact_text(5e5), exact_text(1e16)
    ('0.30000000000000004', '-2.5e-07', '500000', '1e+16')
    """
    s = repr(float(x))
    return s[:-2] if not point and s.endswith(".0") else s


def exact_complex_text(z: complex) -> str:
    """A complex number in Python's complex syntax, exact: ``-1.1+0.5j`` (never
    ``-1.1000000000000001+0.5j``); the real part alone when Im z = 0.

    >>> exact_complex_text(complex(-1.1, 0.5)), exact_complex_text(complex(2, -0.0))
    ('-1.1+0.5j', '2')
    """
    z = complex(z)
    if z.imag == 0:
        return exact_text(z.real)
    im = exact_text(z.imag)
    return f"{exact_text(z.real)}{'' if im.startswith('-') else '+'}{im}j"


def exact_pole_text(poles: Iterable[complex]) -> str:
    """A pole list in exact text, comma separated: ``-1+0.5j, -1-0.5j, -1.25, -1.5``."""
    return ", ".join(exact_complex_text(p) for p in poles)


def display_text(x: float, digits: int = 6) -> str:
    """``x`` rounded to ``digits`` significant digits (``%g``): ``0.000126``, ``5e+05``."""
    return f"{float(x):.{digits}g}"


def complex_text(z: complex, digits: int = 6) -> str:
    """z for display: ``-1.5`` when real, ``-1+0.5j`` otherwise (``digits`` significant)."""
    z = complex(z)
    if z.imag == 0:
        return display_text(z.real, digits)
    return f"{z.real:.{digits}g}{z.imag:+.{digits}g}j"


def pole_text(poles: Iterable[complex], digits: int = 6) -> str:
    """A pole list for display, comma separated (``digits`` significant)."""
    return ", ".join(complex_text(p, digits) for p in poles)


def measure_text(v: float | None, unit: str = "", percent: bool = False) -> str:
    """One step or decay measure as a table cell shows it: ``-`` when it is not defined (None
    or NaN), ``not settled`` for inf, a percentage or four significant digits and the unit."""
    if v is None or v != v:
        return "-"
    if v in (float("inf"), float("-inf")):
        return "not settled"
    if percent:
        return f"{100 * v:.3g} %"
    return f"{v:.4g}" + (f" {unit}" if unit else "")
