"""The app's typed messages: what the output worker posts back (it never touches a widget),
what the widgets post up to the screen, and what the screen says to the App (a notice).  The
engine's runs, comparisons and validations come back as their workers' results
(``Worker.StateChanged``), not as messages."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from textual.message import Message

__all__ = ["Written", "WriteFailed", "StageSelected", "Notice"]


@dataclass
class Written(Message):
    """The outputs were written: ``paths`` into ``outdir``, for ``why`` ("w" or plotter)."""

    paths: list[Path]
    outdir: Path
    why: str


@dataclass
class WriteFailed(Message):
    """Writing the outputs failed: ``error`` is the reason."""

    error: str
    why: str


@dataclass
class StageSelected(Message):
    """A stage was clicked (a name on the stage bar, a line of the banner): show ``stage``."""

    stage: str


@dataclass
class Notice(Message):
    """A notice for the App to show (a toast over the menu): ``text``, its ``title``,
    ``severity`` and ``timeout`` (None: the App's default); ``clear``: take back the last
    routine notice instead (it is answered)."""

    text: str = ""
    title: str = ""
    severity: str = "information"
    timeout: float | None = None
    clear: bool = False
