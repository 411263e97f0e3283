"""The edit line under the INTER menu: the value being typed, and the reason it was refused."""

from __future__ import annotations

from textual import on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical
from textual.message import Message
from textual.widgets import Input, Static

from .inter import MenuRow


class EditLine(Vertical):
    """Shown while a parameter is edited.  Enter submits, escape gives up."""

    DEFAULT_CSS = """
    EditLine { height: auto; display: none; }
    EditLine.-active { display: block; }
    EditLine #edit-prompt { height: auto; text-style: bold; }
    EditLine Input { margin: 0; }
    EditLine #edit-error { height: auto; color: $error; text-style: bold; display: none; }
    EditLine #edit-error.-shown { display: block; }
    """

    BINDINGS = [Binding("escape", "cancel", "cancel edit", show=True)]

    class Submitted(Message):
        def __init__(self, row: MenuRow, text: str) -> None:
            super().__init__()
            self.row = row
            self.text = text

    class Cancelled(Message):
        pass

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.row: MenuRow | None = None

    def compose(self) -> ComposeResult:
        yield Static(id="edit-prompt", markup=False)
        yield Input(id="edit-input", compact=True)
        yield Static(id="edit-error", markup=False)

    def start(self, row: MenuRow, unit: str = "") -> None:
        self.row = row
        prompt = f"{row.key}-ENTER THE {row.label}" + (f" ({unit})" if unit else "")
        self.query_one("#edit-prompt", Static).update(prompt)
        self.refuse(None)
        inp = self.query_one(Input)
        inp.value = row.edit_text       # selected on focus: typing replaces it, as INTER asked
        self.add_class("-active")
        inp.focus()

    def refuse(self, reason: str | None) -> None:
        """Show why the value was refused (the old value stays), or clear it."""
        err = self.query_one("#edit-error", Static)
        err.update(f"refused: {reason}" if reason else "")
        err.set_class(bool(reason), "-shown")

    @property
    def active(self) -> bool:
        return self.has_class("-active")

    def stop(self) -> None:
        self.remove_class("-active")
        self.row = None

    @on(Input.Submitted)
    def _submitted(self, event: Input.Submitted) -> None:
        event.stop()
        if self.row is not None:
            self.post_message(self.Submitted(self.row, event.value))

    def action_cancel(self) -> None:
        self.stop()
        self.post_message(self.Cancelled())
