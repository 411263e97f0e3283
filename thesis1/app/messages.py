"""The app's typed messages: what the output worker posts back (it never touches a widget),
and what the widgets post up to the screen.  The engine's runs, comparisons and validations
come back as their workers' results (``Worker.StateChanged``), not as messages."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from textual.message import Message

__all__ = ["Written", "WriteFailed", "StageSelected"]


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

