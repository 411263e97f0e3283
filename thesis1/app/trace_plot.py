"""One panel of a RUN1/RUN2 response (a plotext figure on :class:`~thesis1.app.figure_plot.
FigurePlot`, drawn by the batch's :func:`~thesis1.present.plots.draw_panel`), and the keys
that zoom and pan its time axis.

The panel opens on :func:`thesis1.present.plots.default_window` (1.5 × the response's own
settling, capped at the record); the time keys act on every panel of the stage at
once, so displacement, velocity and effort keep one time axis:

=====================  ==========================================
``+`` (or ``=``)       zoom in: half the window, same start
``-``                  zoom out: twice the window (capped at the record)
``<`` / ``>``          pan by a quarter of the window
``*``                  the whole record; again: back to the default window
=====================  ==========================================

A screen gets them by inheriting :class:`TimeAxisKeys` and adding :data:`TIME_BINDINGS` to its
``BINDINGS``.  The legend is the panel's border title, a row of its own, so it never covers
data: the axis's quantity and unit and the traces first (they fit in 80 columns), then on the
first panel the stage's title and window ("RUN2 closed-loop response, 0–12 s of 500 s"); the
panel redraws itself when resized.
"""

from __future__ import annotations

from rich.text import Text

from ..present.plots import (
    clamp_window,
    default_window,
    draw_panel,
    legend_entries,
    panel_label,
    panels,
    window_text,
)
from .figure_plot import FigurePlot, legend_style
from .time_keys import (
    TIME_BINDINGS,
    TimeAxisKeys,
    pan_time,
    toggle_whole_record,
    zoom_time,
)

__all__ = ["TracePlot", "TimeAxisKeys", "TIME_BINDINGS", "zoom_time", "pan_time",
           "toggle_whole_record", "panel_height"]

def panel_height(count: int) -> str:
    """The CSS height of one of ``count`` stacked panels: a share of the screen's height (in
    ``vh``, so a resize re-sizes the panels), at most 30 % of it (RUN1's two panels would
    otherwise fill the screen and push the numbers out of sight), never below
    :attr:`TracePlot.MIN_ROWS`."""
    return f"{max(10, min(30, 84 // max(1, count)))}vh"


class TracePlot(FigurePlot):
    """The states of one panel (displacements, velocities, control effort) against time,
    one colour per state, axes labelled with units — :func:`thesis1.present.plots.draw_panel`.

    ``window`` is the time window the user chose with the time keys (None: the default one);
    it survives :meth:`show` (an edit re-runs the stages: the same window is kept, clipped to
    the new record).  ``share`` is how many panels the stage stacks (the height of each).
    """

    MIN_ROWS = 10

    def __init__(self, response, panel: str, title: str | None = None, share: int | None = None,
                 **kwargs) -> None:
        super().__init__(**kwargs)
        self.response = response
        self.panel = panel
        self.title = title
        self.window: tuple[float, float] | None = None
        if share is not None:
            self.styles.height = panel_height(share)

    @property
    def shown_window(self) -> tuple[float, float]:
        """The time window drawn: the user's (clipped to the record) or the default."""
        return clamp_window(self.response, self.window) if self.window is not None \
            else default_window(self.response)

    def _last(self) -> bool:
        return self.panel == panels(self.response)[-1]     # "time (s)" under the last only

    def figure_key(self):
        return (self.panel, self.shown_window, self._last())

    def drawer(self):
        response, panel, window, last = self.response, self.panel, self.shown_window, \
            self._last()
        # mono: trace k with marker k as well as its colour (a reader who cannot tell red
        # from green tells ⠤⠤ from ••), named in the legend — as the batch's text does
        return lambda fig, width, height: draw_panel(fig, response, panel, width=width,
                                                     height=height, window=window, xlabel=last,
                                                     mono=True)

    def draw(self) -> None:
        """The legend now, the panel for the widget's size (a plotext figure built in a
        worker, the samples thinned to what its width can show)."""
        window = self.shown_window
        self.border_title = self._legend(panel_label(self.response, self.panel, window), window)
        self.redraw()

    def _legend(self, label: str, window: tuple[float, float]) -> Text:
        t = Text(no_wrap=True, overflow="ellipsis")
        t.append(f"{label}:")
        for name, color, sample in legend_entries(self.response, self.panel, mono=True):
            t.append("  ")
            t.append(sample, style=legend_style(color))
            t.append(f" {name}")
        if self.title:
            t.append(f"   {self.title}, {window_text(self.response, window)}", style="bold")
        return t

    def show(self, response, panel: str, title: str | None) -> None:
        if response is not self.response:
            self.new_data()
        self.response, self.panel, self.title = response, panel, title
        self.draw()

    def set_window(self, window: tuple[float, float] | None) -> None:
        self.window = window
        self.draw()
