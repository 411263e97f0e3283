"""A progress bar on stderr for long batch computations (sweeps, long runs).

``with progress(total, "sweep") as bar: ... bar.advance(1)`` draws a rich progress bar when
stderr is a terminal and does nothing otherwise (a pipe or a file gets no control characters).
rich is imported only when a bar is drawn, so neither ``thesis1 --help`` nor a batch run into a
file imports it.
"""

from __future__ import annotations

import sys
from contextlib import contextmanager
from typing import Iterator


class _Silent:
    """The bar when stderr is not a terminal: counts, draws nothing."""

    def __init__(self, total: int):
        self.total = total
        self.completed = 0

    def advance(self, k: int = 1) -> None:
        """Count ``k`` more steps done."""
        self.completed += k


class _Bar(_Silent):
    """A rich bar: description, bar, done/total, elapsed and remaining time."""

    def __init__(self, total: int, bar, task):
        super().__init__(total)
        self._bar = bar
        self._task = task

    def advance(self, k: int = 1) -> None:
        """Count ``k`` more steps done and redraw."""
        super().advance(k)
        self._bar.update(self._task, advance=k)


def _is_terminal(stream) -> bool:
    try:
        return stream is not None and stream.isatty()
    except (AttributeError, ValueError, OSError):
        return False


@contextmanager
def progress(total: int, description: str, enabled: bool = True) -> Iterator[_Silent]:
    """A progress bar for ``total`` steps, labelled ``description``, on stderr.

    Parameters
    ----------
    total : int
        The number of steps the computation will take.
    description : str
        The label before the bar (``"sweep"``).
    enabled : bool
        False: no bar in any case (the output itself goes to the terminal).

    Yields
    ------
    object
        With ``advance(k=1)``, to be called as steps complete, and ``completed``, the count.
        The bar is removed when the block ends, interrupted or not.
    """
    if not enabled or not _is_terminal(sys.stderr):
        yield _Silent(total)
        return
    from rich.console import Console
    from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TextColumn,
                               TimeElapsedColumn, TimeRemainingColumn)

    bar = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                   TimeElapsedColumn(), TimeRemainingColumn(),
                   console=Console(file=sys.stderr), transient=True,
                   redirect_stdout=False, redirect_stderr=False)
    with bar:
        yield _Bar(total, bar, bar.add_task(description, total=total))
