"""The right panel: the stage shown — its title, the banner of what failed or warned, and the
stage's matrices and plots (:class:`~thesis1.app.stage_view.StageView`)."""

from __future__ import annotations

from typing import Sequence

from rich.text import Text
from textual.app import ComposeResult
from textual.containers import Vertical
from textual.widgets import Static

from ..present.stage_sections import stage_title
from ..printable import printable
from ..stages import Run
from .banner import Banner, Problem
from .stage_view import StageView

__all__ = ["StagePanel"]


class StagePanel(Vertical):
    """Shows one stage of one run; nothing else."""

    def compose(self) -> ComposeResult:
        yield Static(id="stage-title", markup=False)
        yield Banner(id="banner")
        yield StageView(id="stage")

    def show(self, run: Run | None, stage: str, sets: int, numerical: bool,
             graphical: bool) -> None:
        title = Text(no_wrap=True, overflow="ellipsis")
        title.append(f" {stage} ", style="bold reverse")
        if run is not None and stage in run:
            title.append(f" {printable(stage_title(run[stage]))}")
        if run is not None and sets > 1:
            title.append(f"  · {printable(run.label)}", style="dim")
        self.query_one("#stage-title", Static).update(title)
        self.query_one(StageView).show(run, stage, numerical, graphical)

    def show_problems(self, problems: Sequence[Problem]) -> None:
        self.query_one(Banner).show([Problem(p.stage, p.severity, printable(p.text))
                                     for p in problems])
