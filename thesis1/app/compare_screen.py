"""`c`: the comparison of the pole-placement methods (thesis1.methods.compare), as text."""

from __future__ import annotations

from rich.text import Text
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import VerticalScroll
from textual.widgets import Static

from .dialog import Dialog


class CompareScreen(Dialog[None]):
    """Shows ``Comparison.to_text()``; escape or `q` closes."""

    BINDINGS = [Binding("escape,q,c", "close", "close")]

    def __init__(self, title: str, text: str) -> None:
        super().__init__()
        self.title_text = title
        self.text = text

    def compose(self) -> ComposeResult:
        with VerticalScroll(id="compare-box"):
            yield Static(self.title_text, classes="modal-title", markup=False)
            yield Static(Text(self.text, no_wrap=True))

    def action_close(self) -> None:
        self.dismiss(None)
