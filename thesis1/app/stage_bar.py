"""The stage bar: ABMAT · EIGEN · RUN1 · … · RUN2, the stage being read marked, the stages whose
check failed or that warned marked too; a click on a name goes to that stage."""

from __future__ import annotations

from typing import Mapping

from rich.text import Text
from textual import events
from textual.reactive import reactive
from textual.widget import Widget

from .messages import StageSelected

#: What the bar appends to a stage's name: a failed check or a stopped run, a warning.
MARKS = {"failed": "✗", "warning": "!"}


class StageBar(Widget):
    """THESIS1's stages in its order; the current one reversed, unreached ones dimmed, the one
    that stopped the run or whose check failed in red with ✗, one that warned in yellow
    with !.

    Its state is reactive and bound from the screen (``data_bind``): the screen assigns its
    own stage, busy flag, marks…, the bar redraws itself; nothing calls it."""

    DEFAULT_CSS = """
    StageBar { height: 1; width: 1fr; }
    """

    #: The stages of the model shown (none until the screen has them: the first frame comes
    #: before the engine is imported).
    names: reactive[tuple[str, ...]] = reactive(tuple)
    #: The stage being read.
    stage: reactive[str] = reactive("ABMAT")
    #: The stages the last run reached.
    reached: reactive[frozenset[str]] = reactive(frozenset())
    #: Stage → "failed" or "warning".
    problems: reactive[Mapping[str, str]] = reactive(dict)
    #: The run stopped: the stages after the failed one are struck through.
    stopped: reactive[bool] = reactive(False)
    #: The engine is computing a run for the latest edit.
    busy: reactive[bool] = reactive(False)
    #: How long the engine has been computing, once it is over a second ("3 s").
    progress: reactive[str] = reactive("")

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self._spans: list[tuple[int, int, str]] = []

    @property
    def index(self) -> int:
        return self.names.index(self.stage) if self.stage in self.names else 0

    @property
    def current(self) -> str:
        return self.names[self.index] if self.names else self.stage

    @property
    def failed(self) -> str | None:
        """The first stage marked failed, or None."""
        return next((s for s in self.names if self.problems.get(s) == "failed"), None)

    def render(self) -> Text:
        width = self.size.width or 80
        names = sum(len(n) for n in self.names) + sum(len(MARKS.get(p, ""))
                                                       for p in self.problems.values())
        gaps = len(self.names) - 1
        note = f"computing… {self.progress}".strip() if self.busy else ""
        busy = len(note) + 2 if self.busy else 0
        wide = names + 3 * gaps + 2 + busy <= width
        sep = " · " if wide else ("·" if names + gaps + busy <= width else "")
        out = Text(no_wrap=True, overflow="ellipsis")
        self._spans = []
        for i, name in enumerate(self.names):
            if i and sep:
                out.append(sep, style="dim")
            problem = self.problems.get(name)
            label = name + MARKS.get(problem, "")
            style = ""
            if problem == "failed":
                style = "bold red"
            elif problem == "warning":
                style = "bold yellow"
            elif name not in self.reached:
                style = "dim strike" if self.stopped else "dim"
            if i == self.index:
                style = (style + " bold reverse").strip()
                label = f"[{label}]" if wide else label
            start = len(out)
            out.append(label, style=style)
            self._spans.append((start, len(out), name))
        if self.busy:
            short = f" …{self.progress}" if self.progress else " …"
            out.append(f"  {note}" if len(out) + len(note) + 2 <= width else short,
                       style="italic")
        return out

    def on_click(self, event: events.Click) -> None:
        for start, end, name in self._spans:
            if start <= event.x < end:
                self.post_message(StageSelected(name))
                return
