"""`s`: save the parameters back to the models file, or to a new file the user names.

The models that come with thesis1 (its own data/models.toml) are never written: the dialog
offers a copy in the current folder instead."""

from __future__ import annotations

from pathlib import Path

from textual import on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical
from textual.widgets import Input, Static

from ..printable import printable
from .dialog import Dialog


class SaveDialog(Dialog[str | None]):
    """Asks for the file: the one the models came from or, for the bundled models, a copy
    ``proposal`` in the current folder.  Another file that exists is only overwritten after a
    second enter; the bundled file is refused."""

    BINDINGS = [Binding("escape", "dismiss_none", "cancel")]

    def __init__(self, source: str, proposal: str | None = None,
                 protected: Path | None = None) -> None:
        super().__init__()
        self.source = source
        self.proposal = proposal or source
        self.protected = protected
        self._confirmed: str | None = None

    def compose(self) -> ComposeResult:
        with Vertical(id="save-box"):
            yield Static("Save parameters", classes="modal-title")
            if self.protected is not None:
                note = ("These are the models that come with thesis1 (its own "
                        "data/models.toml): they are not written.  Save a copy in the current "
                        "folder (or name another file); the app then edits the copy.")
            else:
                note = (f"The file {printable(self.source)} is read again and only what was "
                        f"edited here is written into it: other models, another editor's "
                        f"changes, comments and the numbers as written are kept (a value "
                        f"both changed is asked about).  It is replaced whole or not at all: "
                        f"a full disk or a kill leaves it as it was.  Name another file to "
                        f"save a copy (the app then edits the copy).")
            yield Static(note, classes="note", markup=False)
            yield Input(value=self.proposal, id="save-path", select_on_focus=False)
            yield Static("", id="save-warning", markup=False)

    def _is_protected(self, target: Path) -> bool:
        if self.protected is None:
            return False
        try:
            return target.resolve() == self.protected.resolve()
        except OSError:
            return False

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
            warn.update(f"{printable(text)} is a directory: give a file name")
            return
        if self._is_protected(target):
            warn.update(f"{printable(text)} is thesis1's own data file: give a file in your folder, "
                        f"e.g. {self.proposal}")
            return
        same = target.resolve() == Path(self.source).resolve()
        if target.exists() and not same and self._confirmed != text:
            self._confirmed = text
            warn.update(f"{printable(text)} exists and is not the models file: enter again to overwrite")
            return
        self.dismiss(str(target))

    def action_dismiss_none(self) -> None:
        self.dismiss(None)
