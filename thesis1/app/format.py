"""How the app writes a stage's results: engineering notation, aligned matrices, the tables.

Engineering notation writes a number as a mantissa of 1 to 3 digits before the point and a
power of ten that is a multiple of 3 (``-176.558e+00``, ``499.784e+03``, ``5.868e+00``).  With
the same number of decimals in every cell and the cells right-aligned, the points and the
exponents of a column line up, whatever the sizes of the entries — which a rotor's matrices need
(their entries run from 1e-6 to 1e5).  The number of decimals follows the width available: a
wider terminal shows more digits, a narrow one splits a wide matrix into column blocks.

Plain module: no Textual import; nothing here computes a result, it formats the stages' ones.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from ..report import format_number as _num

__all__ = ["eng", "matrix_lines", "fit_decimals", "eigenvalue_lines", "mode_lines",
           "crate_lines", "coefficient_lines", "trace_lines", "complex_text", "MAX_DECIMALS",
           "MIN_DECIMALS"]

MAX_DECIMALS = 5
MIN_DECIMALS = 2
GAP = " "


def eng(x: float, decimals: int = 3) -> str:
    """``x`` in engineering notation: ``eng(-176.5578) == "-176.558e+00"``."""
    x = float(x)
    if not math.isfinite(x):
        return str(x)
    if x == 0.0:
        return f"{0.0:.{decimals}f}e+00"
    exp = 3 * math.floor(math.log10(abs(x)) / 3)
    mant = x / 10.0 ** exp
    if abs(float(f"{mant:.{decimals}f}")) >= 1000.0:   # rounding reached the next power
        exp += 3
        mant /= 1000.0
    elif abs(mant) < 1.0:                               # log10 rounding below the power
        exp -= 3
        mant *= 1000.0
    return f"{mant:.{decimals}f}e{exp:+03d}"


def _cells(a: np.ndarray, decimals: int) -> list[list[str]]:
    return [[eng(v, decimals) for v in row] for row in a]


def _width(cells: list[list[str]]) -> int:
    return max((len(c) for row in cells for c in row), default=0)


def fit_decimals(a: np.ndarray, max_width: int | None) -> int:
    """The most decimals (MIN…MAX) with which all columns of ``a`` fit in ``max_width``."""
    a = np.atleast_2d(np.asarray(a, dtype=float))
    if max_width is None:
        return 3
    for d in range(MAX_DECIMALS, MIN_DECIMALS - 1, -1):
        w = _width(_cells(a, d))
        if a.shape[1] * (w + len(GAP)) - len(GAP) <= max_width:
            return d
    return MIN_DECIMALS


def matrix_lines(a: np.ndarray, max_width: int | None = None,
                 decimals: int | None = None) -> list[str]:
    """The matrix ``a`` as aligned lines in engineering notation, fitted to ``max_width``.

    When even :data:`MIN_DECIMALS` decimals do not fit every column, the matrix is printed in
    blocks of columns, each headed "columns i–j".
    """
    a = np.atleast_2d(np.asarray(a, dtype=float))
    if a.size == 0:
        return [" (empty)"]
    d = fit_decimals(a, max_width) if decimals is None else decimals
    cells = _cells(a, d)
    w = _width(cells)
    per_block = a.shape[1]
    if max_width is not None:
        per_block = max(1, min(a.shape[1], (max_width + len(GAP)) // (w + len(GAP))))
    lines: list[str] = []
    for start in range(0, a.shape[1], per_block):
        stop = min(a.shape[1], start + per_block)
        if per_block < a.shape[1]:
            lines.append(f"columns {start + 1}–{stop}" if stop > start + 1
                         else f"column {start + 1}")
        for row in cells:
            lines.append(GAP.join(c.rjust(w) for c in row[start:stop]))
    return lines


def complex_text(z: complex, digits: int = 6) -> str:
    z = complex(z)
    if z.imag == 0:
        return f"{z.real:.{digits}g}"
    return f"{z.real:.{digits}g}{z.imag:+.{digits}g}j"


def eigenvalue_lines(values: Sequence[complex]) -> list[str]:
    """THESIS1's eigenvalue table: number, real part, imaginary part."""
    values = [complex(v) for v in values]
    if not values:
        return [" (none)"]
    re = [f"{v.real:.6f}" for v in values]
    im = [f"{v.imag:.6f}" for v in values]
    wr = max(max(map(len, re)), 2)
    wi = max(max(map(len, im)), 2)
    lines = [f" {'NO':>3}  {'RE':>{wr}}  {'IM':>{wi}}"]
    for i, (r, m) in enumerate(zip(re, im), 1):
        lines.append(f" {i:>3}  {r:>{wr}}  {m:>{wi}}")
    return lines


def mode_lines(modes) -> list[str]:
    """The mode table of EIGEN: eigenvalue, ωn, ζ, 2 % settling time, direction (§4.1.1)."""
    rows = [(complex_text(m.eigenvalue, 4), _num(m.natural_frequency), _num(m.damping_ratio, ".3g"),
             _num(m.settling_time), m.direction) for m in modes]
    head = ("eigenvalue", "ωn rad/s", "ζ", "ts 2% s", "dir")
    widths = [max(len(head[i]), *(len(r[i]) for r in rows)) if rows else len(head[i])
              for i in range(5)]
    fmt = "{:>{w0}} {:>{w1}} {:>{w2}} {:>{w3}} {:<{w4}}"
    kw = {f"w{i}": w for i, w in enumerate(widths)}
    return [fmt.format(*head, **kw).rstrip()] + [fmt.format(*r, **kw).rstrip() for r in rows]


def crate_lines(crate) -> list[str]:
    """The crate of COM (eq. 2.53): which vectors A^j b_i the search took, and the indices."""
    m = len(crate.indices)
    lines = ["        " + "".join(f"{'b' + str(i + 1):>5}" for i in range(m))]
    for j, row in enumerate(crate.cells):
        power = "I" if j == 0 else ("A" if j == 1 else f"A^{j}")
        lines.append(f" {power:>6} " + "".join(f"{c or '.':>5}" for c in row))
    lines.append(f" indices p = ({', '.join(map(str, crate.indices))}), n̄ = {crate.rank}")
    return lines


def coefficient_lines(d: dict[str, float]) -> list[str]:
    """ABMAT's damping coefficients: polar (eq. 3.2/3.5) and Cartesian (eq. 3.12)."""
    lines = [f" {'polar':<6}{'':>12}   {'Cartesian':<6}"]
    for polar, cart in (("crr", "cxx"), ("crs", "cxy"), ("csr", "cyx"), ("css", "cyy")):
        lines.append(f" {polar.upper():<4}{eng(d[polar], 3):>14}   {cart.upper():<4}"
                     f"{eng(d[cart], 3):>14}")
    return lines


def trace_lines(response, max_rows: int = 12, max_width: int | None = None) -> list[str]:
    """Every k-th sample of a RUN1/RUN2 trace (t and the states), at most ``max_rows`` rows."""
    t, x = response.t, response.x
    count = len(t)
    if count == 0:
        return [" (no samples)"]
    stride = max(1, math.ceil((count - 1) / max(1, max_rows - 1))) if count > max_rows else 1
    idx = list(range(0, count, stride))
    if idx[-1] != count - 1:
        idx.append(count - 1)
    labels = [f"{lab} {u}".strip() for lab, u in zip(response.state_labels,
                                                      response.state_units)]
    body = np.array([x[k] for k in idx])
    d = 2
    if max_width is not None:
        d = max(MIN_DECIMALS, min(3, fit_decimals(body, max_width - 10)))
    cells = _cells(body, d)
    w = max(_width(cells), max(map(len, labels)))
    lines = [f"{'t s':>8}" + "".join(GAP + lab.rjust(w) for lab in labels)]
    for k, row in zip(idx, cells):
        lines.append(f"{t[k]:>8.4g}" + "".join(GAP + c.rjust(w) for c in row))
    if stride > 1:
        lines.append(f" (every {stride}th of {count} samples; `w` writes them all as CSV)")
    return lines
