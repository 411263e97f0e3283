"""The lines of every kind of section, written once for the text listing and the app.

A stage result's sections (:class:`~thesis1.present.results.Section`); :func:`section_lines`
turns one into lines of text according to its :class:`~thesis1.present.results.Kind`.  The same table function
serves both presenters; a :class:`Style` says which look:

* :data:`LISTING` — THESIS1's printout: E15.8 (Fortran's ``FORMAT(4(1X,E15.8))``), the
  Fortran's column layouts, traces over the window the plots show thinned to about 50 rows;
* :func:`screen` — the app's panel: engineering notation with as many decimals as the width
  allows (one precision per panel), zeros written ``0``, traces thinned to 12 rows.

In both, matrix entries below :data:`~thesis1.present.format.ROUNDOFF` times the largest entry
of their matrix are round-off and shown as 0 (the JSON and the CSV keep them as computed).

Plain module: no Textual import; nothing here computes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Sequence

import numpy as np

from .format import (GAP, MIN_DECIMALS, cell_width, complex_text, eng, fit_decimals,
                     format_number, fortran_e, matrix_cells, printable, without_roundoff)
from .results import Kind, Section

__all__ = ["Style", "LISTING", "listing", "screen", "section_lines", "matrix_lines", "eigenvalue_lines",
           "mode_lines", "crate_lines", "coefficient_lines", "trace_lines", "text_lines",
           "ordinal", "RENDERERS", "shown_samples"]


@dataclass(frozen=True)
class Style:
    """How a table is laid out.

    ``fortran``: THESIS1's look (E15.8, fixed columns); else the screen's (engineering
    notation fitted to ``width``).  ``trace_intervals``: a trace shows a sample every
    ⌈(samples − 1) / trace_intervals⌉, so at most trace_intervals + 1 rows plus the last.
    ``decimals``: the matrices' precision on screen (None: fitted to ``width``).
    ``window``: the time window a trace lists (None: the one its plot shows by default).
    """

    fortran: bool
    width: int | None = None
    trace_intervals: int = 50
    decimals: int | None = None
    #: the time window of a trace's table (None: the plots' default window)
    window: tuple[float, float] | None = None


#: THESIS1's listing (``thesis1 run``, ``thesis1-report.txt``), as wide as its matrices are.
LISTING = Style(fortran=True, trace_intervals=50)


def listing(width: int | None) -> Style:
    """THESIS1's listing within ``width`` columns: a matrix wider than that in blocks of
    columns headed "columns i–j" (E15.8 kept)."""
    return Style(fortran=True, width=width, trace_intervals=50)


def screen(width: int | None, decimals: int | None = None) -> Style:
    """The app's look in a panel ``width`` characters wide."""
    return Style(fortran=False, width=width, trace_intervals=11, decimals=decimals)


def ordinal(k: int) -> str:
    """1st, 2nd, 3rd, 4th … 11th, 12th, 13th … 21st."""
    suffix = "th" if 10 <= k % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(k % 10, "th")
    return f"{k}{suffix}"


def _columns(header: Sequence[str], rows: Sequence[Sequence[str]], min_widths: Sequence[int],
             left: Sequence[bool], gap: str = " ", lead: str = " ") -> list[str]:
    """Rows of cells as aligned text: each column as wide as its widest cell (at least
    ``min_widths``), right-aligned unless ``left``."""
    widths = [max([m, len(header[i])] + [len(r[i]) for r in rows])
              for i, m in enumerate(min_widths)]

    def line(cells: Sequence[str]) -> str:
        parts = [c.ljust(w) if lft else c.rjust(w) for c, w, lft in zip(cells, widths, left)]
        return (lead + gap.join(parts)).rstrip()

    return [line(header)] + [line(r) for r in rows]


# -- matrices ----------------------------------------------------------------------------------

def matrix_lines(a: np.ndarray, style: Style = LISTING) -> list[str]:
    """A matrix: rows of E15.8 (listing), or aligned engineering notation fitted to the width,
    in blocks of columns headed "columns i–j" when even the fewest decimals do not fit."""
    a = np.atleast_2d(np.asarray(a, dtype=float))
    if a.size == 0:
        return [" (empty)"]
    if style.fortran:
        clean = without_roundoff(a)
        per = a.shape[1] if style.width is None else max(1, (style.width - 1) // 16)
        if per >= a.shape[1]:
            return [" " + "".join(" " + fortran_e(v) for v in row) for row in clean]
        out: list[str] = []
        for start in range(0, a.shape[1], per):
            stop = min(a.shape[1], start + per)
            out.append(f"  columns {start + 1}–{stop}" if stop > start + 1
                       else f"  column {start + 1}")
            out += [" " + "".join(" " + fortran_e(v) for v in row[start:stop])
                    for row in clean]
        return out
    d = style.decimals if style.decimals is not None else fit_decimals(a, style.width)
    cells = matrix_cells(a, d)
    w = cell_width(cells)
    per_block = a.shape[1]
    if style.width is not None:
        per_block = max(1, min(a.shape[1], (style.width + len(GAP)) // (w + len(GAP))))
    lines: list[str] = []
    for start in range(0, a.shape[1], per_block):
        stop = min(a.shape[1], start + per_block)
        if per_block < a.shape[1]:
            lines.append(f"columns {start + 1}–{stop}" if stop > start + 1
                         else f"column {start + 1}")
        for row in cells:
            lines.append(GAP.join(c.rjust(w) for c in row[start:stop]).rstrip())
    return lines


# -- eigenvalues and modes ---------------------------------------------------------------------

def eigenvalue_lines(values: Sequence[complex], style: Style = LISTING) -> list[str]:
    """THESIS1's eigenvalue table: number, real part, imaginary part (six decimals)."""
    values = [complex(v) for v in values]
    if not values:
        return [" (none)"]
    re = [f"{v.real:.6f}" for v in values]
    im = [f"{v.imag:.6f}" for v in values]
    if style.fortran:       # FORMAT(1X,'EIGENVALUE NO',10X,'RE',16X,'IM') / (10X,I2,2F18.6)
        return ([" EIGENVALUE NO          RE                IM"]
                + [f"{'':10}{i:2d}{r:>18}{m:>18}" for i, (r, m) in enumerate(zip(re, im), 1)])
    rows = [(str(i), r, m) for i, (r, m) in enumerate(zip(re, im), 1)]
    return _columns(("NO", "RE", "IM"), rows, (3, 2, 2), (False, False, False), gap="  ")


def mode_lines(modes: Sequence[Any], style: Style = LISTING) -> list[str]:
    """EIGEN's modes as §4.1.1 reads them: eigenvalue, ωn, ζ, time constant, 2 % settling
    time 4/|σ|, and the direction whose states carry the mode."""
    digits = 6 if style.fortran else 4
    rows = [(complex_text(m.eigenvalue, digits), format_number(m.natural_frequency),
             format_number(m.damping_ratio, ".4g" if style.fortran else ".3g"),
             format_number(m.time_constant), format_number(m.settling_time),
             printable(str(m.direction))) for m in modes]
    if style.fortran:
        header = ("eigenvalue", "wn (rad/s)", "zeta", "T (s)", "ts 2% (s)", " direction")
        rows = [r[:5] + (" " + r[5],) for r in rows]
        widths = (26, 12, 8, 10, 10, 0)
    else:
        header = ("eigenvalue", "ωn rad/s", "ζ", "T s", "ts 2% s", "dir")
        widths = (0,) * 6
    return _columns(header, rows, widths, (False,) * 5 + (True,))


# -- COM's crate -------------------------------------------------------------------------------

def crate_lines(crate: Any, style: Style = LISTING) -> list[str]:
    """The crate of COM (eq. 2.53): which vectors A^j b_i the search took ('x'), the first
    dependent one of each input ('0'), and the controllability indices."""
    m = len(crate.indices)
    lines = ["        " + "".join(f"{'b' + str(i + 1):>5}" for i in range(m))]
    for j, row in enumerate(crate.cells):
        power = "I" if j == 0 else ("A" if j == 1 else f"A^{j}")
        lines.append(f" {power:>6} " + "".join(f"{c or '.':>5}" for c in row))
    lines.append(f" indices p = ({', '.join(map(str, crate.indices))}), n̄ = {crate.rank}")
    return lines


# -- ABMAT's damping coefficients --------------------------------------------------------------

_COEFFICIENT_PAIRS = (("crr", "cxx"), ("crs", "cxy"), ("csr", "cyx"), ("css", "cyy"))


def coefficient_lines(d: dict[str, float], style: Style = LISTING) -> list[str]:
    """ABMAT's damping coefficients: polar (eq. 3.2/3.5) beside Cartesian (eq. 3.12)."""
    if style.fortran:       # THESIS1's own headings, its spelling kept
        lines = ["        **POLAR COORDINATES**      **CARTASIAN COORDINATES**"]
        for polar, cart in _COEFFICIENT_PAIRS:
            lines.append(f"       {polar.upper()}    {d[polar]:15.8f}        {cart.upper()}    "
                         f"{d[cart]:15.8f}")
        return lines
    lines = [f" {'polar':<6}{'':>12}   {'Cartesian':<6}"]
    for polar, cart in _COEFFICIENT_PAIRS:
        lines.append(f" {polar.upper():<4}{eng(d[polar], 3):>14}   {cart.upper():<4}"
                     f"{eng(d[cart], 3):>14}")
    return lines


# -- RUN1 / RUN2 traces ------------------------------------------------------------------------

def _sample_rows(count: int, intervals: int, first: int = 0) -> tuple[list[int], int]:
    """Sample indices ``first`` … ``first + count − 1`` at most ``intervals`` strides apart,
    the last one always included, and the stride (1: every sample)."""
    if count == 0:
        return [], 1
    stride = math.ceil((count - 1) / intervals) if count > intervals + 1 else 1
    idx = list(range(first, first + count, stride))
    if idx[-1] != first + count - 1:
        idx.append(first + count - 1)
    return idx, stride


def shown_samples(response: Any, window: tuple[float, float] | None = None
                  ) -> tuple[int, int, tuple[float, float], bool]:
    """The samples a table lists: those in the window the plots show (``window``, or
    :func:`thesis1.present.plots.default_window` — a few settling times, not 500 s of
    ``-190.83e-222``).  Returns (first index, how many, the window, whether it is the whole
    record)."""
    from .plots import clamp_window

    t = np.asarray(response.t, dtype=float)
    lo, hi = clamp_window(response, window)
    tol = 1e-9 * max(abs(lo), abs(hi), float(t[1] - t[0]) if len(t) > 1 else 1.0)
    inside = np.flatnonzero((t >= lo - tol) & (t <= hi + tol))
    if not len(inside):                       # a window between two samples: the nearest
        inside = np.array([int(np.argmin(np.abs(t - lo)))])
    first, last = int(inside[0]), int(inside[-1])
    return first, last - first + 1, (lo, hi), first == 0 and last == len(t) - 1


def trace_lines(response: Any, style: Style = LISTING) -> list[str]:
    """A RUN1/RUN2 trace over the window the plots show (:func:`shown_samples`; the whole
    record is in the JSON and the CSV): every k-th sample (t and the states), the first and
    the last of the window always (see :class:`Style`); the listing adds the peak control
    effort of the whole record."""
    t, x = response.t, response.x
    count = len(t)
    if count == 0:
        return [" (no samples)"]
    first, shown, window, whole = shown_samples(response, style.window)
    idx, stride = _sample_rows(shown, style.trace_intervals, first)
    n = x.shape[1] if x.ndim == 2 else 0
    if whole:
        part = ""
    else:
        from .plots import window_text

        part = f"t = {window_text(response, window)}: "
    lines: list[str]
    if style.fortran:
        lines = ["      T " + "".join(f"{'X(' + str(i + 1) + ')':>16}" for i in range(n))]
        for k in idx:
            lines.append(f"{t[k]:8.3f}" + "".join(" " + fortran_e(v) for v in x[k]))
        if whole and stride > 1:
            lines.append(f" (every {ordinal(stride)} of {count} samples shown; all of them are "
                         f"in the JSON and CSV output)")
        elif not whole:
            every = f"every {ordinal(stride)} of its {shown}" if stride > 1 else \
                f"all {shown} of its"
            lines.append(f" ({part}{every} samples shown;")
            lines.append(f"  all {count} samples are in the JSON and CSV output)")
        if response.u is not None:
            lines.append(" peak control effort |u|: " +
                         ", ".join(f"u{i + 1} = {v:.6g}" for i, v in enumerate(response.u_peak)))
        return lines
    labels = [printable(f"{lab} {u}".strip())
              for lab, u in zip(response.state_labels, response.state_units)]
    body = np.array([x[k] for k in idx]).reshape(len(idx), n)
    d = 2
    if style.width is not None:
        d = max(MIN_DECIMALS, min(3, fit_decimals(body, style.width - 10)))
    cells = matrix_cells(body, d, roundoff=False)
    w = max([cell_width(cells)] + [len(lab) for lab in labels])
    lines = [f"{'t s':>8}" + "".join(GAP + lab.rjust(w) for lab in labels)]
    for k, row in zip(idx, cells):
        lines.append(f"{t[k]:>8.4g}" + "".join(GAP + c.rjust(w) for c in row))
    if whole and stride > 1:
        lines.append(f" (every {ordinal(stride)} of {count} samples; `w` writes them all as CSV)")
    elif not whole:
        every = f"every {ordinal(stride)} of its {shown}" if stride > 1 else f"all {shown} of its"
        lines.append(f" ({part}{every} samples; `w` writes all {count} as CSV)")
    return lines


# -- text and the rest -------------------------------------------------------------------------

def text_lines(value: Any, style: Style = LISTING) -> list[str]:
    """A sentence (a verdict, a warning, a note), one line per line of it."""
    return [" " + printable(line) for line in str(value).split("\n")]


def _splane_lines(value: Any, style: Style = LISTING) -> list[str]:
    """The poles of an s-plane section, group by group (its figure is the plots' business)."""
    lines = []
    for name, poles in value.groups():                  # value: a poles.SPlane
        lines.append(f" {name}: " + ", ".join(complex_text(p) for p in poles))
    return lines or text_lines(value, style)


#: Kind → the function writing its lines.
RENDERERS: dict[Kind, Callable[[Any, Style], list[str]]] = {
    Kind.MATRIX: matrix_lines,
    Kind.EIGENVALUES: eigenvalue_lines,
    Kind.MODES: mode_lines,
    Kind.CRATE: crate_lines,
    Kind.COEFFICIENTS: coefficient_lines,
    Kind.TRACE: trace_lines,
    Kind.SPLANE: _splane_lines,
    Kind.TEXT: text_lines,
}


def section_lines(section: Section, style: Style = LISTING) -> list[str]:
    """The lines under a section's heading, in ``style``."""
    return RENDERERS[section.kind](section.value, style)     # every Kind has one (tested)
