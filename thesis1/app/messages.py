"""What the app's workers post back to the screen (typed messages; the workers never touch a
widget), and what its widgets post up to it."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from textual.message import Message

__all__ = ["Computed", "EngineFailed", "Compared", "CompareFailed", "Written", "WriteFailed",
           "StageSelected"]


class Computed(Message):
    """The engine ran: ``run`` (a :class:`~thesis1.stages.Run`) for edit ``generation``."""

    def __init__(self, run: Any, generation: int) -> None:
        super().__init__()
        self.run = run
        self.generation = generation


class EngineFailed(Message):
    """The engine raised (it promises not to): ``error`` is its one line."""

    def __init__(self, error: str, generation: int) -> None:
        super().__init__()
        self.error = error
        self.generation = generation


class Compared(Message):
    """The methods were compared on ``model`` (its name) and ``pole_set``: ``comparison``
    (:class:`~thesis1.analysis.compare.Comparison`) and its text."""

    def __init__(self, comparison: Any, text: str, model: str, pole_set: int) -> None:
        super().__init__()
        self.comparison = comparison
        self.text = text
        self.model = model
        self.pole_set = pole_set


class CompareFailed(Message):
    """The comparison could not be made: ``error`` says why; ``severity`` as notify takes."""

    def __init__(self, error: str, severity: str = "error") -> None:
        super().__init__()
        self.error = error
        self.severity = severity


class Written(Message):
    """The outputs were written: ``paths`` into ``outdir``, for ``why`` ("w" or plotter)."""

    def __init__(self, paths: list[Path], outdir: Path, why: str) -> None:
        super().__init__()
        self.paths = paths
        self.outdir = outdir
        self.why = why


class WriteFailed(Message):
    """Writing the outputs failed: ``error`` is the reason."""

    def __init__(self, error: str, why: str) -> None:
        super().__init__()
        self.error = error
        self.why = why


class StageSelected(Message):
    """A stage was clicked (a name on the stage bar, a line of the banner): show ``stage``."""

    def __init__(self, stage: str) -> None:
        super().__init__()
        self.stage = stage
