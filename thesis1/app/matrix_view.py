"""A matrix in engineering notation, aligned, with as many digits as the width allows."""

from __future__ import annotations

import numpy as np
from rich.text import Text
from textual.geometry import Size
from textual.widget import Widget

from .format import matrix_lines


class MatrixView(Widget):
    """Re-lays the matrix out when its width changes (more decimals, or column blocks)."""

    DEFAULT_CSS = """
    MatrixView { width: 1fr; height: auto; }
    """

    def __init__(self, matrix: np.ndarray, **kwargs) -> None:
        super().__init__(**kwargs)
        self.matrix = np.atleast_2d(np.asarray(matrix, dtype=float))

    def show(self, matrix: np.ndarray) -> None:
        new = np.atleast_2d(np.asarray(matrix, dtype=float))
        shape_changed = new.shape != self.matrix.shape
        self.matrix = new
        self.refresh(layout=shape_changed)

    def lines(self, width: int) -> list[str]:
        return matrix_lines(self.matrix, max(10, width))

    def get_content_height(self, container: Size, viewport: Size, width: int) -> int:
        return len(self.lines(width))

    def render(self) -> Text:
        return Text("\n".join(self.lines(self.content_size.width)), no_wrap=True)
