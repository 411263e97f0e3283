"""The banner over the stage panel: what in the last run failed or warned, until the next run."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Sequence

from rich.text import Text
from textual import events
from textual.reactive import reactive
from textual.widget import Widget

from ..printable import printable
from .messages import StageSelected
from .stage_bar import MARKS

if TYPE_CHECKING:
    from ..stages import Run

MAX_LINES = 3


@dataclass(frozen=True)
class Problem:
    """One thing the user must not miss: ``stage`` (its name), ``severity`` ("failed" or
    "warning") and its line, ``"STAGE: …"`` (the presenters' words)."""

    stage: str
    severity: str
    text: str


def run_problems(run: Run | None) -> list[Problem]:
    """What the banner and the stage bar show for ``run``: a stage that stopped the run, a
    check that did not pass (a section of role VERDICT with ``ok`` False: "failed" when the
    stage's result is not ``ok`` either, else "warning"), and every WARNING section."""
    if run is None:
        return []
    from ..present.findings import stopped_text
    from ..present.results import Role, sections

    out: list[Problem] = []
    for name, result in run.stages.items():
        try:
            shown = sections(result)
        except Exception:           # a presenter's problem must not hide the others
            continue
        for s in shown:
            if s.role == Role.VERDICT and s.ok is False:
                severity = "failed" if getattr(result, "ok", False) is False else "warning"
                out.append(Problem(name, severity, f"{name}: {s.value}"))
            elif s.role == Role.WARNING:         # its words are "STAGE: …" already
                out.append(Problem(name, "warning", str(s.value)))
    if run.error is not None:
        out.insert(0, Problem(run.error.stage, "failed", stopped_text(run.error)))
    return out


def stage_marks(problems: Sequence[Problem]) -> dict[str, str]:
    """Stage → its worst problem ("failed" over "warning")."""
    marks: dict[str, str] = {}
    for p in problems:
        if marks.get(p.stage) != "failed":
            marks[p.stage] = p.severity
    return marks


class Banner(Widget):
    """One line per problem (✗ failed, ! warning), the worst first; a click on a line shows
    its stage.  Hidden when the run had none."""

    DEFAULT_CSS = """
    Banner { height: auto; display: none; padding: 0 1; text-wrap: nowrap;
             text-overflow: ellipsis; }
    Banner.-shown { display: block; }
    Banner.-failed { background: $error 35%; }
    Banner.-warning { background: $warning 25%; }
    """

    #: The problems shown, the worst first (text from files escaped): bound from the panel.
    problems: reactive[tuple[Problem, ...]] = reactive(tuple, layout=True, init=False)

    def validate_problems(self, problems: Sequence[Problem]) -> tuple[Problem, ...]:
        order = {"failed": 0, "warning": 1}
        return tuple(sorted((Problem(p.stage, p.severity, printable(p.text)) for p in problems),
                            key=lambda p: order.get(p.severity, 2)))

    def watch_problems(self, problems: tuple[Problem, ...]) -> None:
        self.set_class(bool(problems), "-shown")
        worst = problems[0].severity if problems else None
        self.set_class(worst == "failed", "-failed")
        self.set_class(worst == "warning", "-warning")

    def _lines(self) -> list[Text]:
        out = []
        shown = self.problems if len(self.problems) <= MAX_LINES else \
            self.problems[: MAX_LINES - 1]
        for p in shown:
            t = Text(no_wrap=True, overflow="ellipsis")
            t.append(f"{MARKS.get(p.severity, '')} ", style="bold")
            t.append(p.text, style="bold" if p.severity == "failed" else "")
            out.append(t)
        rest = len(self.problems) - len(shown)
        if rest:
            stages = ", ".join(dict.fromkeys(p.stage for p in self.problems[len(shown):]))
            out.append(Text(f"… and {rest} more ({stages}): the stage bar marks them",
                            style="italic", no_wrap=True, overflow="ellipsis"))
        return out

    def get_content_height(self, container, viewport, width: int) -> int:
        return len(self._lines())

    def render(self) -> Text:
        return Text("\n").join(self._lines())

    def on_click(self, event: events.Click) -> None:
        y = event.y
        if 0 <= y < len(self.problems) and y < MAX_LINES:
            lines = self._lines()
            if y < len(lines) and not lines[y].plain.startswith("…"):
                self.post_message(StageSelected(self.problems[y].stage))
