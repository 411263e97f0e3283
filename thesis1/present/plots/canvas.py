"""The plain text (no colour codes) plotext 5.3.2 builds from a :class:`~.figure.Sketch`'s
recorded calls — byte for byte — without plotext: its ``build_plot`` (``plotext/_build.py``)
ported for the calls the listing's panels make, one function per step, in its order.

plotext fills a matrix of characters (``_matrix.py``: ``insert_element``,
``add_horizontal_string`` …) a cell at a time and turns it into text comparing each cell's
colours with its neighbours' (``set_canvas``); the listing then strips those colours.  Here
the same matrix is filled with the same characters at the same places in the same order (the
frame, the tick labels, the title and x label, the user's horizontal and vertical lines, then
the data, a later signal over an earlier one), and the text is its rows joined.

:func:`plain_text` draws only what it ports exactly — a panel with both limits and both tick
sets given, lines and scatters of finite values with a braille or one-character marker,
``hline``/``vline``, ``title``/``xlabel`` — and returns None for anything else (another call
or keyword, a marker plotext names or the default one, values plotext cannot scale, a line
far off the canvas): the caller then builds with plotext itself.  That is decided from the
calls alone, before anything is drawn.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

__all__ = ["line_dots", "plain_text"]

SPACE = " "
#: Bits of a braille character (U+2800 + bits) for the dot (column, row from the bottom) of
#: its 2 × 4 grid: plotext's ``braille_codes`` (``_dict.py``), whose key is ``hd_group``'s
#: grid read from the top row down.
_BRAILLE_BIT = {(0, 3): 0x01, (1, 3): 0x08, (0, 2): 0x02, (1, 2): 0x10,
                (0, 1): 0x04, (1, 1): 0x20, (0, 0): 0x40, (1, 0): 0x80}
#: The drawing calls ported and the keywords each may take.
_KEYWORDS = {"plot": {"marker", "color"}, "scatter": {"marker", "color"}, "hline": {"color"},
             "vline": {"color"}, "xlim": set(), "ylim": set(), "xticks": set(),
             "yticks": set(), "xlabel": set(), "title": set()}


# -- plotext's arithmetic: values to dots, dots joined into lines --------------------------

def _cell(v: float, lo: float, span: float, bins: int) -> int:
    """The dot plotext puts ``v`` in, on an axis of ``bins`` + 1 dots from ``lo`` over
    ``span`` (its ``get_matrix_data``, to the same rounding)."""
    return math.floor(round(0.5 + bins * (v - lo) / span, 8))


def _cells(values, lo: float, span: float, bins: int) -> np.ndarray:
    """:func:`_cell` of each value, at numpy's speed: the same floating-point operations in
    the same order, floored; the few values within 1e-7 below a whole number (where the
    rounding to 8 decimals can carry into it) through :func:`_cell` itself."""
    v = np.asarray(values, dtype=float)
    t = 0.5 + bins * (v - lo) / span
    out = np.floor(t)
    near = np.flatnonzero(t - out > 1 - 1e-7)
    out = out.astype(np.int64)
    for k in near.tolist():
        out[k] = _cell(float(v[k]), lo, span, bins)
    return out


def _near(v: np.ndarray, lo: float, span: float) -> bool:
    """Whether every value lies within three spans of the axis ``lo`` … ``lo + span`` (its
    dots then are small integers, and the joins between them short)."""
    with np.errstate(all="ignore"):
        return bool(np.all(np.abs((v - lo) / span - 0.5) <= 3.5))


def line_dots(cx: Sequence[int], cy: Sequence[int]) -> tuple[np.ndarray, np.ndarray]:
    """The dots plotext lights for a line through the dots (cx[k], cy[k]) in turn: each two
    consecutive points joined by a = max(|Δx|, |Δy|) + 1 dots at equal steps, each truncated
    to an integer, of which the first a − 1 are kept, and the last point (its ``get_lines``
    and ``get_line``: ``int(x0 + k (x1 − x0) / (a − 1))`` for k < a − 1, the same
    floating-point operations in the same order, so the same dots; the dot k = a − 1 is not
    always the next point: 0 + 49 · (1 / 49) truncates to 0)."""
    x = np.asarray(cx, dtype=np.int64)
    y = np.asarray(cy, dtype=np.int64)
    if len(x) < 2:
        return x, y
    x0, y0 = x[:-1].astype(float), y[:-1].astype(float)
    dx, dy = np.diff(x), np.diff(y)
    a = np.maximum(np.abs(dx), np.abs(dy)) + 1
    steps = np.maximum(a - 1, 1).astype(float)
    sx = np.where(a > 1, dx / steps, 0.0)
    sy = np.where(a > 1, dy / steps, 0.0)
    c = a - 1
    seg = np.repeat(np.arange(len(c)), c)
    k = (np.arange(int(c.sum())) - np.repeat(np.cumsum(c) - c, c)).astype(float)
    xs = np.trunc(x0[seg] + k * sx[seg]).astype(np.int64)
    ys = np.trunc(y0[seg] + k * sy[seg]).astype(np.int64)
    return np.append(xs, x[-1]), np.append(ys, y[-1])



@dataclass
class _Signal:
    """A ``plot`` (joined points) or ``scatter``: its values and its marker."""
    x: np.ndarray
    y: np.ndarray
    lines: bool
    marker: str


@dataclass
class _Panel:
    """The recorded calls as plotext's monitor holds them after drawing (``_monitor.py``)."""
    width: int
    height: int
    xlim: tuple[float, float] = None
    ylim: tuple[float, float] = None
    xticks: tuple[list, list[str]] = None
    yticks: tuple[list, list[str]] = None
    title: str | None = None
    xlabel: str | None = None
    hcoord: list[float] = field(default_factory=list)
    vcoord: list[float] = field(default_factory=list)
    signals: list[_Signal] = field(default_factory=list)


def _real(v) -> bool:
    """A finite number (not a bool, not an int beyond a float's range)."""
    if not isinstance(v, numbers.Real) or isinstance(v, bool):
        return False
    try:
        return math.isfinite(v)
    except OverflowError:
        return False


def _plain(s: str) -> bool:
    """No control character (what the listing's uncolouring would treat apart)."""
    return all(c >= " " and c != "\x7f" for c in s)


def _label(label) -> str | None:
    """plotext's ``set_label``: the label stripped; None when it is only spaces."""
    label = None if label is None else str(label).strip()
    return None if label is None or label == "" else label


def _marker(marker) -> str | None:
    """The marker drawn (``check_marker``): "braille", or a one-character marker; None for
    what is not ported (no marker: plotext's default, a name from ``marker_codes``, hd …)."""
    if marker == "braille" or (isinstance(marker, str) and len(marker) == 1 and _plain(marker)):
        return marker
    return None


def _ticks(ticks, labels) -> tuple[list, list[str]] | None:
    """``set_xticks``/``set_yticks``: ticks and their labels as strings, made unique as
    plotext's ``brush`` makes them (``list(set(zip(…)))``, so in its order)."""
    if not isinstance(ticks, (list, tuple, np.ndarray)) or \
            not isinstance(labels, (list, tuple, np.ndarray)):
        return None
    ticks = list(ticks)
    labels = [str(v) for v in labels]
    if not all(_real(v) for v in ticks) or not all(_plain(s) for s in labels):
        return None
    z = list(set(zip(ticks, labels)))
    return [t for t, _ in z], [s for _, s in z]


def _values(v) -> np.ndarray | None:
    a = np.asarray(v)
    if a.ndim != 1 or a.dtype.kind not in "fiu":
        return None
    a = a.astype(float)
    return a if bool(np.all(np.isfinite(a))) else None


def _record(p: _Panel, name: str, args: tuple, kwargs: dict) -> bool:
    """One recorded call into the panel, as plotext's figure method stores it; False when it
    is not one this module ports."""
    if name not in _KEYWORDS or not set(kwargs) <= _KEYWORDS[name]:
        return False
    color = kwargs.get("color", args[1] if name in ("hline", "vline") and len(args) > 1 else None)
    if not (color is None or isinstance(color, (str, int))):
        return False                                # plotext's colours: a name or a code
    if name in ("plot", "scatter"):
        marker = _marker(kwargs.get("marker"))
        if len(args) != 2 or marker is None:
            return False
        x, y = _values(args[0]), _values(args[1])
        if x is None or y is None:
            return False
        n = min(len(x), len(y))                              # set_data
        p.signals.append(_Signal(x[:n], y[:n], name == "plot", marker))
    elif name in ("hline", "vline"):
        if not 1 <= len(args) <= 2 - len(kwargs) or not _real(args[0]):
            return False
        (p.hcoord if name == "hline" else p.vcoord).append(float(args[0]))
    elif name in ("xlim", "ylim"):
        if len(args) != 2 or not all(_real(v) for v in args):
            return False
        lo, hi = float(args[0]), float(args[1])
        setattr(p, name, (min(lo, hi), max(lo, hi)))         # set_xlim: sorted
    elif name in ("xticks", "yticks"):
        ticks = _ticks(*args) if len(args) == 2 else None
        if ticks is None:
            return False
        setattr(p, name, ticks)
    else:
        if len(args) != 1:
            return False
        label = _label(args[0])
        if label is not None and not _plain(label):
            return False
        setattr(p, name, label)
    return True


def _panel(width: int, height: int, calls) -> _Panel | None:
    """The calls as a panel this module draws exactly as plotext does, or None."""
    p = _Panel(int(width), int(height))
    if not all(_record(p, name, args, kwargs) for name, args, kwargs in calls):
        return None
    if None in (p.xlim, p.ylim, p.xticks, p.yticks):
        return None                       # plotext's own limits and tick labels: not ported
    if not (p.xlim[1] > p.xlim[0] and p.ylim[1] > p.ylim[0]):
        return None
    if not all(math.isfinite(hi - lo) for lo, hi in (p.xlim, p.ylim)):
        return None
    return p


# -- build_plot's steps --------------------------------------------------------------------

class _Matrix:
    """plotext's ``matrix_class`` without colours: ``marker[row][col]``, row 0 at the
    bottom."""

    def __init__(self, cols: int, rows: int):
        self.cols, self.rows = cols, rows
        self.marker = [[SPACE] * cols for _ in range(rows)]      # set_matrices

    def insert_element(self, col: int, row: int, marker: str) -> None:
        if 0 <= col < self.cols and 0 <= row < self.rows:     # legal
            self.marker[row][col] = marker

    def add_horizontal_string(self, col: int, row: int, string, alignment: str = "left",
                              check_space: bool = False) -> bool:
        n = len(string)
        col = (col if alignment == "left" else col - n // 2 if alignment == "center" else
               col - n + 1 if alignment == "right" else
               _correct_coord(self.marker[row], string, col))
        if check_space:
            b, e = max(col - 1, 0), min(col + n + 1, self.cols)
            if not (all(self.marker[row][c] == SPACE for c in range(b, e)) and col >= 0
                    and col + n <= self.cols):
                return False
        for i in range(n):
            self.insert_element(col + i, row, string[i])
        return True

    def add_vertical_string(self, col: int, row: int, string) -> None:
        for i in range(len(string)):
            self.insert_element(col, row + i, string[i])

    def text(self) -> str:
        """``set_canvas`` without the colour codes: the rows from the top, each ended by a
        newline."""
        return "".join("".join(r) + "\n" for r in reversed(self.marker))


def _correct_coord(string, label, coord: int) -> int:
    """plotext's ``correct_coord`` (the "dynamic" alignment of an x tick label): the label's
    start moved so that it does not hit what is already written in the row."""
    n = len(label)
    b, e = max(coord - n + 1, 0), min(coord + n, len(string) - 1)
    data = [i for i in range(b, e) if string[i] == SPACE]
    b, e = min(data, default=coord - n + 1), max(data, default=coord + n)
    b, e = e - n + 1, b + n
    return (b + e - n) // 2


def _matrix_data(values, lim: tuple[float, float], bins: int) -> list[int] | None:
    """plotext's ``get_matrix_data``: each value's cell on an axis of ``bins`` cells; None
    when one is not finite (plotext raises) or beyond 2⁵² (not worth porting)."""
    v = np.asarray(values, dtype=float)
    with np.errstate(all="ignore"):
        t = 0.5 + (bins - 1) * (v - lim[0]) / (lim[1] - lim[0])
    if not np.all(np.abs(t) < 2.0 ** 52):
        return None
    return _cells(v, lim[0], lim[1] - lim[0], bins - 1).tolist() if len(v) else []


@dataclass
class _Layout:
    """``build_plot``'s canvas dimensions and offsets (one lower x axis, one left y axis, a
    frame on every side)."""
    ylabels: list[str]
    width_canvas: int
    height_canvas: int
    col_start: int
    col_end: int
    row_start: int
    row_end: int
    height_xlabels: int


def _layout(p: _Panel) -> _Layout:
    """``build_plot``'s "Get Y Ticks and Labels" (``add_extra_spaces``: right-aligned),
    "Get X Ticks and Labels" and "Canvas Dimensions"/"Canvas Offset"."""
    labels = p.yticks[1]
    length = max((len(s) for s in labels), default=0)
    ylabels = [SPACE * (length - len(s)) + s for s in labels]
    height_xlabels = int(len(p.xticks[1]) > 0)
    width_canvas = p.width - 2 - length
    highbar, lowbar = int(p.title is not None), int(p.xlabel is not None)
    height_canvas = p.height - 2 - height_xlabels - highbar - lowbar
    col_start = length + 1
    row_start = lowbar + height_xlabels + 1
    return _Layout(ylabels, width_canvas, height_canvas, col_start, col_start + width_canvas,
                   row_start, row_start + height_canvas, height_xlabels)


def _scaled(p: _Panel, g: _Layout) -> dict | None:
    """"Get Absolute X and Y Ticks" and "… Coordinates for user defined Lines", and each
    signal's values on its canvas of dots ("Expand Canvas to accommodate HD markers", "Get
    Relative Data"); None when plotext would fail to scale one (not finite) or a line runs
    far off the canvas (plotext would join thousands of dots outside it)."""
    out = {"cticks": _matrix_data(p.xticks[0], p.xlim, g.width_canvas),
           "rticks": _matrix_data(p.yticks[0], p.ylim, g.height_canvas),
           "hticks": _matrix_data(p.hcoord, p.ylim, g.height_canvas),
           "vticks": _matrix_data(p.vcoord, p.xlim, g.width_canvas), "signals": []}
    if any(v is None for v in out.values()):
        return None
    with np.errstate(all="ignore"):
        for s in p.signals:
            xf, yf = (2, 4) if s.marker == "braille" else (1, 1)
            bins_x, bins_y = g.width_canvas * xf, g.height_canvas * yf
            if not (_near(s.x, p.xlim[0], p.xlim[1] - p.xlim[0])
                    and _near(s.y, p.ylim[0], p.ylim[1] - p.ylim[0])):
                return None
            cx = _cells(s.x, p.xlim[0], p.xlim[1] - p.xlim[0], bins_x - 1)
            cy = _cells(s.y, p.ylim[0], p.ylim[1] - p.ylim[0], bins_y - 1)
            out["signals"].append((cx, cy))
    return out


def _frame_and_labels(m: _Matrix, p: _Panel, g: _Layout, sc: dict) -> None:
    """``build_plot`` from "Add Title" to "Add Lower X Label", in its order: the title and
    the x tick labels (centred or "dynamic", each only where it has space), the top frame
    (``┬`` under a vertical line), the y tick labels, the side frames (``┤`` at a tick,
    ``├``/``┤`` at a horizontal line), the corners, the bottom frame (``┬`` at each x tick
    whose label was written, ``┴`` at a vertical line), the x label."""
    col_center = g.col_start + g.width_canvas // 2
    if p.title and p.height > 0:
        m.add_horizontal_string(col_center, g.row_end + 1, p.title, alignment="center",
                                check_space=True)
    row_xticks = min(g.row_start - 2, p.height - 1)
    cticks = [c for c, label in zip(sc["cticks"], p.xticks[1])
              if p.height > 0 and m.add_horizontal_string(g.col_start + c, row_xticks, label,
                                                          alignment="dynamic",
                                                          check_space=True)]
    vticks, hticks, rticks = set(sc["vticks"]), set(sc["hticks"]), set(sc["rticks"])
    if g.height_canvas >= -1:
        m.add_horizontal_string(g.col_start, g.row_end,
                                ["┬" if i in vticks else "─" for i in range(g.width_canvas)])
    width_ylabels = g.col_start - 1
    if p.width >= width_ylabels:
        for r, label in zip(sc["rticks"], g.ylabels):
            m.add_horizontal_string(0, r + g.row_start, label)
    if p.width >= width_ylabels + 1:
        m.add_vertical_string(width_ylabels, g.row_start,
                              ["├" if i in hticks else "┤" if i in rticks else "│"
                               for i in range(g.height_canvas)])
    if p.width >= width_ylabels + 2:
        m.add_vertical_string(g.col_end, g.row_start,
                              ["┤" if i in hticks else "│" for i in range(g.height_canvas)])
    if g.height_canvas >= 0 and g.width_canvas >= 0:
        m.insert_element(g.col_start - 1, g.row_start - 1, "└")
        m.insert_element(g.col_end, g.row_start - 1, "┘")
        m.insert_element(g.col_start - 1, g.row_end, "┌")
        m.insert_element(g.col_end, g.row_end, "┐")
    cset = set(cticks)
    if g.height_canvas >= -1:
        m.add_horizontal_string(g.col_start, g.row_start - 1,
                                ["┴" if i in vticks else "┬" if i in cset else "─"
                                 for i in range(g.width_canvas)])
    if p.xlabel and p.height > 0:
        m.add_horizontal_string(col_center, 0, p.xlabel, alignment="center", check_space=True)


def _user_lines(m: _Matrix, g: _Layout, sc: dict) -> None:
    """``build_plot``'s "Add user defined Lines": each horizontal line across the canvas,
    each vertical line up it, ``┼`` where they cross (no grid)."""
    hline, vline = "─" * g.width_canvas, "│" * g.height_canvas
    for r in sc["hticks"]:
        m.add_horizontal_string(g.col_start, r + g.row_start, hline)
    for c in sc["vticks"]:
        m.add_vertical_string(c + g.col_start, g.row_start, vline)
    for c in sc["vticks"]:
        for r in sc["hticks"]:
            m.insert_element(g.col_start + c, r + g.row_start, "┼")


def _signal_cells(s: _Signal, cx: np.ndarray, cy: np.ndarray, g: _Layout):
    """A signal's characters and their canvas cells: its dots joined when a line
    (``get_lines``, :func:`.figure.line_dots`), grouped into braille characters
    (``hd_group``, ``get_hd_marker``: the dots of one cell merge), those outside the canvas
    dropped (``remove_outsiders``)."""
    if s.lines:
        cx, cy = line_dots(cx, cy)
    if s.marker != "braille":
        inside = (cx >= 0) & (cx < g.width_canvas) & (cy >= 0) & (cy < g.height_canvas)
        cells = np.unique(cy[inside] * g.width_canvas + cx[inside])
        return [(int(c) % g.width_canvas, int(c) // g.width_canvas, s.marker) for c in cells]
    col, row = cx // 2, cy // 4
    inside = (col >= 0) & (col < g.width_canvas) & (row >= 0) & (row < g.height_canvas)
    bits = np.array([[_BRAILLE_BIT[(i, j)] for j in range(4)] for i in range(2)])
    code = np.zeros(g.width_canvas * g.height_canvas, dtype=np.int64)
    np.bitwise_or.at(code, row[inside] * g.width_canvas + col[inside],
                     bits[cx[inside] % 2, cy[inside] % 4])
    cells = np.flatnonzero(code)
    return [(int(c) % g.width_canvas, int(c) // g.width_canvas, chr(0x2800 + int(code[c])))
            for c in cells]


def _data(m: _Matrix, p: _Panel, g: _Layout, sc: dict) -> None:
    """``build_plot``'s "Add Data to Canvas": each signal in turn, a later one over an
    earlier one's cells (inside one signal each cell is written once, so plotext's order
    within it does not matter)."""
    for s, (cx, cy) in zip(p.signals, sc["signals"]):
        for col, row, ch in _signal_cells(s, cx, cy, g):
            m.marker[row + g.row_start][col + g.col_start] = ch


def plain_text(width: int, height: int, calls) -> str | None:
    """What ``uncolorize(fig.build())`` gives for ``calls`` (name, args, kwargs) on a
    :func:`~.figure.new_figure` of ``width`` × ``height``, or None when this module does not
    draw them (see the module's docstring): the caller builds with plotext then."""
    p = _panel(width, height, calls)
    if p is None:
        return None
    g = _layout(p)
    if g.width_canvas < 1 or g.height_canvas < 1:
        return None
    sc = _scaled(p, g)
    if sc is None:
        return None
    m = _Matrix(p.width, p.height)
    _frame_and_labels(m, p, g, sc)
    _user_lines(m, g, sc)
    _data(m, p, g, sc)
    return m.text()
