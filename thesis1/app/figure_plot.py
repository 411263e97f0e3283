"""A widget showing one plotext figure (:func:`thesis1.present.plots.new_figure`), built off
the event loop and kept by size.

A subclass says what it draws — :meth:`FigurePlot.figure_key` (what the picture depends on,
besides the size) and :meth:`FigurePlot.drawer` (a function drawing it on a plotext figure, reading
only data that does not change) — and calls :meth:`FigurePlot.redraw` when either changes; a
resize redraws by itself.  A figure not seen at this size before is built by plotext in a thread
worker (one per widget: a newer request replaces an older one), so keys, edits and the rest of
the screen never wait for plotext (the worker starts after the next refresh, so the screen first
shows what else changed); until it arrives the previous picture stays, drawn dim.  The last
:data:`FigurePlot.CACHE_SIZE` pictures (ANSI text read by rich's ``Text.from_ansi``) are kept,
so going back to a size or a window shows at once.  Lines are turned into strips once per
picture and theme; a repaint for another reason (a neighbour, the border title) reuses them.
"""

from __future__ import annotations

from collections import OrderedDict
from typing import Any, Callable, Hashable

from rich.segment import Segment
from rich.style import Style
from rich.text import Text
from textual.message import Message
from textual.strip import Strip
from textual.widget import Widget

from ..present.plots import figure_text, legend_style

__all__ = ["FigurePlot", "legend_style"]

Drawer = Callable[[Any, int, int], Any]


class FigurePlot(Widget):
    """One plotext figure, as big as the widget (see the module's docstring)."""

    DEFAULT_CSS = """
    FigurePlot { height: 12; min-height: 10; width: 1fr; border-top: blank;
                 border-title-align: left; }
    """

    #: Pictures kept per widget (sizes × windows × data).
    CACHE_SIZE = 8

    class Built(Message):
        """A worker built the picture ``key``: its ``lines``."""

        def __init__(self, key: Hashable, lines: list[Text]) -> None:
            super().__init__()
            self.key, self.lines = key, lines

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.draws = 0                    # pictures shown (tests count them)
        self.builds = 0                   # pictures built by plotext (tests count them)
        self._cache: OrderedDict[Hashable, list[Text]] = OrderedDict()
        self._wanted: Hashable | None = None
        self._shown: tuple[Hashable, list[Text]] | None = None
        self._strips: tuple[tuple, list[Strip]] | None = None
        self._generation = 0

    # -- what a subclass says ---------------------------------------------------------------

    def figure_key(self) -> Hashable:
        """What the picture depends on besides the widget's size (a subclass adds its window,
        its box …); :meth:`new_data` tells that the data behind it changed."""
        return ()

    def drawer(self) -> Drawer | None:
        """A function ``draw(fig, width, height)`` drawing the picture on a plotext figure
        (run in a worker thread: it must read only data that will not change), or None."""
        return None

    def draw(self) -> None:
        """The subclass's border title, then :meth:`redraw` (called on mount)."""
        self.redraw()

    # -- the machinery ----------------------------------------------------------------------

    def new_data(self) -> None:
        """The data behind the picture changed: forget the pictures kept."""
        self._generation += 1
        self._cache.clear()

    def on_mount(self) -> None:
        self.draw()

    def on_resize(self) -> None:
        self.redraw()

    @property
    def wanted_key(self) -> Hashable | None:
        """The key of the picture the widget should show now (None before it has a size)."""
        width, height = self.size
        if not width or not height:
            return None
        return (self._generation, self.figure_key(), width, height)

    @property
    def shown_key(self) -> Hashable | None:
        """The key of the picture shown (None before the first one arrives)."""
        return self._shown[0] if self._shown is not None else None

    def redraw(self) -> None:
        """Show the picture for the current data and size: from the cache, or built by plotext
        in a thread worker."""
        key = self.wanted_key
        if key is None:
            return
        if key != self._wanted:
            self._wanted = key
            self.refresh()                # the picture shown is dim until the new one comes
        if self._shown is not None and self._shown[0] == key:
            return
        lines = self._cache.get(key)
        if lines is not None:
            self._cache.move_to_end(key)
            self._show(key, lines)
            return
        draw = self.drawer()
        if draw is None:
            return
        width, height = key[-2], key[-1]
        # after the next refresh: the screen shows what changed (the numbers, the legend)
        # before plotext's thread competes with it for the interpreter
        self.call_after_refresh(self._start, key, draw, width, height)

    def _start(self, key: Hashable, draw: Drawer, width: int, height: int) -> None:
        if key != self._wanted or not self.is_attached:
            return                        # a newer picture was asked for meanwhile
        self.run_worker(lambda: self._build(key, draw, width, height), name="figure",
                        group="figure", thread=True, exclusive=True)

    def _build(self, key: Hashable, draw: Drawer, width: int, height: int) -> None:
        """In the worker thread: plotext builds the picture, rich reads its ANSI codes."""
        text = figure_text(lambda fig: draw(fig, width, height), width, height)
        text = text[:-1] if text.endswith("\n") else text     # plotext ends with one
        self.post_message(self.Built(key, Text.from_ansi(text).split("\n", allow_blank=True)))

    def on_figure_plot_built(self, message: Built) -> None:
        message.stop()
        self.builds += 1
        self._cache[message.key] = message.lines
        while len(self._cache) > self.CACHE_SIZE:
            self._cache.popitem(last=False)
        if message.key == self._wanted:
            self._show(message.key, message.lines)

    def _show(self, key: Hashable, lines: list[Text]) -> None:
        self._shown = (key, lines)
        self._strips = None
        self.draws += 1
        self.refresh()

    @property
    def stale(self) -> bool:
        """The picture shown is not the one asked for (its data, window or size changed and
        the new one is being built): it is drawn dim until the new one arrives."""
        return self._shown is not None and self._shown[0] != self._wanted

    def _lines(self) -> list[Strip]:
        if self._shown is None:
            return []
        width = self.size.width
        stale = self.stale
        key = (self._shown[0], width, self.app.theme, stale)
        if self._strips is None or self._strips[0] != key:
            base = self.rich_style
            post = Style(dim=True) if stale else None
            console = self.app.console
            strips = [Strip(list(Segment.apply_style(line.render(console, end=""), base, post)))
                      .adjust_cell_length(width, base) for line in self._shown[1]]
            self._strips = (key, strips)
        return self._strips[1]

    def render_line(self, y: int) -> Strip:
        lines = self._lines()
        if 0 <= y < len(lines):
            return lines[y]
        return Strip.blank(self.size.width, self.rich_style)
