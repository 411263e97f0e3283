"""Numbers and names as thesis1 writes them: the one formatting module of the text listing, the
output files and the app.

* :func:`fortran_e` — Fortran's E15.8 (``0.12345678E+03``), THESIS1's listing;
* :func:`eng` — engineering notation (``-176.558e+00``): a mantissa of 1 to 3 digits and a power
  of ten that is a multiple of 3, so that with the same decimals in every cell the points and
  the exponents of a right-aligned column line up (the app's matrices);
* :func:`format_number` — a float in a table, ``inf`` / ``-inf`` / ``-`` (NaN) spelled out;
* :func:`complex_text`, :func:`pole_text` — complex numbers, :mod:`thesis1.poles`'s (the only
  complex formatter);
* :func:`without_roundoff` — a matrix with its round-off (entries below ``ROUNDOFF`` times the
  largest of their row and of their column) shown as the zeros it stands for;
* :func:`matrix_cells`, :func:`fit_decimals` — one precision per matrix, zeros written ``0``;
* :func:`printable` — :func:`thesis1.printable.printable`, re-exported for the presenters: user
  text with control characters escaped, so that a name cannot start a line of its own in a
  listing (``RESULT: ok``).

Plain module: numpy only, no Textual; nothing here computes a result.
"""

from __future__ import annotations

import math
from decimal import ROUND_HALF_EVEN, Decimal
from typing import Sequence

import numpy as np

from ..numbers import complex_text, exact_text, pole_text
from ..printable import printable

__all__ = ["fortran_e", "eng", "format_number", "complex_text", "pole_text", "printable",
           "ROUNDOFF", "without_roundoff", "matrix_cells", "fit_decimals", "cell_width",
           "MAX_DECIMALS", "MIN_DECIMALS", "GAP", "matrix_literal", "LITERAL_STYLES"]

#: An entry smaller than this times the largest entry of its row and of its column is round-off:
#: shown as 0
#: (the JSON and the CSV keep every value as computed).
ROUNDOFF = 1e-12
#: The most and the fewest decimals a matrix gets in engineering notation.
MAX_DECIMALS = 5
MIN_DECIMALS = 2
#: Between two columns.
GAP = " "


def _digits(x: float, significant: int) -> tuple[str, int]:
    """The ``significant`` leading digits of |x| (correctly rounded) and the decimal exponent
    of the first one: ``_digits(123.456, 4) == ("1235", 2)``."""
    s = f"{abs(x):.{significant - 1}e}"
    mantissa, exp = s.split("e")
    return mantissa.replace(".", ""), int(exp)


def fortran_e(x: float, width: int = 15, digits: int = 8) -> str:
    """A number as Fortran's E15.8 writes it: ``0.12345678E+03``, right-aligned in ``width``.

    Correctly rounded at every magnitude, subnormals and 1.8e308 included; non-finite values
    are written ``inf``, ``-inf``, ``nan``.
    """
    x = float(x)
    if not math.isfinite(x):
        return f"{x!s:>{width}}"
    if x == 0.0:
        body = f"0.{'0' * digits}E+00"
    else:
        d, exp = _digits(x, digits)
        body = f"{'-' if x < 0 else ''}0.{d}E{exp + 1:+03d}"
    return f"{body:>{width}}"


def eng(x: float, decimals: int = 3) -> str:
    """``x`` in engineering notation: ``eng(-176.5578) == "-176.558e+00"``.

    The mantissa has 1 to 3 digits before the point and ``decimals`` after it, correctly
    rounded from the exact binary value (``eng(999.9996) == "1.000e+03"``); non-finite values
    are ``inf``, ``-inf``, ``nan``.
    """
    x = float(x)
    if not math.isfinite(x):
        return str(x)
    if x == 0.0:
        return f"{0.0:.{decimals}f}e+00"
    exact = Decimal(x)
    power = 3 * math.floor(exact.adjusted() / 3)
    quantum = Decimal(1).scaleb(-decimals)
    mantissa = exact.scaleb(-power).quantize(quantum, rounding=ROUND_HALF_EVEN)
    if abs(mantissa) >= 1000:              # rounding reached the next power of 1000
        power += 3
        mantissa = exact.scaleb(-power).quantize(quantum, rounding=ROUND_HALF_EVEN)
    return f"{mantissa:f}e{power:+03d}"


def format_number(v: float | None, spec: str = ".4g") -> str:
    """A float for a table: ``inf``, ``-inf`` and ``-`` (NaN or None) spelled out, else
    ``format(v, spec)``."""
    if v is None:
        return "-"
    v = float(v)
    if math.isnan(v):
        return "-"
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    return format(v, spec)


def without_roundoff(a: np.ndarray, tol: float = ROUNDOFF) -> np.ndarray:
    """A copy of the matrix ``a`` in which every entry smaller than ``tol`` times the largest
    finite entry of its row *and* of its column is 0 (and −0 is 0): round-off shown as the
    zero it stands for, never an entry that counts on its own row's or column's scale.

    ``T = 25·I`` computed as ``[[25, 0, -3.1e-14, 1.1e-17], …]`` reads ``[[25, 0, 0, 0], …]``;
    the structural 1 of ẋ = v in a rotor's A stays beside dampings of 1e16 s⁻¹ (its row is
    ``[0, 1, 0, 0]``).  A single row (or column) is judged against itself alone.
    """
    a = np.array(a, dtype=float, copy=True)
    finite = np.isfinite(a)
    if not finite.any():
        return a
    mag = np.where(finite, np.abs(a), 0.0)
    if mag.ndim != 2:
        scale = float(mag.max())
    else:
        rows = mag.max(axis=1, keepdims=True)
        cols = mag.max(axis=0, keepdims=True)
        if a.shape[0] == 1:
            scale = rows
        elif a.shape[1] == 1:
            scale = cols
        else:
            scale = np.minimum(rows, cols)
    small = finite & (np.abs(a) < tol * scale)
    a[small] = 0.0
    return a


def _zero_cell(decimals: int) -> str:
    """``0`` placed where the units digit of the column's other cells is."""
    return "0" + " " * ((decimals + 1 if decimals else 0) + 4)


def matrix_cells(a: np.ndarray, decimals: int, roundoff: bool = True) -> list[list[str]]:
    """The cells of ``a`` in engineering notation with ``decimals`` decimals; zeros are
    ``0``, aligned on the units digit of the others.  ``roundoff``: entries below
    :data:`ROUNDOFF` times the largest are zeros too (a matrix; not a trace's samples)."""
    a = np.atleast_2d(np.asarray(a, dtype=float))
    if roundoff:
        a = without_roundoff(a)
    zero = _zero_cell(decimals)
    return [[zero if v == 0.0 else eng(v, decimals) for v in row] for row in a]


def cell_width(cells: Sequence[Sequence[str]]) -> int:
    """The widest cell."""
    return max((len(c) for row in cells for c in row), default=0)


def fit_decimals(a: np.ndarray | Sequence[np.ndarray], max_width: int | None) -> int:
    """The most decimals (:data:`MIN_DECIMALS` … :data:`MAX_DECIMALS`) with which every column
    of ``a`` fits in ``max_width`` (3 when there is no limit).  ``a`` may be a list of
    matrices: then the precision that fits them all, so that one screen has one precision."""
    mats = [a] if isinstance(a, np.ndarray) else list(a)
    mats = [np.atleast_2d(np.asarray(m, dtype=float)) for m in mats]
    mats = [m for m in mats if m.size]
    if max_width is None or not mats:
        return 3
    for d in range(MAX_DECIMALS, MIN_DECIMALS - 1, -1):
        if all(m.shape[1] * (cell_width(matrix_cells(m, d)) + len(GAP)) - len(GAP) <= max_width
               for m in mats):
            return d
    return MIN_DECIMALS


#: The languages :func:`matrix_literal` writes.
LITERAL_STYLES = ("numpy", "matlab")


#: How each language spells what is not a finite number.
_NON_FINITE = {"numpy": {"nan": "np.nan", "inf": "np.inf", "-inf": "-np.inf"},
               "matlab": {"nan": "NaN", "inf": "Inf", "-inf": "-Inf"}}


def _literal_number(v: float, style: str) -> str:
    if np.isfinite(v):
        return exact_text(v, point=True)    # reads back as the same double, a float literal
    return _NON_FINITE[style]["nan" if np.isnan(v) else ("inf" if v > 0 else "-inf")]


def matrix_literal(a: np.ndarray, style: str = "numpy", name: str | None = None) -> str:
    """``a`` as source text that reads back exactly (every entry in its shortest round-trip
    form, nothing rounded): ``np.array([[…], […]])`` for NumPy, ``[… ; …]`` for MATLAB/Octave;
    ``name = `` before it when given (and ``;`` after it for MATLAB)."""
    if style not in LITERAL_STYLES:
        raise ValueError(f"style must be one of {', '.join(LITERAL_STYLES)}, got {style!r}")
    m = np.atleast_2d(np.asarray(a, dtype=float))
    if style == "numpy":
        rows = ", ".join("[" + ", ".join(_literal_number(v, style) for v in row) + "]"
                         for row in m)
        text = f"np.array([{rows}])"
        return f"{name} = {text}" if name else text
    rows = "; ".join(" ".join(_literal_number(v, style) for v in row) for row in m)
    return f"{name} = [{rows}];" if name else f"[{rows}]"
