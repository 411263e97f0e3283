"""The right panel: the stage shown — its title, the banner of what failed or warned, and the
stage's matrices and plots (:class:`~thesis1.app.stage_view.StageView`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from rich.text import Text
from textual.app import ComposeResult
from textual.containers import Vertical
from textual.reactive import var
from textual.widgets import Static

from ..printable import printable
from .banner import Banner, Problem
from .stage_view import StageView

if TYPE_CHECKING:
    from ..stages import Run

__all__ = ["StagePanel", "Shown"]


@dataclass(frozen=True)
class Shown:
    """What of the model decides how its stages are shown: its pole sets (the run's label
    when more than one), INTER 13 (the matrices) and 14 (the plots)."""

    sets: int = 1
    numerical: bool = True
    graphical: bool = True


class StagePanel(Vertical):
    """Shows one stage of one run; nothing else.

    Its state is reactive (``var``: it draws its children, it renders nothing itself) and
    bound from the screen (``data_bind``): the screen assigns the
    run, the stage, what the model shows and the problems; the panel draws itself."""

    #: The run shown (None while the first is being computed).
    run: var[Run | None] = var(None, always_update=True, init=False)
    #: The stage shown.
    stage: var[str] = var("ABMAT", init=False)
    #: The model's pole sets and output switches.
    shown: var[Shown] = var(Shown, init=False)
    #: What failed or warned in the run (the banner's lines).
    problems: var[tuple[Problem, ...]] = var(tuple, init=False)

    def compose(self) -> ComposeResult:
        yield Static(id="stage-title", markup=False)
        yield Banner(id="banner").data_bind(StagePanel.problems)
        yield StageView(id="stage")

    def on_mount(self) -> None:
        self.draw()

    def watch_run(self) -> None:
        self.draw()

    def watch_stage(self) -> None:
        self.draw()

    def watch_shown(self) -> None:
        self.draw()

    def draw(self) -> None:
        """The title and the stage's view, for the run and stage now assigned."""
        views = self.query(StageView)
        if not views:
            return                      # not composed yet: on_mount draws
        run, stage = self.run, self.stage
        title = Text(no_wrap=True, overflow="ellipsis")
        title.append(f" {stage} ", style="bold reverse")
        if run is not None and stage in run:
            from ..present.stage_sections import stage_title

            title.append(f" {printable(stage_title(run[stage]))}")
        if run is not None and self.shown.sets > 1:
            title.append(f"  · {printable(run.label)}", style="dim")
        self.query_one("#stage-title", Static).update(title)
        views.first().show(run, stage, self.shown.numerical, self.shown.graphical)
