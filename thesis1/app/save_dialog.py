"""`s`: save the parameters back to the models file, or to a new file the user names."""

from __future__ import annotations

from pathlib import Path

from textual import on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical
from textual.widgets import Input, Static

from .dialog import Dialog


class SaveDialog(Dialog[str | None]):
    """Asks for the file (default: the one the models came from).  Another file that exists
    is only overwritten after a second enter."""

    BINDINGS = [Binding("escape", "dismiss_none", "cancel")]

    def __init__(self, source: str) -> None:
        super().__init__()
        self.source = source
        self._confirmed: str | None = None

    def compose(self) -> ComposeResult:
        with Vertical(id="save-box"):
            yield Static("Save parameters — enter saves, escape cancels", classes="modal-title")
            yield Static("The edited [[model]] tables are updated in place; comments and "
                         "layout are kept.  Name another file to save a copy.",
                         classes="note", markup=False)
            yield Input(value=self.source, id="save-path")
            yield Static("", id="save-warning", markup=False)

    @on(Input.Submitted)
    def _submitted(self, event: Input.Submitted) -> None:
        event.stop()
        text = event.value.strip()
        warn = self.query_one("#save-warning", Static)
        if not text:
            warn.update("give a file name")
            return
        target = Path(text).expanduser()
        if target.is_dir():
            warn.update(f"{text} is a directory: give a file name")
            return
        same = target.resolve() == Path(self.source).resolve()
        if target.exists() and not same and self._confirmed != text:
            self._confirmed = text
            warn.update(f"{text} exists and is not the models file: enter again to overwrite")
            return
        self.dismiss(str(target))

    def action_dismiss_none(self) -> None:
        self.dismiss(None)
