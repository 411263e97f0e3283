"""The s-plane of EIGEN and COE (the thesis's Fig. 4.1.1), drawn by the batch's
:func:`~thesis1.present.plots.draw_splane` on a :class:`~thesis1.app.figure_plot.FigurePlot`
(a plotext figure built in a worker).

Open-loop eigenvalues ``x``, desired poles ``o``, achieved closed-loop poles ``+`` (``⊕`` where
an achieved pole sits on its desired one) — :func:`thesis1.present.plots.draw_splane`.  When
the desired poles would crowd a corner of the whole plane (Model IV's open loop reaches
−3480 s⁻¹, its desired poles −1 … −5), a second plane below zooms on them.  Each plane's
legend is its border title, a row of its own; the planes redraw themselves when resized.
"""

from __future__ import annotations

from rich.text import Text
from textual.containers import Vertical

from ..present.plots import Box, draw_splane, pole_groups, splane_boxes, splane_marks
from .figure_plot import FigurePlot, legend_style

__all__ = ["SPlanePlot", "PlanePlot"]


class PlanePlot(FigurePlot):
    """One box of the s-plane."""

    DEFAULT_CSS = """
    PlanePlot { height: 16; min-height: 10; width: 1fr; border-top: blank;
                border-title-align: left; }
    """

    def __init__(self, value, box: Box, subtitle: str = "", **kwargs) -> None:
        super().__init__(**kwargs)
        self.value, self.box, self.subtitle = value, box, subtitle

    def figure_key(self):
        return (self.box,)

    def drawer(self):
        groups, box = pole_groups(self.value), self.box
        return lambda fig, width, height: draw_splane(fig, groups, box, width, height)

    def draw(self) -> None:
        """The legend (what :func:`draw_splane` draws in this box) now, the plane in a
        worker."""
        drawn = self._drawn()
        t = Text(no_wrap=True, overflow="ellipsis")
        t.append("s-plane" + (f", {self.subtitle}" if self.subtitle else "") +
                 ", Im s (rad/s):")
        for label, color, marker in drawn:
            t.append("  ")
            t.append(marker, style=legend_style(color))
            t.append(f" {label}")
        self.border_title = t
        self.redraw()

    def _drawn(self) -> list[tuple[str, str, str]]:
        """The legend entries of this box at this size, as :func:`draw_splane` draws them."""
        width, height = self.size
        return [(m.label, m.color, m.marker) for m in
                splane_marks(pole_groups(self.value), self.box, width or 80, height or 16)]

    def on_resize(self) -> None:
        self.draw()                       # the ⊕ cells depend on the size

    def show(self, value, box: Box, subtitle: str) -> None:
        if value is not self.value:
            self.new_data()
        self.value, self.box, self.subtitle = value, box, subtitle
        self.draw()


class SPlanePlot(Vertical):
    """One :class:`~thesis1.poles.SPlane` (a section of kind ``splane``): the whole plane
    and, when needed, a zoom near the desired poles; :meth:`show` replaces it."""

    DEFAULT_CSS = """
    SPlanePlot { height: auto; width: 1fr; }
    """

    def __init__(self, value, **kwargs) -> None:
        super().__init__(**kwargs)
        self.value = value

    def compose(self):
        for sub, box in splane_boxes(pole_groups(self.value)):
            yield PlanePlot(self.value, box, sub)

    def show(self, value) -> None:
        self.value = value
        boxes = splane_boxes(pole_groups(value))
        planes = list(self.query(PlanePlot))
        if len(planes) == len(boxes):
            for plane, (sub, box) in zip(planes, boxes):
                plane.show(value, box, sub)
            return
        self.remove_children()
        self.mount_all([PlanePlot(value, box, sub) for sub, box in boxes])
