"""A matrix in engineering notation, aligned, with as many digits as the width allows — the same
number of decimals for every matrix of the panel (:mod:`thesis1.present.tables`)."""

from __future__ import annotations

import numpy as np
from rich.text import Text
from textual.geometry import Size
from textual.widget import Widget

from ..present.format import fit_decimals
from ..present.tables import matrix_lines, screen


class MatrixView(Widget):
    """Re-lays the matrix out when its width changes (more decimals, or column blocks).

    ``peers`` is the list of the MatrixViews of one panel (this one included): they share one
    precision, the most decimals with which every one of them fits the width.
    """

    DEFAULT_CSS = """
    MatrixView { width: 1fr; height: auto; }
    """

    def __init__(self, matrix: np.ndarray, peers: list["MatrixView"] | None = None,
                 **kwargs) -> None:
        super().__init__(**kwargs)
        self.matrix = np.atleast_2d(np.asarray(matrix, dtype=float))
        self.peers = peers if peers is not None else [self]
        if self not in self.peers:
            self.peers.append(self)

    def show(self, matrix: np.ndarray) -> None:
        """Show ``matrix`` in place of the current one."""
        self.matrix = np.atleast_2d(np.asarray(matrix, dtype=float))
        self.refresh(layout=True)

    def decimals(self, width: int) -> int:
        """The panel's precision at ``width``."""
        return fit_decimals([p.matrix for p in self.peers], max(10, width))

    def lines(self, width: int) -> list[str]:
        width = max(10, width)
        return matrix_lines(self.matrix, screen(width, self.decimals(width)))

    def get_content_height(self, container: Size, viewport: Size, width: int) -> int:
        return len(self.lines(width))

    def render(self) -> Text:
        return Text("\n".join(self.lines(self.content_size.width)), no_wrap=True)
