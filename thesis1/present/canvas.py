"""A braille plot drawn with numpy, for the app's live panels: the subset of plotext's calls
that :func:`thesis1.present.plots.draw_panel` and :func:`~thesis1.present.plots.draw_splane`
make, so one drawing function serves both.

Why: plotext rasterises every pixel of a trace in Python.  A RUN2 panel of 70 × 10 cells
took it 5–17 ms to build on the reference machine (and as much again to turn its ANSI text
back into styled segments), so RUN2's three panels alone spent the app's whole 50 ms budget
for an edit (issue 10).  :class:`Canvas` rasterises the same line segments with array
arithmetic in well under a millisecond and hands back styled runs, not ANSI text.  The files
(the batch listing's plots, ``thesis1 figures``, plotter output) are still drawn by plotext.

What is drawn, for a figure ``width`` × ``height`` cells::

    title                       (a row, when set)
     yl ┌──────────────────┐
        │⠉⠢⢄⣀   braille     │
     yl ┤    ⠉⠒⠤⣀          │    y ticks (┤) at their rows, labels right-aligned
        └┬───────┬───────┬─┘    x ticks (┬) at their columns
         0       5      10      labels centred on their ticks
              time (s)          (a row, when an x label is set)

A trace is the straight segments between its points, sampled at every braille dot they
cross (2 × 4 dots a cell); traces sharing a cell share its dots and take the colour of the
last drawn.  ``hline``/``vline`` draw ``─``/``│`` in cells no trace uses; a scatter marker
(``x``, ``o``, ``+`` …) takes its cell whole.  Non-finite values break a trace.  Colours
are plotext's names (the app maps them to the terminal's palette).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

__all__ = ["Canvas", "Run", "BRAILLE_BASE"]

#: U+2800, the blank braille cell; a cell's dots are added to it as bits.
BRAILLE_BASE = 0x2800
#: The bit of the dot in row ``r`` (0–3, top down) and column ``c`` (0–1) of a braille cell.
_DOT_BITS = np.array([[0x01, 0x08], [0x02, 0x10], [0x04, 0x20], [0x40, 0x80]], dtype=np.uint8)

#: One run of a row: its text and its colour (None: the widget's own).
Run = tuple[str, str | None]


@dataclass
class _Series:
    x: np.ndarray
    y: np.ndarray
    color: str | None
    marker: str


@dataclass
class _Figure:
    series: list[_Series] = field(default_factory=list)
    hlines: list[tuple[float, str | None]] = field(default_factory=list)
    vlines: list[tuple[float, str | None]] = field(default_factory=list)
    xlim: tuple[float, float] | None = None
    ylim: tuple[float, float] | None = None
    xticks: tuple[list[float], list[str]] | None = None
    yticks: tuple[list[float], list[str]] | None = None
    xlabel: str | None = None
    title: str | None = None


def _limits(values: list[np.ndarray], given: tuple[float, float] | None) -> tuple[float, float]:
    if given is not None:
        lo, hi = given
    else:
        finite = [v[np.isfinite(v)] for v in values]
        finite = [v for v in finite if len(v)]
        lo = min((float(v.min()) for v in finite), default=-1.0)
        hi = max((float(v.max()) for v in finite), default=1.0)
    if not hi > lo:
        lo, hi = lo - 1.0, hi + 1.0
    return float(lo), float(hi)


class Canvas:
    """A figure, drawn by :meth:`rows` (styled runs) or :meth:`build` (plain text).

    Mirrors the plotext calls thesis1 makes: ``clear_figure``/``clf``, ``plot``, ``scatter``,
    ``hline``, ``vline``, ``xlim``, ``ylim``, ``xticks``, ``yticks``, ``xlabel``, ``title``,
    ``plotsize``, ``theme`` (ignored: the widget has the app's colours).
    """

    def __init__(self, width: int = 80, height: int = 16) -> None:
        self.size = (width, height)
        self._fig = _Figure()

    # -- the plotext calls ------------------------------------------------------------------

    def clear_figure(self) -> None:
        self._fig = _Figure()

    clf = clear_figure

    def plotsize(self, width: int, height: int) -> None:
        self.size = (int(width), int(height))

    def theme(self, name: str) -> None:    # the widget's colours are the app's theme
        pass

    def plot(self, x: Sequence[float], y: Sequence[float], color: str | None = None,
             marker: str = "braille") -> None:
        self._fig.series.append(_Series(np.asarray(x, dtype=float), np.asarray(y, dtype=float),
                                        color, "line"))

    def scatter(self, x: Sequence[float], y: Sequence[float], marker: str = "braille",
                color: str | None = None) -> None:
        self._fig.series.append(_Series(np.asarray(x, dtype=float), np.asarray(y, dtype=float),
                                        color, marker))

    def hline(self, y: float, color: str | None = None) -> None:
        self._fig.hlines.append((float(y), color))

    def vline(self, x: float, color: str | None = None) -> None:
        self._fig.vlines.append((float(x), color))

    def xlim(self, lo: float, hi: float) -> None:
        self._fig.xlim = (float(lo), float(hi))

    def ylim(self, lo: float, hi: float) -> None:
        self._fig.ylim = (float(lo), float(hi))

    def xticks(self, ticks: Sequence[float], labels: Sequence[str] | None = None) -> None:
        self._fig.xticks = (list(map(float, ticks)),
                            list(labels) if labels is not None else [f"{t:g}" for t in ticks])

    def yticks(self, ticks: Sequence[float], labels: Sequence[str] | None = None) -> None:
        self._fig.yticks = (list(map(float, ticks)),
                            list(labels) if labels is not None else [f"{t:g}" for t in ticks])

    def xlabel(self, label: str) -> None:
        self._fig.xlabel = label

    def title(self, label: str) -> None:
        self._fig.title = label

    # -- drawing ----------------------------------------------------------------------------

    def build(self) -> str:
        """The figure as plain text (no colour), one line a row."""
        return "\n".join("".join(text for text, _ in row) for row in self.rows())

    def rows(self) -> list[list[Run]]:
        """The figure as ``height`` rows of styled runs, each row ``width`` cells."""
        width, height = self.size
        f = self._fig
        if width < 8 or height < 4:
            return [[(" " * max(0, width), None)] for _ in range(max(0, height))]
        yticks, ylabels = f.yticks if f.yticks else ([], [])
        margin = max((len(s) for s in ylabels), default=0)
        cw = width - margin - 2                           # the canvas between │ and │
        top = 1 if f.title else 0
        ch = height - top - 3 - (1 if f.xlabel else 0)    # frame top, bottom, tick labels
        if cw < 2 or ch < 1:
            return [[(" " * width, None)] for _ in range(height)]
        x0, x1 = _limits([s.x for s in f.series], f.xlim)
        y0, y1 = _limits([s.y for s in f.series], f.ylim)
        nx, ny = 2 * cw, 4 * ch                           # braille dots across and down

        def px(x):
            return (np.asarray(x, dtype=float) - x0) / (x1 - x0) * (nx - 1)

        def py(y):
            return (y1 - np.asarray(y, dtype=float)) / (y1 - y0) * (ny - 1)

        dots = np.zeros((ch, cw), dtype=np.uint8)
        colour = np.full((ch, cw), -1, dtype=np.int16)    # index into `colours`
        chars = np.full((ch, cw), "", dtype=object)       # markers and lines, by cell
        colours: list[str | None] = []

        def colour_index(c: str | None) -> int:
            if c not in colours:
                colours.append(c)
            return colours.index(c)

        for s in f.series:
            k = colour_index(s.color)
            xs, ys = px(s.x), py(s.y)
            if s.marker == "line":
                cols, rows_ = _segment_dots(xs, ys, nx, ny)
            else:
                ok = np.isfinite(xs) & np.isfinite(ys)
                cols, rows_ = np.rint(xs[ok]).astype(int), np.rint(ys[ok]).astype(int)
                inside = (cols >= 0) & (cols < nx) & (rows_ >= 0) & (rows_ < ny)
                cols, rows_ = cols[inside], rows_[inside]
                if s.marker not in ("braille", "hd", "fhd", "dot"):
                    chars[rows_ // 4, cols // 2] = s.marker[:1]
                    colour[rows_ // 4, cols // 2] = k
                    continue
            if len(cols):
                cell_r, cell_c = rows_ // 4, cols // 2
                trace = np.zeros_like(dots)
                np.bitwise_or.at(trace, (cell_r, cell_c), _DOT_BITS[rows_ % 4, cols % 2])
                dots |= trace
                colour[trace > 0] = k

        line_cells = np.zeros((ch, cw), dtype=np.uint8)   # 1: ─, 2: │, 3: ┼
        line_colour = np.full((ch, cw), -1, dtype=np.int16)
        for y, c in f.hlines:
            r = int(np.rint(py(y))) // 4 if np.isfinite(y) else -1
            if 0 <= r < ch:
                line_cells[r] |= 1
                line_colour[r] = colour_index(c)
        for x, c in f.vlines:
            col = int(np.rint(px(x))) // 2 if np.isfinite(x) else -1
            if 0 <= col < cw:
                line_cells[:, col] |= 2
                line_colour[:, col] = colour_index(c)

        tick_rows: dict[int, str] = {}
        for t, lab in zip(yticks, ylabels):
            r = int(np.rint(py(t))) // 4 if np.isfinite(t) else -1
            if 0 <= r < ch:
                tick_rows.setdefault(r, lab)
        tick_cols: dict[int, str] = {}
        if f.xticks:
            for t, lab in zip(*f.xticks):
                col = int(np.rint(px(t))) // 2 if np.isfinite(t) else -1
                if 0 <= col < cw:
                    tick_cols.setdefault(col, lab)

        hline_rows = set(np.flatnonzero(line_cells[:, 0] & 1))
        vline_cols = set(np.flatnonzero(line_cells[0] & 2))
        out: list[list[Run]] = []
        if f.title:
            out.append([(_centre(f.title, width), None)])
        top = ["┬" if col in vline_cols else "─" for col in range(cw)]
        out.append([(" " * margin + "┌" + "".join(top) + "┐", None)])
        glyph = {1: "─", 2: "│", 3: "┼"}
        for r in range(ch):
            left = "├" if r in hline_rows else "┤" if r in tick_rows else "│"
            runs: list[Run] = [(tick_rows.get(r, "").rjust(margin) + left, None)]
            for cidx in range(cw):
                if chars[r, cidx]:
                    text, k = chars[r, cidx], int(colour[r, cidx])
                elif dots[r, cidx]:
                    text, k = chr(BRAILLE_BASE + int(dots[r, cidx])), int(colour[r, cidx])
                elif line_cells[r, cidx]:
                    text, k = glyph[int(line_cells[r, cidx])], int(line_colour[r, cidx])
                else:
                    text, k = " ", -1
                _append(runs, text, colours[k] if k >= 0 else None)
            _append(runs, "┤" if r in hline_rows else "│", None)
            out.append(runs)
        bottom = ["┴" if col in vline_cols else "─" for col in range(cw)]
        for col in tick_cols:
            bottom[col] = "┼" if col in vline_cols else "┬"
        out.append([(" " * margin + "└" + "".join(bottom) + "┘", None)])
        labels = [" "] * width
        last_end = -1
        for col, lab in sorted(tick_cols.items()):
            centre = margin + 1 + col
            start = min(max(0, centre - (len(lab) - 1) // 2), width - len(lab))
            if start <= last_end:                     # would touch the previous label
                continue
            labels[start:start + len(lab)] = list(lab)
            last_end = start + len(lab)
        out.append([("".join(labels)[:width], None)])
        if f.xlabel:
            out.append([(_centre(f.xlabel, width, margin + 1, cw), None)])
        return out


def _append(runs: list[Run], text: str, colour: str | None) -> None:
    if runs and runs[-1][1] == colour:
        runs[-1] = (runs[-1][0] + text, colour)
    else:
        runs.append((text, colour))


def _centre(text: str, width: int, start: int = 0, span: int | None = None) -> str:
    span = width - start if span is None else span
    text = text[:width]
    left = min(max(0, start + (span - len(text)) // 2), width - len(text))
    return (" " * left + text).ljust(width)


def _segment_dots(xs: np.ndarray, ys: np.ndarray, nx: int, ny: int
                  ) -> tuple[np.ndarray, np.ndarray]:
    """The dots (columns, rows) inside an ``nx`` × ``ny`` grid that the straight segments
    between consecutive finite points cross, one sample per dot along the longer axis."""
    ok = np.isfinite(xs) & np.isfinite(ys)
    # far-away points are pulled in (the segment's part inside the grid barely bends)
    xs = np.clip(np.where(ok, xs, 0.0), -nx, 2 * nx)
    ys = np.clip(np.where(ok, ys, 0.0), -ny, 2 * ny)
    pair = ok[:-1] & ok[1:]
    lone = ok & ~np.concatenate([[False], pair]) & ~np.concatenate([pair, [False]])
    a = np.flatnonzero(pair)
    dx, dy = xs[a + 1] - xs[a], ys[a + 1] - ys[a]
    steps = np.maximum(1, np.ceil(np.maximum(np.abs(dx), np.abs(dy)))).astype(int)
    seg = np.repeat(np.arange(len(a)), steps + 1)
    first = np.repeat(np.cumsum(steps + 1) - (steps + 1), steps + 1)
    frac = (np.arange(len(seg)) - first) / np.repeat(steps, steps + 1)
    cols = np.concatenate([xs[a][seg] + dx[seg] * frac, xs[lone]])
    rows = np.concatenate([ys[a][seg] + dy[seg] * frac, ys[lone]])
    cols, rows = np.rint(cols).astype(int), np.rint(rows).astype(int)
    inside = (cols >= 0) & (cols < nx) & (rows >= 0) & (rows < ny)
    return cols[inside], rows[inside]
