"""`?`: the keys, as THESIS1's INTER would have listed them."""

from __future__ import annotations

from typing import Sequence

from rich.table import Table
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import VerticalScroll
from textual.widgets import Static

from .dialog import Dialog


class HelpScreen(Dialog[None]):
    """Lists the keys; escape, `q` or `?` closes it."""

    BINDINGS = [Binding("escape,q,question_mark", "close", "close", show=True)]

    def __init__(self, keys: Sequence[tuple[str, str]], intro: str = "") -> None:
        super().__init__()
        self.keys = list(keys)
        self.intro = intro

    def compose(self) -> ComposeResult:
        table = Table.grid(padding=(0, 2))
        table.add_column(style="bold", no_wrap=True)
        table.add_column()
        for key, what in self.keys:
            table.add_row(key, what)
        with VerticalScroll(id="help-box"):
            yield Static("thesis1 — keys", classes="modal-title")
            if self.intro:
                yield Static(self.intro, classes="note", markup=False)
            yield Static(table)

    def action_close(self) -> None:
        self.dismiss(None)
