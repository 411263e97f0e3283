"""One panel of a RUN1/RUN2 response drawn by plotext (textual-plotext)."""

from __future__ import annotations

from textual_plotext import PlotextPlot

from ..present.plots import draw_panel


class TracePlot(PlotextPlot):
    """The states of one panel (displacements, velocities, control effort) against time,
    one colour per state, axes labelled with units — :func:`thesis1.present.plots.draw_panel`."""

    DEFAULT_CSS = """
    TracePlot { height: 12; width: 1fr; }
    """

    def __init__(self, response, panel: str, title: str | None = None, **kwargs) -> None:
        super().__init__(**kwargs)
        self.response = response
        self.panel = panel
        self.title = title

    def on_mount(self) -> None:
        self.draw()

    def draw(self) -> None:
        """(Re)draw the panel; the samples are thinned to what the plot's width can show."""
        self.plt.clear_figure()
        draw_panel(self.plt, self.response, self.panel, self.title,
                   width=self.size.width or 120)       # min and max per column of the plot
        self.refresh()

    def show(self, response, panel: str, title: str | None) -> None:
        self.response, self.panel, self.title = response, panel, title
        self.draw()
