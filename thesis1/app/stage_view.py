"""The stage panel: one stage's results under THESIS1's headings.

Each :class:`~thesis1.present.results.Section` (from the one dispatch,
:func:`thesis1.present.results.sections`) is drawn by its kind — a matrix as a
:class:`MatrixView` (engineering notation, one precision for the panel), the tables
(eigenvalues, modes, crate, damping coefficients, the sampled trace) by
:mod:`thesis1.present.tables`, the s-plane as a :class:`SPlanePlot` — and coloured by its role:
a verdict (COE's answer to "WHICH ARE SAME AS DESIRED ONES ?") is set apart first, framed green
when it passed and loudly when it did not; a warning in the warning colour; a note plain.  On
RUN1/RUN2 one plot per panel
(:class:`TracePlot`).  Switch 13 (numerical output) hides the numbers, leaving the summary
line, the verdicts, warnings and notes; switch 14 (graphical output) hides the plots.  Nothing
here computes: it shows a :class:`~thesis1.stages.Run`.

The presenters and the plot widgets are imported when a run is first shown, not with the
module: the app's first screen ("computing…") needs none of them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from rich.text import Text
from textual.containers import VerticalScroll
from textual.widget import Widget
from textual.widgets import Static

from ..printable import printable

if TYPE_CHECKING:
    from ..present.results import Section
    from ..stages import Run
    from .matrix_view import MatrixView

#: The CSS class of a text section, by its role (a ``Role`` is its ``str`` value).
_TEXT_CLASS = {"warning": "warning", "note": "note", "content": "note"}


def _lines(lines: list[str], classes: str = "table") -> Static:
    return Static(Text("\n".join(lines), no_wrap=True), classes=classes)


def _table(lines: list[str], classes: str = "table") -> list[Widget]:
    """A table's rows never wrap: as wide as its widest row, the panel scrolls sideways to
    it (its scroll bar says so).  The parenthesised note under a table (which samples are
    shown) is a sentence: wrapped at words under it, so that it neither cuts a word nor widens
    the table."""
    end = len(lines)
    while end > 1 and lines[end - 1].startswith(" (") and lines[end - 1].rstrip().endswith(")"):
        end -= 1
    out: list[Widget] = [_lines(lines[:end], classes)]
    if end < len(lines):
        out.append(Static(" ".join(line.strip() for line in lines[end:]), classes="note",
                          markup=False))
    return out


def verdict_class(section: Section, result) -> str:
    """``verdict -ok`` when the check passed; ``-warn`` when it did not but the stage still
    counts as passed (digits lost); ``-bad`` when it failed."""
    if section.ok:
        return "verdict -ok"
    return "verdict -warn" if getattr(result, "ok", False) else "verdict -bad"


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

    def _section_widgets(self, section: Section, matrices: list[MatrixView]) -> list[Widget]:
        from ..present.results import Kind
        from ..present.tables import screen, section_lines
        from .matrix_view import MatrixView
        from .splane_plot import SPlanePlot

        kind = section.kind
        if kind == Kind.SPLANE and not self.graphical:
            return []
        out: list[Widget] = [Static(f"*** {printable(section.heading)} ***",
                                    classes="heading", markup=False)]
        if kind == Kind.MATRIX:
            out.append(MatrixView(section.value, peers=matrices, classes="matrix"))
        elif kind == Kind.SPLANE:
            out.append(SPlanePlot(section.value, classes="plot"))
        elif kind == Kind.TEXT:
            lines = [printable(line) for line in str(section.value).split("\n")]
            role = _TEXT_CLASS.get(section.role, "note")
            if len(lines) == 1:                 # a sentence: wrapped at words
                out.append(Static(lines[0], classes=role, markup=False))
            else:                               # a table (STEP MEASURES, T_ij(s)): rows whole
                out += _table(lines, f"table {role}")
        else:
            out += _table(section_lines(section, screen(self._width())))
        return out

    def _width(self) -> int:
        return max(20, self.scrollable_content_region.width - 1)

    def _plots(self, response, stage: str) -> list[Widget]:
        from ..present.plots import panels
        from ..present.stage_sections import stage_title
        from .trace_plot import TracePlot

        names = panels(response)
        title = f"{stage} {stage_title(response)}"
        return [TracePlot(response, name, title if i == 0 else None, share=len(names),
                          classes="plot")
                for i, name in enumerate(names)]

    def widgets_for(self, run: Run, stage: str) -> list[Widget]:
        """The widgets showing ``stage`` of ``run``."""
        from ..present.findings import stopped_text
        from ..present.results import Role, sections, stage_summary

        if stage not in run:
            reason = stopped_text(run.error) if run.error is not None else \
                "the run stopped before this stage"
            return [Static(f"{stage} was not reached.\n{printable(reason)}", classes="error",
                           markup=False)]
        result = run[stage]
        shown = sections(result)
        verdicts = [s for s in shown if s.role == Role.VERDICT]
        out: list[Widget] = [Static(printable(str(s.value)), classes=verdict_class(s, result),
                                    markup=False) for s in verdicts]
        if not verdicts:
            out.append(Static(printable(stage_summary(run, stage)), classes="summary",
                              markup=False))
        if stage in ("RUN1", "RUN2") and self.graphical:
            out += self._plots(result, stage)
        if stage == "FREQ" and self.graphical:
            from ..present.bode import bode_panels
            from ..present.plots import drawn_text

            # open and closed loop each with its own marker (the batch text's) in its colour,
            # the legend naming the marker: told apart without telling red from blue
            text = drawn_text(lambda: bode_panels(result, self._width(), mono=True), mono=False)
            out.append(Static(Text.from_ansi(text), classes="plot"))
        if stage == "MARGINS" and self.graphical:
            from ..present.margins import sensitivity_panels
            from ..present.plots import drawn_text

            # σ̄(S) and σ̄(T) each with its own marker in its colour, as FREQ's panels
            text = drawn_text(lambda: sensitivity_panels(result, self._width(), mono=True),
                              mono=False)
            out.append(Static(Text.from_ansi(text), classes="plot"))
        matrices: list[MatrixView] = []
        for section in shown:
            if section.role == Role.VERDICT:
                continue                   # shown on its own, first
            if not self.numerical and section.role == Role.CONTENT:
                continue
            out += self._section_widgets(section, matrices)
        if run.error is not None and run.error.stage == stage:
            out.append(Static(printable(stopped_text(run.error)), classes="error", markup=False))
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
    """Give ``old`` the content of ``new`` (same type and classes).  A text is updated without
    the plot and matrix widgets' modules (the first frame's "computing…" needs none)."""
    if type(old) is Static:
        if old.content != new.content:
            old.update(new.content)
        return
    from .matrix_view import MatrixView
    from .splane_plot import SPlanePlot
    from .trace_plot import TracePlot

    if isinstance(old, TracePlot):
        old.show(new.response, new.panel, new.title)
    elif isinstance(old, MatrixView):
        old.show(new.matrix)
    elif isinstance(old, SPlanePlot):
        old.show(new.value)
    elif isinstance(old, Static):
        if old.content != new.content:
            old.update(new.content)
