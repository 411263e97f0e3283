"""plotext figures, one object per panel — the only place thesis1 makes a plotext figure.

plotext 5.x has no public way to make a figure of one's own: every module function
(``plotext.plot``, ``plotext.build`` …) draws on the one global figure ``plotext._global.figure``,
and ``plotext.subplots``/``plotext.subplot`` only split that same global figure (their sub-figures
share its master, its size and its "active" pointer).  Two panels drawn at once — the app draws in
worker threads, the batch writes its files — would draw on each other, so the old code held a
module lock around every figure.  :func:`new_figure` instead makes an independent figure from
``plotext._figure._figure_class``, the class behind the global figure (what textual-plotext does
for its widget), and turns off its terminal-size limit (``_limit_size``, what the public
``plotext.limitsize(False)`` does on the global one).  Those two private names are used here and
nowhere else; ``tests/present/test_plot_figure.py`` fails loudly if they change, and plotext is
pinned to ``>=5.3.2,<5.4`` (pyproject) so an upgrade is a deliberate step.  Everything after
:func:`new_figure` is the figure's public drawing methods (``plot``, ``scatter``, ``hline``,
``xlim``, ``yticks``, ``build`` …), the same names as plotext's module functions.

The listing's panels are drawn through a :class:`Sketch`, which records those calls and builds
the text a :func:`new_figure` builds from them — byte for byte — with less of plotext's
per-point Python: a line is handed over as the dots it lights, and a text drawn before (the
same calls on the same size) is not drawn again.  Plain text (the listing: :func:`drawn_text`
with ``mono``) is drawn without plotext at all when :mod:`.canvas` ports the calls (it ports
``build_plot`` for what the listing's panels call), by plotext and uncoloured otherwise.
"""

from __future__ import annotations

import contextvars
import itertools
import math
import threading
from collections import OrderedDict
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from .canvas import _cells, _near, line_dots, plain_text
from .html import uncolorize

__all__ = [
    "PLOTEXT_FAILURES",
    "PLOTEXT_VERSIONS",
    "Sketch",
    "drawn_text",
    "figure_text",
    "forget_built",
    "line_dots",
    "line_points",
    "new_figure",
    "not_drawn",
]

#: The plotext releases :func:`new_figure` is written for (the pin in pyproject).
PLOTEXT_VERSIONS = ("5.3.2", "5.4")

#: What plotext raises on extreme values (its tick rounding computes 10 ** digits).
PLOTEXT_FAILURES = (OverflowError, ValueError, ZeroDivisionError, IndexError)


def new_figure(width: int, height: int) -> Any:
    """A new plotext figure of its own, ``width`` × ``height`` characters (not limited to the
    terminal's size), in the ``clear`` theme (no background, so it reads on any terminal and
    page).  It shares nothing with plotext's global figure or with any other figure, so
    figures may be drawn in several threads at once.

    The one use of plotext's private ``_figure._figure_class`` and ``_limit_size`` (see the
    module's docstring for why)."""
    from plotext._figure import _figure_class

    fig = _figure_class()
    fig._limit_size(False, False)
    fig.plot_size(int(width), int(height))
    fig.theme("clear")
    return fig


def not_drawn(e: Exception) -> str:
    """The line shown in place of a figure plotext cannot scale."""
    return f" (figure not drawn: plotext cannot scale these values: {type(e).__name__}: {e})"


def figure_text(draw: Callable[[Any], None], width: int, height: int) -> str:
    """``draw`` called on a :func:`new_figure` of ``width`` × ``height``, built: its text with
    ANSI colour codes, or :func:`not_drawn`'s line when plotext cannot scale the values (e.g.
    1e-300 or 1e99)."""
    try:
        fig = new_figure(width, height)
        draw(fig)
        return fig.build()
    except PLOTEXT_FAILURES as e:
        return not_drawn(e)


#: Whether the text being drawn is plain (:func:`drawn_text` with ``mono``): a
#: :meth:`Sketch.build` inside it then builds plain text itself (:mod:`.canvas`).
_PLAIN: contextvars.ContextVar[bool] = contextvars.ContextVar("plain", default=False)


def drawn_text(build: Callable[[], Sequence[str]], mono: bool) -> str:
    """The lines ``build`` returns — each figure in them drawn on a :func:`new_figure` of its
    own and built — joined; without colour codes when ``mono``; or :func:`not_drawn`'s line
    when plotext cannot scale the values.  (No lock: figures share nothing.)  When ``mono``,
    each :class:`Sketch` built inside ``build`` gives its plain text directly
    (:meth:`Sketch.build`)."""
    token = _PLAIN.set(bool(mono))
    try:
        text = "\n".join(build())
    except PLOTEXT_FAILURES as e:
        return not_drawn(e)
    finally:
        _PLAIN.reset(token)
    return uncolorize(text) if mono else text


# -- the listing's panels: drawn with only the points plotext can show, each text built once -----

def _dots(marker: str | None) -> tuple[int, int]:
    """Dots a character of plotext's canvas holds across and up for ``marker``: 2 × 4 for
    braille, 2 × 3 for fhd, 2 × 2 for hd, else 1 × 1 (plotext 5.3's ``marker_factor``)."""
    return {"braille": (2, 4), "fhd": (2, 3), "hd": (2, 2)}.get(marker or "", (1, 1))


def _plot_columns(width: int, ylabels: Sequence[str], marker: str | None) -> int:
    """The columns of dots a line in plotext's canvas has across a panel ``width`` characters
    wide whose y tick labels are ``ylabels``: the panel less its two side frames and the
    labels' width (plotext 5.3's ``build_plot``: ``width - sum(yaxes) - sum(width_ylabels)``),
    times the dots a character holds across (:func:`_dots`)."""
    columns = int(width) - 2 - max((len(str(v)) for v in ylabels), default=0)
    return columns * _dots(marker)[0]


def _plot_rows(height: int, xlabels: Sequence[str], title: bool, xlabel: bool,
               marker: str | None) -> int:
    """The rows of dots of plotext's canvas in a panel ``height`` characters tall: less its
    top and bottom frames, the x tick labels' row (when there are labels), the row of the
    title and the row of the x label (plotext 5.3's ``build_plot``: ``height - sum(xaxes) -
    sum(height_xlabels) - height_highbar - height_lowbar``), times the dots a character holds
    up (:func:`_dots`)."""
    rows = int(height) - 2 - int(len(xlabels) > 0) - int(title) - int(xlabel)
    return rows * _dots(marker)[1]


def line_points(x: Sequence[float], y: Sequence[float], xlim: tuple[float, float],
                columns: int) -> list[int]:
    """The indices of the points of a line (plotext's ``plot``: consecutive points joined)
    that draw the same cells as all of them on a canvas ``columns`` dots wide over ``xlim``:
    of each run of consecutive points in one column, the first, the lowest, the highest and
    the last.

    Why the same: plotext puts point k in column ⌊½ + (columns − 1)(x_k − lo)/(hi − lo)⌋
    (rounded to 8 decimals first, as here) and its row by the same monotone rule, then joins
    consecutive points by a line of cells; the joins inside one column light every row from
    the run's lowest to its highest, which first → lowest → highest → last lights too (in
    either order of the two), and the joins between columns start and end at the same points
    as before.  So a resonance peak keeps its row, and its column, exactly.  Every index
    (nothing thinned) when a value is not finite or ``xlim`` is empty."""
    count = len(x)
    lo, hi = float(xlim[0]), float(xlim[1])
    if count <= 4 or columns < 1 or not hi > lo or not (math.isfinite(lo) and math.isfinite(hi)):
        return list(range(count))
    xv, yv = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if len(yv) != count or not (np.all(np.isfinite(yv)) and np.all(np.isfinite(xv))):
        return list(range(count))
    if not _near(xv, lo, hi - lo):
        return list(range(count))
    col = _cells(xv, lo, hi - lo, columns - 1)
    starts = [0, *(np.flatnonzero(np.diff(col)) + 1).tolist(), count]
    keep: list[int] = []
    for a, b in itertools.pairwise(starts):
        if b - a <= 4:
            keep.extend(range(a, b))
            continue
        run = yv[a:b]
        i, j = a + int(run.argmin()), a + int(run.argmax())
        keep.extend(sorted({a, i, j, b - 1}))
    return keep


def _scatter_of(x: list[float], y: list[float], xlim: tuple, ylim: tuple, columns: int,
                rows: int) -> tuple[list[float], list[float]] | None:
    """The line through (x, y) as the points of a scatter lighting the same dots of a canvas
    ``columns`` × ``rows`` dots over ``xlim`` × ``ylim``: one point in the middle of each dot
    it lights inside the canvas (each checked to fall back into its dot), or None when that
    cannot be done exactly or cheaply (a value not finite or beyond three spans of its axis,
    an axis of one dot, nothing inside)."""
    xlo, xhi = float(xlim[0]), float(xlim[1])
    ylo, yhi = float(ylim[0]), float(ylim[1])
    xv, yv = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if columns < 2 or rows < 2 or not (xhi > xlo and yhi > ylo) or \
            not all(math.isfinite(v) for v in (xlo, xhi, ylo, yhi)) or \
            not (np.all(np.isfinite(xv)) and np.all(np.isfinite(yv))):
        return None
    xspan, yspan, bx, by = xhi - xlo, yhi - ylo, columns - 1, rows - 1
    if not (_near(xv, xlo, xspan) and _near(yv, ylo, yspan)):
        return None                       # a line far off the canvas: plotext's own way
    dx, dy = line_dots(_cells(xv, xlo, xspan, bx), _cells(yv, ylo, yspan, by))
    inside = (dx >= 0) & (dx < columns) & (dy >= 0) & (dy < rows)
    cells = np.unique(dx[inside] * rows + dy[inside])
    if not len(cells):
        return None
    px = xlo + (cells // rows) * (xspan / bx)
    py = ylo + (cells % rows) * (yspan / by)
    if not np.array_equal(_cells(px, xlo, xspan, bx) * rows + _cells(py, ylo, yspan, by),
                          cells):
        return None                                            # pragma: no cover
    return px.tolist(), py.tolist()


#: What a :class:`Sketch` records: plotext's drawing and layout methods the panels use.
_RECORDED = frozenset({"plot", "scatter", "hline", "vline", "xlim", "ylim", "xticks",
                       "yticks", "xlabel", "title"})
#: Built texts kept (the listing draws some figures twice: a model's two pole sets share its
#: open loop, so its s-plane of the eigenvalues and its RUN1).
_BUILT_KEEP = 64
_built: OrderedDict[str, str] = OrderedDict()
_built_lock = threading.Lock()


def forget_built() -> None:
    """Forget every text :class:`Sketch` has built (a benchmark timing the drawing itself)."""
    with _built_lock:
        _built.clear()


class Sketch:
    """A panel's plotext calls, recorded, and built into the text a :func:`new_figure` of
    ``width`` × ``height`` would build from them — byte for byte — at less cost:

    * each line (``plot``) is handed over as the dots it lights (a ``scatter``,
      :func:`line_dots`), or else with only the points plotext can show
      (:func:`line_points`), when the panel's limits and tick labels are set (else as it is);
    * the text is built once for the same calls on the same size (a model's two pole sets
      draw the same open-loop figures): the calls' ``repr`` is the key, so only calls that
      would draw the same text share one; plain and coloured texts apart;
    * plain text (``build(plain=True)``, or inside :func:`drawn_text` with ``mono``) is drawn
      by :func:`.canvas.plain_text` when it ports the calls — plotext's text, uncoloured,
      byte for byte — else by plotext and uncoloured.

    Only the drawing methods in :data:`_RECORDED` exist on it (what the listing's panels
    call: ``plot``, ``scatter``, ``hline``, ``vline``, ``xlim``, ``ylim``, ``xticks``,
    ``yticks``, ``xlabel``, ``title``); each returns None, as plotext's do."""

    def __init__(self, width: int, height: int):
        self.width, self.height = int(width), int(height)
        self.calls: list[tuple[str, tuple, dict]] = []

    def __getattr__(self, name: str):
        if name not in _RECORDED:
            raise AttributeError(name)

        def record(*args, **kwargs) -> None:
            self.calls.append((name, args, kwargs))
        return record

    def _last(self, name: str) -> tuple | None:
        return next((args for n, args, _ in reversed(self.calls) if n == name), None)

    def thinned(self) -> list[tuple[str, tuple, dict]]:
        """The recorded calls, each line (``plot``) drawn as plotext would draw it with less
        work, when the panel's x and y limits and tick labels are set: as the dots it lights
        (a ``scatter`` of one point in each, :func:`line_dots`), else with only the points
        it needs (:func:`line_points`)."""
        xlim, ylim = self._last("xlim"), self._last("ylim")
        yticks, xticks = self._last("yticks"), self._last("xticks")
        if xlim is None or yticks is None or len(xlim) != 2 or len(yticks) != 2:
            return self.calls
        title = self._last("title") is not None
        xlabel = self._last("xlabel") is not None
        out = []
        for name, args, kwargs in self.calls:
            if name == "plot" and len(args) == 2 and len(args[0]) > 1:
                marker = kwargs.get("marker")
                columns = _plot_columns(self.width, yticks[1], marker)
                x, y = args
                dots = None
                if ylim is not None and len(ylim) == 2 and xticks is not None and \
                        len(xticks) == 2 and marker is not None and \
                        set(kwargs) <= {"marker", "color"}:
                    rows = _plot_rows(self.height, xticks[1], title, xlabel, marker)
                    dots = _scatter_of(x, y, xlim, ylim, columns, rows)
                if dots is not None:
                    name, args = "scatter", dots
                else:
                    x, y = list(x), list(y)
                    keep = line_points(x, y, xlim, columns)
                    if len(keep) < len(x):
                        args = ([x[k] for k in keep], [y[k] for k in keep])
            out.append((name, args, kwargs))
        return out

    def build(self, plain: bool | None = None) -> str:
        """The text of the recorded calls on a new figure: with plotext's colour codes, or
        when ``plain`` without them (what :func:`~.html.uncolorize` leaves of it), drawn by
        :func:`.canvas.plain_text` when it draws these calls, else by plotext.  ``plain``
        None: as the :func:`drawn_text` it is built in says (plain when ``mono``)."""
        plain = _PLAIN.get() if plain is None else plain
        if plain:
            text = plain_text(self.width, self.height, self.calls)
            if text is not None:
                return text
        calls = self.thinned()
        key = repr((bool(plain), self.width, self.height, calls))
        with _built_lock:
            text = _built.get(key)
            if text is not None:
                _built.move_to_end(key)
                return text
        fig = new_figure(self.width, self.height)
        for name, args, kwargs in calls:
            getattr(fig, name)(*args, **kwargs)
        text = fig.build()
        if plain:
            text = uncolorize(text)
        with _built_lock:
            _built[key] = text
            while len(_built) > _BUILT_KEEP:
                _built.popitem(last=False)
        return text
