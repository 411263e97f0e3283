"""A widget that shows a :class:`thesis1.present.canvas.Canvas` through Textual's line API.

A subclass draws its figure on :attr:`CanvasPlot.canvas` in :meth:`CanvasPlot.draw` (the same
calls the batch makes on plotext) and calls :meth:`CanvasPlot.drawn`; the rows are turned
into strips once per drawing, size and theme, and every repaint after that (a neighbour's
layout, a border title) reuses them.
"""

from __future__ import annotations

from rich.segment import Segment
from rich.style import Style
from textual.strip import Strip
from textual.widget import Widget

from ..present.canvas import Canvas

__all__ = ["CanvasPlot", "RICH_COLOURS"]

#: plotext's colour names that the terminal (rich) calls otherwise.
RICH_COLOURS = {"orange": "dark_orange", "gray": "grey50"}


class CanvasPlot(Widget):
    """A figure of braille traces, markers and axes (see :mod:`thesis1.present.canvas`)."""

    DEFAULT_CSS = """
    CanvasPlot { height: 12; min-height: 10; width: 1fr; border-top: blank;
                 border-title-align: left; }
    """

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.canvas = Canvas()
        self.draws = 0                    # how many times the figure was drawn (tests)
        self._strips: tuple[tuple, list[Strip]] | None = None

    def on_mount(self) -> None:
        if self.size.width:               # else the first Resize draws it, at its real size
            self.draw()

    def on_resize(self) -> None:
        self.draw()

    def draw(self) -> None:               # the subclass's figure, then self.drawn()
        self.drawn()

    def drawn(self) -> None:
        """The figure on :attr:`canvas` changed: show it."""
        self.draws += 1
        self._strips = None
        self.refresh()

    def _lines(self) -> list[Strip]:
        width, height = self.size
        key = (self.draws, width, height, self.app.theme)
        if self._strips is None or self._strips[0] != key:
            self.canvas.plotsize(width, height)
            base = self.rich_style
            styles: dict[str | None, Style] = {None: base}

            def style(colour: str | None) -> Style:
                if colour not in styles:
                    styles[colour] = base + Style(color=RICH_COLOURS.get(colour, colour))
                return styles[colour]

            strips = [Strip([Segment(text, style(colour)) for text, colour in row], width)
                      for row in self.canvas.rows()]
            self._strips = (key, strips)
        return self._strips[1]

    def render_line(self, y: int) -> Strip:
        lines = self._lines()
        if 0 <= y < len(lines):
            return lines[y]
        return Strip.blank(self.size.width, self.rich_style)
