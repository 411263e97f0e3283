"""The stage panel: one stage's results under THESIS1's headings.

Matrices aligned in engineering notation (:class:`MatrixView`), the eigenvalue and mode tables
on EIGEN, the crate on COM, COE's answer to "WHICH ARE SAME AS DESIRED ONES ?" set apart (loud
when the check fails), and on RUN1/RUN2 one plot per panel (:class:`TracePlot`).  Switch 13
(numerical output) hides the numbers, leaving one summary line; switch 14 (graphical output)
hides the plots.  Nothing here computes: it shows a :class:`~thesis1.stages.Run`.
"""

from __future__ import annotations

from rich.text import Text
from textual.containers import VerticalScroll
from textual.widget import Widget
from textual.widgets import Static

from ..present.plots import panels
from ..report import stage_summary
from ..stages import Run
from .format import (coefficient_lines, crate_lines, eigenvalue_lines, mode_lines,
                     trace_lines)
from .matrix_view import MatrixView
from .trace_plot import TracePlot

VERDICT_HEADING = "WHICH ARE SAME AS DESIRED ONES ?"


def _lines(lines: list[str], classes: str = "table") -> Static:
    return Static(Text("\n".join(lines), no_wrap=True), classes=classes)


class StageView(VerticalScroll):
    """Shows ``run[stage]``; :meth:`show` rebuilds it."""

    DEFAULT_CSS = """
    StageView { width: 1fr; height: 1fr; overflow-x: auto; }
    """

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.run: Run | None = None
        self.stage: str | None = None
        self.numerical = True
        self.graphical = True

    # What is shown --------------------------------------------------------------------------

    def _section_widgets(self, section, stage: str) -> list[Widget]:
        kind, v = section.kind, section.value
        if kind == "text" and section.heading == VERDICT_HEADING:
            return []                      # COE's verdict is shown on its own, first
        out: list[Widget] = [Static(f"*** {section.heading} ***", classes="heading",
                                    markup=False)]
        if kind == "matrix":
            out.append(MatrixView(v, classes="matrix"))
        elif kind == "eigenvalues":
            out.append(_lines(eigenvalue_lines(v)))
        elif kind == "modes":
            out.append(_lines(mode_lines(v)))
        elif kind == "coefficients":
            out.append(_lines(coefficient_lines(v)))
        elif kind == "crate":
            out.append(_lines(crate_lines(v)))
        elif kind == "trace":
            out.append(_lines(trace_lines(v, max_rows=12, max_width=self._width())))
        else:
            cls = "warning" if section.heading in ("WARNING", "PARTIALLY CONTROLLABLE") \
                else "note"
            out.append(Static(str(v), classes=cls, markup=False))
        return out

    def _width(self) -> int:
        return max(20, self.scrollable_content_region.width - 1)

    def _plots(self, response, stage: str) -> list[Widget]:
        names = panels(response)
        height = max(8, (self.size.height - 2) // max(1, len(names))) if self.size.height \
            else 10
        out = []
        for i, name in enumerate(names):
            plot = TracePlot(response, name, f"{stage} {response.title}" if i == 0 else None,
                             classes="plot")
            plot.styles.height = height
            out.append(plot)
        return out

    def widgets_for(self, run: Run, stage: str) -> list[Widget]:
        """The widgets showing ``stage`` of ``run``."""
        out: list[Widget] = []
        if stage not in run:
            reason = run.error or "the run stopped before this stage"
            out.append(Static(f"{stage} was not reached.\n{reason}", classes="error",
                              markup=False))
            return out
        result = run[stage]
        if stage == "COE":
            cls = "verdict -ok" if result.status == "ok" else (
                "verdict -warn" if result.status == "warning" else "verdict -bad")
            text = result.verdict if result.status == "ok" else result.verdict.upper() \
                if result.status == "failed" else result.verdict
            out.append(Static(text, classes=cls, markup=False))
        else:
            out.append(Static(stage_summary(run, stage), classes="summary", markup=False))
        sections = result.sections()
        if stage in ("RUN1", "RUN2") and self.graphical:
            out += self._plots(result, stage)
        for section in sections:
            if not self.numerical and section.heading not in ("WARNING", "NOTE",
                                                              "PARTIALLY CONTROLLABLE"):
                continue
            out += self._section_widgets(section, stage)
        if run.error and run.error.startswith(f"{stage}:"):
            out.append(Static(run.error, classes="error", markup=False))
        return out

    def show(self, run: Run | None, stage: str, numerical: bool = True,
             graphical: bool = True) -> None:
        """Show ``stage`` of ``run`` (None: nothing computed yet).

        When the panel already shows the same kinds of widgets (the same stage after an edit),
        they are updated in place, which keeps the scroll position and is much faster than
        mounting new ones."""
        self.run, self.stage = run, stage
        self.numerical, self.graphical = numerical, graphical
        if run is None:
            new: list[Widget] = [Static("computing…", classes="summary")]
        else:
            new = self.widgets_for(run, stage)
        old = list(self.children)
        if [_shape(w) for w in old] == [_shape(w) for w in new]:
            for o, n in zip(old, new):
                _update(o, n)
            return
        with self.app.batch_update():
            self.remove_children()
            self.mount_all(new)
        self.scroll_home(animate=False)


def _shape(w: Widget) -> tuple:
    return type(w), tuple(sorted(w.classes)), getattr(w, "panel", None)


def _update(old: Widget, new: Widget) -> None:
    """Give ``old`` the content of ``new`` (same type and classes)."""
    if isinstance(old, TracePlot):
        old.show(new.response, new.panel, new.title)
        old.styles.height = new.styles.height
    elif isinstance(old, MatrixView):
        old.show(new.matrix)
    elif isinstance(old, Static):
        if old.content != new.content:
            old.update(new.content)
